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
secondary:
  - kind: avoid_obstacles
    weight: 0.5
    influence: 0.5
    targets: [Forklift]
  - kind: level_horizon
    weight: 4.0
expect:
  converged: true
