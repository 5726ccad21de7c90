# The breakwater study on the bed treatment at dx 0.01, the faces of issue 26's questions only:
# the vertical wall (the standing-wave streaming rung, docs/verification/streaming.md) and the
# 2:1 face (the secondary cell at its toe, docs/verification/slopes.md), with waves; their
# controls at rest are not run at this spacing (docs/verification/still_water.md has them at
# dx 0.04-0.015, docs/verification/loads.md the still tanks at dx 0.01):
#   csph sweep sweeps/slopes_bed_layer_dx0.01.yaml --out runs/study_bed_dx0.01
# two runs side by side, one thread each: about 1.9 h on this 2-core machine.
name: slopes_bed_layer_dx001
cases: [cases/paper/slope_vertical.yaml, cases/paper/slope_2to1.yaml]
parameters:
  geometry.wavemaker.height: [0.06]
set:
  sph.scheme: modern
  sph.mdbc_velocity: free_slip
  sph.bed_layer: {type: longuet_higgins}
  geometry.wavemaker.absorption: active
  time.end: 45.79
  analysis.steady_streaming: {start: 21.69, periods: 10, cell: 0.02}
  output.frames_every: 1.0
  output.checkpoint_every: 4.82
  fluid.spacing: 0.01
