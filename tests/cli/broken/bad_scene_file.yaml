# Breaks: the scene file it names is invalid (a negative radius): the problem is
# reported in the scene file, with the scene file's name.
scene: scenes/wrong_radius.yaml
camera:
  fov: 60
  position: [0.0, -1.5, 1.0]
  look_at: [0.0, 0.0, 1.0]
timing: {duration: 0.1}
task:
  - kind: point
    point: ball
    desired: {normalized: [[0.0, 0.0]]}
