# Breaks: a mesh whose vertices all lie on one line (a QhullError in the occlusion cost).
scene:
  objects:
    - {name: ball, shape: {kind: sphere, radius: 0.2}, pose: {position: [0, 0, 1]}}
    - {name: rod, shape: {kind: mesh, path: scenes/line.obj}, pose: {position: [0, 1, 1]}}
camera:
  fov: 60
  position: [0.0, -2.0, 1.0]
  look_at: [0.0, 0.0, 1.0]
timing: {duration: 0.1}
task:
  - kind: point
    point: ball
    desired: {normalized: [[0.0, 0.0]]}
