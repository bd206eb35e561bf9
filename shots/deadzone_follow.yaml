# yaml-language-server: $schema=../schemas/shot.schema.json
# A dead-zone follow on a tripod: while the character shuffles about on the spot the
# camera does not move at all (her head stays inside the dead zone); when she walks
# off, the correction rises smoothly across the soft zone, and the hard limits (solver
# qp) keep her head from ever getting closer to the edge than 0.22 of the frame.
name: deadzone_follow
scene: ../scenes/wanderer.yaml
camera:
  fov: 50
  resolution: [640, 360]
  position: [0.0, -3.0, 1.6]
  look_at: [-2.0, 1.0, 1.55]
timing: {duration: 9.0, dt: 0.02, fps: 25}
task:
  - kind: point
    name: head
    point: walker.head
    desired: {fraction: [[0.5, 0.45]]}
    zone:
      dead: [0.08, 0.1]
      soft: [0.2, 0.2]
      hard: [0.28, 0.3]
control:
  rig: tripod
  gain: 1.0
  feedforward: 0.0                 # a lazy operator: the hard limits catch her
  max_angular: 60
  max_angular_accel: 120
expect:   # not 'converged': she walks on at the end, outside the dead zone
  motion: {acc_angular: 120, chatter: 0, zigzag: 0}
