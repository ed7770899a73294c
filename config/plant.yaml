# Plant node: the motorcycle of Lu & Shih (2004), Table 1, plus every value the
# paper leaves out (each with the reason it was chosen). Doubles are written
# with a decimal point, as ROS 2 parameters require.
/**/plant_node:  # this node in any namespace (-r __ns:=/bike2, motoabs run --namespace)
  ros__parameters:
    scenario:
      surface: asphalt        # dry asphalt (Table 2 left column); or slippery
      v0_kmh: 65.0            # the paper's asphalt tests start at about 65 km/h
      lever: t4_asphalt_65_smc_pwm_moderate  # the rider input of Table 4 "SMC-PWM, moderate lever, asphalt" (the paper rows have their own, below)
      seed: 1                 # sensor noise is seeded so runs repeat
      noise: true             # false gives exact (still quantised) readings
      faults: ""              # none; e.g. "front_wheel:zero@0.3;modulator:motor_open@0.5" (README, Faults)
      road: ""                # the surface alone; e.g. "asphalt:8,slippery" (README, Campaigns)
      mu_scale: 1.0           # grip of every segment times this (a wet or worn patch: below 1)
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
      pitch_dof: true         # the bike pitches over the front wheel once the rear unloads (false: front load clamped at the weight, README "Pitch and the rear lift")
      pitch_inertia_kgm2: 32.0  # not given: 160 kg at a radius of gyration of 0.45 m about the CG (0.37 L; bike-and-rider data sit at 0.3-0.4 L)
    modulator:
      cam_travel_rad: 3.14159 # not given: half a cam turn from idle to full lift
      cam_lift_m: 0.006       # not given: 6 mm lift; with the spool area a full lift drops ~12 MPa
      cam_law: linear         # not given: constant slope, so the first release acts at once (the harmonic law's zero slope at idle delayed it ~0.1 s and locked the wheel, README "The first cycle")
      spool_area_m2: 8.0e-5   # not given: 10 mm spool
      caliper_compliance_m3_per_pa: 4.0e-14  # not given: 0.2 cm^3 of fluid per 5 MPa (caliper, hose)
      valve_open_lift_m: 0.0003 # not given: the spool reconnects master and caliper in the last 5 % of lift
      valve_time_const_s: 0.003 # not given: a short brake line and an open spool port
      orifice_coeff_m3_per_s_sqrt_pa: 5.0e-11  # not given: refills ~3 MPa in about a second (fail-safe path)
      cam_no_load_speed_radps: 22.53922143974055  # fitted (ABS rows, slip band, first cycle): full lift in ~0.14 s
      cam_stall_torque_nm: 4.0  # not given: about 2x the peak cam torque at 7 MPa (eq. 3)
      motor_time_const_s: 0.004 # not given: small geared DC motor
      member_mass_kg: 0.05    # not given: spool and follower (mc of eq. 1)
      member_damping_ns_per_m: 50.0  # not given: seal friction as viscous damping (cc of eq. 1)
    sensors:
      encoder_ppr: 2048       # not given: optical rotary encoder; 0.31 rad/s resolution at 10 ms
      accel_noise_mps2: 0.05  # not given: MEMS accelerometer at 100 Hz
      accel_bias_mps2: 0.02   # not given: residual bias after calibration
      pressure_noise_pa: 5000.0     # not given: 0.05 % of a 10 MPa transmitter
      pressure_range_pa: 1.5e7      # not given: 150 bar transmitters, above the 12 MPa a hand gets from the master cylinder (a saturated reading loses the monitor its rate bound)
    driver:
      watchdog_ticks: 2       # a command is held 2 ticks (20 ms) at most without a fresh one, then the watchdog trips
      watchdog_home_s: 0.35   # and turns the cam home (full travel takes 0.14 s at no load), then the motor off
    integration:
      tick_s: 0.01            # paper: sensors and controller at 10 ms
      step_s: 0.001           # 10 sub-steps per tick; halving it moves the stop by < 0.2 %
      slip_speed_floor_mps: 0.1     # slip uses max(Vv, this) near standstill
    tyre:
      asphalt:
        mu_max: 1.3549147295605035  # fitted (README, scripts/calibrate.py): peak adhesion
        mu_s: 1.0995996097066734  # fitted: large-slip adhesion (the locked-wheel row)
        slip_peak: 0.3496821561480832  # fitted: Sm
        slip_stiffness: 6.504358639918912  # fitted: cs
        c1: 0.008476          # Table 2
        c2: 0.00071
        c3: -0.001736
        c4: 0.242983
        c5: 5.605701
        c6: 0.453304
        c7: -0.0075
      slippery:
        mu_max: 0.9861191214639955  # fitted (README, scripts/calibrate.py): peak adhesion
        mu_s: 0.7648794677491053  # fitted: large-slip adhesion (the locked-wheel row)
        slip_peak: 0.31041000552418185  # fitted: Sm
        slip_stiffness: 9.006831751735211  # fitted: cs
        c1: 0.007385          # Table 2
        c2: 0.00038
        c3: -0.002
        c4: 0.15537
        c5: 2.793245
        c6: 0.425224
        c7: -0.009061
    lever:
      # Generic levels for scenarios of one's own (from the earlier one-lever-for-all fit); the
      # paper rows use their own below. On dry asphalt without ABS, moderate and high pitch the
      # bike over its front wheel from 40-50 km/h (from 65 km/h they lock the wheel first).
      low:
        plateau_pa: 4688000.0         # a light squeeze: brakes on asphalt, does not lock
        ramp_s: 0.005                 # a quick squeeze
        ease_at_s: 0.0                # holds the peak
        hold_pa: 4688000.0
        ease_s: 0.0
        pulse_period_s: 0.0           # one squeeze (identification tests pulse, below)
        pulse_release_s: 0.0
      moderate:
        plateau_pa: 6766000.0         # locks the slippery wheel, pitches the bike on asphalt
        ramp_s: 0.037904584852561214  # a firm squeeze
        ease_at_s: 0.0                # holds the peak
        hold_pa: 6766000.0
        ease_s: 0.0
        pulse_period_s: 0.0
        pulse_release_s: 0.0
      high:
        plateau_pa: 9.0e+6    # above moderate
        ramp_s: 0.3           # a slower, harder squeeze
        ease_at_s: 0.0                # holds the peak
        hold_pa: 9.0e+6
        ease_s: 0.0
        pulse_period_s: 0.0
        pulse_release_s: 0.0
      locked:
        plateau_pa: 2.0e7     # a step far above lock pressure: Table 4 "wheel locked"
        ramp_s: 0.0
        ease_at_s: 0.0                # holds the peak
        hold_pa: 2.0e7
        ease_s: 0.0
        pulse_period_s: 0.0
        pulse_release_s: 0.0
      # Each paper row's own rider input (motoabs paper), fitted by scripts/calibrate.py within
      # the bounds it states: ramp >= 30 ms, peak <= 12 MPa, easing off only after the wheel locked
      # (README, "Reproducing the paper").
      t3_asphalt_65_off_moderate:
        plateau_pa: 5313610.36116927
        ramp_s: 0.03
        ease_at_s: 0.0
        hold_pa: 6766000.0
        ease_s: 0.0
        pulse_period_s: 0.0
        pulse_release_s: 0.0
      t3_asphalt_65_off_high:
        plateau_pa: 11997083.053296654
        ramp_s: 0.031689689116840704
        ease_at_s: 0.4597928933096004
        hold_pa: 4438486.119940331
        ease_s: 0.0
        pulse_period_s: 0.0
        pulse_release_s: 0.0
      t3_asphalt_70_off_moderate:
        plateau_pa: 5313607.902639378
        ramp_s: 0.03
        ease_at_s: 0.0
        hold_pa: 6766000.0
        ease_s: 0.0
        pulse_period_s: 0.0
        pulse_release_s: 0.0
      t3_slippery_45_off_moderate:
        plateau_pa: 8663343.736035127
        ramp_s: 0.19176786939364782
        ease_at_s: 0.0
        hold_pa: 6766000.0
        ease_s: 0.0
        pulse_period_s: 0.0
        pulse_release_s: 0.0
      t3_slippery_45_off_high:
        plateau_pa: 11878542.798536617
        ramp_s: 0.5943136957880745
        ease_at_s: 0.5943136957880745
        hold_pa: 1858489.318996915
        ease_s: 0.0
        pulse_period_s: 0.0
        pulse_release_s: 0.0
      t3_slippery_50_off_moderate:
        plateau_pa: 3476185.2736428212
        ramp_s: 0.039200385234084346
        ease_at_s: 0.0
        hold_pa: 6766000.0
        ease_s: 0.0
        pulse_period_s: 0.0
        pulse_release_s: 0.0
      t4_asphalt_65_off_locked:
        plateau_pa: 11894281.776838865
        ramp_s: 0.03319444092729929
        ease_at_s: 0.0
        hold_pa: 10223338.315017145
        ease_s: 0.0
        pulse_period_s: 0.0
        pulse_release_s: 0.0
      t4_slippery_45_off_locked:
        plateau_pa: 7812060.009429237
        ramp_s: 0.10407366755267898
        ease_at_s: 0.0
        hold_pa: 12000000.0
        ease_s: 0.0
        pulse_period_s: 0.0
        pulse_release_s: 0.0
      t4_asphalt_65_off_low:
        plateau_pa: 4671165.691336766
        ramp_s: 0.030033907241821287
        ease_at_s: 0.0
        hold_pa: 4688000.0
        ease_s: 0.0
        pulse_period_s: 0.0
        pulse_release_s: 0.0
      t4_slippery_45_off_low:
        plateau_pa: 2334065.911735416
        ramp_s: 0.03
        ease_at_s: 0.0
        hold_pa: 4688000.0
        ease_s: 0.0
        pulse_period_s: 0.0
        pulse_release_s: 0.0
      t4_asphalt_65_p1r4_moderate:
        plateau_pa: 8634792.379457504
        ramp_s: 0.06651648577851055
        ease_at_s: 0.0
        hold_pa: 6766000.0
        ease_s: 0.0
        pulse_period_s: 0.0
        pulse_release_s: 0.0
      t4_slippery_45_p1r4_moderate:
        plateau_pa: 4428453.408183548
        ramp_s: 0.03
        ease_at_s: 0.0
        hold_pa: 6766000.0
        ease_s: 0.0
        pulse_period_s: 0.0
        pulse_release_s: 0.0
      t4_asphalt_65_smc_pwm_moderate:
        plateau_pa: 10432122.521568684
        ramp_s: 0.09431237510015049
        ease_at_s: 0.0
        hold_pa: 6766000.0
        ease_s: 0.0
        pulse_period_s: 0.0
        pulse_release_s: 0.0
      t4_slippery_45_smc_pwm_moderate:
        plateau_pa: 3802242.0637098937
        ramp_s: 0.1595867368183992
        ease_at_s: 0.0
        hold_pa: 6766000.0
        ease_s: 0.0
        pulse_period_s: 0.0
        pulse_release_s: 0.0
      # Tyre identification tests (motoabs identify-test, README "Identifying a tyre"): the rider
      # squeezes to well past lock, holds, lets go, and again, every half second, so that each cycle
      # sweeps the slip 0 -> 1 on the stable branch (the slow ramp) and 1 -> 0 as the wheel spins
      # back up, at the speed the bike has then.
      identify_asphalt:
        plateau_pa: 8.0e+6            # locks the asphalt wheel at any speed of the test
        ramp_s: 0.3                   # slow enough that the wheel walks the curve up to its peak
        ease_at_s: 0.0
        hold_pa: 8.0e+6
        ease_s: 0.0
        pulse_period_s: 0.5           # about 6 km/h of speed lost per cycle on asphalt
        pulse_release_s: 0.12         # long enough for the wheel to spin back up to rolling
      identify_asphalt_grab:
        plateau_pa: 1.0e+7            # a hard grab: the wheel is past the peak in ~30 ms, before the rear has lifted, and locks where the locked tyre holds the bike down (above ~40 km/h)
        ramp_s: 0.03                  # the quickest squeeze a hand makes
        ease_at_s: 0.0
        hold_pa: 1.0e+7
        ease_s: 0.0
        pulse_period_s: 0.4
        pulse_release_s: 0.12
      identify_slippery:
        plateau_pa: 7.0e+6            # locks the slippery wheel at any speed of the test
        ramp_s: 0.3
        ease_at_s: 0.0
        hold_pa: 7.0e+6
        ease_s: 0.0
        pulse_period_s: 0.5
        pulse_release_s: 0.12
    run:
      clock: lockstep         # lockstep (simulated time, deterministic) | realtime (100 Hz wall clock)
      command_timeout_s: 1.0  # lockstep: a command later than this (awake wall time) counts a miss (the driver's watchdog decides)
      pace_window_ticks: 0    # lockstep: ticks ahead of the logger allowed; the launcher sets 50 when recording (queues stay far below the depth of 1000)
      wait_for_logger: false  # hold tick 0 for the logger's ready; the launcher sets true
      report_to: ""           # hold tick 0 until this node subscribes to bike/run_state (the launcher names its own)
      start_timeout_s: 30.0   # how long to wait for the ECU and logger to come up
      max_duration_s: 30.0    # a stop still rolling after this is cut off
      exit_after_stop: true   # the run ends with the stop (false: the node stays up until ended)
      exit_linger_s: 1.0      # after the stop report, at most this long for the logger to say it has it
      diagnostics_period_s: 0.01 # /diagnostics every tick, with the samples (100 Hz), and on every event
