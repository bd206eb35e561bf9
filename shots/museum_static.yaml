# yaml-language-server: $schema=../schemas/shot.schema.json
# Museum walkthrough (paper, section 5.1, Figures 5-7), strategy (b): the focusing task
# plus occlusion avoidance of the static scene (the partition, its paintings and the
# exhibits; the outer walls can never come between two points inside the room). The
# camera swings round the end of the partition with the visitor, but it does not know
# about the trolley, which hides her legs when it is pushed across behind her (t = 5.5 s).
# The three points of the visitor keep her whole body, not only its centre, clear.
name: museum_static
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
  # the paper's strategy alone: under the automatic guide (plan: auto) neither failure
  # shows (clearance 0.31 m, the visitor at least 0.997 visible on every frame)
  plan: "off"
secondary:
  - kind: avoid_occlusions
    name: static_occluders
    targets: [visitor.top, visitor, visitor.bottom]
    occluders: [partition, painting_p1, painting_p2, plinth, statue, showcase, bench]
    alpha: 1.0
    beta: 30.0
    weight: 2.0
  - kind: level_horizon
    weight: 4.0
output:
  visibility: [visitor]
