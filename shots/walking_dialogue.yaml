# yaml-language-server: $schema=../schemas/shot.schema.json
# Over the shoulder, one speaker walking: Alice walks round her side of the table while
# she talks; the camera keeps her left of centre past Bob's shoulder (external_view),
# at its starting distance from her, on the right side of the line of interest (the
# 180-degree rule), with feed-forward on her motion.
name: walking_dialogue
scene: ../scenes/walking_dialogue.yaml
camera:
  fov: 50
  resolution: [640, 360]
  position: [1.6, -1.63, 1.97]
  look_at: [-0.49, 0.44, 1.41]
timing: {duration: 6.0, dt: 0.02, fps: 25}
move:
  kind: external_view
  subject: alice.head
  other: bob.shoulder
  side: right
  at: [0.4, 0.4]
  other_at: [0.85, 0.6]
control:
  gain: 1.5
  max_linear_accel: 3.0
  max_angular_accel: 180
expect:
  # no converged: the subjects keep walking, and the distance band holds the camera
  # off the framing's closer position
  side: {line: [alice.head, bob.head], side: right}
  visibility:   # the table stands between the camera and her: it hides her legs in most frames
    - {target: alice, min: 0.75}
  motion: {acc_linear: 3.01, acc_angular: 180.01, chatter: 0, zigzag: 0}   # the bounds, to rounding
