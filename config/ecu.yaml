# ECU node: estimator and control laws. Doubles are written with a decimal point.
ecu_node:
  ros__parameters:
    controller: smc_pwm       # smc_pwm | p1r4 | off; can be changed while running
    node:                     # the node only (not the ECU's logic): how it waits for samples
      sample_timeout_s: 0.005 # realtime: half a tick after a tick's first message, answer with what came
      lockstep_sample_timeout_s: 0.5  # lockstep: long, so that a busy machine never looks like a lost message
      overrun_s: 0.2          # realtime: the ECU's own loop stalled 20 ticks: it cannot have controlled anything
      tick_s: 0.01            # the plant's sample period
    ecu:
      wheel_radius_m: 0.215   # the bike's tyre (Table 1)
      abs_min_speed_kmh: 5.0  # paper: ABS does not act below 5 km/h
      rear_gain: 0.05         # rear encoder pulls the accelerometer integral back gently
      rear_gate_mps: 0.7      # a lifted rear wheel runs away from the estimate: ignore it then
      accel_filter_s: 0.013790198433070722  # fitted with P1R4: smooths the encoder-difference wheel acceleration
    smc_pwm:
      target_slip: 0.2        # paper: S* = 0.2
      lambda_s: 0.01220837544472326   # fitted with the ABS rows and the slip band: weight of dE/dt on the sliding surface
      boundary: 0.47658575189691277   # fitted with the ABS rows and the slip band: boundary-layer width of the PWM decision
    p1r4:
      k1_mps2: 6.795131439332629      # fitted: wheel decel that signals a wheel heading for lock
      min_slip: 0.12093663322755446   # fitted: needs real slip before releasing
      release_duty: 0.25360812286619394  # fitted: PWM duty while decreasing pressure
      apply_duty: 0.8623727881733305  # fitted: PWM duty while increasing pressure
    monitor:                  # README "Faults and the fail-safe": what each check catches, measured margins
      enabled: true
      confirm_samples: 2      # a missing, NaN, out-of-range or too-fast reading twice in a row confirms (20 ms); once is a rejected glitch
      wheel_max_radps: 500.0  # encoder input limit: 387 km/h at 0.215 m
      accel_max_mps2: 40.0    # a +-4 g MEMS accelerometer
      pressure_max_pa: 1.0e7  # the 100 bar transmitters (readings clip at full scale)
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
      accel_jerk_max_mps3: 1500.0  # 15 m/s^2 in one tick; healthy worst 10.9 (the locked lever's step)
      accel_drop_max_mps2: 5.0     # the deceleration falls only when the front tyre lets go, and then the wheel spins up
      accel_spinup_radps: 3.0
      recovery_slip: 0.12     # a released wheel (caliper < 0.2 MPa) above 12 % slip must be spinning up
      recovery_pressure_pa: 2.0e5
      recovery_rise_radps: 2.0
      recovery_samples: 5
      estimate_margin_mps: 0.5     # the braked front wheel never runs faster than the bike: healthy worst +0.13 m/s
      estimate_samples: 3
      lift_decel_mps2: 11.0   # the rear unloads at g La / HG = 11.84 m/s^2 (Table 1); below 11 it is on the ground
      reference_margin_mps: 1.0    # a grounded rear wheel and the estimate: the rear gate (0.7 m/s) plus noise
      reference_samples: 5
      accel_bias_window_s: 0.2    # the estimator's own pull-in time (10 ms / rear_gain)
      accel_bias_max_mps2: 1.0    # the sensor's bias is 0.02 m/s^2
      accel_bias_samples: 5
      accel_bias_settle_samples: 20   # a landing rear wheel pulls in the estimate's drift while lifted: wait 0.2 s
      caliper_over_master_pa: 3.0e5  # the spool relieves the caliper to the master: healthy worst +0.02 MPa (noise)
      caliper_over_samples: 2
      cam_speed_radps: 10.887 # the modulator's no-load cam speed (the loaded cam is slower: the check waits longer)
      cam_travel_rad: 3.14159
      modulator_travel_rad: 3.0    # a whole travel commanded (at no-load speed; the loaded cam is slower) and the caliper has not moved 0.3 MPa
      modulator_response_pa: 1.0e6    # room of at least 1 MPa for the caliper to move; home, it reads within 1 MPa of master
      modulator_response_share: 0.5   # and half of it covered (the orifice refills ~3 MPa/s: 0.8 MPa in the 0.28 s of a travel)
      modulator_samples: 3    # and so for three samples in a row (a pressure glitch is not a dead motor)
      failsafe_return_s: 0.5  # full travel home takes 0.29 s at no load
