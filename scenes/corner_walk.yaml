# yaml-language-server: $schema=../schemas/scene.schema.json
# The room of room_walk.yaml; the character walks to the right across the room, turns
# at the far corner of a U (walking away from the camera for a while) and walks back to
# the left on a line further off. Used by shots/composition/lead_room_walk.yaml.
objects:
  - name: walker
    shape: {kind: cylinder, radius: 0.2, height: 1.5}
    pose: {position: [-3.0, 0.8, 0.75]}
    material: {color: [0.2, 0.45, 0.8]}
    motion:
      kind: waypoints
      interp: smooth
      points:
        - {t: 0.0, position: [-3.0, 0.8, 0.75]}
        - {t: 4.0, position: [0.6, 0.8, 0.75]}
        - {t: 5.5, position: [1.5, 1.6, 0.75]}
        - {t: 7.0, position: [0.6, 2.4, 0.75]}
        - {t: 10.0, position: [-2.4, 2.4, 0.75]}
    anchors: {head: [0.0, 0.0, 0.9]}
  - name: head
    shape: {kind: sphere, radius: 0.15}
    pose: {position: [0.0, 0.0, 0.9]}
    attached_to: walker
    material: {color: [0.95, 0.8, 0.65]}
  - {name: wall_back, shape: {kind: box, size: [9.0, 0.2, 3.0]}, pose: {position: [0.0, 3.5, 1.5]}, material: {color: [0.85, 0.83, 0.78]}}
  - {name: wall_left, shape: {kind: box, size: [0.2, 7.0, 3.0]}, pose: {position: [-4.5, 0.0, 1.5]}, material: {color: [0.8, 0.78, 0.72]}}
  - {name: wall_right, shape: {kind: box, size: [0.2, 7.0, 3.0]}, pose: {position: [4.5, 0.0, 1.5]}, material: {color: [0.8, 0.78, 0.72]}}
  - {name: table, shape: {kind: box, size: [1.2, 0.7, 0.75]}, pose: {position: [2.8, 2.6, 0.375]}, material: {color: [0.55, 0.35, 0.2]}}
  - {name: plant, shape: {kind: cylinder, radius: 0.3, height: 1.2}, pose: {position: [-3.6, 2.8, 0.6]}, material: {color: [0.2, 0.6, 0.25]}}
  - name: floor
    shape: {kind: plane, size: [9.0, 7.0]}
    pose: {position: [0.0, 0.0, 0.0]}
    material: {color: [0.6, 0.5, 0.4], roughness: 0.9}
lights:
  - {kind: point, position: [0.0, 0.0, 2.8], intensity: 25.0}
  - {kind: directional, direction: [0.3, 0.8, -1.0], intensity: 2.0}
ambient: [0.3, 0.3, 0.3]
