# yaml-language-server: $schema=../schemas/shot.schema.json
# The dolly zoom ("vertigo"): the camera dollies back from the ball while the lens zooms
# in, holding the ball centred at its size (the sphere task, 3 rows over 7 axes with the
# zoom); the background (pillars, the far "moon", the back wall) swells behind it.
# The dolly is a secondary task (move_toward a point behind the camera): in the null
# space of the ball's features it can only move back with a zoom that compensates.
name: dolly_zoom
scene: ../scenes/vertigo.yaml
camera:
  fov: 50
  resolution: [480, 270]
  position: [0.0, -2.5, 1.3]
  look_at: [0.0, 0.0, 1.3]
timing: {duration: 4.0, dt: 0.02, fps: 25}
task:
  - kind: sphere
    name: ball
    object: ball
    desired: {fraction: [[0.5, 0.5]], size: 0.12}   # centred, R / distance = 0.12 (2.5 m)
control:
  gain: 2.0
  smooth_start: 3.0
  max_linear: 2.0
  max_linear_accel: 2.0     # m/s^2 (solver qp): the dolly eases in and out
  zoom: {fov: [15, 55], max_rate: 0.6}
secondary:
  - kind: move_toward
    name: dolly
    position: [0.0, -7.0, 1.3]
    weight: 0.8
expect:
  converged: true
  motion: {acc_linear: 2.01, chatter: 0, zigzag: 0, first_step: 0.01}
