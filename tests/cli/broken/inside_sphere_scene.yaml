# Breaks: the camera starts inside the sphere it must see (was 'behind the camera').
scene:
  objects:
    - {name: ball, shape: {kind: sphere, radius: 1.0}, pose: {position: [0, 0, 1]}}
camera:
  fov: 60
  position: [0.0, -0.5, 1.0]
  look_at: [0.0, 0.0, 1.0]
timing: {duration: 0.1}
task:
  - kind: sphere
    object: ball
    desired: {fraction: [[0.5, 0.5]], size: 0.3}
