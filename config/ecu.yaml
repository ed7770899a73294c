# ECU node: estimator and control laws. Doubles are written with a decimal point.
ecu_node:
  ros__parameters:
    controller: smc_pwm       # smc_pwm | p1r4 | off; can be changed while running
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
