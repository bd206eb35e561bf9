# Breaks: a focus distance and an auto-focus target at once.
scene: scenes/board.yaml
camera:
  lens:
    focal_length: 50
    focus: {distance: 2.0, target: board.tl}
  position: [0.0, -1.5, 1.0]
  look_at: [0.0, 0.0, 1.0]
timing: {duration: 2.0}
task:
  - kind: point
    point: board.tl
    desired: {normalized: [[0.0, 0.0]]}
