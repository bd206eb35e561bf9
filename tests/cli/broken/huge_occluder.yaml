# Breaks: a 5e16 m occluder box (a QhullError).
scene:
  objects:
    - {name: target, shape: {kind: sphere, radius: 0.2}, pose: {position: [0, 0, 1]}}
    - {name: wall, shape: {kind: box, size: [5.0e+16, 0.1, 2.0]}, pose: {position: [0, 3, 1]}}
camera:
  fov: 60
  position: [0.0, -2.0, 1.0]
  look_at: [0.0, 0.0, 1.0]
timing: {duration: 0.1}
task:
  - kind: point
    point: target
    desired: {normalized: [[0.0, 0.0]]}
secondary:
  - {kind: avoid_occlusions, targets: [target], occluders: [wall]}
