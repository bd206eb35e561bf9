# yaml-language-server: $schema=../schemas/scene.schema.json
# An L-shaped corridor (paper, section 5.2, Figure 8), 1.5 m wide and 3 m high: east
# along y = 0 from the west end (x = -8), then a right turn into the leg that runs south
# (x from 1.2 to 2.7). 'corner' is the last metre of wall on the inside of the turn (its
# edge at x = 1.2, y = -0.75): what hides whoever turns the corner. A walker goes down
# the first leg, turns right at t = 4.5-6 s and walks on down the second, stopping at
# t = 11 s.
objects:
  - name: walker
    shape: {kind: cylinder, radius: 0.2, height: 1.5}
    pose: {position: [-4.0, 0.0, 0.75]}
    material: {color: [0.2, 0.45, 0.8]}
    anchors: {shoulders: [0.0, 0.0, 0.5], eyes: [0.0, 0.0, 0.85], top: [0.0, 0.0, 0.6], bottom: [0.0, 0.0, -0.5]}
    motion:
      kind: waypoints
      interp: smooth
      points:
        - {t: 0.0, position: [-4.0, 0.0, 0.75]}
        - {t: 4.5, position: [1.0, 0.0, 0.75]}
        - {t: 6.0, position: [1.95, -0.9, 0.75]}
        - {t: 8.0, position: [1.95, -3.0, 0.75]}
        - {t: 11.0, position: [1.95, -6.0, 0.75]}
  - name: walker_head
    shape: {kind: sphere, radius: 0.13}
    pose: {position: [0.0, 0.0, 0.88]}
    attached_to: walker
    material: {color: [0.95, 0.8, 0.65]}
  - {name: corner, shape: {kind: box, size: [1.0, 1.0, 3.0]}, pose: {position: [0.7, -1.25, 1.5]}, material: {color: [0.72, 0.52, 0.4]}}
  - {name: wall_south, shape: {kind: box, size: [8.4, 0.2, 3.0]}, pose: {position: [-4.0, -0.85, 1.5]}, material: {color: [0.62, 0.66, 0.6]}}
  - {name: wall_west, shape: {kind: box, size: [0.2, 6.45, 3.0]}, pose: {position: [1.1, -4.97, 1.5]}, material: {color: [0.62, 0.66, 0.6]}}
  - {name: wall_north, shape: {kind: box, size: [11.1, 0.2, 3.0]}, pose: {position: [-2.65, 0.85, 1.5]}, material: {color: [0.78, 0.76, 0.7]}}
  - {name: wall_east, shape: {kind: box, size: [0.2, 9.15, 3.0]}, pose: {position: [2.8, -3.62, 1.5]}, material: {color: [0.78, 0.76, 0.7]}}
  - {name: wall_west_end, shape: {kind: box, size: [0.2, 1.5, 3.0]}, pose: {position: [-8.1, 0.0, 1.5]}, material: {color: [0.7, 0.68, 0.62]}}
  - {name: wall_south_end, shape: {kind: box, size: [1.5, 0.2, 3.0]}, pose: {position: [1.95, -8.1, 1.5]}, material: {color: [0.7, 0.68, 0.62]}}
  - name: floor
    shape: {kind: plane, size: [11.1, 9.15]}
    pose: {position: [-2.65, -3.62, 0.0]}
    material: {color: [0.55, 0.5, 0.45], roughness: 0.9}
lights:
  - {kind: point, position: [-5.0, 0.0, 2.7], intensity: 4.0}
  - {kind: point, position: [-1.0, 0.0, 2.7], intensity: 4.0}
  - {kind: point, position: [1.95, 0.0, 2.7], intensity: 4.0}
  - {kind: point, position: [1.95, -4.0, 2.7], intensity: 4.0}
  - {kind: directional, direction: [0.3, 0.5, -1.0], intensity: 1.0}
ambient: [0.35, 0.35, 0.35]
