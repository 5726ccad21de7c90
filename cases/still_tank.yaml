# A closed tank of still water at rest: the hydrostatic test of the method.
name: still_tank
fluid:
  spacing: 0.02
  depth: 0.5
geometry:
  walls:
    - [[0.0, 0.8], [0.0, 0.0], [1.0, 0.0], [1.0, 0.8]]
time:
  end: 2.0
gauges:
  every: 0.01
  points:
    - {name: eta_mid, kind: surface, x: 0.5}
    - {name: p_bed, kind: pressure, x: 0.5, z: 0.02}
    - {name: v_mid, kind: velocity, x: 0.5, z: 0.25}
