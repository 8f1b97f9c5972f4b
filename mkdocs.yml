# The documentation site: mkdocs build --strict (tests/test_docs.py builds it on every run).
site_name: ringsuite
site_description: Coupled in-plane / out-of-plane elastodynamics of piston compression rings
docs_dir: docs
site_dir: site
strict: true
exclude_docs: |
  hooks/
hooks:
  - docs/hooks/site.py  # README home page, sections/README, examples/ pages, code-path links

theme:
  name: material
  font: false  # no web fonts: the site reads offline
  features:
    - navigation.sections
    - content.code.copy

markdown_extensions:
  - toc:
      permalink: true
  - admonition
  - attr_list
  - tables
  - pymdownx.superfences

plugins:
  - search
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [.]
          options:
            docstring_style: numpy
            extensions:
              - docs/hooks/griffe_exports.py:LazyExports
              - docs/hooks/griffe_roles.py:SphinxRoles
            show_root_heading: true
            show_root_full_path: true
            show_source: false
            show_if_no_docstring: true
            filters: public  # a module's __all__, a class's names without _
            members_order: source
            heading_level: 2
            merge_init_into_class: true
            separate_signature: true
            show_signature_annotations: false

validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn

nav:
  - Home: index.md
  - Design:
      - architecture.md
      - reproducibility.md
      - resources.md
      - test_run.md
  - Sections:
      - section_properties.md
      - asymmetric_sections.md
      - The shipped drawings: sections.md
  - Ring models:
      - beam_models.md
      - free_shape.md
      - clamp.md
      - bore.md
      - solid_fea.md
      - eigensolver.md
  - Dynamics and analysis:
      - base_excitation.md
      - damping.md
      - modal_identification.md
      - ridge_bias.md
      - ridge_bias_table.md
  - Studies and formats:
      - studies.md
      - hdf5_schema.md
      - cli_json.md
  - Examples:
      - examples/quickstart.md
      - examples/section_to_frequencies.md
      - examples/beam_beside_solid.md
      - examples/paper_sweep.md
      - examples/record_to_f_zeta.md
      - examples/design_study.md
      - examples/ring_in_bore.md
  - API reference:
      - api/index.md
      - api/ringsuite.md
      - api/api.md
      - api/vocabulary.md
      - api/section.md
      - api/free_shape.md
      - api/modal.md
      - api/beam.md
      - api/solid.md
      - api/bore.md
      - api/dynamics.md
      - api/analysis.md
      - api/study.md
      - api/report.md
      - api/cli.md
