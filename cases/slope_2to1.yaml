# The paper's breakwater study (Table 3): T 2.41 s, H 0.06 m, d 0.3 m (L = 3.99 m by linear
# dispersion), dx 0.01 m, 19.28 s = 8 T. Breakwater face: 26.57 deg (2:1, horizontal:vertical).
# Choices the paper does not print: the toe stands 8.0 m (2 L) from the flap, so that the
# standing wave has two wave lengths to form in; the crest is at 0.6 m, 0.3 m (5 H) above still
# water, well above the run-up of a fully reflected wave (about 2 H = 0.12 m), so there is no
# overtopping. The crest runs back to x = 9.4 m, where the flume ends.
name: slope_2to1
fluid:
  spacing: 0.01
  depth: 0.3
geometry:
  walls:
    - [[-0.1, 0.0], [9.4, 0.0]]
  wavemaker:
    type: flap
    x: 0.0
    hinge_z: 0.0
    top_z: 0.6
    period: 2.41
    height: 0.06
    ramp: 4.82
  breakwater:
    toe_x: 8.0
    slope: "2:1"
    crest_z: 0.6
time:
  end: 19.28
output:
  frames_every: 0.2
gauges:
  every: 0.02
  points:
    - {name: eta_toe, kind: surface, x: 7.95}
    - {name: eta_q1, kind: surface, x: 7.0}     # L/4 from the toe: first node of a full reflection
    - {name: eta_q2, kind: surface, x: 6.0}     # L/2: first antinode
    - {name: eta_mid, kind: surface, x: 4.0}
    - {name: u_toe, kind: velocity, x: 7.95, z: 0.06}   # 0.06 m above the bed (the paper's Fig. 9)
    - {name: u_q1, kind: velocity, x: 7.0, z: 0.06}
