# Breaks: a desired frame fraction of 1e300 (final_error was written as Infinity).
scene: scenes/board.yaml
camera:
  fov: 60
  position: [0.0, -1.5, 1.0]
  look_at: [0.0, 0.0, 1.0]
timing: {duration: 0.1}
task:
  - kind: point
    point: board.tl
    desired: {fraction: [[1.0e+300, 0.5]]}
