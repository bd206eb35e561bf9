# yaml-language-server: $schema=../schemas/scene.schema.json
# An 8 m tower on a square with a few houses around (paper, section 5.3).
objects:
  - name: tower
    shape: {kind: box, size: [0.8, 0.8, 8.0]}
    pose: {position: [0.0, 0.0, 4.0]}
    material: {color: [0.75, 0.7, 0.6]}
    anchors: {top: [0.0, 0.0, 4.0], bottom: [0.0, 0.0, -4.0]}
  - {name: house_a, shape: {kind: box, size: [3.0, 2.5, 2.5]}, pose: {position: [-7.0, 4.0, 1.25]}, material: {color: [0.8, 0.4, 0.3]}}
  - {name: house_b, shape: {kind: box, size: [2.5, 3.0, 3.0]}, pose: {position: [6.0, 7.0, 1.5]}, material: {color: [0.4, 0.55, 0.75]}}
  - {name: house_c, shape: {kind: box, size: [2.0, 2.0, 2.0]}, pose: {position: [-5.0, -6.0, 1.0]}, material: {color: [0.85, 0.8, 0.4]}}
  - name: ground
    shape: {kind: plane, size: [60.0, 60.0]}
    pose: {position: [0.0, 0.0, 0.0]}
    material: {color: [0.45, 0.55, 0.4], roughness: 0.95}
lights:
  - {kind: directional, direction: [-0.5, 0.4, -1.0], intensity: 3.5}
ambient: [0.35, 0.35, 0.38]
