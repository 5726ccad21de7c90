# `make docs`: the manual as a static site in site/ (mkdocs: Markdown pages as they are in the
# repository, a navigation of our own, and --strict turns every broken link into an error;
# sphinx would ask for reStructuredText or MyST for the same pages)
site_name: csph
docs_dir: docs
site_dir: site
strict: true
validation:
  links:
    not_found: warn
    anchors: warn
    absolute_links: warn
    unrecognized_links: warn
nav:
  - Overview: index.md
  - User guide:
      - Commands: user/commands.md
      - A case by example: user/case-by-example.md
      - The case file, key by key: user/case-file.md
      - Outputs and exit codes: user/outputs.md
      - Sweeps: user/sweeps.md
      - Python: user/python.md
  - Theory:
      - The method: theory/method.md
      - The bed's Stokes layer: theory/bed-layer.md
  - Verification:
      - Validations: verification/validation.md
      - Zhang 2001, a standing wave: verification/zhang2001.md
      - Still tank: verification/still_tank.md
      - The surface gauge: verification/surface_gauge.md
      - Wave propagation: verification/propagation.md
      - Dam breaks: verification/dambreak.md
      - Absorbing paddle: verification/absorption.md
      - Stokes' second problem: verification/stokes.md
      - Progressive-wave streaming: verification/progressive_streaming.md
      - Steady streaming: verification/streaming.md
      - Walls and loads: verification/loads.md
      - Stability: verification/stability.md
      - The breakwater study: verification/slopes.md
  - Developer:
      - Architecture: developer/architecture.md
      - Performance: developer/performance.md
  - Notes:
      - The schemes measured side by side (2026-12): notes/2026-12-fidelity.md
      - Walls (2026-12-21): notes/2026-12-21-walls.md
      - The validations, as measured (2026-12): notes/2026-12-validations.md
      - The slope study, as run (2026-12): notes/2026-12-slopes-study.md
      - The sweep's cluster cost (2026-12-17): notes/2026-12-17-sweep-cluster.md
      - The surface gauge's amplitude (2026-12-24): notes/2026-12-24-surface-gauge.md
      - The modern step's speed (2026-12): notes/2026-12-speed.md
