# The breakwater-slope study (docs/slopes.md): the three slopes, each with the paper's scheme
# and the modern one. `make sweep` runs it; `make sweep SPACING=0.02` a coarser one.
# Case paths are relative to the folder csph is run from (the repository's root here).
name: slopes
cases: [cases/slope_vertical.yaml, cases/slope_1to2.yaml, cases/slope_2to1.yaml]
parameters:
  sph.scheme: [paper, modern]
