# Breaks: a circle feature whose plane normal is the zero vector.
scene: scenes/board.yaml
camera:
  fov: 60
  position: [0.0, -1.5, 1.0]
  look_at: [0.0, 0.0, 1.0]
timing: {duration: 0.1}
task:
  - kind: circle
    centre: board
    normal: [0.0, 0.0, 0.0]
    radius: 0.1
    desired: {values: [0.0, 0.0, 0.01, 0.0, 0.01]}
