# Breaks: four different points all desired at one image spot (flew 341 m away).
scene: scenes/board.yaml
camera:
  fov: 60
  position: [0.0, -1.5, 1.0]
  look_at: [0.0, 0.0, 1.0]
timing: {duration: 0.1}
task:
  - kind: points
    points: [board.tl, board.tr, board.br, board.bl]
    desired: {pixels: [[320, 240], [320, 240], [320, 240], [320, 240]]}
