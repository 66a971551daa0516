# The documentation site: `pip install ".[docs]" && mkdocs serve` (or `mkdocs build --strict`, as CI does).
site_name: gapath_rs
site_description: A genetic-algorithm path planner for mobile robots in 2D, with a Rust core.
docs_dir: docs
site_dir: site
strict: true
theme:
  name: material
  features:
    - navigation.sections
    - content.code.copy
markdown_extensions:
  - tables
  - toc:
      permalink: true
  - admonition
  - pymdownx.superfences
plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          paths: [python]
          options:
            docstring_style: sphinx
            show_source: false
            show_root_heading: true
            show_signature_annotations: true
            separate_signature: true
            members_order: source
            filters: ["!^_"]
validation:
  links:
    not_found: warn
    anchors: warn
nav:
  - Home: index.md
  - Install and test: install.md
  - User guide:
      - The Python API: api.md
      - Configuration: configuration.md
      - The command line: cli.md
      - Scenario files: formats.md
      - Real maps and grids: maps.md
      - On a robot (ROS 2, costmaps, poses): robot.md
      - Drivable paths: drivable.md
      - Pareto fronts: pareto.md
      - Moving obstacles and planning in time: dynamic.md
      - Sweeps on Dask: sweeps.md
      - Geometry and the tolerance policy: geometry.md
      - Robustness and limits: limits.md
  - The method:
      - The method: method.md
      - Notes on the paper: paper.md
      - Design: design.md
  - API reference: reference.md
  - Benchmarks:
      - Overview: benchmarks.md
      - The paper's experiment: experiment.md
      - GPPC any-angle: bench-gppc.md
      - Real maps: bench-maps.md
      - Methods and threads: bench-compare.md
      - Pareto fronts: bench-pareto.md
      - Drivable paths: bench-smoothing.md
      - Moving obstacles: bench-dynamic.md
      - Planning in time vs TO-AA-SIPP: bench-sipp.md
      - Sweeps: bench-sweep.md
      - Robustness: bench-robustness.md
