# yaml-language-server: $schema=../schemas/shot.schema.json
# Following a walker through a cluttered room (issue 11, items 4-5): 26 pillars, crates
# and shelves, and a cart that crosses her path right behind her at t = 6.6 s. The
# primary task keeps her chest at the centre of the image (2 dof). The camera's path is
# planned before it moves (follow_plan): every 0.25 s, positions 2.25-3.75 m from her are
# scored for a clear sight line to her whole body, clearance, the set 3 m and being
# behind her; the cheapest sequence is smoothed under 1 m/s^2 and followed. She starts
# in a corner with a wall behind her: the camera starts at her side, eases in over 2.5 s
# and swings round behind her when there is room. Obstacle avoidance is a safety net;
# the horizon is kept level.
name: clutter_follow
scene: ../scenes/clutter_room.yaml
camera:
  fov: 60
  resolution: [640, 480]
  position: [-2.7, -2.5, 1.6]
  look_at: [-5.6, -3.2, 1.1]
timing: {duration: 14.5, dt: 0.02, fps: 25}
task:
  - kind: point
    name: walker
    point: walker.chest
    desired: {fraction: [[0.5, 0.5]]}
control:
  gain: 2.0
  feedforward: 1.0
  max_linear: 2.0
  max_angular: 90
secondary:
  - kind: follow_plan
    name: guide
    target: walker.chest
    distance: 3.0
    bearing: behind
    ease_in: 2.5
    weight: 3.0
  - kind: avoid_obstacles
    weight: 0.5
    influence: 0.3
    targets: [walker, walker_head]
  - kind: level_horizon
    weight: 4.0
output:
  visibility: [walker]
expect:
  converged: true
  visibility:
    - {target: walker, below: 0.95, share_below: 0.05}
  clearance: 0.1
  motion: {acc_linear: 3.0, chatter: 0, zigzag: 0}
  distance:
    - {target: walker, range: [2.1, 3.9], after: 1.0}
  golden: {metrics: 1.0e-3}
