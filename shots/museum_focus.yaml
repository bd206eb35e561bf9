# yaml-language-server: $schema=../schemas/shot.schema.json
# Museum walkthrough (paper, section 5.1, Figures 5-7), strategy (a): the focusing task
# alone. The camera keeps the visitor's bounding sphere centred at a constant size
# (3 dof) and chases her: when she turns round the end of the partition it cuts the
# corner, the partition comes between them and the camera goes through it. The trolley
# hides her too. Same start, task and control in museum_static and museum_full.
name: museum_focus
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
  - kind: level_horizon
    weight: 4.0
output:
  visibility: [visitor]
expect:
  converged: true
  clearance: -0.2   # the paper's failure: focusing alone drives the camera into the partition
