# Like tiny.yaml with a huge gain: the first step overshoots and the board ends up
# behind the camera, so the run fails with a SolveError (exit code 3).
name: diverge
scene: board.yaml
camera:
  fov: 60
  resolution: [64, 48]
  position: [0.3, -1.6, 1.2]
  look_at: [0.0, 0.0, 1.0]
timing: {duration: 0.5, dt: 0.01, fps: 10}
task:
  - kind: points
    name: corners
    points: [board.tl, board.tr, board.br, board.bl]
    desired:
      from_camera: {position: [0.0, -1.2, 1.0], look_at: [0.0, 0.0, 1.0]}
control:
  # The paper law: under the cinematic profile's acceleration and jerk bounds the huge
  # gain no longer overshoots (the run completes, not converged in 0.5 s).
  profile: paper
  gain: 1000.0
