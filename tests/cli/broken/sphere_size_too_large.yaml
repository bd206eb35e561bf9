# Breaks: a sphere's desired apparent size R/distance of 1.5: the camera would have
# to be inside the ball (R/d < 1 always).
scene:
  objects:
    - name: ball
      shape: {kind: sphere, radius: 0.3}
      pose: {position: [0.0, 0.0, 1.0]}
camera:
  fov: 60
  position: [0.0, -2.0, 1.0]
  look_at: [0.0, 0.0, 1.0]
timing: {duration: 0.1}
task:
  - kind: sphere
    object: ball
    desired: {fraction: [[0.5, 0.5]], size: 1.5}
