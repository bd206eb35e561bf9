# Breaks: a lens focal length and a fov at once (which one?).
scene: scenes/board.yaml
camera:
  fov: 40
  lens: {focal_length: 35, sensor: super35}
  position: [0.0, -1.5, 1.0]
  look_at: [0.0, 0.0, 1.0]
timing: {duration: 2.0}
task:
  - kind: point
    point: board.tl
    desired: {normalized: [[0.0, 0.0]]}
