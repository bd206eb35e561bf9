# Breaks: fps 1e5 over 10 s: a million frames (fps 1e9 tried to allocate 45 GiB).
scene: scenes/board.yaml
camera:
  fov: 60
  position: [0.0, -1.5, 1.0]
  look_at: [0.0, 0.0, 1.0]
timing: {duration: 10.0, fps: 1.0e+5}
task:
  - kind: point
    point: board.tl
    desired: {normalized: [[0.0, 0.0]]}
