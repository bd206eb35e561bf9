# yaml-language-server: $schema=../schemas/shot.schema.json
# Tracking: a rigid link between the camera and the van, from a full-rank task on
# four points of its side (the move turns the feed-forward on): the camera moves
# parallel to the van.
name: track
scene: ../scenes/car_lane.yaml
camera:
  fov: 50
  position: [-4.0, -4.2, 1.8]
  look_at: [-3.0, 0.0, 0.5]
timing: {duration: 8.0, dt: 0.01, fps: 25}
move:
  kind: track
  points: [van.fl, van.fr, van.rr, van.rl]
  view: {position: [-2.2, -3.6, 1.3], look_at: [-3.0, 0.0, 0.5]}
control:
  gain: 2.0
