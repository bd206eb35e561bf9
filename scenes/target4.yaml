# yaml-language-server: $schema=../schemas/scene.schema.json
# A poster on an easel with four coloured markers: the classic 4-point target.
objects:
  - name: board
    shape: {kind: box, size: [0.6, 0.02, 0.6]}
    pose: {position: [0.0, 0.0, 1.0]}
    material: {color: [0.92, 0.92, 0.88]}
    anchors:            # the four marker centres, on the board's front face (-y)
      tl: [-0.2, -0.011, 0.2]
      tr: [0.2, -0.011, 0.2]
      br: [0.2, -0.011, -0.2]
      bl: [-0.2, -0.011, -0.2]
  - name: m_tl
    shape: {kind: sphere, radius: 0.03}
    pose: {position: [-0.2, -0.011, 1.2]}
    material: {color: [0.85, 0.1, 0.1]}
  - name: m_tr
    shape: {kind: sphere, radius: 0.03}
    pose: {position: [0.2, -0.011, 1.2]}
    material: {color: [0.1, 0.7, 0.1]}
  - name: m_br
    shape: {kind: sphere, radius: 0.03}
    pose: {position: [0.2, -0.011, 0.8]}
    material: {color: [0.1, 0.2, 0.9]}
  - name: m_bl
    shape: {kind: sphere, radius: 0.03}
    pose: {position: [-0.2, -0.011, 0.8]}
    material: {color: [0.9, 0.8, 0.1]}
  - name: easel
    shape: {kind: cylinder, radius: 0.02, height: 0.7}
    pose: {position: [0.0, 0.03, 0.35]}
    material: {color: [0.35, 0.25, 0.15]}
  - name: floor
    shape: {kind: plane, size: [8.0, 8.0]}
    pose: {position: [0.0, 0.0, 0.0]}
    material: {color: [0.45, 0.47, 0.5], roughness: 0.9}
lights:
  - {kind: directional, direction: [0.3, 0.6, -1.0], intensity: 3.0}
  - {kind: point, position: [0.5, -2.0, 2.5], intensity: 12.0}
ambient: [0.25, 0.25, 0.25]
