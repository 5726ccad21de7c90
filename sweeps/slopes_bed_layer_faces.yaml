# The 2:1 face of the breakwater study on the bed treatment with the Stokes layer's streaming
# imposed along the face too (`sph.bed_layer.faces`, docs/theory/bed-layer.md), beside the same
# face with the flat bed's alone, each with waves and at rest (the paddle's height 1e-6 m),
# averaged alike (docs/verification/slopes.md):
#   csph sweep sweeps/slopes_bed_layer_faces.yaml --set fluid.spacing=0.02 --out runs/study_faces_dx0.02
# four runs, two at a time on the two cores of this machine. The 1:2 face is left out: its
# submerged part below the troughs is 0.12 m wide in x, fewer stations than the fit needs at
# dx 0.02.
name: slopes_bed_layer_faces
cases: [cases/paper/slope_2to1.yaml]
parameters:
  sph.bed_layer.faces: [true, false]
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
