# yaml-language-server: $schema=../schemas/scene.schema.json
# Figure 11 of Marchand & Courty (2000): the Utah teapot under one point light.
# teapot.obj is generated from Newell's 32 Bezier patches by
#   python -m shotkit.lighting.teapot scenes/teapot.obj
# (data units: 3.15 high; scale 0.15 makes it 0.47 m high, 0.98 m from handle to spout;
# spout toward +x). 'bounds' is an invisible sphere around it, for a focusing task.
objects:
  - name: teapot
    shape: {kind: mesh, path: teapot.obj, scale: 0.15}
    pose: {position: [0.0, 0.0, 0.0]}
    material: {color: [0.85, 0.8, 0.7], roughness: 1.0, metallic: 0.0}
  - name: bounds
    shape: {kind: sphere, radius: 0.5}
    pose: {position: [0.04, 0.0, 0.236]}
    visible: false
lights:
  - {kind: point, position: [2.5, 1.0, 0.9], intensity: 25.0}
ambient: [0.03, 0.03, 0.03]
