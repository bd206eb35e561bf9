# Breaks: output.visibility names an object the scene does not have.
scene: scenes/board.yaml
camera:
  fov: 60
  position: [0.0, -1.5, 1.0]
  look_at: [0.0, 0.0, 1.0]
timing: {duration: 0.1}
task:
  - kind: point
    point: board.tl
    desired: {normalized: [[0.0, 0.0]]}
output:
  visibility: [ghost]
