# yaml-language-server: $schema=../schemas/shot.schema.json
# Keep the ball centred at a constant apparent size (3 dof) while a secondary task
# draws the camera toward a point behind the ball: the camera swings around the ball
# in the null space of the focusing task, which stays satisfied all along. A second
# secondary task keeps the horizon level (the null space would otherwise let it roll).
name: focus_sphere
scene: ../scenes/sphere_plinth.yaml
camera:
  fov: 55
  resolution: [640, 480]
  position: [0.4, -2.6, 1.6]
  look_at: [0.0, 0.0, 1.3]
timing: {duration: 8.0, dt: 0.01, fps: 25}
task:
  - kind: sphere
    name: ball
    object: ball
    desired: {fraction: [[0.5, 0.5]], size: 0.12}   # centred, R / distance = 0.12 (2.5 m)
control:
  gain: 2.0
secondary:
  - kind: move_toward
    name: swing
    position: [2.5, 2.5, 2.0]
    weight: 0.4
  - kind: level_horizon
    weight: 6.0
