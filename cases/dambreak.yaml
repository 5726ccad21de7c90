# A water column 0.6 m wide and 1.2 m high collapses in a closed tank 3.22 m long
# (the geometry of Colagrossi & Landrini 2003 / the SPHERIC dam-break test).
name: dambreak
fluid:
  spacing: 0.02
  blocks:
    - {x: [0.0, 0.6], z: [0.0, 1.2]}
geometry:
  walls:
    - [[0.0, 1.8], [0.0, 0.0], [3.22, 0.0], [3.22, 1.8]]
time:
  end: 2.0
output:
  frames_every: 0.02
gauges:
  every: 0.005
  points:
    - {name: h_left, kind: surface, x: 0.1}
    - {name: p_wall, kind: pressure, x: 3.2, z: 0.1}
