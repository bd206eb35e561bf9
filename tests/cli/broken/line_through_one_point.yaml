# Breaks: a line feature 'through' the same point twice (no direction).
scene: scenes/board.yaml
camera:
  fov: 60
  position: [0.0, -1.5, 1.0]
  look_at: [0.0, 0.0, 1.0]
timing: {duration: 0.1}
task:
  - kind: line
    through: [board.tl, board.tl]
    desired: {values: [0.0, 0.0]}
