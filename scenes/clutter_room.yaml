# yaml-language-server: $schema=../schemas/scene.schema.json
# Written by tools/clutter_room.py (do not edit; run `python tools/clutter_room.py scenes/clutter_room.yaml`).
# A 14 m x 10 m room with 26 obstacles (10 pillars, 10 crates, 6 shelves) around a
# walker's 12 m path, south-west to north-east, and a cart that crosses her path
# right behind her at t = 6.6 s. See the generator's docstring.
objects:
  - name: walker
    shape: {kind: cylinder, radius: 0.2, height: 1.5}
    pose: {position: [-5.6, -3.2, 0.75]}
    material: {color: [0.2, 0.45, 0.8]}
    anchors: {chest: [0.0, 0.0, 0.35], top: [0.0, 0.0, 0.6], bottom: [0.0, 0.0, -0.5]}
    motion:
      kind: waypoints
      interp: smooth
      points:
        - {t: 0, position: [-5.6, -3.2, 0.75]}
        - {t: 1.5, position: [-5.2, -3, 0.75]}
        - {t: 4, position: [-3.3, -2, 0.75]}
        - {t: 7, position: [-0.6, -0.6, 0.75]}
        - {t: 10, position: [2, 0.9, 0.75]}
        - {t: 13, position: [4.3, 2.4, 0.75]}
        - {t: 15, position: [5.2, 3, 0.75]}
  - name: walker_head
    shape: {kind: sphere, radius: 0.13}
    pose: {position: [0.0, 0.0, 0.88]}
    attached_to: walker
    material: {color: [0.95, 0.8, 0.65]}
  - name: cart
    shape: {kind: box, size: [0.8, 1.2, 1.1]}
    pose: {position: [-1.9, -4.2, 0.55]}
    material: {color: [0.8, 0.25, 0.2]}
    motion: {kind: line, direction: [0.0, 1.0, 0.0], speed: 0.9, start: 4, duration: 9}
  - {name: shelf_1, shape: {kind: box, size: [0.45, 1.703, 1.811]}, pose: {position: [-4.295, 3.511, 0.906]}, material: {color: [0.35, 0.42, 0.5]}}
  - {name: shelf_2, shape: {kind: box, size: [1.883, 0.459, 2.121]}, pose: {position: [4.481, -3.044, 1.06]}, material: {color: [0.35, 0.42, 0.5]}}
  - {name: shelf_3, shape: {kind: box, size: [1.774, 0.432, 2.191]}, pose: {position: [5.38, -1.306, 1.096]}, material: {color: [0.35, 0.42, 0.5]}}
  - {name: shelf_4, shape: {kind: box, size: [0.431, 1.949, 1.816]}, pose: {position: [-5.277, -0.787, 0.908]}, material: {color: [0.35, 0.42, 0.5]}}
  - {name: shelf_5, shape: {kind: box, size: [2.109, 0.416, 1.831]}, pose: {position: [1.354, -2.2, 0.916]}, material: {color: [0.35, 0.42, 0.5]}}
  - {name: shelf_6, shape: {kind: box, size: [0.481, 2.044, 2.121]}, pose: {position: [-0.048, 3.127, 1.061]}, material: {color: [0.35, 0.42, 0.5]}}
  - {name: crate_1, shape: {kind: box, size: [0.647, 0.961, 1.148]}, pose: {position: [5.705, 0.771, 0.574]}, material: {color: [0.62, 0.45, 0.28]}}
  - {name: crate_2, shape: {kind: box, size: [0.62, 0.822, 1.05]}, pose: {position: [3.043, 3.751, 0.525]}, material: {color: [0.62, 0.45, 0.28]}}
  - {name: crate_3, shape: {kind: box, size: [0.606, 0.679, 0.965]}, pose: {position: [2.289, -0.505, 0.482]}, material: {color: [0.62, 0.45, 0.28]}}
  - {name: crate_4, shape: {kind: box, size: [0.805, 0.904, 0.828]}, pose: {position: [2.175, -3.7, 0.414]}, material: {color: [0.62, 0.45, 0.28]}}
  - {name: crate_5, shape: {kind: box, size: [0.933, 0.821, 1.185]}, pose: {position: [-3.827, 0.205, 0.592]}, material: {color: [0.62, 0.45, 0.28]}}
  - {name: crate_6, shape: {kind: box, size: [0.872, 0.919, 0.899]}, pose: {position: [-0.28, -3.726, 0.45]}, material: {color: [0.62, 0.45, 0.28]}}
  - {name: crate_7, shape: {kind: box, size: [0.722, 0.654, 1.054]}, pose: {position: [-5.738, 2.453, 0.527]}, material: {color: [0.62, 0.45, 0.28]}}
  - {name: crate_8, shape: {kind: box, size: [0.859, 0.851, 0.8]}, pose: {position: [1.595, 2.642, 0.4]}, material: {color: [0.62, 0.45, 0.28]}}
  - {name: crate_9, shape: {kind: box, size: [0.827, 0.78, 0.865]}, pose: {position: [-5.808, 4.066, 0.433]}, material: {color: [0.62, 0.45, 0.28]}}
  - {name: crate_10, shape: {kind: box, size: [0.768, 0.897, 0.997]}, pose: {position: [4.022, 0.294, 0.498]}, material: {color: [0.62, 0.45, 0.28]}}
  - {name: pillar_1, shape: {kind: cylinder, radius: 0.202, height: 3}, pose: {position: [-3.27, 1.982, 1.5]}, material: {color: [0.7, 0.7, 0.72]}}
  - {name: pillar_2, shape: {kind: cylinder, radius: 0.24, height: 3}, pose: {position: [-0.008, 1.099, 1.5]}, material: {color: [0.7, 0.7, 0.72]}}
  - {name: pillar_3, shape: {kind: cylinder, radius: 0.207, height: 3}, pose: {position: [3.389, -1.749, 1.5]}, material: {color: [0.7, 0.7, 0.72]}}
  - {name: pillar_4, shape: {kind: cylinder, radius: 0.292, height: 3}, pose: {position: [-3.991, -3.899, 1.5]}, material: {color: [0.7, 0.7, 0.72]}}
  - {name: pillar_5, shape: {kind: cylinder, radius: 0.191, height: 3}, pose: {position: [-5.894, 1.204, 1.5]}, material: {color: [0.7, 0.7, 0.72]}}
  - {name: pillar_6, shape: {kind: cylinder, radius: 0.234, height: 3}, pose: {position: [4.437, 3.882, 1.5]}, material: {color: [0.7, 0.7, 0.72]}}
  - {name: pillar_7, shape: {kind: cylinder, radius: 0.235, height: 3}, pose: {position: [5.776, 4.042, 1.5]}, material: {color: [0.7, 0.7, 0.72]}}
  - {name: pillar_8, shape: {kind: cylinder, radius: 0.193, height: 3}, pose: {position: [-4.509, 1.534, 1.5]}, material: {color: [0.7, 0.7, 0.72]}}
  - {name: pillar_9, shape: {kind: cylinder, radius: 0.253, height: 3}, pose: {position: [1.372, 4.041, 1.5]}, material: {color: [0.7, 0.7, 0.72]}}
  - {name: pillar_10, shape: {kind: cylinder, radius: 0.185, height: 3}, pose: {position: [1.025, -0.958, 1.5]}, material: {color: [0.7, 0.7, 0.72]}}
  - {name: wall_north, shape: {kind: box, size: [14.4, 0.2, 3]}, pose: {position: [0, 5.1, 1.5]}, material: {color: [0.8, 0.78, 0.72]}}
  - {name: wall_south, shape: {kind: box, size: [14.4, 0.2, 3]}, pose: {position: [0, -5.1, 1.5]}, material: {color: [0.8, 0.78, 0.72]}}
  - {name: wall_west, shape: {kind: box, size: [0.2, 10, 3]}, pose: {position: [-7.1, 0, 1.5]}, material: {color: [0.8, 0.78, 0.72]}}
  - {name: wall_east, shape: {kind: box, size: [0.2, 10, 3]}, pose: {position: [7.1, 0, 1.5]}, material: {color: [0.8, 0.78, 0.72]}}
  - name: floor
    shape: {kind: plane, size: [14, 10]}
    pose: {position: [0.0, 0.0, 0.0]}
    material: {color: [0.62, 0.55, 0.45], roughness: 0.9}
lights:
  - {kind: point, position: [-3.5, -2.0, 2.9], intensity: 25.0}
  - {kind: point, position: [3.5, 2.0, 2.9], intensity: 25.0}
  - {kind: directional, direction: [0.3, 0.6, -1.0], intensity: 2.0}
ambient: [0.35, 0.35, 0.35]
