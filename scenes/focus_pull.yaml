# yaml-language-server: $schema=../schemas/scene.schema.json
# Two people at different depths for a focus pull (shots/focus_pull.yaml): Ann stands
# 4.1 m from the camera on the left, Ben 8 m away on the right, a wall behind him.
objects:
  - name: ann
    shape: {kind: cylinder, radius: 0.22, height: 1.45}
    pose: {position: [-0.3, -0.4, 0.725]}
    material: {color: [0.75, 0.2, 0.3]}
    anchors: {head: [0.0, 0.0, 0.87]}
  - name: ann_head
    shape: {kind: sphere, radius: 0.14}
    pose: {position: [0.0, 0.0, 0.87]}
    attached_to: ann
    material: {color: [0.85, 0.68, 0.55]}
  - name: ben
    shape: {kind: cylinder, radius: 0.25, height: 1.5}
    pose: {position: [0.9, 3.5, 0.75]}
    material: {color: [0.2, 0.35, 0.7]}
    anchors: {head: [0.0, 0.0, 0.9]}
  - name: ben_head
    shape: {kind: sphere, radius: 0.15}
    pose: {position: [0.0, 0.0, 0.9]}
    attached_to: ben
    material: {color: [0.85, 0.68, 0.55]}
  - {name: plant, shape: {kind: cylinder, radius: 0.3, height: 1.0}, pose: {position: [2.2, 6.0, 0.5]}, material: {color: [0.25, 0.5, 0.25]}}
  - {name: back_wall, shape: {kind: box, size: [12.0, 0.2, 3.0]}, pose: {position: [0.0, 9.0, 1.5]}, material: {color: [0.82, 0.82, 0.76]}}
  - name: floor
    shape: {kind: plane, size: [14.0, 20.0]}
    pose: {position: [0.0, 2.0, 0.0]}
    material: {color: [0.55, 0.5, 0.45], roughness: 0.9}
lights:
  - {kind: point, position: [0.0, -2.0, 3.0], intensity: 20.0}
  - {kind: directional, direction: [0.3, 0.6, -1.0], intensity: 2.0}
ambient: [0.3, 0.3, 0.3]
