# yaml-language-server: $schema=../schemas/scene.schema.json
# A figure stands facing +x (its red nose shows its facing, the object's local +x), turns
# left from 1.5 s to 6.5 s (keyed yaw, smooth: at rest at both ends) and, from 4 s,
# walks off along +y, where it then faces. Used by shots/vantage/turn_away.yaml.
objects:
  - name: figure
    shape: {kind: capsule, radius: 0.25, height: 1.7}
    pose: {position: [0.0, 0.0, 0.85]}
    material: {color: [0.25, 0.45, 0.75]}
    motion:
      kind: waypoints
      interp: smooth
      points:
        - {t: 0.0, position: [0.0, 0.0, 0.85]}
        - {t: 4.0, position: [0.0, 0.0, 0.85]}
        - {t: 7.0, position: [0.0, 2.4, 0.85]}
        - {t: 10.0, position: [0.0, 4.6, 0.85]}
    turn:
      kind: keys
      interp: smooth
      keys: [{t: 0.0, yaw: 0}, {t: 1.5, yaw: 0}, {t: 6.5, yaw: 90}, {t: 10.0, yaw: 90}]
    anchors: {head: [0.0, 0.0, 0.6]}
  - name: figure_nose
    shape: {kind: box, size: [0.3, 0.1, 0.1]}
    pose: {position: [0.3, 0.0, 0.55]}
    attached_to: figure
    material: {color: [0.9, 0.3, 0.15]}
    obstacle: false
    occluder: false
  - name: floor
    shape: {kind: plane, size: [30.0, 30.0]}
    pose: {position: [0.0, 3.0, 0.0]}
    material: {color: [0.55, 0.52, 0.46], roughness: 0.9}
  - {name: post_a, shape: {kind: box, size: [0.3, 0.3, 2.0]}, pose: {position: [4.0, 3.0, 1.0]}, material: {color: [0.7, 0.6, 0.4]}}
  - {name: post_b, shape: {kind: box, size: [0.3, 0.3, 2.0]}, pose: {position: [-3.0, 5.0, 1.0]}, material: {color: [0.4, 0.6, 0.5]}}
lights:
  - {kind: directional, direction: [0.3, 0.5, -1.0], intensity: 3.0}
  - {kind: point, position: [2.0, -2.0, 4.0], intensity: 30.0}
ambient: [0.3, 0.3, 0.3]
