# yaml-language-server: $schema=../schemas/shot.schema.json
# With the task-priority solver (control.solver: qp): the speed
# limits, the acceleration limits (3 m/s^2, 180 deg/s^2) and the obstacle velocity
# dampers are hard inequalities, so the camera cannot switch direction between steps
# (the projection law chatters here: see corridor_paper.yaml).
# Following a walker down an L-shaped corridor (paper, section 5.2, Figure 8). The
# primary task keeps the walker's chest at the centre of the image (2 dof); three
# secondary tasks share the 4 dof left: hold the camera 3.5 m from the walker, keep it
# off the walls, and keep the corner of the corridor off the walker. When the walker
# turns right the corner would hide her from 3.5 m away: the camera closes in on the
# corner (under 2.5 m from her), swings round it, and falls back to 3.5 m behind her.
name: corridor
scene: ../scenes/corridor.yaml
camera:
  fov: 60
  resolution: [640, 480]
  position: [-7.5, 0.0, 1.6]
  look_at: [-4.0, 0.0, 1.25]
timing: {duration: 13.0, dt: 0.02, fps: 25}
task:
  - kind: point
    name: walker
    point: walker.shoulders
    desired: {fraction: [[0.5, 0.5]]}
control:
  # Figure 8 under the task-priority solver with acceleration bounds: the paper's
  # merged tasks, kept as they were tuned (under the cinematic profile's distance band
  # the walker is lost at the corner: issue 24)
  profile: paper
  gain: 2.0
  feedforward: 1.0
  lock: [vy, wz]
  max_linear: 2.0
  max_angular: 90
  solver: qp
  max_linear_accel: 3.0
  max_angular_accel: 180
secondary:
  - kind: keep_distance
    target: walker.eyes
    distance: 3.5
    weight: 4.0
  - kind: avoid_obstacles
    weight: 0.5
    influence: 0.6
    targets: [walker, walker_head]
  - kind: avoid_occlusions
    name: corner
    targets: [walker.top, walker, walker.bottom]
    occluders: [corner]
    alpha: 1.0
    beta: 30.0
    weight: 16.0
    margin: 1.0                      # a wide depth gate: a smooth onset as she passes the corner
output:
  visibility: [walker]
expect:
  converged: true
  visibility:
    - {target: walker, min: 0.996}
  clearance: 0.3
  motion: {acc_linear: 3.01, acc_angular: 180.01, chatter: 0, zigzag: 0}   # the bounds, to rounding
  golden: {metrics: 1.0e-3}
