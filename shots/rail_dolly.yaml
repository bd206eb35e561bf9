# yaml-language-server: $schema=../schemas/shot.schema.json
# A rail-dolly tracking shot: the camera rides a curved rail along the room (solver qp:
# the rail is a hard constraint) and keeps abreast of the walker (auto), while the
# image task keeps her head on the left third, looking where she goes.
name: rail_dolly
scene: ../scenes/room_walk.yaml
camera:
  fov: 50
  resolution: [640, 360]
  position: [-3.5, -2.0, 1.5]
  look_at: [-3.0, 1.0, 1.5]
timing: {duration: 8.0, dt: 0.02, fps: 25}
task:
  - kind: point
    name: head
    point: walker.head
    desired: {fraction: [[0.4, 0.45]]}
control:
  gain: 2.0
  feedforward: 1.0
  max_linear: 1.5
  max_angular: 60
  max_linear_accel: 2.0
  max_angular_accel: 120
secondary:
  - kind: dolly
    rail: [[-3.5, -2.0, 1.5], [0.0, -2.4, 1.5], [3.5, -2.0, 1.5]]
    auto: walker
    weight: 1.0
expect:
  # no 'converged': the walker is still walking when the shot ends, and the dolly brakes
  # for the rail's end in its last 0.4 s (the head drifts to 0.0017 off its mark, shaped
  # law); the framing gate holds the whole shot
  framing: {after: 1.0, fraction: 0.045}
  motion: {acc_linear: 2.0, chatter: 0, zigzag: 0}
