# yaml-language-server: $schema=../schemas/scene.schema.json
# Alice and Bob talk across a table, and Alice walks round her side of it while she
# talks (6 s). Used by shots/walking_dialogue.yaml.
objects:
  - name: alice
    shape: {kind: cylinder, radius: 0.22, height: 1.45}
    pose: {position: [-1.2, 0.8, 0.725]}
    material: {color: [0.75, 0.2, 0.3]}
    motion:
      kind: waypoints
      interp: smooth
      points:
        - {t: 0.0, position: [-1.2, 0.8, 0.725]}
        - {t: 1.0, position: [-1.2, 0.8, 0.725]}
        - {t: 4.0, position: [-1.3, -0.2, 0.725]}
        - {t: 6.0, position: [-0.9, -0.7, 0.725]}
    anchors: {head: [0.0, 0.0, 0.87], shoulder: [0.0, 0.0, 0.6]}
  - name: alice_head
    shape: {kind: sphere, radius: 0.14}
    pose: {position: [0.0, 0.0, 0.87]}
    attached_to: alice
    material: {color: [0.95, 0.78, 0.62]}
  - name: bob
    shape: {kind: cylinder, radius: 0.25, height: 1.5}
    pose: {position: [1.0, 0.0, 0.75]}
    material: {color: [0.2, 0.35, 0.7]}
    anchors: {head: [0.0, 0.0, 0.9], shoulder: [0.0, 0.0, 0.62]}
  - name: bob_head
    shape: {kind: sphere, radius: 0.15}
    pose: {position: [0.0, 0.0, 0.9]}
    attached_to: bob
    material: {color: [0.85, 0.65, 0.5]}
  - {name: table, shape: {kind: cylinder, radius: 0.45, height: 0.75}, pose: {position: [0.0, 0.0, 0.375]}, material: {color: [0.5, 0.33, 0.2]}}
  - {name: back_wall, shape: {kind: box, size: [10.0, 0.2, 3.0]}, pose: {position: [0.0, 4.0, 1.5]}, material: {color: [0.82, 0.82, 0.76]}}
  - name: floor
    shape: {kind: plane, size: [10.0, 10.0]}
    pose: {position: [0.0, 0.0, 0.0]}
    material: {color: [0.55, 0.5, 0.45], roughness: 0.9}
lights:
  - {kind: point, position: [0.0, -2.0, 3.0], intensity: 20.0}
  - {kind: directional, direction: [0.2, 0.6, -1.0], intensity: 2.0}
ambient: [0.3, 0.3, 0.3]
