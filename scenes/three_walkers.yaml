# yaml-language-server: $schema=../schemas/scene.schema.json
# Three people start side by side and walk apart (8 s): Ann to the left, Ben straight
# ahead, Cat to the right and towards the camera. Used by shots/spreading_group.yaml.
objects:
  - name: ann
    shape: {kind: cylinder, radius: 0.2, height: 1.5}
    pose: {position: [-0.6, 0.0, 0.75]}
    material: {color: [0.75, 0.2, 0.3]}
    anchors: {head: [0.0, 0.0, 0.88]}
    motion:
      kind: waypoints
      interp: smooth
      points:
        - {t: 0.0, position: [-0.6, 0.0, 0.75]}
        - {t: 1.0, position: [-0.6, 0.0, 0.75]}
        - {t: 8.0, position: [-3.2, 1.2, 0.75]}
  - {name: ann_head, shape: {kind: sphere, radius: 0.12}, pose: {position: [0.0, 0.0, 0.88]}, attached_to: ann, material: {color: [0.95, 0.78, 0.62]}}
  - name: ben
    shape: {kind: cylinder, radius: 0.22, height: 1.6}
    pose: {position: [0.0, 0.3, 0.8]}
    material: {color: [0.2, 0.35, 0.7]}
    anchors: {head: [0.0, 0.0, 0.92]}
    motion:
      kind: waypoints
      interp: smooth
      points:
        - {t: 0.0, position: [0.0, 0.3, 0.8]}
        - {t: 1.0, position: [0.0, 0.3, 0.8]}
        - {t: 8.0, position: [0.3, 3.0, 0.8]}
  - {name: ben_head, shape: {kind: sphere, radius: 0.12}, pose: {position: [0.0, 0.0, 0.92]}, attached_to: ben, material: {color: [0.85, 0.65, 0.5]}}
  - name: cat
    shape: {kind: cylinder, radius: 0.18, height: 1.4}
    pose: {position: [0.6, 0.0, 0.7]}
    material: {color: [0.25, 0.6, 0.3]}
    anchors: {head: [0.0, 0.0, 0.82]}
    motion:
      kind: waypoints
      interp: smooth
      points:
        - {t: 0.0, position: [0.6, 0.0, 0.7]}
        - {t: 1.0, position: [0.6, 0.0, 0.7]}
        - {t: 8.0, position: [2.8, -0.8, 0.7]}
  - {name: cat_head, shape: {kind: sphere, radius: 0.12}, pose: {position: [0.0, 0.0, 0.82]}, attached_to: cat, material: {color: [0.9, 0.72, 0.58]}}
  - {name: back_wall, shape: {kind: box, size: [16.0, 0.2, 3.0]}, pose: {position: [0.0, 6.0, 1.5]}, material: {color: [0.82, 0.82, 0.76]}}
  - name: floor
    shape: {kind: plane, size: [20.0, 20.0]}
    pose: {position: [0.0, 0.0, 0.0]}
    material: {color: [0.55, 0.5, 0.45], roughness: 0.9}
lights:
  - {kind: point, position: [0.0, -3.0, 3.5], intensity: 30.0}
  - {kind: directional, direction: [0.2, 0.6, -1.0], intensity: 2.0}
ambient: [0.3, 0.3, 0.3]
