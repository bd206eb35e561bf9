# yaml-language-server: $schema=../schemas/shot.schema.json
# A tripod pan: the camera stays where it stands and pans/tilts to keep the walker's
# head a little above the centre of the frame while the walker crosses the room.
name: pan
scene: ../scenes/room_walk.yaml
camera:
  fov: 50
  position: [0.0, -3.0, 1.6]
  look_at: [-1.5, 1.0, 1.2]
timing: {duration: 8.0, dt: 0.01, fps: 25}
move:
  kind: pan
  subjects: [walker.head]
  at: [[0.5, 0.4]]
control:
  gain: 3.0
  feedforward: 1.0
  max_angular: 60
