# yaml-language-server: $schema=../schemas/scene.schema.json
# A ball on a plinth in the middle of a floor with a few blocks around for reference.
objects:
  - name: ball
    shape: {kind: sphere, radius: 0.3}
    pose: {position: [0.0, 0.0, 1.3]}
    material: {color: [0.9, 0.35, 0.1], roughness: 0.4}
  - name: plinth
    shape: {kind: cylinder, radius: 0.25, height: 1.0}
    pose: {position: [0.0, 0.0, 0.5]}
    material: {color: [0.7, 0.7, 0.72]}
  - name: block_n
    shape: {kind: box, size: [0.5, 0.5, 0.5]}
    pose: {position: [0.0, 3.0, 0.25]}
    material: {color: [0.2, 0.4, 0.8]}
  - name: block_e
    shape: {kind: box, size: [0.5, 0.5, 1.0]}
    pose: {position: [3.0, 0.5, 0.5]}
    material: {color: [0.2, 0.7, 0.3]}
  - name: block_w
    shape: {kind: box, size: [0.4, 0.8, 0.4]}
    pose: {position: [-3.0, -0.5, 0.2]}
    material: {color: [0.8, 0.75, 0.2]}
  - name: floor
    shape: {kind: plane, size: [12.0, 12.0]}
    pose: {position: [0.0, 0.0, 0.0]}
    material: {color: [0.5, 0.5, 0.52], roughness: 0.9}
lights:
  - {kind: directional, direction: [-0.4, 0.3, -1.0], intensity: 3.0}
  - {kind: point, position: [2.0, -2.0, 3.0], intensity: 15.0}
ambient: [0.3, 0.3, 0.3]
