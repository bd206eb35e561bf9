# The documentation site: `mkdocs build --strict` (pip install -e '.[docs]'); the
# reference pages are generated at build time by docs/gen_reference.py.
site_name: shotkit
site_description: Declarative shot scripting for virtual cameras by image-based visual servoing
repo_name: shotkit
docs_dir: docs
site_dir: site
strict: true
exclude_docs: |
  gen_reference.py
  hooks.py
hooks:
  - docs/hooks.py

theme:
  name: material
  features:
    - navigation.sections
    - navigation.top
    - navigation.indexes
    - content.code.copy
    - search.highlight
  palette:
    - scheme: default
      primary: indigo
      accent: indigo

extra_css:
  - stylesheets/extra.css

markdown_extensions:
  - admonition
  - attr_list
  - tables
  - toc:
      permalink: true
  - pymdownx.superfences
  - pymdownx.highlight
  - pymdownx.details
  - pymdownx.snippets:
      base_path: ["."]
      check_paths: true
  - pymdownx.arithmatex:
      generic: true

plugins:
  - search
  - gen-files:
      scripts:
        - docs/gen_reference.py
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: ["."]
          options:
            docstring_style: numpy
            show_source: false
            show_root_heading: true
            show_signature_annotations: true
            separate_signature: true
            members_order: source
            heading_level: 2

validation:
  links:
    absolute_links: warn
    unrecognized_links: warn
    anchors: warn

nav:
  - Home: index.md
  - Tutorial: tutorial.md
  - How-to guides:
      - Follow a walker: how-to/follow-a-walker.md
      - Frame a group: how-to/frame-a-group.md
      - A dolly zoom: how-to/dolly-zoom.md
      - Take the camera to Blender: how-to/blender.md
      - Run on Dask: how-to/dask.md
      - Gate shots in CI: how-to/ci.md
      - Write a plug-in kind: how-to/plugin-kind.md
  - The shot language:
      - Conventions: guide/conventions.md
      - Scene files: guide/scenes.md
      - Turning objects: guide/turning.md
      - Camera, lens and shake: guide/camera.md
      - Primary task: guide/tasks.md
      - Control and profiles: guide/control.md
      - Secondary tasks: guide/secondary.md
      - Camera moves: guide/moves.md
      - Vantage: guide/vantage.md
      - Timing, stop, output: guide/output.md
      - Expectations: guide/expect.md
      - Measuring a camera made elsewhere: guide/measure.md
      - Composition: guide/composition.md
      - Sequences: guide/sequences.md
      - Continuity and the score: guide/continuity.md
      - Commands in depth: guide/cli.md
      - The output folder: guide/outputs.md
      - Example shots: guide/examples.md
      - Development: guide/development.md
  - Reference:
      - Shot file: reference/shot-file.md
      - Scene file: reference/scene-file.md
      - Sequence file: reference/sequence-file.md
      - Command line: reference/cli.md
      - Python API: reference/api.md
  - Explanation:
      - Architecture: architecture.md
      - Screen-space zones: zones.md
      - Shaping under jerk bounds: shaping.md
      - Beats inside a shot: beats.md
      - Zoom: zoom.md
      - Depth of field: depth_of_field.md
      - Occlusion: occlusion.md
      - Over the heads: over_heads.md
      - Risk: risk.md
      - glTF scenes: gltf.md
      - "Plan: cinematic defaults (issue 24)": plans/issue-24-cinematic-defaults.md
