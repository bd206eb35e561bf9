# A scene with a negative sphere radius (used by bad_scene_file.yaml).
objects:
  - name: ball
    shape: {kind: sphere, radius: -0.3}
    pose: {position: [0.0, 0.0, 1.0]}
