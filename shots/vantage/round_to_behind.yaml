# yaml-language-server: $schema=../../schemas/shot.schema.json
# A standing figure faces +x (its nose shows it). The camera starts at its three-quarter
# front (45 degrees round to its left) and goes round it to behind it over 5 s, from
# t = 1 s, while a framing task holds the figure's head on the frame's centre line.
name: vantage_round_to_behind
scene: ../../scenes/vantage_figure.yaml
camera:
  fov: 50
  resolution: [640, 480]
  position: [2.47, 2.47, 1.9]
  look_at: [0.0, 0.0, 1.45]
timing: {duration: 8.0, dt: 0.01, fps: 25}
task:
  - kind: point
    name: head
    point: figure.head
    desired: {fraction: [[0.5, 0.4]]}
secondary:
  - kind: vantage
    subject: figure.head
    from: {vantage: three_quarter_front, elevation_deg: 8, distance: 3.5}
    to: {vantage: behind, elevation_deg: 15}
    start: 1.0
    duration: 5.0
control:
  gain: 1.5
expect:
  vantage: {within_deg: 5}   # the largest angle off the eased vantage, all the way round
