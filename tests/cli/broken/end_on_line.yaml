# Breaks: a line seen end-on: it passes through the camera centre (was 'behind the camera').
scene: scenes/board.yaml
camera:
  fov: 60
  position: [-0.2, -0.011, 3.0]
  look_at: [0.0, 0.0, 1.0]
timing: {duration: 0.1}
task:
  - kind: line
    through: [board.tl, board.bl]
    desired: {values: [0.0, 90.0]}
