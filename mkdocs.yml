# The documentation site: `mkdocs build --strict` (run by the test command, so a broken link or
# anchor fails CI), `mkdocs serve` to read it locally. Needs the [docs] extra.
site_name: hhpso
site_description: The HHPSO quadcopter path planner — C++ library, Python bindings and CLI
docs_dir: docs
site_dir: site
strict: true
theme:
  name: material
  features:
    - navigation.sections
    - navigation.top
    - search.highlight
    - content.code.copy
  palette:
    - scheme: default
      toggle: {icon: material/weather-night, name: Dark mode}
    - scheme: slate
      toggle: {icon: material/weather-sunny, name: Light mode}
validation:
  omitted_files: info  # the C++ reference's generated pages are reached from its index pages
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn
markdown_extensions:
  - admonition
  - attr_list
  - tables
  - toc:
      permalink: true
  - pymdownx.superfences
  - pymdownx.details
  - mkdocs-click
hooks:
  - tools/docs_hooks.py  # builds the 3D view that docs/view.md embeds
plugins:
  - search
  # The C++ reference: Doxygen reads the public headers, mkdoxy turns its XML into pages.
  - mkdoxy:
      projects:
        cpp:
          src-dirs: cpp/include/hhpso sim/include/hhpso lcm/include/hhpso
          full-doc: true
          doxy-cfg:
            FILE_PATTERNS: "*.hpp"
            RECURSIVE: true
            EXTRACT_ALL: true
            EXCLUDE_PATTERNS: "*/detail/*"
      save-api: .mkdoxy
  - mkdocstrings:
      handlers:
        python:
          paths: [.]
          options:
            docstring_style: google
            show_root_heading: true
            show_source: false
            members_order: source
            heading_level: 2
nav:
  - Home: index.md
  - User guide:
      - Scenarios and their format: scenario-format.md
      - Sizing and budgets: sizing-and-budgets.md
      - Route seeds: route-seeds.md
      - Refinement and budgets: refinement-and-budgets.md
      - Hard worlds: hard-worlds.md
      - The baselines: the-baselines.md
      - Reproducing the paper's comparison: reproducing-the-paper-s-comparison.md
      - Trajectories, LCM and the Crazyflie: trajectories-lcm-and-the-crazyflie.md
      - Flying a real Crazyflie: crazyflie-hardware.md
      - Flying the plan (ODE): flying-the-plan.md
      - The simulator over LCM: the-simulator-over-lcm.md
      - The replanning mission: the-replanning-mission.md
      - Real worlds (DEM, GeoJSON, autopilot files): real-worlds.md
      - The 3D view: view.md
  - The model:
      - The model in full: model.md
      - The model, made definite: the-model-made-definite.md
      - The planner, made definite: the-planner-made-definite.md
  - Results:
      - Measured results: measured-results.md
      - The planner's measurements: results-planner.md
      # Written by benchmarks/results_page.py from what a benchmark prints, never by hand.
      - "Generated: the paper's comparison": results/paper-comparison.md
      - "Generated: optimality": results/optimality.md
      - "Generated: the planner at its defaults": results/planner-defaults.md
      - "Generated: the defaults without the refinement": results/planner-unrefined.md
      - "Generated: the paper-exact configuration": results/planner-paper.md
      - "Generated: paper-exact with the velocity clamp": results/planner-paper-clamped.md
      - "Generated: the paper's open choices": results/planner-open-choices.md
      - "Generated: the open choices, before the refinement": results/planner-open-choices-unrefined.md
      - "Generated: what each improvement buys": results/planner-improvements.md
      - "Generated: the improvements, before the refinement": results/planner-improvements-unrefined.md
      - "Generated: time budgets": results/planner-budgets.md
      - "Generated: time budgets, before the refinement": results/planner-budgets-unrefined.md
      - "Generated: evaluation costs": results/evaluation-costs.md
      - "Generated: raw speed, old against new": results/speed.md
  - Reliability:
      - The planning side: reliability-planning.md
      - The flight side: reliability.md
  - Reference:
      - CLI: cli.md
      - Python API: python-api.md
      - C++ API: cpp-api.md
      - C++ reference:
          - Classes: cpp/annotated.md
          - Class hierarchy: cpp/hierarchy.md
          - Class members: cpp/class_members.md
          - Namespaces: cpp/namespaces.md
          - Functions: cpp/functions.md
          - Files: cpp/files.md
  - Development: layout-and-development.md
