# Plant node: the motorcycle of Lu & Shih (2004), Table 1, plus every value the
# paper leaves out (each with the reason it was chosen). Doubles are written
# with a decimal point, as ROS 2 parameters require.
plant_node:
  ros__parameters:
    scenario:
      surface: asphalt        # dry asphalt (Table 2 left column); or slippery
      v0_kmh: 65.0            # the paper's asphalt tests start at about 65 km/h
      lever: moderate         # Table 4's ABS rows use a moderate lever
      seed: 1                 # sensor noise is seeded so runs repeat
      noise: true             # false gives exact (still quantised) readings
      faults: ""              # none; e.g. "front_wheel:zero@0.3;modulator:motor_open@0.5" (README, Faults)
    bike:
      mass_kg: 160.0          # Table 1: bike and one rider
      wheel_radius_m: 0.215   # Table 1
      cg_height_m: 0.58       # Table 1: HG
      wheelbase_m: 1.2        # Table 1: L
      cg_to_rear_m: 0.5       # Table 1: Lb
      wind_coeff_n_per_m2s2: 0.15   # paper: Fw = 0.15 Vv^2 from rho, cw, Aw of Table 1
      wind_height_m: 0.8      # not given: centre of the rider's frontal area, above the CG
      front_inertia_kgm2: 0.3 # not given: 12-13 in scooter wheel with disc and tyre, 0.2-0.5 range
      brake_gain_nm_per_pa: 8.0e-5  # not given: 2 * 0.4 pad mu * 9.8 cm^2 twin pistons * 0.1 m radius
      rear_spin_down_radps2: 5.0    # not given: bearing and air drag of a lifted rear wheel
    modulator:
      cam_travel_rad: 3.14159 # not given: half a cam turn from idle to full lift
      cam_lift_m: 0.006       # not given: 6 mm lift; with the spool area a full lift drops ~12 MPa
      spool_area_m2: 8.0e-5   # not given: 10 mm spool
      caliper_compliance_m3_per_pa: 4.0e-14  # not given: 0.2 cm^3 of fluid per 5 MPa (caliper, hose)
      valve_open_lift_m: 0.0003 # not given: the spool reconnects master and caliper in the last 5 % of lift
      valve_time_const_s: 0.003 # not given: a short brake line and an open spool port
      orifice_coeff_m3_per_s_sqrt_pa: 5.0e-11  # not given: refills ~3 MPa in about a second (fail-safe path)
      cam_no_load_speed_radps: 10.887014749778524  # fitted (ABS rows, slip band): full lift in ~0.3 s
      cam_stall_torque_nm: 4.0  # not given: about 2x the peak cam torque at 7 MPa (eq. 3)
      motor_time_const_s: 0.004 # not given: small geared DC motor
      member_mass_kg: 0.05    # not given: spool and follower (mc of eq. 1)
      member_damping_ns_per_m: 50.0  # not given: seal friction as viscous damping (cc of eq. 1)
    sensors:
      encoder_ppr: 2048       # not given: optical rotary encoder; 0.31 rad/s resolution at 10 ms
      accel_noise_mps2: 0.05  # not given: MEMS accelerometer at 100 Hz
      accel_bias_mps2: 0.02   # not given: residual bias after calibration
      pressure_noise_pa: 5000.0     # not given: 0.05 % of a 10 MPa transmitter
      pressure_range_pa: 1.0e7      # not given: 100 bar transmitters
    driver:
      watchdog_ticks: 2       # a command is held 2 ticks (20 ms) at most without a fresh one, then the watchdog trips
      watchdog_home_s: 0.35   # and turns the cam home (full travel takes 0.29 s at no load), then the motor off
    integration:
      tick_s: 0.01            # paper: sensors and controller at 10 ms
      step_s: 0.001           # 10 sub-steps per tick; halving it moves the stop by < 0.2 %
      slip_speed_floor_mps: 0.1     # slip uses max(Vv, this) near standstill
    tyre:
      asphalt:
        mu_max: 1.3798869584176514    # fitted (README): peak adhesion, set by the ABS rows of Table 4
        mu_s: 1.0549399897453908      # fitted: large-slip adhesion, set by the locked-wheel row
        slip_peak: 0.32570388196974265  # fitted: Sm, with the ABS rows and the slip band
        slip_stiffness: 9.41983247704935  # fitted: cs, with the ABS rows and the slip band
        c1: 0.008476          # Table 2
        c2: 0.00071
        c3: -0.001736
        c4: 0.242983
        c5: 5.605701
        c6: 0.453304
        c7: -0.0075
      slippery:
        mu_max: 1.005078183940301     # fitted (README): peak adhesion, set by the ABS rows of Table 4
        mu_s: 0.7885470436070088      # fitted: large-slip adhesion, set by the locked-wheel row
        slip_peak: 0.2759662952889942  # fitted: Sm, with the ABS rows and the slip band
        slip_stiffness: 9.161026684476699  # fitted: cs, with the ABS rows and the slip band
        c1: 0.007385          # Table 2
        c2: 0.00038
        c3: -0.002
        c4: 0.15537
        c5: 2.793245
        c6: 0.425224
        c7: -0.009061
    lever:
      low:
        plateau_pa: 4688000.0         # fitted to Table 4 "none, low lever" on asphalt (brakes, does not lock)
        ramp_s: 0.005                 # fitted: a quick squeeze to a light plateau
      moderate:
        plateau_pa: 6766000.0         # fitted with the ABS rows of Table 4 and Table 3's moderate rows
        ramp_s: 0.037904584852561214  # fitted together with the plateau
      high:
        plateau_pa: 9.0e+6    # chosen above moderate; locks the wheel on both surfaces
        ramp_s: 0.3           # fitted to Table 3 "asphalt, 65 km/h, high" (14.89 m)
      locked:
        plateau_pa: 2.0e7     # a step far above lock pressure: Table 4 "wheel locked"
        ramp_s: 0.0
    run:
      clock: lockstep         # lockstep (simulated time, deterministic) | realtime (100 Hz wall clock)
      command_timeout_s: 1.0  # lockstep: a command later than this counts a miss (the driver's watchdog decides)
      pace_window_ticks: 0    # lockstep: ticks ahead of the logger allowed; the launcher sets 50 when recording (queues stay far below the depth of 1000)
      wait_for_logger: false  # hold tick 0 for the logger's ready; the launcher sets true
      start_timeout_s: 30.0   # how long to wait for the ECU and logger to come up
      max_duration_s: 30.0    # a stop still rolling after this is cut off
      exit_after_stop: true   # the run ends with the stop (false: the node stays up until ended)
      exit_linger_s: 1.0      # after the stop report, at most this long for the logger to say it has it
      diagnostics_period_s: 0.01 # /diagnostics every tick, with the samples (100 Hz), and on every event
