# yaml-language-server: $schema=../schemas/shot.schema.json
# Figure 10 of Marchand & Courty (2000), "photography": the camera moves to where the
# target is well lit, using the rendered image itself. A focusing task keeps the ball
# centred at a constant apparent size (3 dof); in the remaining null space the camera
# climbs the mean intensity of the ball's pixels (image in the loop, 160 x 120 control
# image). It starts on the dim side (a thin lit crescent) and swings round the ball
# until it sits between the ball and the light, on the ball-light axis. The horizon is
# kept level (the roll about the optical axis is also free and does not change the
# intensity).
name: light_sphere
scene: ../scenes/light_sphere.yaml
camera:
  fov: 50
  resolution: [640, 480]
  position: [-1.434, 2.048, 1.2]    # 2.5 m from the ball, 125 deg away from the light
  look_at: [0.0, 0.0, 1.0]
timing: {duration: 12.0, dt: 0.04, fps: 25}
task:
  - kind: sphere
    name: ball
    object: ball
    desired: {fraction: [[0.5, 0.5]], size: 0.12}   # centred, R / distance = 0.12 (2.5 m)
control:
  profile: paper  # Figure 10 as the paper computes it (uniform speed saturation)
  gain: 2.0
  max_linear: 1.0
secondary:
  - kind: maximize_intensity
    name: light
    target: ball
    weight: 30.0
    resolution: [160, 120]
  - kind: level_horizon
    weight: 4.0
expect:
  converged: true
  golden: {position: 1.0e-3, angle: 0.05, metrics: 1.0e-3}   # the image is in the loop: another host's renderer may flip pixels
