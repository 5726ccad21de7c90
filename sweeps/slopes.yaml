# The breakwater-slope study (docs/slopes.md): the three slopes, each with the paper's scheme
# (to reproduce the paper) and the modern one (to answer it), side by side. Beyond the paper's
# cases: the paddle absorbs what the breakwater sends back (so the flume becomes periodic), and
# the streaming is averaged over 10 periods of that steady state, from 9 T = 21.69 s (the
# ramp, 4.82 s, plus a round trip of the 8 m to the toe at c_g 1.545 m/s, 10.4 s, plus one more
# for the absorber to settle; docs/slopes.md measures the incident wave period by period).
# `make sweep` runs it; `make sweep SPACING=0.03` a coarser one.
# Case paths are relative to the folder csph is run from (the repository's root here).
name: slopes
cases: [cases/slope_vertical.yaml, cases/slope_1to2.yaml, cases/slope_2to1.yaml]
parameters:
  sph.scheme: [paper, modern]
set:
  # the modern runs of docs/slopes.md used the artificial viscosity (the preset until the
  # laminar one replaced it, docs/fidelity.md); kept, so that this file reproduces them
  # (--set sph.viscosity=laminar runs the study with today's preset; the paper's scheme has
  # the artificial viscosity anyway). They also ran at CFL 0.2, the modern preset's until it
  # became 0.3 (the paper's is 0.3): a key here would set both schemes, so this file runs the
  # modern scheme at today's 0.3; sweeps/slopes_modern.yaml keeps 0.2
  sph.viscosity: artificial
  geometry.wavemaker.absorption: active
  time.end: 45.79
  analysis.steady_streaming: {start: 21.69, periods: 10, cell: 0.02}
  output.frames_every: 1.0
  output.checkpoint_every: 4.82
