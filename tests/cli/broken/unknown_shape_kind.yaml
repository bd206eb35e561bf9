# Breaks: an unknown shape kind in an inline scene ('cube' is not a shape; 'box' is).
scene:
  objects:
    - name: board
      shape: {kind: cube, size: [0.6, 0.02, 0.6]}
      pose: {position: [0.0, 0.0, 1.0]}
camera:
  fov: 60
  position: [0.0, -1.5, 1.0]
  look_at: [0.0, 0.0, 1.0]
timing: {duration: 0.1}
task:
  - kind: point
    point: board
    desired: {normalized: [[0.0, 0.0]]}
