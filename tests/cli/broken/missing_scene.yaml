# Breaks: the scene file does not exist.
scene: scenes/no_such_scene.yaml
camera:
  fov: 60
  position: [0.0, -1.5, 1.0]
  look_at: [0.0, 0.0, 1.0]
timing: {duration: 0.1}
task:
  - kind: point
    point: board
    desired: {normalized: [[0.0, 0.0]]}
