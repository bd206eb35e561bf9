# Breaks: the camera looks straight down while 'up' is the default +z, so the
# viewing direction is parallel to 'up' and no orientation follows from look_at.
scene: scenes/board.yaml
camera:
  fov: 60
  position: [0.0, -1.0, 3.0]
  look_at: [0.0, -1.0, 1.0]
timing: {duration: 0.1}
task:
  - kind: point
    point: board.tl
    desired: {normalized: [[0.0, 0.0]]}
