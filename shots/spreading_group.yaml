# yaml-language-server: $schema=../schemas/shot.schema.json
# Group framing: three people walk apart and the camera keeps all three heads in frame,
# their bounding box filling 45 % of the frame (policy dolly: by moving back and
# turning), every head at least 2 % of the frame from an edge (solver qp: hard rows).
name: spreading_group
scene: ../scenes/three_walkers.yaml
camera:
  fov: 50
  resolution: [640, 360]
  position: [0.0, -2.2, 1.6]
  look_at: [0.0, 0.2, 1.5]
timing: {duration: 8.0, dt: 0.02, fps: 25}
task:
  - kind: group
    name: heads
    targets:
      - {at: ann.head, radius: 0.12}
      - {at: ben.head, radius: 0.12}
      - {at: cat.head, radius: 0.12}
    desired: {fraction: [[0.5, 0.4]], size: 0.45}
    margin: 0.02
    distance: [1.5, 12.0]
control:
  gain: 1.5
  feedforward: 1.0
  max_linear: 2.0
  max_angular: 60
  max_linear_accel: 2.0
  max_angular_accel: 90
  smooth_start: 3.0
secondary:
  - kind: height_band
    low: 1.2
    high: 2.5
expect:
  converged: true
  motion: {acc_linear: 2.0, acc_angular: 90, chatter: 0, zigzag: 0, first_step: 0.05}
