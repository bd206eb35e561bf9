# yaml-language-server: $schema=../schemas/shot.schema.json
# With the task-priority solver (control.solver: qp): the speed
# limits, the acceleration limits (3 m/s^2, 180 deg/s^2) and the obstacle velocity
# dampers are hard inequalities, so the camera cannot switch direction between steps
# (the projection law chatters here: see museum_full_paper.yaml).
# Museum walkthrough (paper, section 5.1, Figures 5-7), strategy (c): the focusing task
# plus occlusion avoidance of the static scene, predicted occlusion by the moving
# trolley (paper, section 3.2: the avoidance starts 2.5 s before the trolley reaches the
# line of sight, at full strength when it gets there) and obstacle avoidance: the
# visitor is at least 95 % visible on every frame and the camera stays clear of every
# surface.
name: museum_full
scene: ../scenes/museum.yaml
camera:
  fov: 60
  resolution: [640, 480]
  position: [-7.2, -1.0, 1.7]
  look_at: [-6.0, 2.2, 1.1]
timing: {duration: 18.0, dt: 0.02, fps: 25}
task:
  - kind: sphere
    name: focus
    object: focus
    desired:
      from_camera: {position: [-7.2, -1.0, 1.7], look_at: [-6.0, 2.2, 1.1]}
control:
  gain: 2.0
  feedforward: 1.0
  max_linear: 2.0
  max_angular: 90
  solver: qp
  max_linear_accel: 3.0
  max_angular_accel: 180
secondary:
  - kind: avoid_occlusions
    name: static_occluders
    targets: [visitor.top, visitor, visitor.bottom]
    occluders: [partition, painting_p1, painting_p2, plinth, statue, showcase, bench]
    alpha: 1.0
    beta: 30.0
    weight: 2.0
  - kind: predict_occlusions
    name: moving_occluders
    targets: [visitor.top, visitor, visitor.bottom]
    occluders: [trolley]
    alpha: 3.0
    beta: 15.0
    horizon: 2.5
    weight: 4.0
  - kind: avoid_obstacles
    weight: 0.5
    influence: 1.0
    targets: [visitor, visitor_head]
  - kind: level_horizon
    weight: 4.0
output:
  visibility: [visitor]
expect:
  converged: true
  visibility:
    - {target: visitor, min: 0.97, share_below: 0.0}   # 0.972: the jerk-limited camera lags the trolley a little more (0.997 with acceleration bounds only)
  clearance: 0.3
  motion: {acc_linear: 3.01, acc_angular: 180.01, chatter: 0, zigzag: 0, first_step: 0.061}
  golden: {metrics: 1.0e-3}   # visible fractions: another host's renderer may flip pixels
