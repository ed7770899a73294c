# ECU node: estimator and control laws. Doubles are written with a decimal point.
/**/ecu_node:  # this node in any namespace (-r __ns:=/bike2, motoabs run --namespace)
  ros__parameters:
    controller: smc_pwm       # smc_pwm | p1r4 | none (no ABS; "off" is accepted too); can be changed while running
    node:                     # the node only (not the ECU's logic): how it waits for samples
      sample_timeout_s: 0.005 # realtime: half a tick after a tick's first message, answer with what came
      lockstep_sample_timeout_s: 0.5  # lockstep: long (awake wall time), so that a busy machine never looks like a lost message
      overrun_s: 0.2          # realtime: the ECU's own loop stalled 20 ticks: it cannot have controlled anything
      tick_s: 0.01            # the plant's sample period
    ecu:
      wheel_radius_m: 0.215   # the bike's tyre (Table 1)
      abs_min_speed_kmh: 5.0  # paper: ABS does not act below 5 km/h
      rear_gain: 0.05         # rear encoder pulls the accelerometer integral back gently
      rear_gate_mps: 0.7      # a lifted rear wheel runs away from the estimate: ignore it then
      accel_filter_s: 0.009389758643695557  # fitted with P1R4: smooths the encoder-difference wheel acceleration
    lift:                     # rear lift-off mitigation (ecu/lift.py; README "Pitch and the rear lift")
      enabled: true
      hold_decel_mps2: 11.6   # the rear unloads at g La / HG = 11.84 m/s^2 at rest (Table 1): held 2 % below it, a margin for a rider who sits higher (HG); the shortest asphalt ABS stops come at 11.7 (SMC-PWM 14.40 m against 14.49, README "Pitch and the rear lift")
      hold_rise_per_m: 0.001293  # the wind's moment raises the limit by k Hw / (M HG) = 0.15 x 0.8 / (160 x 0.58) per (m/s)^2
      lift_decel_mps2: 9.0    # the guard engages above it, and a rear faster than the estimate only counts as lifted while braking this hard
      rear_margin_mps: 0.3    # a lifted rear spins down at 5 rad/s^2 while the bike slows at ~12 m/s^2: 0.3 m/s in ~30 ms
      decel_per_pa: 2.33e-6   # brake gain 8e-5 N m/Pa over 160 kg x 0.215 m: the pressure of the held deceleration at steady slip
      integral_gain_pa_per_mps2s: 1.0e7  # 0.1 MPa a second per m/s^2 of error: the target settles in ~40 ms (2.33 m/s^2 per MPa)
      pressure_gain_per_pa: 1.2e-6  # full duty at 0.83 MPa from the target: the cam moves the caliper ~100 MPa/s at full duty
      lead_s: 0.01            # the caliper judged a tick ahead along its rise: the cam's first travel does not yet close the valve
      windup_pa: 5.0e5        # while the law asks for less, the target stays within 0.5 MPa of the caliper
      lifted_drop_mps2: 2.0   # the rear up: held 2 m/s^2 lower, so the bike pitches back (0.5 and 1: more quick grabs tipped over)
      clear_samples: 2        # the landed rear reads the estimate again for 20 ms: the rear is down
      decel_gain_per_mps2: 0.25  # no caliper reading (its transmitter failed): full duty 4 m/s^2 from the held deceleration
      decel_lead_s: 0.02      # ... judged 20 ms ahead along its change (the tyre's lag): 2 of the 144 quick grabs over (scripts/quick_grabs.py --faults caliper_pressure:dropout@0), 10 at 0.01, 6 at 0.03
    smc_pwm:
      target_slip: 0.2        # paper: S* = 0.2
      lambda_s: 0.033099800232654804  # fitted with the ABS rows and the slip band: weight of dE/dt on the sliding surface
      boundary: 0.22339739652720855  # fitted with the ABS rows and the slip band: boundary-layer width of the PWM decision
    p1r4:
      k1_mps2: 34.76378072183751  # above the vehicle's deceleration on either surface (at most 12 m/s^2 on asphalt): a wheel slowing faster than the bike is heading for lock
      release_duty: 0.22537425028780145  # fitted: PWM duty while decreasing pressure
      apply_duty: 0.805701213626439  # fitted: PWM duty while increasing pressure
    monitor:                  # README "Faults and the fail-safe": what each check catches, measured margins
      enabled: true
      confirm_samples: 2      # a missing, NaN, out-of-range or too-fast reading twice in a row confirms (20 ms); once is a rejected glitch
      wheel_max_radps: 500.0  # encoder input limit: 387 km/h at 0.215 m
      accel_max_mps2: 40.0    # a +-4 g MEMS accelerometer
      pressure_max_pa: 1.5e7  # the 150 bar transmitters (readings clip at full scale)
      wheel_decel_per_pa_radps2: 0.0002667  # brake gain 8e-5 N m/Pa over wheel inertia 0.3 kg m^2: the brake alone, the tyre only slows it less
      wheel_spinup_max_radps2: 2000.0  # all of 1.4 x 160 kg x g at 0.215 m over 0.3 kg m^2 is 1576; healthy worst 1473
      rear_drop_max_radps2: 10000.0    # a lifted rear wheel lands at road speed: healthy worst 68 rad/s in one tick (130 km/h)
      rear_rise_max_radps2: 200.0      # unbraked and undriven, the rear only slows: healthy worst one pulse (0.31 rad/s)
      wheel_margin_radps: 1.5 # two encoder pulses (0.31 rad/s each) and the pressure noise in the bound
      frozen_samples: 10      # healthy worst 7 identical front readings in a row while braking harder than 3 m/s^2
      accel_frozen_samples: 3 # a noisy accelerometer never repeats to the bit (healthy worst 1, also without noise)
      frozen_min_decel_mps2: 3.0  # below it a wheel changes by under half a pulse per tick and may repeat
      frozen_pressure_step_pa: 3.0e5  # ... unless its brake pressure swings 0.3 MPa in a tick (8 rad/s of wheel speed per tick)
      mismatch_samples: 3     # front faster than rear three times: healthy worst front - rear is 0.92 rad/s
      mismatch_ratio: 0.02
      accel_jerk_max_mps3: 2500.0  # 25 m/s^2 in one tick: the front tyre's whole force can come or go in a tick; healthy worst 19.7 while moving (a 30 ms grab of 10.4 MPa on asphalt, the released wheel's force collapsing through the peak)
      accel_rest_mps2: 1.0         # but the deceleration ends at once at rest: up to 24 m/s^2 in one tick at mu x1.15 (robustness grid); with the front wheel at 0 a reading between the last and 0 (+-1 m/s^2) is taken
      accel_drop_max_mps2: 5.0     # the deceleration falls only when the front tyre's force falls: released, the wheel spins up; braked past the peak, it runs into lock
      accel_spinup_radps: 3.0
      recovery_slip: 0.12     # a released wheel (caliper < 0.2 MPa) above 12 % slip must be spinning up
      recovery_pressure_pa: 2.0e5
      recovery_rise_radps: 2.0      # ... by 2 rad/s a sample at most (a road with grip to spare)
      recovery_rise_min_radps: 0.5  # and by 0.5 (1.6 encoder pulses) with no deceleration: a reading held low by a fault rises by none
      recovery_rise_per_decel_radps: 0.2  # plus 0.2 per m/s^2 of deceleration: a tyre making all of it would spin the wheel up by 1.15 (160 kg x 0.215 m / 0.3 kg m^2 x 10 ms); at 120-130 km/h the wind makes most of it and a healthy released wheel on a road of mu x0.5 rises by 0.9-1.8 rad/s at 2.2-2.5 m/s^2 (robustness grid)
      recovery_samples: 5
      estimate_margin_mps: 0.5     # the braked front wheel never runs faster than the bike: healthy worst +0.13 m/s
      estimate_samples: 3
      lift_decel_mps2: 11.0   # the rear unloads at g La / HG = 11.84 m/s^2 (Table 1); below 11 it is on the ground
      lift_hold_s: 0.6        # a lifted rear is back down within 0.6 s of the last hard deceleration (the pitch model's healthy stops)
      reference_margin_mps: 1.0    # a grounded rear wheel and the estimate: the rear gate (0.7 m/s) plus noise
      reference_samples: 5
      accel_bias_window_s: 0.2    # the estimator's own pull-in time (10 ms / rear_gain)
      accel_bias_max_mps2: 1.0    # the sensor's bias is 0.02 m/s^2
      accel_bias_samples: 5
      accel_bias_settle_samples: 20   # a landing rear wheel pulls in the estimate's drift while lifted: wait 0.2 s
      caliper_over_master_pa: 3.0e5  # the spool relieves the caliper to the master: healthy worst +0.02 MPa (noise)
      caliper_over_samples: 2
      cam_speed_radps: 22.54  # the modulator's no-load cam speed (the loaded cam is slower: the check waits longer)
      cam_travel_rad: 3.14159
      modulator_travel_rad: 3.0    # a whole travel commanded (at no-load speed; the loaded cam is slower), or to full lift by half of it, and the caliper has not lost half its pressure
      modulator_response_pa: 1.0e6    # room of at least 1 MPa for the caliper to move; home, it reads within 1 MPa of master
      modulator_response_share: 0.3   # and 30 % of it covered: a dead motor covers none; a healthy one at P1R4's slow release duty only 43 % when the model reaches full lift (the loaded cam is slower: robustness grid, asphalt 90 km/h x0.95)
      modulator_samples: 3    # and so for three samples in a row (a pressure glitch is not a dead motor)
      caliper_frozen_samples: 3  # a noisy transmitter never repeats to the bit while the released cam moves a caliper held 1 MPa (modulator_response_pa) below the master
      caliper_rate_per_duty_pa_per_s: 1.5e8  # the cam moves the caliper at most ~150 MPa/s at full duty (healthy worst: 33 kPa a tick over this, 954 stops)
      caliper_noise_margin_pa: 2.0e5  # six times that worst; the healthy transmitter's noise is 5 kPa
      caliper_valve_rad: 1.0  # an apply reopens the spool near home: the caliper jumps to the master (3 MPa in a tick, tried)
      caliper_noise_hits: 3.0  # three changes beyond the rate, less 0.1 for each within it: a noisy transmitter (0.5 MPa noise breaks it at 8-18 % of the judged samples)
      caliper_noise_leak: 0.1
      modulator_min_duty: 0.1  # a release under 10 % duty starts afresh: the lift guard holds the caliper against the orifice's refill by bleeding at 2-6 % (a whole travel of it at 120 km/h)
      failsafe_return_s: 0.5  # full travel home takes 0.14 s at no load, longer loaded
