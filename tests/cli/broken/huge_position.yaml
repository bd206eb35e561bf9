# Breaks: a camera position of 1e300 m (finite, but absurd).
scene: scenes/board.yaml
camera:
  fov: 60
  position: [1.0e+300, -1.5, 1.0]
  look_at: [0.0, 0.0, 1.0]
timing: {duration: 0.1}
task:
  - kind: point
    point: board.tl
    desired: {normalized: [[0.0, 0.0]]}
