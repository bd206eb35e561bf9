# Breaks: three independent problems; each must get its own line, in file order.
scene: scenes/board.yaml
camera:
  fov: 60
  position: [0.0, -1.5]
  look_at: [0.0, 0.0, 1.0]
timing: {duration: 0.1, dt: 0}
task:
  - kind: point
    point: board.tl
    desired: {normalized: [[0.0, 0.0]]}
control:
  interaction: sometimes
