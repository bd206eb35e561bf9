# A short 4-point positioning shot: fast enough for every CLI test.
name: tiny
scene: board.yaml
camera:
  fov: 60
  resolution: [64, 48]
  position: [0.3, -1.6, 1.2]
  look_at: [0.0, 0.0, 1.0]
timing: {duration: 0.5, dt: 0.01, fps: 10}
task:
  - kind: points
    name: corners
    points: [board.tl, board.tr, board.br, board.bl]
    desired:
      from_camera: {position: [0.0, -1.2, 1.0], look_at: [0.0, 0.0, 1.0]}
control:
  gain: 2.0
