# yaml-language-server: $schema=../../schemas/shot.schema.json
# A character turns to walk away (scenes/turn_away.yaml: it stands facing +x, turns
# left from 1.5 s to 6.5 s and walks off along +y from 4 s), and the camera goes round
# it from its three-quarter front to behind it over the same 5 s, while a framing
# task holds its head on the frame's centre line. The vantage is taken about where the
# figure faces at each instant: the camera's way round in the world is the vantage's
# change (225 deg round its right side) less the figure's turn (90 deg left).
name: vantage_turn_away
scene: ../../scenes/turn_away.yaml
camera:
  fov: 50
  resolution: [640, 480]
  position: [2.47, 2.47, 1.9]
  look_at: [0.0, 0.0, 1.45]
timing: {duration: 10.0, dt: 0.01, fps: 25}
task:
  - kind: point
    name: head
    point: figure.head
    desired: {fraction: [[0.5, 0.4]]}
secondary:
  - kind: vantage
    subject: figure.head
    keys:                    # the vantage about where the figure faces, at times
      - {at: 0.0, vantage: three_quarter_front, elevation_deg: 8, distance: 3.5}
      - {at: 1.5, vantage: three_quarter_front}
      - {at: 6.5, vantage: behind, elevation_deg: 12}
    way: decreasing          # round its right side: the camera never crosses its path
control:
  gain: 1.5
expect:
  vantage: {within_deg: 10}
