# yaml-language-server: $schema=../schemas/shot.schema.json
# The same tower seen as a segment through its two end points (4 dof constrained:
# the camera-tower distance is fixed), with the same trajectory to follow: only 2 dof
# are left, and the curve cannot be followed without breaking the framing (Figure 9).
name: tower_points
scene: ../scenes/tower.yaml
camera:
  fov: 55
  position: [9.0, -9.0, 2.0]
  look_at: [0.0, 0.0, 4.0]
timing: {duration: 20.0, dt: 0.02, fps: 25}
task:
  - kind: segment
    name: tower
    ends: [tower.bottom, tower.top]
    desired:                          # the tower as seen from the start of the curve
      from_camera: {position: [9.0, -9.0, 2.0], look_at: [0.0, 0.0, 4.0]}
control:
  profile: paper  # the GI 2000 law: gradient projection, no motion limits
  gain: 2.0
secondary:
  - kind: follow_curve
    name: path
    weight: 1.5
    curve:
      kind: spline
      points: [[9.0, -9.0, 2.0], [9.0, -1.0, 5.0], [5.0, 9.0, 7.0], [-8.0, 13.0, 3.0], [-16.0, 6.0, 2.0]]
      duration: 18.0
      start: 1.0
