# A board with four marked corners (the classic 4-point target), for the CLI tests.
objects:
  - name: board
    shape: {kind: box, size: [0.6, 0.02, 0.6]}
    pose: {position: [0.0, 0.0, 1.0]}
    anchors:
      tl: [-0.2, -0.011, 0.2]
      tr: [0.2, -0.011, 0.2]
      br: [0.2, -0.011, -0.2]
      bl: [-0.2, -0.011, -0.2]
lights:
  - {kind: directional, direction: [0.3, 0.6, -1.0]}
