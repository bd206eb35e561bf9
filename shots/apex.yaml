# yaml-language-server: $schema=../schemas/shot.schema.json
# Apex: Alice and Bob framed together, each head on a third of the width. Two points
# fix 4 dof; the level-horizon cost the move adds uses what is left.
name: apex
scene: ../scenes/two_characters.yaml
camera:
  fov: 50
  position: [1.2, -3.8, 2.2]
  look_at: [0.3, 0.0, 1.2]
timing: {duration: 6.0, dt: 0.01, fps: 25}
move:
  kind: apex
  subjects: [alice.head, bob.head]
  at: [[0.333, 0.4], [0.667, 0.4]]
control:
  gain: 1.5
