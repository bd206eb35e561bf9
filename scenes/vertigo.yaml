# yaml-language-server: $schema=../schemas/scene.schema.json
# A ball on a plinth in a corridor of pillars, a back wall and a large "moon" sphere far
# behind: the background of the dolly-zoom shot (shots/dolly_zoom.yaml).
objects:
  - name: ball
    shape: {kind: sphere, radius: 0.3}
    pose: {position: [0.0, 0.0, 1.3]}
    material: {color: [0.9, 0.35, 0.1], roughness: 0.4}
  - name: plinth
    shape: {kind: cylinder, radius: 0.2, height: 1.0}
    pose: {position: [0.0, 0.0, 0.5]}
    material: {color: [0.7, 0.7, 0.72]}
  - name: moon
    shape: {kind: sphere, radius: 1.2}
    pose: {position: [2.2, 9.0, 2.6]}
    material: {color: [0.85, 0.85, 0.6], roughness: 0.8}
  - {name: pillar_l1, shape: {kind: box, size: [0.4, 0.4, 3.0]}, pose: {position: [-1.6, 2.0, 1.5]}, material: {color: [0.2, 0.4, 0.8]}}
  - {name: pillar_r1, shape: {kind: box, size: [0.4, 0.4, 3.0]}, pose: {position: [1.6, 2.0, 1.5]}, material: {color: [0.2, 0.4, 0.8]}}
  - {name: pillar_l2, shape: {kind: box, size: [0.4, 0.4, 3.0]}, pose: {position: [-1.6, 5.0, 1.5]}, material: {color: [0.2, 0.7, 0.3]}}
  - {name: pillar_r2, shape: {kind: box, size: [0.4, 0.4, 3.0]}, pose: {position: [1.6, 5.0, 1.5]}, material: {color: [0.2, 0.7, 0.3]}}
  - {name: pillar_l3, shape: {kind: box, size: [0.4, 0.4, 3.0]}, pose: {position: [-1.6, 8.0, 1.5]}, material: {color: [0.8, 0.75, 0.2]}}
  - {name: pillar_r3, shape: {kind: box, size: [0.4, 0.4, 3.0]}, pose: {position: [1.6, 8.0, 1.5]}, material: {color: [0.8, 0.75, 0.2]}}
  - name: wall
    shape: {kind: box, size: [12.0, 0.2, 6.0]}
    pose: {position: [0.0, 12.0, 3.0]}
    material: {color: [0.55, 0.3, 0.5], roughness: 0.9}
  - name: floor
    shape: {kind: plane, size: [14.0, 30.0]}
    pose: {position: [0.0, 3.0, 0.0]}
    material: {color: [0.5, 0.5, 0.52], roughness: 0.9}
lights:
  - {kind: directional, direction: [-0.4, 0.5, -1.0], intensity: 3.0}
  - {kind: point, position: [1.5, -3.0, 3.0], intensity: 20.0}
ambient: [0.35, 0.35, 0.35]
