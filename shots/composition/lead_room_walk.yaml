# yaml-language-server: $schema=../../schemas/shot.schema.json
# Lead room on a walk with a corner: a tripod pans with the walker, her head on the
# upper-left third while she walks to the right (room ahead of her on the right); as she
# turns away at the corner of her U a beat moves her to the upper-right third, so that
# when she walks back to the left the room is ahead of her again. The composition gates
# hold it: lead room, headroom, the eyes on a third, a long shot
# (docs/guide/composition.md).
name: lead_room_walk
scene: ../../scenes/corner_walk.yaml
camera:
  fov: 50
  resolution: [640, 360]
  position: [-0.5, -2.4, 1.6]
  look_at: [-2.0, 0.8, 1.4]
timing: {duration: 10.0, dt: 0.02, fps: 25}
task:
  - kind: point
    name: head
    point: walker.head
    desired: {fraction: [[0.333, 0.333]]}
control:
  rig: tripod
  gain: 2.0
  feedforward: 1.0
beats:
  - name: turn
    at: 4.4
    over: 1.2
    desired: {head: {fraction: [[0.667, 0.333]]}}
output:
  composition: [walker]
expect:
  lead_room: {subject: walker, min: 0.5, after: 1.0}   # 2/3 but for the turn
  headroom: {subject: walker, min: 0.2, max: 0.4, after: 1.0}
  thirds: {subject: walker, within: 0.05, after: 1.0}
  shot_size: {subject: walker, is: long}
