# yaml-language-server: $schema=../schemas/scene.schema.json
# A van driving along a straight lane past a row of posts.
objects:
  - name: van
    shape: {kind: box, size: [1.6, 0.8, 0.8]}
    pose: {position: [-3.0, 0.0, 0.5]}
    material: {color: [0.85, 0.2, 0.2]}
    motion: {kind: line, direction: [1.0, 0.0, 0.0], speed: 0.8, start: 0.5}
    anchors:            # four corners of the van's side that faces -y
      fl: [0.7, -0.41, 0.3]
      fr: [-0.7, -0.41, 0.3]
      rr: [-0.7, -0.41, -0.3]
      rl: [0.7, -0.41, -0.3]
  - name: lane
    shape: {kind: box, size: [14.0, 1.6, 0.02]}
    pose: {position: [0.0, 0.0, 0.01]}
    material: {color: [0.25, 0.25, 0.27]}
  - {name: post_a, shape: {kind: cylinder, radius: 0.08, height: 1.4}, pose: {position: [-2.0, 1.5, 0.7]}, material: {color: [0.9, 0.9, 0.9]}}
  - {name: post_b, shape: {kind: cylinder, radius: 0.08, height: 1.4}, pose: {position: [0.0, 1.5, 0.7]}, material: {color: [0.9, 0.9, 0.9]}}
  - {name: post_c, shape: {kind: cylinder, radius: 0.08, height: 1.4}, pose: {position: [2.0, 1.5, 0.7]}, material: {color: [0.9, 0.9, 0.9]}}
  - {name: post_d, shape: {kind: cylinder, radius: 0.08, height: 1.4}, pose: {position: [4.0, 1.5, 0.7]}, material: {color: [0.9, 0.9, 0.9]}}
  - name: floor
    shape: {kind: plane, size: [16.0, 10.0]}
    pose: {position: [0.0, 0.0, 0.0]}
    material: {color: [0.4, 0.55, 0.35], roughness: 0.95}
lights:
  - {kind: directional, direction: [0.2, 0.5, -1.0], intensity: 3.5}
ambient: [0.3, 0.3, 0.3]
