# Breaks: avoid_obstacles with influence 1e150 (an OverflowError).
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
secondary:
  - {kind: avoid_obstacles, obstacles: [board], influence: 1.0e+150}
