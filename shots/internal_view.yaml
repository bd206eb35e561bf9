# yaml-language-server: $schema=../schemas/shot.schema.json
# Internal view (reverse): only Alice in frame, from between the two characters, on
# the same side of the line of interest as the external view, 1.4 m from her (the
# move's distance keeping; without 'distance' it keeps the start's).
name: internal_view
scene: ../scenes/two_characters.yaml
camera:
  fov: 45
  position: [0.8, -1.6, 1.6]
  look_at: [-1.0, 0.0, 1.6]
timing: {duration: 6.0, dt: 0.01, fps: 25}
move:
  kind: internal_view
  subject: alice.head
  other: bob.head
  side: right
  at: [0.5, 0.4]
  margin: 0.4
  distance: 1.4
  distance_weight: 1.0  # the weight of the keep_distance this shot used to write itself
control:
  max_linear_accel: 3.0  # m/s^2 (solver qp): no jump at the first step
  max_angular_accel: 180
  gain: 1.5
