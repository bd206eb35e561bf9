# Breaks: a reference to an object the scene does not have ('bord' for 'board').
scene: scenes/board.yaml
camera:
  fov: 60
  position: [0.0, -1.5, 1.0]
  look_at: [0.0, 0.0, 1.0]
timing: {duration: 0.1}
task:
  - kind: points
    points: [board.tl, bord.tr]
    desired: {normalized: [[-0.1, -0.1], [0.1, -0.1]]}
