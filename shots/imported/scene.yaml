# yaml-language-server: $schema=../../schemas/scene.schema.json
# What the imported camera films: a board on an easel, and a pillar the camera's path
# goes through (tools/camera_glb.py: PILLAR).
objects:
  - name: board
    shape: {kind: box, size: [0.8, 0.05, 0.6]}
    pose: {position: [0.0, 0.0, 1.2]}
    material: {color: [0.92, 0.92, 0.88]}
  - name: easel
    shape: {kind: cylinder, radius: 0.03, height: 0.9}
    pose: {position: [0.0, 0.05, 0.45]}
    material: {color: [0.35, 0.25, 0.15]}
  - name: pillar
    shape: {kind: box, size: [0.4, 0.4, 2.0]}
    pose: {position: [1.5, -4.5, 1.0]}
    material: {color: [0.6, 0.3, 0.2]}
  - name: floor
    shape: {kind: plane, size: [12.0, 12.0]}
    pose: {position: [0.0, 0.0, 0.0]}
    material: {color: [0.45, 0.47, 0.5], roughness: 0.9}
lights:
  - {kind: directional, direction: [0.3, 0.6, -1.0], intensity: 3.0}
  - {kind: point, position: [0.5, -2.0, 2.5], intensity: 12.0}
ambient: [0.25, 0.25, 0.25]
