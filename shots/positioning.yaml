# yaml-language-server: $schema=../schemas/shot.schema.json
# Classic 4-point positioning from a large displacement: the camera ends facing the
# board from 1.2 m, the four markers at the corners of a centred square.
name: positioning
scene: ../scenes/target4.yaml
camera:
  fov: 60
  resolution: [640, 480]
  position: [1.3, -2.2, 1.9]
  look_at: [0.3, 0.0, 0.8]
  up: [0.25, 0.0, 1.0]          # a tilted horizon: rotation about the optical axis too
timing: {duration: 6.0, dt: 0.01, fps: 25}
task:
  - kind: points
    name: markers
    points: [board.tl, board.tr, board.br, board.bl]
    desired:
      from_camera: {position: [0.0, -1.2, 1.0], look_at: [0.0, 0.0, 1.0]}
control:
  profile: paper  # the GI 2000 law: gradient projection, no motion limits
  gain: 1.2
stop:
  converged_below: 1.0e-3
