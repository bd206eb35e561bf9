# yaml-language-server: $schema=../../schemas/shot.schema.json
# A walker heads along +x at about 1 m/s. The camera travels beside it at its left
# profile (azimuth 90), then, from t = 2.5 s over 5 s, goes round behind it (azimuth
# 180) and follows it from there, a little higher; a framing task holds its head in frame.
name: vantage_walk_profile_to_behind
scene: ../../scenes/vantage_walk.yaml
camera:
  fov: 50
  resolution: [640, 480]
  position: [-4.0, 3.5, 1.7]
  look_at: [-4.0, 0.0, 1.45]
timing: {duration: 9.0, dt: 0.01, fps: 25}
task:
  - kind: point
    name: head
    point: walker.head
    desired: {fraction: [[0.5, 0.4]]}
secondary:
  - kind: vantage
    subject: walker.head
    from: {vantage: profile_left, elevation_deg: 4, distance: 3.5}
    to: {vantage: behind, elevation_deg: 12}
    start: 2.5
    duration: 5.0
control:
  gain: 1.5
expect:
  vantage: {within_deg: 6}
