# Breaks: an inline scene names a mesh file that does not exist.
scene:
  objects:
    - name: statue
      shape: {kind: mesh, path: meshes/no_such_statue.obj}
      pose: {position: [0.0, 0.0, 1.0]}
camera:
  fov: 60
  position: [0.0, -1.5, 1.0]
  look_at: [0.0, 0.0, 1.0]
timing: {duration: 0.1}
task:
  - kind: point
    point: statue
    desired: {normalized: [[0.0, 0.0]]}
