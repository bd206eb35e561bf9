# Breaks: the file is Latin-1, not UTF-8 (an e-acute byte in the comment below).
scene: scenes/board.yaml
# caméra
camera: {fov: 60, position: [0.0, -1.5, 1.0], look_at: [0.0, 0.0, 1.0]}
timing: {duration: 0.1}
task:
  - {kind: point, point: board.tl, desired: {normalized: [[0.0, 0.0]]}}
