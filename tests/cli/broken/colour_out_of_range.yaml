# Breaks: a colour component of 2 (colours are 0..1).
scene:
  objects:
    - {name: ball, shape: {kind: sphere, radius: 0.2}, pose: {position: [0, 0, 1]}, material: {color: [2.0, 0.0, 0.0]}}
camera:
  fov: 60
  position: [0.0, -2.0, 1.0]
  look_at: [0.0, 0.0, 1.0]
timing: {duration: 0.1}
task:
  - kind: point
    point: ball
    desired: {normalized: [[0.0, 0.0]]}
