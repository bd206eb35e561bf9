# yaml-language-server: $schema=../schemas/shot.schema.json
# Track a moving van: four points of its side held on screen (full rank: a rigid
# camera-van link); the feed-forward term cancels the lag its motion would cause.
name: follow
scene: ../scenes/car_lane.yaml
camera:
  fov: 50
  resolution: [640, 480]
  position: [-2.2, -3.6, 1.4]
  look_at: [-3.0, 0.0, 0.5]
timing: {duration: 8.0, dt: 0.01, fps: 25}
task:
  - kind: points
    name: van_side
    points: [van.fl, van.fr, van.rr, van.rl]
    desired:
      from_camera: {position: [-3.0, -3.5, 1.2], look_at: [-3.0, 0.0, 0.5]}
control:
  gain: 1.5
  feedforward: 1.0
