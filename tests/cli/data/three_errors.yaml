# Problems in four sections, found by three phases (references, compile): told in one run.
name: three_errors
scene: board.yaml
camera:
  fov: 60
  resolution: [64, 48]
  position: [0.3, -1.6, 1.2]
  look_at: [0.0, 0.0, 1.0]
timing: {duration: 0.5, dt: 0.01, fps: 10}
move: {kind: apex, subjects: [board.tl, board.middle]}
task:
  - kind: line
    through: [board.tl, board.tr]
    desired: {values: [0.1, 0.2, 0.3]}
secondary:
  - {kind: keep_distance, target: ghost, distance: 2.0}
output:
  visibility: [board, phantom]
