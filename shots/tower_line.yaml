# yaml-language-server: $schema=../schemas/shot.schema.json
# The tower seen as its supporting straight line (2 dof: vertical and centred), while
# the camera follows a 3-D trajectory: the line leaves 4 dof free, so the camera can
# follow the curve and keep the tower vertical and centred (paper, Figure 9).
name: tower_line
scene: ../scenes/tower.yaml
camera:
  fov: 55
  position: [9.0, -9.0, 2.0]
  look_at: [0.0, 0.0, 4.0]
timing: {duration: 20.0, dt: 0.02, fps: 25}
task:
  - kind: line
    name: tower
    through: [tower.bottom, tower.top]
    desired: {values: [0.0, 0.0]}     # rho = 0, theta = 0 degrees: the vertical centre line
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
