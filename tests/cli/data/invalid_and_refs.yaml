# A shot that fails validation still gets the references of its valid entries checked.
name: invalid_and_refs
scene: board.yaml
camera:
  fov: 60
  position: [0.3, -1.6, 1.2]
  look_at: [0.0, 0.0, 1.0]
timing: {duration: 0.5, dt: fast}
task:
  - kind: point
    point: board.nowhere
    desired: {fraction: [[0.5, 0.5]]}
  - kind: pont
    point: board.tl
secondary:
  - {kind: keep_distance, target: ghost, distance: 2.0}
