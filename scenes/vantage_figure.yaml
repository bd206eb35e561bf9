# yaml-language-server: $schema=../schemas/scene.schema.json
# A figure that faces +x (its local +x axis: the facing a vantage reads), with a nose on
# its head that shows which way it looks, on a floor with two posts for reference.
objects:
  - name: figure
    shape: {kind: capsule, radius: 0.25, height: 1.7}
    pose: {position: [0.0, 0.0, 0.85]}
    material: {color: [0.25, 0.45, 0.75]}
    anchors: {head: [0.0, 0.0, 0.6]}
  - name: figure_nose
    shape: {kind: box, size: [0.3, 0.1, 0.1]}
    pose: {position: [0.3, 0.0, 0.55]}
    attached_to: figure
    material: {color: [0.9, 0.3, 0.15]}
    obstacle: false
  - name: floor
    shape: {kind: plane, size: [30.0, 30.0]}
    pose: {position: [0.0, 0.0, 0.0]}
    material: {color: [0.55, 0.52, 0.46], roughness: 0.9}
  - {name: post_a, shape: {kind: box, size: [0.3, 0.3, 2.0]}, pose: {position: [4.0, 3.0, 1.0]}, material: {color: [0.7, 0.6, 0.4]}}
  - {name: post_b, shape: {kind: box, size: [0.3, 0.3, 2.0]}, pose: {position: [-4.0, -3.0, 1.0]}, material: {color: [0.4, 0.6, 0.5]}}
lights:
  - {kind: directional, direction: [0.3, 0.5, -1.0], intensity: 3.0}
  - {kind: point, position: [2.0, -2.0, 4.0], intensity: 30.0}
ambient: [0.3, 0.3, 0.3]
