# Breaks: a value of the wrong type (a duration must be a number, not text).
scene: scenes/board.yaml
camera:
  fov: 60
  position: [0.0, -1.5, 1.0]
  look_at: [0.0, 0.0, 1.0]
timing:
  duration: long
task:
  - kind: point
    point: board.tl
    desired: {normalized: [[0.0, 0.0]]}
