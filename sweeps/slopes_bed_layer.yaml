# The breakwater-slope study on the bed treatment (docs/theory/bed-layer.md): the three faces of
# sweeps/slopes_modern.yaml, the modern preset with a free-slip bed whose near-bed band is held at
# Longuet-Higgins' streaming, each face with its control, the same flume at rest (the paddle's
# height 1e-6 m) averaged alike (docs/verification/slopes.md):
#   csph sweep sweeps/slopes_bed_layer.yaml --set fluid.spacing=0.02 --out runs/study_bed_dx0.02
# six runs, two at a time on the two cores of this machine; a run stopped mid-way resumes from its
# checkpoint. Case paths are relative to the folder csph is run from (the repository's root).
name: slopes_bed_layer
cases: [cases/paper/slope_vertical.yaml, cases/paper/slope_1to2.yaml, cases/paper/slope_2to1.yaml]
parameters:
  geometry.wavemaker.height: [0.06, 1.0e-6]
set:
  sph.scheme: modern
  sph.mdbc_velocity: free_slip
  sph.bed_layer: {type: longuet_higgins}
  geometry.wavemaker.absorption: active
  time.end: 45.79
  analysis.steady_streaming: {start: 21.69, periods: 10, cell: 0.02}
  output.frames_every: 1.0
  output.checkpoint_every: 4.82
