# yaml-language-server: $schema=../../schemas/scene.schema.json
# A walker (a capsule with a red nose on its facing, +x) walks 3 m along +x, stops,
# then walks off along +y. `turn: face_travel` turns it to face where it goes: at the
# corner it turns left at most 120 degrees/s (0.75 s for the quarter turn, while it
# starts off again); while it stands it keeps its heading. Used by turning.yaml.
objects:
  - name: walker
    shape: {kind: capsule, radius: 0.25, height: 1.7}
    pose: {position: [-3.0, 0.0, 0.85]}
    material: {color: [0.2, 0.45, 0.8]}
    motion:
      kind: waypoints
      points:
        - {t: 0.0, position: [-3.0, 0.0, 0.85]}
        - {t: 3.0, position: [0.0, 0.0, 0.85]}
        - {t: 4.0, position: [0.0, 0.0, 0.85]}
        - {t: 7.0, position: [0.0, 3.0, 0.85]}
    turn: {kind: face_travel, max_rate: 120}
    anchors: {head: [0.0, 0.0, 0.7], nose_tip: [0.45, 0.0, 0.55]}
  - name: nose
    shape: {kind: box, size: [0.3, 0.12, 0.12]}
    pose: {position: [0.3, 0.0, 0.55]}
    attached_to: walker
    material: {color: [0.9, 0.15, 0.1]}
    obstacle: false
    occluder: false
  - name: floor
    shape: {kind: plane, size: [12.0, 12.0]}
    pose: {position: [0.0, 1.0, 0.0]}
    material: {color: [0.6, 0.55, 0.45], roughness: 0.9}
  - {name: post_a, shape: {kind: cylinder, radius: 0.1, height: 1.0}, pose: {position: [1.5, -2.0, 0.5]}, material: {color: [0.3, 0.6, 0.3]}}
  - {name: post_b, shape: {kind: cylinder, radius: 0.1, height: 1.0}, pose: {position: [-1.5, 2.5, 0.5]}, material: {color: [0.3, 0.6, 0.3]}}
  - {name: post_c, shape: {kind: cylinder, radius: 0.1, height: 1.0}, pose: {position: [-2.0, 4.5, 0.5]}, material: {color: [0.3, 0.6, 0.3]}}
lights:
  - {kind: point, position: [0.0, 0.0, 4.0], intensity: 40.0}
  - {kind: point, position: [4.0, 3.0, 3.0], intensity: 25.0}
  - {kind: directional, direction: [0.3, 0.8, -1.0], intensity: 2.0}
ambient: [0.3, 0.3, 0.3]
