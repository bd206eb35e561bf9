# Breaks: a negative shake seed.
scene: scenes/board.yaml
camera:
  shake: {seed: -1, rotation: {amplitude: 0.2, frequency: 2.0}}
  position: [0.0, -1.5, 1.0]
  look_at: [0.0, 0.0, 1.0]
timing: {duration: 2.0}
task:
  - kind: point
    point: board.tl
    desired: {normalized: [[0.0, 0.0]]}
