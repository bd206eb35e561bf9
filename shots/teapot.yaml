# yaml-language-server: $schema=../schemas/shot.schema.json
# Figure 11 of Marchand & Courty (2000): light the teapot. A focusing task keeps the
# teapot's bounding sphere (an invisible object) centred at a constant apparent size;
# in its null space the camera climbs the mean intensity of the teapot's pixels (image
# in the loop, 160 x 120), from a start where the light is behind the teapot.
name: teapot
scene: ../scenes/teapot.yaml
camera:
  fov: 50
  resolution: [640, 480]
  position: [-1.373, 0.751, 0.6]    # 1.6 m from the centre, 130 deg away from the light
  look_at: [0.04, 0.0, 0.236]
timing: {duration: 12.0, dt: 0.04, fps: 25}
task:
  - kind: sphere
    name: bounds
    object: bounds
    desired: {fraction: [[0.5, 0.5]], size: 0.3}   # centred, R / distance = 0.3 (1.67 m)
control:
  profile: paper  # Figure 10 as the paper computes it (uniform speed saturation)
  gain: 2.0
  max_linear: 1.0
secondary:
  - kind: maximize_intensity
    name: light
    target: teapot
    weight: 30.0
    resolution: [160, 120]
  - kind: level_horizon
    weight: 4.0
expect:
  converged: true
  golden: {position: 1.0e-3, angle: 0.05, metrics: 1.0e-3}   # the image is in the loop: another host's renderer may flip pixels
