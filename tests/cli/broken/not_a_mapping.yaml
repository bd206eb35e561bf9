# Breaks: the top level is a list, not a mapping.
- scene: scenes/board.yaml
- camera: {fov: 60, position: [0.0, -1.5, 1.0]}
