# The documentation site: `mkdocs serve` (live) or `mkdocs build --strict` (into site/).
site_name: swarmmap
site_description: >-
  Reproduce and extend Billard, Ijspeert & Martinoli's adaptive multi-robot exploration:
  the paper's model, a discrete-event and a sensor-level simulation, and a pipeline.
docs_dir: docs
site_dir: site
strict: true
# the griffe extension below is code, not a page
exclude_docs: |
  *.py
theme:
  name: material
  features:
    - navigation.sections
    - content.code.copy
  palette:
    - scheme: default
markdown_extensions:
  - admonition
  - tables
  - toc:
      permalink: true
  - pymdownx.superfences
plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          paths: [src]
          options:
            # the docstrings' Sphinx roles (:func:`x`) as links (a path from the repository root)
            extensions:
              - docs/griffe_roles.py:SphinxRoles
            docstring_style: numpy
            show_source: false
            show_root_heading: true
            members_order: source
            merge_init_into_class: true
            show_signature_annotations: true
            separate_signature: true
validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn
nav:
  - Home: index.md
  - Architecture: architecture.md
  - Backends:
      - The analytic model: model.md
      - The event backend: event-backend.md
      - The sensor backend: sensor-backend.md
  - The pipeline: pipeline.md
  - Beyond the paper: beyond.md
  - The model hierarchy: hierarchy.md
  - Decisions: decisions.md
  - Which reading the paper meant: readings.md
  - Benchmarks: benchmarks.md
  - Reliability: reliability.md
  - API reference:
      - Python API: reference/api.md
      - Runs and results: reference/runs.md
      - Configuration: reference/config.md
      - The pipeline's modules: reference/pipeline.md
