# Breaks: dt 1e-7 over 1 s: ten million control steps.
scene: scenes/board.yaml
camera:
  fov: 60
  position: [0.0, -1.5, 1.0]
  look_at: [0.0, 0.0, 1.0]
timing: {duration: 1.0, dt: 1.0e-7}
task:
  - kind: point
    point: board.tl
    desired: {normalized: [[0.0, 0.0]]}
