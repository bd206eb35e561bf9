# Breaks: a shake impulse after the end of the shot (duration 2 s).
scene: scenes/board.yaml
camera:
  shake:
    seed: 3
    rotation: {amplitude: 0.2, frequency: 2.0}
    impulses:
      - {t: 1.0, rotation: [1, 0, 0]}
      - {t: 5.0, rotation: [1, 0, 0]}
  position: [0.0, -1.5, 1.0]
  look_at: [0.0, 0.0, 1.0]
timing: {duration: 2.0}
task:
  - kind: point
    point: board.tl
    desired: {normalized: [[0.0, 0.0]]}
