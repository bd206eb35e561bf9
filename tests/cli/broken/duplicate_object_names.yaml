# Breaks: two objects of the (inline) scene share the name 'ball'.
scene:
  objects:
    - name: ball
      shape: {kind: sphere, radius: 0.2}
      pose: {position: [0.0, 0.0, 1.0]}
    - name: ball
      shape: {kind: sphere, radius: 0.1}
      pose: {position: [0.5, 0.0, 1.0]}
camera:
  fov: 60
  position: [0.0, -1.5, 1.0]
  look_at: [0.0, 0.0, 1.0]
timing: {duration: 0.1}
task:
  - kind: point
    point: ball
    desired: {normalized: [[0.0, 0.0]]}
