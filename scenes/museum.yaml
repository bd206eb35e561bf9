# yaml-language-server: $schema=../schemas/scene.schema.json
# A museum room (paper, section 5.1, Figures 5-7): 16 m x 10 m, walls 3 m high, a
# partition wall in the middle of the room (x from -3 to 3 m at y = 0), paintings and a
# few exhibits. A visitor walks east along the north side of the partition, turns around
# its east end and walks back west along the south side. Her bounding sphere ('focus',
# invisible) is what the camera focuses on. At t = 4 s a museum trolley is pushed south
# across her path, right behind her: between her and a camera that follows her.
objects:
  - name: visitor
    shape: {kind: cylinder, radius: 0.2, height: 1.5}
    pose: {position: [-6.0, 2.2, 0.75]}
    material: {color: [0.2, 0.45, 0.8]}
    anchors: {top: [0.0, 0.0, 0.6], bottom: [0.0, 0.0, -0.5], head: [0.0, 0.0, 0.88]}
    motion:
      kind: waypoints
      interp: smooth
      points:
        - {t: 0.0, position: [-6.0, 2.2, 0.75]}
        - {t: 5.0, position: [-0.5, 2.4, 0.75]}
        - {t: 9.0, position: [4.0, 1.9, 0.75]}
        - {t: 11.0, position: [5.4, 0.0, 0.75]}
        - {t: 13.0, position: [4.0, -1.9, 0.75]}
        - {t: 18.0, position: [-2.5, -2.3, 0.75]}
  - name: visitor_head
    shape: {kind: sphere, radius: 0.13}
    pose: {position: [0.0, 0.0, 0.88]}
    attached_to: visitor
    material: {color: [0.95, 0.8, 0.65]}
  - name: focus                                # bounding sphere of the visitor: the task
    shape: {kind: sphere, radius: 1.0}
    pose: {position: [0.0, 0.0, 0.35]}
    attached_to: visitor
    visible: false
  - name: trolley                              # crosses the visitor's path behind her
    shape: {kind: box, size: [0.7, 1.4, 0.9]}
    pose: {position: [-1.2, 4.2, 0.45]}
    material: {color: [0.75, 0.25, 0.2]}
    motion: {kind: line, direction: [0.0, -1.0, 0.0], speed: 0.8, start: 4.0, duration: 4.125}
  - {name: partition, shape: {kind: box, size: [6.0, 0.2, 3.0]}, pose: {position: [0.0, 0.0, 1.5]}, material: {color: [0.86, 0.84, 0.78]}}
  - {name: wall_north, shape: {kind: box, size: [16.4, 0.2, 3.0]}, pose: {position: [0.0, 5.1, 1.5]}, material: {color: [0.8, 0.78, 0.72]}}
  - {name: wall_south, shape: {kind: box, size: [16.4, 0.2, 3.0]}, pose: {position: [0.0, -5.1, 1.5]}, material: {color: [0.8, 0.78, 0.72]}}
  - {name: wall_west, shape: {kind: box, size: [0.2, 10.0, 3.0]}, pose: {position: [-8.1, 0.0, 1.5]}, material: {color: [0.78, 0.76, 0.7]}}
  - {name: wall_east, shape: {kind: box, size: [0.2, 10.0, 3.0]}, pose: {position: [8.1, 0.0, 1.5]}, material: {color: [0.78, 0.76, 0.7]}}
  - {name: painting_n1, shape: {kind: box, size: [1.4, 0.04, 1.0]}, pose: {position: [-4.5, 4.98, 1.6]}, material: {color: [0.7, 0.3, 0.15]}}
  - {name: painting_n2, shape: {kind: box, size: [1.0, 0.04, 1.2]}, pose: {position: [1.5, 4.98, 1.6]}, material: {color: [0.2, 0.35, 0.6]}}
  - {name: painting_s1, shape: {kind: box, size: [1.6, 0.04, 1.0]}, pose: {position: [-1.5, -4.98, 1.6]}, material: {color: [0.25, 0.5, 0.3]}}
  - {name: painting_e1, shape: {kind: box, size: [0.04, 1.4, 1.0]}, pose: {position: [7.98, 0.0, 1.6]}, material: {color: [0.8, 0.65, 0.2]}}
  - {name: painting_p1, shape: {kind: box, size: [1.2, 0.04, 0.8]}, pose: {position: [-1.5, 0.12, 1.6]}, material: {color: [0.55, 0.2, 0.45]}}
  - {name: painting_p2, shape: {kind: box, size: [1.2, 0.04, 0.8]}, pose: {position: [1.5, -0.12, 1.6]}, material: {color: [0.15, 0.45, 0.55]}}
  - {name: plinth, shape: {kind: cylinder, radius: 0.35, height: 1.1}, pose: {position: [-5.5, -3.3, 0.55]}, material: {color: [0.7, 0.7, 0.72]}}
  - {name: statue, shape: {kind: sphere, radius: 0.3}, pose: {position: [-5.5, -3.3, 1.4]}, material: {color: [0.75, 0.6, 0.3]}}
  - {name: showcase, shape: {kind: box, size: [1.6, 0.8, 1.0]}, pose: {position: [5.5, -3.8, 0.5]}, material: {color: [0.35, 0.5, 0.55]}}
  - {name: bench, shape: {kind: box, size: [2.0, 0.5, 0.45]}, pose: {position: [4.5, 4.4, 0.225]}, material: {color: [0.5, 0.33, 0.2]}}
  - name: floor
    shape: {kind: plane, size: [16.4, 10.4]}
    pose: {position: [0.0, 0.0, 0.0]}
    material: {color: [0.62, 0.55, 0.45], roughness: 0.9}
lights:
  - {kind: point, position: [-3.5, 2.5, 2.9], intensity: 25.0}
  - {kind: point, position: [3.5, -2.5, 2.9], intensity: 25.0}
  - {kind: directional, direction: [0.3, 0.6, -1.0], intensity: 2.0}
ambient: [0.35, 0.35, 0.35]
