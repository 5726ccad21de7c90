# The main job (`make run`): the breakwater study's question for the 2:1 face, answered the way
# csph answers it (docs/verification/slopes.md): is there a secondary streaming cell at the toe? The default
# scheme (`modern`), the paper's flume and wave (T 2.41 s, H 0.06 m, d 0.3 m, L = 3.99 m; the
# toe 8.0 m = 2 L from a flap hinged at the bed, the crest 0.6 m, 5 H above still water), and
# beyond the paper: the flap absorbs what the face sends back, so the flume becomes periodic,
# and the streaming is averaged over 10 periods of that steady state, from 9 T = 21.69 s (the
# 4.82 s ramp, a round trip of the 8 m at c_g 1.545 m/s, one more period for the absorber),
# with error bars; the run prints the findings at its end. The bed's Stokes layer, far below the
# spacing, stands in by its streaming (sph.bed_layer over a free-slip bed, docs/theory/bed-layer.md):
# without it the scheme drives little of the bed's streaming. dx 0.02 (H = 3 dx): about 20 minutes
# on one thread, 15 on two.
# The paper's own case, its scheme exactly: cases/paper/slope_2to1.yaml.
name: slope_2to1
fluid:
  spacing: 0.02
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
    absorption: active
  breakwater:
    toe_x: 8.0
    slope: "2:1"
    crest_z: 0.6
sph:
  mdbc_velocity: free_slip
  bed_layer: {type: longuet_higgins}
time:
  end: 45.79
output:
  frames_every: 1.0
  checkpoint_every: 4.82
analysis:
  steady_streaming: {start: 21.69, periods: 10, cell: 0.02}
gauges:
  every: 0.02
  points:
    - {name: eta_toe, kind: surface, x: 7.95}
    - {name: eta_mid, kind: surface, x: 4.0}
    # the reflection row: surface gauges every 0.1 m over 3/4 of a wave length before the toe
    - {name: eta_r00, kind: surface, x: 7.95}
    - {name: eta_r01, kind: surface, x: 7.85}
    - {name: eta_r02, kind: surface, x: 7.75}
    - {name: eta_r03, kind: surface, x: 7.65}
    - {name: eta_r04, kind: surface, x: 7.55}
    - {name: eta_r05, kind: surface, x: 7.45}
    - {name: eta_r06, kind: surface, x: 7.35}
    - {name: eta_r07, kind: surface, x: 7.25}
    - {name: eta_r08, kind: surface, x: 7.15}
    - {name: eta_r09, kind: surface, x: 7.05}
    - {name: eta_r10, kind: surface, x: 6.95}
    - {name: eta_r11, kind: surface, x: 6.85}
    - {name: eta_r12, kind: surface, x: 6.75}
    - {name: eta_r13, kind: surface, x: 6.65}
    - {name: eta_r14, kind: surface, x: 6.55}
    - {name: eta_r15, kind: surface, x: 6.45}
    - {name: eta_r16, kind: surface, x: 6.35}
    - {name: eta_r17, kind: surface, x: 6.25}
    - {name: eta_r18, kind: surface, x: 6.15}
    - {name: eta_r19, kind: surface, x: 6.05}
    - {name: eta_r20, kind: surface, x: 5.95}
    - {name: eta_r21, kind: surface, x: 5.85}
    - {name: eta_r22, kind: surface, x: 5.75}
    - {name: eta_r23, kind: surface, x: 5.65}
    - {name: eta_r24, kind: surface, x: 5.55}
    - {name: eta_r25, kind: surface, x: 5.45}
    - {name: eta_r26, kind: surface, x: 5.35}
    - {name: eta_r27, kind: surface, x: 5.25}
    - {name: eta_r28, kind: surface, x: 5.15}
    - {name: eta_r29, kind: surface, x: 5.05}
    # near-bed velocity 0.06 m above the bed from the toe to beyond the first node (Fig. 9)
    - {name: ubed_00, kind: velocity, x: 7.95, z: 0.06}
    - {name: ubed_01, kind: velocity, x: 7.90, z: 0.06}
    - {name: ubed_02, kind: velocity, x: 7.85, z: 0.06}
    - {name: ubed_03, kind: velocity, x: 7.80, z: 0.06}
    - {name: ubed_04, kind: velocity, x: 7.75, z: 0.06}
    - {name: ubed_05, kind: velocity, x: 7.70, z: 0.06}
    - {name: ubed_06, kind: velocity, x: 7.65, z: 0.06}
    - {name: ubed_07, kind: velocity, x: 7.60, z: 0.06}
    - {name: ubed_08, kind: velocity, x: 7.55, z: 0.06}
    - {name: ubed_09, kind: velocity, x: 7.50, z: 0.06}
    - {name: ubed_10, kind: velocity, x: 7.45, z: 0.06}
    - {name: ubed_11, kind: velocity, x: 7.40, z: 0.06}
    - {name: ubed_12, kind: velocity, x: 7.35, z: 0.06}
    - {name: ubed_13, kind: velocity, x: 7.30, z: 0.06}
    - {name: ubed_14, kind: velocity, x: 7.25, z: 0.06}
    - {name: ubed_15, kind: velocity, x: 7.20, z: 0.06}
    - {name: ubed_16, kind: velocity, x: 7.15, z: 0.06}
    - {name: ubed_17, kind: velocity, x: 7.10, z: 0.06}
    - {name: ubed_18, kind: velocity, x: 7.05, z: 0.06}
    - {name: ubed_19, kind: velocity, x: 7.00, z: 0.06}
    - {name: ubed_20, kind: velocity, x: 6.95, z: 0.06}
    - {name: ubed_21, kind: velocity, x: 6.90, z: 0.06}
    - {name: ubed_22, kind: velocity, x: 6.85, z: 0.06}
    - {name: ubed_23, kind: velocity, x: 6.80, z: 0.06}
