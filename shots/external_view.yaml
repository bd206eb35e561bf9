# yaml-language-server: $schema=../schemas/shot.schema.json
# External view (over the shoulder): Alice is the subject, seen past Bob's shoulder.
# The line of interest runs from Alice to Bob; the camera keeps to its right side
# (the 180-degree rule): Alice left of centre, Bob's shoulder near the right edge.
name: external_view
scene: ../scenes/two_characters.yaml
camera:
  fov: 50
  position: [2.4, -1.3, 1.7]
  look_at: [-0.5, 0.0, 1.45]
timing: {duration: 6.0, dt: 0.01, fps: 25}
move:
  kind: external_view
  subject: alice.head
  other: bob.shoulder
  side: right
  at: [0.4, 0.4]
  other_at: [0.85, 0.6]
control:
  max_linear_accel: 3.0  # m/s^2 (solver qp): no jump at the first step
  max_angular_accel: 180
  gain: 1.5
