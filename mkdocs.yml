site_name: yardopt
site_description: Crane paths and schedules for rail-mounted gantry cranes
docs_dir: docs
site_dir: site
strict: true
theme:
  name: mkdocs
nav:
  - Home: index.md
  - Tutorial: tutorial.md
  - Instance format: instance-format.md
  - Importing a TOS export: import.md
  - Command line: cli.md
  - Scheduling model: scheduling.md
  - Motion model: motion.md
  - Re-planning: replanning.md
  - Live service: service.md
  - Scale: scale.md
  - API reference: api.md
  - Developers: dev.md
plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          options:
            docstring_style: numpy
            show_source: false
            show_root_heading: true
            show_root_full_path: false
            heading_level: 3
            members_order: source
            filters: ["!^_"]
validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
