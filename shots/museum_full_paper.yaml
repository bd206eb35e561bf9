# yaml-language-server: $schema=../schemas/shot.schema.json
# The paper-faithful run of museum_full.yaml: the gradient-projection law of eq. 9 with its
# barrier costs (control.solver: projection), kept to compare with the task-priority
# solver (README, "The two solvers"). Its velocity chatters near the constraints.
# Museum walkthrough (paper, section 5.1, Figures 5-7), strategy (c): the focusing task
# plus occlusion avoidance of the static scene, predicted occlusion by the moving
# trolley (paper, section 3.2: the avoidance starts 2.5 s before the trolley reaches the
# line of sight, at full strength when it gets there) and obstacle avoidance: the
# visitor is at least 95 % visible on every frame and the camera stays clear of every
# surface.
name: museum_full_paper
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
  profile: paper  # the GI 2000 law: gradient projection, no motion limits
  gain: 2.0
  feedforward: 1.0
  max_linear: 2.0
  max_angular: 90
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
    release: 0  # the paper's law: the amplitude follows the prediction at once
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
    - {target: visitor, min: 0.98}
  clearance: 0.3
  golden: {metrics: 1.0e-3}   # visible fractions: another host's renderer may flip pixels
