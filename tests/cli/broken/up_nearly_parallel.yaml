# Breaks: an 'up' only 1e-8 away from the viewing direction (straight down).
scene: scenes/board.yaml
camera:
  fov: 60
  position: [0.0, 0.0, 3.0]
  look_at: [0.0, 0.0, 1.0]
  up: [1.0e-8, 0.0, 1.0]
timing: {duration: 0.1}
task:
  - kind: point
    point: board.tl
    desired: {normalized: [[0.0, 0.0]]}
