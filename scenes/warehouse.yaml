# yaml-language-server: $schema=../schemas/scene.schema.json
# A warehouse exported from a DCC tool as one GLB (tools/gltf_layout.py writes it):
# 210 nodes, six aisles of shelves and crates, a forklift driving down the middle aisle
# and a turntable. Its nodes become objects named after them ('Shelf.0.1' is Shelf_0_1),
# empties anchors (Shelf_0_1.Label_0_1, Forklift.Seat) or invisible markers (Beacon).
gltf:
  path: warehouse.glb
  shape: box                            # constraints see each mesh's bounding box
  ignore: ["Wall.N"]                    # the back wall is left out (open set)
  nodes:
    Display: {animation: path, shape: capsule}   # turns with its turntable: its path only; a capsule around it
    "Crate.*": {obstacle: false}        # crates sit inside their shelf's box
    Floor: {material: {color: [0.45, 0.45, 0.42], roughness: 0.95}}
lights:
  - {kind: directional, direction: [0.3, 0.6, -1.0], intensity: 3.0}
  - {kind: point, position: [0.0, -2.0, 4.0], intensity: 40.0}
ambient: [0.3, 0.3, 0.3]
