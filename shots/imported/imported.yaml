# yaml-language-server: $schema=../../schemas/shot.schema.json
# A camera made elsewhere, measured: bad_camera.glb (python shots/imported/make_camera.py)
# is a dolly past the board with a pop at 1 s, a jitter at 2.4-2.8 s and a pass through
# the pillar at 3.2 s. `shotkit measure shots/imported/imported.yaml` writes its figures
# and plots; `shotkit check shots/imported/imported.yaml` fails these gates, each at its
# time. The camera's field of view and aspect come from the file.
name: imported
scene: scene.yaml
camera_path:
  file: bad_camera.glb
  node: Camera
timing: {duration: 4.0, dt: 0.04, fps: 25}
expect:
  defaults: false
  clearance: 0.1
  motion: {acc_linear: 3.0, jerk_linear: 20.0, chatter: 0, zigzag: 0}
  visibility:
    - {target: board, min: 0.9}
