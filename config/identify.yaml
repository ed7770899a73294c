# Tyre identification (motoabs identify, identify-test; README "Identifying a tyre"): how points
# are made from a braking test's sensors, and how eq. 8 is fitted to them. The paper calls the
# choice of the GA's starting ranges "a matter of experience": each box below says whose.
# Doubles are written with a decimal point, as ROS 2 parameter files require.
identify:
  ros__parameters:
    points:
      min_speed_kmh: 5.0            # the ABS speed: below it the slip (a ratio to the speed) is ill-defined
      rear_rolling_tol_mps: 0.1     # the unbraked rear wheel reads the vehicle's speed within ~0.07 m/s (one encoder pulse) while it rolls; faster by more: it is in the air or skidding back after landing, and the sample is left out (eq. 4 has no pitch: with the rear up the accelerometer reads the rotating body, measured 0.01-0.05 too high in mu)
      speed_anchor_tol_mps: 0.1     # the rear-wheel samples that anchor the integrated speed: within 1.5 encoder pulses of it (with 0.3, wheels still spinning down after a lift biased the asphalt speed by +0.014 m/s)
      rear_rolling_resistance: 0.012  # rear tyre force per newton of load, needed by the longitudinal balance; a motorcycle tyre on a dry floor is 0.01-0.02
      mu_sigma: 0.01                # one point's mu apart from its slip: 0.05 m/s^2 accelerometer noise over g is 0.005, the load from eq. 4 as much again
      min_points: 100               # below this the eleven values of eq. 7 are not determined (the CLI refuses)
    ga:
      seed: 1
      population: 100               # per island; two islands (below): 200 individuals a generation in all
      generations: 800              # per pass: with 400 the seeds' curves ended 0.011 (slippery) and 0.027 (asphalt) apart, with 800 0.004 and 0.017 (README)
      parents: 30
      elitism: 2                    # the two best always survive, so the error never grows between generations
      mutation_share: 0.2           # about two genes of eleven mutated per child
      mutation_step: 0.2            # by up to a fifth of its box either way in the first generation,
      mutation_step_end: 0.01       # a hundredth in the last: wide first, fine at the end (a constant 0.1 left the seeds' curves 0.04-0.05 apart)
      islands: 2                    # two independent populations a pass, the better kept: with one of 200, one seed in six settled in a side valley (README)
      passes: 2                     # the second pass weights each point by the slope of the first pass's curve
      polish: true                  # then one least-squares descent from the GA's best (kept if it lowers the cost): the GA finds the valley, the descent its floor: 10 seeds' asphalt curves 0.0009 apart with it, 0.017 without (README)
      huber_k: 3.0                  # residuals beyond 3 sigma count linearly: a wrong point pulls little
    box:                            # the search ranges of the eleven genes (Vv in m/s)
      mu_max:                       # measured from the points first (paper s. 2.4) and both fits start there; searched too, because on asphalt the bike lifts before the tyre peaks, so the peak is never seen
        lo: 0.3
        hi: 2.0
      mu_s:                         # large-slip adhesion at rest: extrapolated from the locked points, searched as widely
        lo: 0.1
        hi: 2.0
      slip_peak:                    # Sm: road tyres peak at slip 0.1-0.4 (wider here)
        lo: 0.05
        hi: 0.6
      slip_stiffness:               # cs = B*C*D at rest: the slope of mu over slip, 5-30 for road tyres
        lo: 2.0
        hi: 40.0
      c1:                           # rolling resistance at rest: 0-3 % for a tyre on a dry floor
        lo: 0.0
        hi: 0.03
      c2:                           # rolling resistance grows with speed, by at most 0.08 up to 40 m/s
        lo: 0.0
        hi: 0.002
      c3:                           # the peak adhesion falls with speed (wet and worn tyres fall most), by at most 0.4 up to 40 m/s
        lo: -0.01
        hi: 0.0
      c4:                           # the shape factor C's speed term: Table 2 has 0.16 and 0.24, so positive, up to twice that (-0.3 to 0.6 let seeds settle on the box's edge)
        lo: 0.0
        hi: 0.5
      c5:                           # its speed scale, m/s: Table 2 has 2.8-5.6
        lo: 0.5
        hi: 20.0
      c6:                           # B's speed term: the curve steepens with speed (Table 2: 0.43-0.45)
        lo: 0.0
        hi: 1.0
      c7:                           # E's speed term: Table 2 has -0.009 and -0.0075, so negative, up to twice that (with -0.03 to 0.01 seeds settled on the edge)
        lo: -0.02
        hi: 0.0
    cover:                          # the covered region: cells of the slip-speed plane that hold points
      slip_width: 0.05
      speed_width_kmh: 5.0
      min_points: 3
    test:                           # what identify-test records: a bag per start speed and lever
      asphalt:
        levers: identify_asphalt,identify_asphalt_grab  # config/plant.yaml: a slow squeeze past lock (the flank up to the peak) and a hard grab (locks before the rear lifts: the locked tyre at speed); each released and repeated
        v0_kmh: 70.0                # the paper tested 5-65 km/h on asphalt; from 70 the covered region reaches 65
        step_kmh: 8.0               # each speed 8 km/h slower: the cycles fall at other speeds
        speeds: 6
      slippery:
        levers: identify_slippery   # on the slippery floor the rear never lifts: one slow squeeze covers the whole curve
        v0_kmh: 50.0                # the paper: 5-45 km/h on the slippery floor
        step_kmh: 6.0
        speeds: 6
