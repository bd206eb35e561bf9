# Breaks: auto-focus on an object the scene lacks.
scene: scenes/board.yaml
camera:
  lens:
    focal_length: 50
    focus: {target: ghost.head}
  position: [0.0, -1.5, 1.0]
  look_at: [0.0, 0.0, 1.0]
timing: {duration: 2.0}
task:
  - kind: point
    point: board.tl
    desired: {normalized: [[0.0, 0.0]]}
