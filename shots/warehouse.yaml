# yaml-language-server: $schema=../schemas/shot.schema.json
# Follow the forklift of a glTF layout (scenes/warehouse.glb) down the aisles: its seat
# (an empty of the file, now an anchor) held at the centre of the frame, the feed-forward
# from the node animation cancelling the lag, the camera kept off the shelves.
name: warehouse
scene: ../scenes/warehouse.yaml
camera:
  fov: 70
  resolution: [640, 480]
  position: [-10.0, -6.0, 2.6]
  look_at: [-8.0, -1.0, 1.0]
timing: {duration: 10.0, dt: 0.02, fps: 10}
task:
  - kind: point
    name: seat
    point: Forklift.Seat
    desired: {fraction: [[0.7, 0.6]]}
  - kind: depth
    name: distance
    point: Forklift.Seat
    desired: {values: [5.0]}
control:
  gain: 2.0
  feedforward: 1.0
  max_linear: 3.0
  max_linear_accel: 3.0     # m/s^2 (solver qp): no jump at the first step nor at the
  max_angular_accel: 90     # deg/s^2  forklift's corners (its path turns at t = 4 and 6 s)
secondary:
  - kind: avoid_obstacles
    weight: 0.5
    influence: 0.5
    targets: [Forklift]
  - kind: level_horizon
    weight: 4.0
expect:
  converged: true
  clearance: 0.3
  motion: {acc_linear: 3.01, acc_angular: 115.0, chatter: 0, zigzag: 0, first_step: 0.07}
