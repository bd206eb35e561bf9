# Breaks: 'fov: true', a boolean where a number is wanted (it ran as 1 degree).
scene: scenes/board.yaml
camera:
  fov: true
  position: [0.0, -1.5, 1.0]
  look_at: [0.0, 0.0, 1.0]
timing: {duration: 0.1}
task:
  - kind: point
    point: board.tl
    desired: {normalized: [[0.0, 0.0]]}
