# yaml-language-server: $schema=../../schemas/shot.schema.json
# A tripod pan on a walker that turns (scene.yaml: face_travel): the camera keeps the
# walker's head above the centre of the frame; the red nose shows its facing: to the
# left of the frame while it walks along x (towards the camera's side), to the right
# once it has turned the corner onto y.
name: turning
scene: scene.yaml
camera:
  fov: 55
  resolution: [640, 360]
  position: [5.0, 4.5, 1.9]
  look_at: [-3.0, 0.0, 1.3]
timing: {duration: 9.0, dt: 0.01, fps: 25}
move:
  kind: pan
  subjects: [walker.head]
  at: [[0.5, 0.4]]
control:
  gain: 3.0
  feedforward: 1.0
  max_angular: 60
