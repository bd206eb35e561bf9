# yaml-language-server: $schema=../schemas/scene.schema.json
# A walker facing +x (its local +x axis), with a nose, walks along +x past a row of
# posts: it sets off at t = 0.5 s, walks about 1 m/s and comes to rest at t = 8.5 s
# (smooth waypoints: it starts and stops at rest, as people do).
objects:
  - name: walker
    shape: {kind: capsule, radius: 0.25, height: 1.7}
    pose: {position: [-4.0, 0.0, 0.85]}
    motion:
      kind: waypoints
      interp: smooth
      points:
        - {t: 0.0, position: [-4.0, 0.0, 0.85]}
        - {t: 0.5, position: [-4.0, 0.0, 0.85]}
        - {t: 4.5, position: [0.0, 0.0, 0.85]}
        - {t: 8.5, position: [4.0, 0.0, 0.85]}
        - {t: 9.0, position: [4.0, 0.0, 0.85]}
    material: {color: [0.25, 0.45, 0.75]}
    anchors: {head: [0.0, 0.0, 0.6]}
  - name: walker_nose
    shape: {kind: box, size: [0.3, 0.1, 0.1]}
    pose: {position: [0.3, 0.0, 0.55]}
    attached_to: walker
    material: {color: [0.9, 0.3, 0.15]}
    obstacle: false
  - name: floor
    shape: {kind: plane, size: [40.0, 40.0]}
    pose: {position: [0.0, 0.0, 0.0]}
    material: {color: [0.55, 0.52, 0.46], roughness: 0.9}
  - {name: post_1, shape: {kind: box, size: [0.3, 0.3, 2.0]}, pose: {position: [-3.0, -4.0, 1.0]}, material: {color: [0.7, 0.6, 0.4]}}
  - {name: post_2, shape: {kind: box, size: [0.3, 0.3, 2.0]}, pose: {position: [1.0, -4.0, 1.0]}, material: {color: [0.4, 0.6, 0.5]}}
  - {name: post_3, shape: {kind: box, size: [0.3, 0.3, 2.0]}, pose: {position: [5.0, -4.0, 1.0]}, material: {color: [0.6, 0.4, 0.5]}}
lights:
  - {kind: directional, direction: [0.3, 0.5, -1.0], intensity: 3.0}
  - {kind: point, position: [0.0, -3.0, 4.0], intensity: 30.0}
ambient: [0.3, 0.3, 0.3]
