# Breaks: a lens with a focal length of 0 mm.
scene: scenes/board.yaml
camera:
  lens: {focal_length: 0}
  position: [0.0, -1.5, 1.0]
  look_at: [0.0, 0.0, 1.0]
timing: {duration: 2.0}
task:
  - kind: point
    point: board.tl
    desired: {normalized: [[0.0, 0.0]]}
