# Breaks: a smooth waypoint at 1.7e308 m.
scene:
  objects:
    - name: ball
      shape: {kind: sphere, radius: 0.2}
      pose: {position: [0, 0, 1]}
      motion:
        kind: waypoints
        interp: smooth
        points: [{t: 0, position: [0, 0, 1]}, {t: 1, position: [1.7e+308, 0, 1]}]
camera:
  fov: 60
  position: [0.0, -2.0, 1.0]
  look_at: [0.0, 0.0, 1.0]
timing: {duration: 0.1}
task:
  - kind: point
    point: ball
    desired: {normalized: [[0.0, 0.0]]}
