# Surviving mutants that no test can tell apart from the code, each with the reason
# (read by scripts/mutation_report.py; a name here that is killed later is simply not listed).
motoabs_ros.model.hydraulics.xǁModulatorǁstate_name__mutmut_1: >-
  '> 1e-6' to '>= 1e-6' on the cam's speed: differs only at exactly 1e-6 rad/s, a value the
  motor's exponential relaxation never lands on.
motoabs_ros.model.hydraulics.xǁModulatorǁstate_name__mutmut_5: >-
  '< -1e-6' to '<= -1e-6': as above, on the way back.
motoabs_ros.model.hydraulics.xǁModulatorǁstate_name__mutmut_14: >-
  '<=' to '<' against the valve's opening lift: differs only with the cam resting exactly at the
  lift that opens the valve; at rest the cam is at home (lift 0) or where the motor left it.
motoabs_ros.model.faults.xǁFaultInjectorǁapply_command__mutmut_4: >-
  '<' to '<=' against the fault time less 1e-9 s: the commands come on the 10 ms tick grid, never
  exactly 1 ns before a fault time.
motoabs_ros.model.faults.xǁFaultInjectorǁ_corrupt__mutmut_31: >-
  gain's 'arg if arg is not None else 1.0' to 'arg if True': the parser refuses a gain without
  a number, so arg is never None.
motoabs_ros.model.faults.xǁFaultInjectorǁ_corrupt__mutmut_33: >-
  gain's fallback factor 1.0 to 2.0: unreachable for the same reason.
motoabs_ros.model.faults.xǁFaultInjectorǁ_corrupt__mutmut_37: >-
  noise added as 'value - sigma z' instead of 'value + sigma z' with z standard normal: the same
  distribution; the draws come from the fault's own stream, so nothing else sees the sign.
motoabs_ros.ecu.controllers.xǁP1R4ǁcommand__mutmut_9: >-
  '-accel > k1' to '>=': differs only with the filtered wheel deceleration exactly at k1, a
  value a filtered float signal does not land on.
motoabs_ros.ecu.controllers.xǁP1R4ǁcommand__mutmut_12: >-
  'releasing = False' to 'None': the flag is only read as a truth value.
motoabs_ros.ecu.controllers.xǁOffǁ__init____mutmut_1: >-
  the passive law's gains to None: it has none and never reads them.
motoabs_ros.ecu.monitor.xǁMonitorǁ_caliper_rate_check__mutmut_64: >-
  '>' to '>=' against the caliper's rate bound: differs only with a change of exactly the bound
  (rate x duty x dt + margin), which two transmitter readings with noise never give.
motoabs_ros.ecu.lift.xǁLiftGuardǁreset__mutmut_4: >-
  the landing count reset to 1 instead of 0: reset also clears the lift, and update sets the count
  to 0 on every sample while the rear is not lifted, before it is read.
motoabs_ros.ecu.lift.xǁLiftGuardǁreset__mutmut_7: >-
  the caliper's rise reset to 1 Pa/s instead of 0: update computes it afresh on every sample
  before limit reads it (the ECU calls update, then limit).
motoabs_ros.ecu.lift.xǁLiftGuardǁreset__mutmut_9: >-
  the master's rise reset to 1 Pa/s: as reset__mutmut_7.
motoabs_ros.ecu.lift.xǁLiftGuardǁreset__mutmut_11: >-
  the deceleration's rate reset to 1 m/s^3: as reset__mutmut_7.
motoabs_ros.ecu.lift.x__duty__mutmut_5: >-
  '< -1.0' to '<= -1.0' in the duty's clamp: at exactly -1 both branches give -1.0.
motoabs_ros.ecu.lift.x__duty__mutmut_11: >-
  '> 1.0' to '>= 1.0': at exactly 1 both branches give 1.0.
motoabs_ros.ecu.lift.xǁLiftGuardǁlimit__mutmut_11: >-
  '> lift_decel' to '>=': the measured deceleration exactly at the threshold only.
motoabs_ros.ecu.lift.xǁLiftGuardǁlimit__mutmut_13: >-
  '> hold_decel' to '>=': as above.
motoabs_ros.ecu.monitor.xǁMonitorǁcross_check__mutmut_15: >-
  '-accel >= lift' to '>': the accelerometer exactly at the lift threshold only.
motoabs_ros.ecu.lift.xǁLiftGuardǁupdate__mutmut_22: >-
  '> lift_decel' to '>=' before adding the look-ahead: differs only with the measured
  deceleration exactly at the threshold, a value a noisy accelerometer's reading does not land on.
motoabs_ros.ecu.monitor.xǁMonitorǁ_modulator_check__mutmut_10: >-
  'p0 > d' to 'p0 >= d': differs only with the caliper exactly at 1 MPa where the opening began.
motoabs_ros.ecu.monitor.xǁMonitorǁ_modulator_check__mutmut_11: >-
  'pc > p0 (1 - share)' to '>=': differs only with the caliper exactly at that fraction of its
  starting pressure.
motoabs_ros.ecu.monitor.xǁMonitorǁ_screen_slow__mutmut_89: >-
  '<=' to '<' at the upper end of the band a reading toward rest may take: differs only with
  the reading exactly at the last accepted one (or 0) plus 1 m/s^2.
motoabs_ros.ecu.monitor.xǁMonitorǁ_front_repeats__mutmut_11: >-
  '> frozen_pressure_step' to '>=': differs only with the caliper exactly 0.3 MPa from its last
  reading.
motoabs_ros.ecu.monitor.xǁMonitorǁcross_check__mutmut_9: >-
  'speed > abs_min' to '>=': differs only with the speed estimate exactly at 5 km/h.
motoabs_ros.ecu.monitor.xǁMonitorǁcross_check__mutmut_216: >-
  'bias > bias_max' to '>=': differs only with the low-passed bias exactly at 1 m/s^2.
motoabs_ros.ecu.monitor.xǁMonitorǁscreen__mutmut_46: &fastpath >-
  narrows the screen's unrolled healthy path: a sample it no longer takes falls to _screen_slow,
  which applies the same checks one signal at a time and gives the same readings, memory and
  held values (test_the_healthy_path_of_the_screen_equals_the_checks_one_signal_at_a_time
  holds the two paths equal on random walks); only slower.
motoabs_ros.ecu.monitor.xǁMonitorǁscreen__mutmut_68: *fastpath
motoabs_ros.ecu.monitor.xǁMonitorǁscreen__mutmut_79: *fastpath
motoabs_ros.ecu.monitor.xǁMonitorǁscreen__mutmut_88: *fastpath
motoabs_ros.ecu.monitor.xǁMonitorǁscreen__mutmut_96: *fastpath
motoabs_ros.ecu.monitor.xǁMonitorǁscreen__mutmut_104: *fastpath
motoabs_ros.ecu.monitor.xǁMonitorǁscreen__mutmut_126: *fastpath
motoabs_ros.ecu.monitor.xǁMonitorǁscreen__mutmut_69: *fastpath
motoabs_ros.ecu.lift.xǁLiftGuardǁ__init____mutmut_6: >-
  the release count starts at None instead of 0: every path sets it to 0 before it is counted up
  (the guard starts not lifted, and the not-lifted branch resets it).
motoabs_ros.ecu.monitor.xǁMonitorǁcross_check__mutmut_28: >-
  'front > rear (1 + ratio) + margin' to '>=': differs only with the front reading exactly there.
motoabs_ros.model.plant.xǁPlantǁadvance__mutmut_11: >-
  the drive's sign for a zero command taken as + instead of -: a zero command has no duty, so
  the drive is +0.0 or -0.0, which the modulator treats alike (0.0 == -0.0, and neither is > 0).
motoabs_ros.ecu.monitor.xǁMonitorǁ__init____mutmut_33: >-
  the first modulator reference's cam 0.0 to 1.0: its caliper is NaN, which never equals itself,
  so the first sample with both pressures replaces the reference before its cam is read.
motoabs_ros.model.plant.xǁIntegrationParamsǁvalidate__mutmut_7: >-
  '> 1e-6' to '>= 1e-6' on how far tick_s / step_s is from a whole number: differs only with the
  ratio exactly 1e-6 off one.
motoabs_ros.sim.metrics.x_summarise__mutmut_141: >-
  the slip-band share taken as the mean of the band even when no sample is in the ABS phase:
  the mean of an empty array is NaN too (numpy warns), the value the guard gives.
motoabs_ros.ecu.ecu.xǁSpeedEstimatorǁupdate__mutmut_27: >-
  '<' to '<=' on the rear wheel's gate: differs only with the rear reading exactly the gate away
  from the prediction.
motoabs_ros.ecu.monitor.xǁMonitorǁscreen__mutmut_51: *fastpath
motoabs_ros.ecu.monitor.xǁMonitorǁscreen__mutmut_87: *fastpath
motoabs_ros.ecu.monitor.xǁMonitorǁscreen__mutmut_111: *fastpath
motoabs_ros.ecu.monitor.xǁMonitorǁscreen__mutmut_117: *fastpath
motoabs_ros.ecu.monitor.xǁMonitorǁscreen__mutmut_125: *fastpath
motoabs_ros.ecu.monitor.xǁMonitorǁ__init____mutmut_24: >-
  the previous rise of the front wheel starts as "" instead of None: it is only read as
  '(prev_rise or 0.0)', where both give 0.0.
motoabs_ros.ecu.monitor.xǁMonitorǁ__init____mutmut_36: >-
  the count of modulator samples judged starts as None instead of 0: the first sample with both
  pressures finds no reference (its caliper NaN) and sets the count to 0 before it is compared.
# Third sample (seed 3, 2026-12-18), on the model as the compiled kernel has it:
motoabs_ros.model.bike.x_loads_k__mutmut_32: >-
  'nf < weight' to '<=': differs only with the front load exactly at the bike's weight (the
  same change as x_loads__mutmut_32 before the kernel).
motoabs_ros.model.hydraulics.x_modulator_step__mutmut_67: >-
  '>= cam_travel_rad' to '>' at full lift: differs only with the cam landing exactly on full
  travel; once past it the clamp acts the same (cam at travel, its speed no longer positive), and
  a cam held there by a lifting motor overshoots again on the next step and is clamped again.
motoabs_ros.model.hydraulics.x_modulator_step__mutmut_18: >-
  the at-rest fast path taken for 'drive == 1.0' instead of 'drive == 0.0' (cam at home and
  still): with the drive at +1 the motor turns the cam toward home, the step's clamp puts it back
  at 0 with its speed 0 and the lift is 0, as the fast path leaves it; with the drive at 0 the
  motor part leaves both exactly 0 as well.
motoabs_ros.model.hydraulics.x_modulator_step__mutmut_35: >-
  '-load if direction > 0' to '>=': differs only with the drive at 0, where the motor's target
  speed is direction times the no-load speed times that factor, 0 whichever way the load counts.
motoabs_ros.model.hydraulics.x_modulator_step__mutmut_41: >-
  the motor's upper speed clip 'speed > 1.5' to '>=': at exactly 1.5 both branches give 1.5.
motoabs_ros.model.hydraulics.x_modulator_step__mutmut_45: >-
  the motor's lower speed clip 'speed > 0.0' to '>=': at exactly 0 both branches give 0.
motoabs_ros.model.hydraulics.x_modulator_step__mutmut_58: >-
  '<= 0' to '< 0' at home: differs only with the cam landing exactly on 0 (its step exactly
  cancelling its angle); once past it the clamp acts the same, as at full travel (_67).
motoabs_ros.model.hydraulics.x_modulator_step__mutmut_85: >-
  the check valve's 'gap > 0' to '>= 0': at a gap of exactly 0 the orifice's flow k sqrt(0) dt
  is 0.
motoabs_ros.model.hydraulics.x_modulator_step__mutmut_103: >-
  the spool's relief 'relieved < fluid' to '<=': where the two are equal both branches give the
  same volume.
motoabs_ros.model.hydraulics.x_modulator_step__mutmut_111: >-
  the caliper's floor 'pa > 0' to '>= 0': at exactly 0 both give 0 (a -0.0 kept by the mutant
  compares equal to 0 and adds as 0).
motoabs_ros.model.hydraulics.xǁModulatorǁfactors__mutmut_3: >-
  the step the cached factors are for kept as None: the cache never matches and the factors are
  computed again on every call, the same values (a cost, not a result).
motoabs_ros.model.plant.xǁPlantǁ__post_init____mutmut_6: >-
  the plant's state array one slot longer: the kernel reads and writes the slots by their names
  (up to N_EVENTS); the spare one is never touched.
motoabs_ros.model.plant.xǁPlantǁ__post_init____mutmut_11: >-
  the event buffer 3 x EVENT_ROOM long instead of 2 x: the kernel hands the tick back by the
  count of waiting events against EVENT_ROOM, so the rows past 2 x EVENT_ROOM are never written.
motoabs_ros.model.plant.xǁPlantǁ__post_init____mutmut_16: &first_segment >-
  the first segment's tyre, grip scale, packed tyre and the next segment's start are set before
  '_enter_segment(0.0)' only to declare them; that call sets all four from the road's first
  segment at once, so another starting value is never read.
motoabs_ros.model.plant.xǁPlantǁ__post_init____mutmut_17: *first_segment
motoabs_ros.model.plant.xǁPlantǁ__post_init____mutmut_20: *first_segment
motoabs_ros.model.plant.xǁPlantǁ__post_init____mutmut_21: *first_segment
motoabs_ros.model.plant.xǁPlantǁ__post_init____mutmut_22: &no_event >-
  the time handed to '_enter_segment' for the first segment (None or 1.0 instead of 0.0): it is
  read only for the event of a later segment (index above 0); the first gives none.
motoabs_ros.model.plant.xǁPlantǁ__post_init____mutmut_23: *no_event
motoabs_ros.model.plant.x__keep_loads__mutmut_5: >-
  the kept lift-off flag written as 2.0 instead of 1.0: the slot is only read as a truth value
  (bool() in the plant's '_loads' view), and 2.0 is as true as 1.0.
motoabs_ros.model.plant.xǁPlantǁ__post_init____mutmut_104: >-
  'min(1.0, 2 mm / L)' to 'min(2.0, ...)' in the rear's lift-off angle: the clip guards asin only
  for a wheelbase under 2 mm, and the wheelbase's range starts at 0.2 m.
motoabs_ros.model.hydraulics.xǁModulatorǁ__init____mutmut_6: >-
  the modulator's state array one slot longer: the kernel reads and writes its five slots by
  name (CAM..TORQUE); the spare one is never touched.
motoabs_ros.model.hydraulics.xǁModulatorǁ__init____mutmut_7: &no_factors_yet >-
  the cached factors and the step they are for start as None instead of NaN: 'factors' computes
  them on its first call (dt_s differs from None as from NaN), and nothing reads them before.
motoabs_ros.model.hydraulics.xǁModulatorǁ__init____mutmut_8: *no_factors_yet
motoabs_ros.model.jit.x_state__mutmut_1: &compiled_branch >-
  the state vector's compiled branch (an array when the kernel is compiled): mutmut runs the
  kernel interpreted (MOTOABS_JIT=0, so that a mutant of it acts), where ENABLED is False and
  this branch is not taken; the compiled kernel on arrays is what the suite's ordinary run
  (CI) takes, every stop of it through this line. Mutant 1 turns the branch off (the list the
  interpreted run gets anyway).
motoabs_ros.model.jit.x_state__mutmut_2: >-
  the state vector an array even when interpreted: the interpreted kernel then steps numpy
  doubles instead of Python floats, the same IEEE arithmetic (slower, the reason for the list);
  every value leaves through jit.values as a float.
motoabs_ros.model.jit.x_state__mutmut_3: *compiled_branch
motoabs_ros.model.sensors.xǁEncoderǁ__init____mutmut_1: >-
  the encoder's default phase 1.0 instead of 0.0: the one caller (SensorSuite) always passes the
  phase; and a whole pulse of phase shifts the count and its starting value alike.
motoabs_ros.model.bike.x_loads_k__mutmut_21: >-
  'den > 0' to 'den > 1' (kg) in eq. 4's closed form: with den in (0, 1] the solved deceleration
  is over (M - 1) n0 / M per unit of den, hundreds of g, so the front load it gives is above the
  weight and the code falls through to the lift-off loads, as the mutant goes there directly.
motoabs_ros.model.bike.x_loads_k__mutmut_36: >-
  the rear-down loads' lifted flag None instead of False: every reader takes it as a truth value
  ('if ld.lifted', 'ld.lifted or ...', '1.0 if ld.lifted else 0.0').
motoabs_ros.model.sensors.xǁSensorSuiteǁ__init____mutmut_10: &whole_pulse >-
  an encoder's phase without noise 1.0 instead of 0.0 (a whole pulse): the count and its
  starting value shift by the same one pulse, so every window's pulses are the same (to the
  last bit of the float sum angle / pulse + 1).
motoabs_ros.model.sensors.xǁSensorSuiteǁ__init____mutmut_11: *whole_pulse
motoabs_ros.model.faults.xǁFaultInjectorǁ__init____mutmut_19: >-
  the fault stream's second seed word 0xFA17 + 1: another fixed constant, so the stream is as
  repeatable and as apart from the sensor noise's (seed alone); no result depends on which.
motoabs_ros.ecu.ecu.xǁEcuǁ__init____mutmut_10: >-
  the previous wheel speed starts as "" instead of None: it is read only when the step since the
  last sample is positive, and the first sample's is 0 (no previous stamp), which sets it.
motoabs_ros.ecu.ecu.xǁEcuǁ__init____mutmut_13: >-
  the active flag starts as None instead of False: it is read only as 'not self._active'.
motoabs_ros.ecu.ecu.xǁEcuǁ__init____mutmut_14: >-
  the active flag starts True: the law and the lift guard are then not reset at the first active
  sample; the one caller (EcuConfig.make) passes a law just made and the ECU builds its lift
  guard, both in their reset state already, so the reset would change nothing (select() resets a
  law swapped in later).
motoabs_ros.ecu.ecu.xǁEcuǁ__init____mutmut_16: >-
  the last command starts as 1.0 instead of 0.0: the monitor reads it only to advance its model
  of the cam by last command x cam speed x dt, and the first sample's dt is 0 (no previous
  stamp); every step then sets it to the command it gave.
motoabs_ros.ecu.ecu.xǁSpeedEstimatorǁ__init____mutmut_3: >-
  the rear wheel's correction starts as "" instead of None: update() sets it to None before
  anything else, and it is read only after an update.
motoabs_ros.ecu.lift.xǁLiftGuardǁ__init____mutmut_2: >-
  the lift flag starts as None instead of False: it is read only as a truth value.
motoabs_ros.ecu.lift.xǁLiftGuardǁ__init____mutmut_4: &acted_reset >-
  the guard's acted flag starts as None or True: the ECU sets it to False after every update and
  limit() sets it before it is read (the ECU's output of the same step); nothing reads it
  before the first step.
motoabs_ros.ecu.lift.xǁLiftGuardǁ__init____mutmut_5: *acted_reset
motoabs_ros.ecu.lift.xǁLiftGuardǁ__init____mutmut_6: &down_count >-
  the count of samples with the rear down starts as None or 1 instead of 0: update() sets it to
  0 whenever the rear is not (yet) judged lifted, and it is counted only once it is, so its
  starting value is never read.
motoabs_ros.ecu.lift.xǁLiftGuardǁ__init____mutmut_7: *down_count
motoabs_ros.ecu.lift.xǁLiftGuardǁ__init____mutmut_9: &ahead_set >-
  the deceleration judged ahead starts as None or 1.0 instead of 0.0: update() sets it on every
  sample before limit() reads it, and nothing else reads it.
motoabs_ros.ecu.lift.xǁLiftGuardǁ__init____mutmut_10: *ahead_set
motoabs_ros.ecu.monitor.xǁMonitorǁ__init____mutmut_5: >-
  the modulator-fault flag starts as None instead of False: it is read only as a truth value
  ('or self.modulator_fault' in the fail-safe command; 'not' in tests).
motoabs_ros.ecu.monitor.xǁMonitorǁ__init____mutmut_10: >-
  the per-signal bad flags one longer: they are set and read by the index of one of the five
  signal names, and listed by zip with those five names, so the sixth is never touched.
motoabs_ros.ecu.monitor.xǁMonitorǁ__init____mutmut_12: >-
  the any-bad flag starts True: the screen's healthy fast path is then never taken and every
  sample goes to the slow path, which judges it the same (a property test holds the two paths
  equal).
motoabs_ros.ecu.monitor.xǁMonitorǁ__init____mutmut_19: &first_repeat >-
  a repeat count (front wheel or accelerometer) starts at 1 instead of 0: the first sample has
  no previous raw reading to equal, so both paths of the screen set the count to 0 before any
  repeat is counted.
motoabs_ros.ecu.monitor.xǁMonitorǁ__init____mutmut_20: *first_repeat
motoabs_ros.ecu.monitor.xǁMonitorǁ__init____mutmut_21: >-
  the previous raw front reading starts as "" instead of None: a float reading equals neither,
  and the first sample replaces it.
motoabs_ros.ecu.monitor.xǁMonitorǁ__init____mutmut_22: >-
  the previous raw accelerometer reading starts as "" instead of None: a float reading equals
  neither (a missing one is tested for None first), and the first sample replaces it.
motoabs_ros.ecu.monitor.xǁMonitorǁ__init____mutmut_37: >-
  the count of modulator samples judged starts at 1 instead of 0: the first sample with both
  pressures finds no reference (its caliper NaN) and sets the count to 0 before it is compared
  (as for _36).
motoabs_ros.model.tyre.x_coefficients_k__mutmut_10: >-
  a float speed's asin argument clipped by numpy's minimum instead of min: the same value bit
  for bit (as a numpy float64, a float), and math.asin turns it back into a float on the next
  line, so every coefficient is the same float as before (test_tyre.py checks them exactly at
  12002 speeds, and their type; mutants 2, 23, 28, 55 and 66, which send later steps down the
  array branch, fail it).
motoabs_ros.ecu.monitor.xǁMonitorǁ__init____mutmut_11: >-
  the any-bad flag starts as None instead of False: it is only read as 'not self._any_bad'.
motoabs_ros.ecu.monitor.xǁMonitorǁcross_check__mutmut_106: >-
  the front wheel's rise of a sample without a previous front reading is "" instead of None: it
  is kept as the previous rise, which is only read as '(prev_rise or 0.0)'.
motoabs_ros.ecu.monitor.xǁMonitorǁ_screen_slow__mutmut_88: >-
  '<=' to '<' at the lower end of the accelerometer's rest band: differs only with the reading
  exactly at the band's edge.
motoabs_ros.model.jit.x_kernel__mutmut_2: &cast_type >-
  'cast(F, ...)' to 'cast(None, ...)': typing.cast returns its second argument unchanged; the
  first is read by the type checker only.
motoabs_ros.model.jit.x_python_of__mutmut_1: *cast_type
motoabs_ros.model.plant.x_load_kernel__mutmut_1: >-
  the throwaway plant's one tick given no command (None) instead of 0.0: the same compiled
  sub-steps run (the driver's watchdog hands them a float as a command does), and the plant is
  dropped; what load_kernel is for, having the kernel compiled or loaded, is the same.
motoabs_ros.model.plant.x_load_kernel__mutmut_3: >-
  the throwaway plant's command 1.0 instead of 0.0: as above, the same sub-steps compiled, the
  plant dropped.
motoabs_ros.model.tyre.x_adhesion__mutmut_3: >-
  np.asarray(slip) without dtype=float: the next line adds the float shift SH, so an integer
  or boolean slip becomes float all the same; a float input is unchanged.
motoabs_ros.model.tyre.x_adhesion__mutmut_5: >-
  as mutmut_3 (the dtype argument removed).
motoabs_ros.model.tyre.x_adhesion__mutmut_8: >-
  np.asarray(speed) without dtype=float: the coefficients multiply it by float parameters (an
  array of any numeric type takes the numpy path), so the result is float all the same.
motoabs_ros.model.tyre.x_adhesion__mutmut_10: >-
  as mutmut_8 (the dtype argument removed).
motoabs_ros.ecu.monitor.xǁMonitorǁ_screen_slow__mutmut_25: >-
  '< top' to '<= top' on the pressures before the front-wheel bound: differs only with a
  reading exactly at 99 % of full scale; the transmitters clip at full scale itself.
motoabs_ros.ecu.monitor.xǁMonitorǁ_screen_slow__mutmut_67: >-
  'v <= hi' to 'v < hi' on a reading's range: differs only with a reading exactly at the top
  of its range (500 rad/s, 40 m/s^2, 1.001 x the pressures' full scale); the transmitters clip
  at full scale, below that top, and nothing else clips.
motoabs_ros.ecu.monitor.xǁMonitorǁ_screen_slow__mutmut_77: >-
  '<=' to '<' at the upper end of a rate bound: differs only with a reading's change exactly
  equal to a bound computed from the pressures and the period.
motoabs_ros.model.faults.xǁFaultInjectorǁapply_sample__mutmut_3: >-
  '<' to '<=' against the fault time less 1e-9 s: the samples come on the 10 ms tick grid,
  never exactly 1 ns before a fault time.
motoabs_ros.sim.metrics.x_summarise__mutmut_40: >-
  '>= 5 km/h' to '>' for the samples that count toward a lock: differs only with the true
  speed exactly at 5/3.6 m/s on a sample, which a decelerating bike passes between samples.
motoabs_ros.sim.metrics.x_fault_rows__mutmut_28: >-
  '>=' to '>' for a detection no earlier than the fault less 1 us: differs only with a detection
  stamped exactly 1 us before the fault acted; both come on the tick grid.
motoabs_ros.sim.metrics.x_summarise__mutmut_144: >-
  the mean slip of the ABS phase taken also when it has no sample: numpy's mean of nothing is
  NaN, the value given then anyway (only a warning differs).
motoabs_ros.sim.metrics.x_longest_lock_s__mutmut_33: >-
  '>= 5 km/h' to '>': differs only with the true speed exactly at 5/3.6 m/s on a sample.
motoabs_ros.ecu.controllers.xǁP1R4ǁcommand__mutmut_6: >-
  'accel < last' to '<=' for R4 (d2omega/dt2 < 0): differs only with two successive filtered
  wheel accelerations exactly equal, as for the '>=' on k1 (mutmut_9): a first-order filter of
  encoder differences moves by some bits each tick while the wheel's speed changes.
motoabs_ros.ecu.controllers.xǁP1R4ǁreset__mutmut_1: >-
  'releasing = False' to 'None' on reset: the flag is only read as a truth value (as
  command__mutmut_12).
motoabs_ros.ecu.controllers.xǁP1R4ǁ__init____mutmut_3: >-
  'releasing = False' to 'None' at construction: the flag is only read as a truth value.
motoabs_ros.model.bike.x_pitched_k__mutmut_32: >-
  'den <= 0' to 'den < 0' on the divergence of the rigid pitch: differs only with the pitch
  inertia exactly equal to (mu z - x) M x, a product of the state's floats.
motoabs_ros.model.plant.x_body__mutmut_9: >-
  '>' to '>=' on the rear load that ends a lift-off without the pitch model: differs only with
  eq. 4's rear load exactly at 2 % of the weight.
motoabs_ros.model.plant.x_body__mutmut_17: >-
  'LIFTED = 1.0' to '2.0' on a lift-off without the pitch model: the flag is read only as
  'x[LIFTED] != 0.0' or '== 0.0' (body, the plant's lifted property, the ground truth).
motoabs_ros.model.plant.x_body__mutmut_58: >-
  'PITCH <= 0' to '< 0' on the landing of the pitched body: differs only when the pitch comes
  out of its integration at exactly 0.0 (a sum of the state's floats), and then the landing
  comes one sub-step later.
motoabs_ros.model.plant.x_body__mutmut_87: >-
  'PITCH >= lift_rad' to '>' on the pitched body's lift-off report: differs only with the pitch
  exactly at the lift-off height's angle (a sum of the state's floats).
motoabs_ros.model.plant.x_body__mutmut_88: >-
  'LIFTED = 1.0' to 'None' on the pitched body's lift-off: the interpreted kernel that mutation
  runs need (MOTOABS_JIT=0, a list) reads None as not equal to 0.0, as 1.0; compiled, numba
  would refuse to type it, which no interpreted run can show.
motoabs_ros.model.plant.x_body__mutmut_89: >-
  'LIFTED = 1.0' to '2.0' on the pitched body's lift-off: the flag is read only against zero
  (as x_body__mutmut_17).
motoabs_ros.model.plant.x_body__mutmut_100: >-
  'PITCH >= tip_over_rad' to '>': differs only with the pitch exactly at the tip-over angle
  after its integration (a sum of the state's floats); above it, the same tip-over.
motoabs_ros.ecu.lift.xǁLiftGuardǁreset__mutmut_4: >-
  '_down = 0' to '1' on reset: the count of grounded samples is read only while the guard
  holds the rear lifted, and reset leaves it not lifted; the next update sets it to 0 before
  any lift is seen again.
motoabs_ros.ecu.ecu.xǁEcuǁstep__mutmut_18: >-
  'use_rear=mon.rear_trusted' dropped (the estimator's default, True): the rear is untrusted only
  once a rear-wheel fault is confirmed, and then the monitor's screened sample carries no rear
  reading at all (a confirmed signal is handed on as None), so the estimator sees none either way.
motoabs_ros.ecu.ecu.xǁEcuǁstep__mutmut_89: >-
  the lift guard handed the rear reading even when the rear is not trusted: a rear confirmed
  faulty by the screen is handed on as None from that sample (so the guard sees none either
  way, test_the_lift_guard_reads_the_rear_wheel_only_while_the_monitor_trusts_it); the one rear
  fault the cross-check confirms, REAR_WHEEL_LOW, reads below the estimate for
  mismatch_samples (3) first, which has cleared any lift (clear_samples, 2) before it confirms.
motoabs_ros.ecu.lift.xǁLiftGuardǁupdate__mutmut_29: >-
  '_down = 0' to '1' where the guard is handed no rear (or is off): it leaves the guard not
  lifted, and the count of grounded samples is read only while lifted; the next update that
  sees a rear sets it to 0 before any lift is seen again (as for reset's).
motoabs_ros.ecu.ecu.xǁEcuǁstep__mutmut_28: >-
  'speed > 0.1' to '>=' on the slip's floor: differs only with the estimate at exactly 0.1 m/s
  (a sum of the state's floats).
motoabs_ros.sim.metrics.x_fault_rows__mutmut_37: >-
  '>=' to '>' for a confirmation no earlier than the fault less 1 us: differs only with a
  confirmation stamped exactly 1 us before the fault acted; both come on the tick grid.
motoabs_ros.ecu.monitor.xǁMonitorǁ_screen_slow__mutmut_58: >-
  the bits of the signals accepted in a sample start at 1 instead of 0: bit 0 is the front
  wheel's, and only the two pressures' bits (3 and 4) are ever read.
motoabs_ros.ecu.monitor.xǁMonitorǁcross_check__mutmut_37: >-
  'rear < est (1 - ratio) - margin' to '<=': differs only with the rear reading exactly at
  that bound.
motoabs_ros.ecu.monitor.xǁMonitorǁcross_check__mutmut_42: >-
  'front <= est 1.05 + margin' to '<': differs only with the front reading exactly at that
  bound.
motoabs_ros.ecu.monitor.xǁMonitorǁcross_check__mutmut_69: &grounded_gentle >-
  changes the conjunct '-(accel or 0.0) < lift' of the reference check, which grounded already
  implies: grounded needs an accelerometer reading and no hard deceleration within lift_hold_s,
  and a reading with -accel >= lift sets the hard deceleration to this very sample.
motoabs_ros.ecu.monitor.xǁMonitorǁcross_check__mutmut_70: *grounded_gentle
motoabs_ros.ecu.monitor.xǁMonitorǁcross_check__mutmut_71: *grounded_gentle
motoabs_ros.ecu.monitor.xǁMonitorǁcross_check__mutmut_74: >-
  'rear > estimate + margin' to '>=': differs only with the rear wheel's speed exactly at the
  estimate plus 1 m/s.
motoabs_ros.ecu.monitor.xǁMonitorǁcross_check__mutmut_89: >-
  'rear < estimate - margin' to '<=': differs only with the rear wheel's speed exactly at the
  estimate less 1 m/s.
motoabs_ros.ecu.monitor.xǁMonitorǁcross_check__mutmut_112: >-
  'front > estimate 1.03 + margin' to '>=': differs only with the front wheel's speed exactly
  at that bound.
motoabs_ros.ecu.monitor.xǁMonitorǁcross_check__mutmut_135: >-
  'slip > recovery_slip' to '>=': differs only with the slip exactly 0.12.
motoabs_ros.ecu.monitor.xǁMonitorǁcross_check__mutmut_137: >-
  'caliper < recovery_pressure' to '<=': differs only with the caliper reading exactly 0.2 MPa.
motoabs_ros.ecu.monitor.xǁMonitorǁcross_check__mutmut_145: >-
  'accel < 0.0' to 'accel <= 0.0' after 'accel and': a reading of 0.0 is falsy and never
  reaches the comparison.
motoabs_ros.ecu.monitor.xǁMonitorǁcross_check__mutmut_148: >-
  'rise < need' to '<=': differs only with the wheel's rise exactly at the rise it owes.
motoabs_ros.ecu.monitor.xǁMonitorǁcross_check__mutmut_151: >-
  'need < recovery_rise' to '<=' in choosing the smaller of the two: where they are equal
  either branch gives the same value.
motoabs_ros.ecu.monitor.xǁMonitorǁcross_check__mutmut_170: >-
  'accel - previous > drop' to '>=': differs only with the deceleration falling by exactly
  5 m/s^2 in one sample.
motoabs_ros.ecu.monitor.xǁMonitorǁcross_check__mutmut_174: >-
  'rise over two ticks < accel_spinup' to '<=': differs only with the rise exactly 3 rad/s.
motoabs_ros.ecu.monitor.xǁMonitorǁcross_check__mutmut_212: >-
  'k < 1.0' to 'k <= 1.0' in capping the bias filter's weight at 1: where k is 1 either branch
  gives 1.
motoabs_ros.ecu.lift.xǁLiftGuardǁupdate__mutmut_32: >-
  'rear - estimate > margin' to '>=': differs only with the rear wheel exactly 0.3 m/s above the
  estimate, a difference of a quantised encoder speed and an integrated estimate does not land on.
motoabs_ros.ecu.lift.xǁLiftGuardǁupdate__mutmut_36: >-
  'decel > lift_decel' to '>=' in seeing the lift: differs only with the measured deceleration
  exactly at the threshold (as update__mutmut_22).
motoabs_ros.ecu.monitor.xǁMonitorǁ_modulator_check__mutmut_4: >-
  'cam - cam0 > half a travel' to 'cam + cam0': the cam model is clipped to [0, travel], so
  cam0 >= 0 and the sum is no less than the difference, which the open check's caller already
  asks to exceed half a travel; the home check's caller sees the cam at 0 with its reference
  reset to 0 every sample at home, so both sides are 0 there.
motoabs_ros.ecu.monitor.xǁMonitorǁ_modulator_check__mutmut_5: >-
  'cam - cam0 > half a travel' to '>=': the open check's caller asks for strictly more than half
  a travel; at home both sides are 0 against a travel of at least 0.01 rad.
motoabs_ros.ecu.monitor.xǁMonitorǁ_modulator_check__mutmut_17: >-
  'master - caliper > d' to '>=' at home: differs only with the gap exactly 1 MPa.
motoabs_ros.ecu.monitor.xǁMonitorǁ_modulator_check__mutmut_25: >-
  'max(...) < saturated' to '<=': differs only with a reading exactly at 99 % of full scale.
motoabs_ros.ecu.monitor.xǁMonitorǁcross_check__mutmut_217: >-
  'bias < -bias_max' to '<=': differs only with the filtered bias exactly at minus its bound.
motoabs_ros.ecu.monitor.xǁMonitorǁcross_check__mutmut_240: >-
  'caliper > master + over' to '>=': differs only with the caliper exactly 0.3 MPa above the
  master.
motoabs_ros.ecu.monitor.xǁMonitorǁcross_check__mutmut_263: >-
  clipping the cam model with 'cam <= 0' instead of 'cam < 0': at exactly 0 both give 0.
motoabs_ros.ecu.monitor.xǁMonitorǁcross_check__mutmut_267: >-
  clipping the cam model with 'cam >= travel' instead of 'cam > travel': at exactly the travel
  both give the travel.
motoabs_ros.ecu.monitor.xǁMonitorǁcross_check__mutmut_295: >-
  'opened > modulator travel' to '>=': differs only with the cam model exactly 3 rad past its
  reference, a sum of float steps that does not land on it.
motoabs_ros.ecu.monitor.xǁMonitorǁcross_check__mutmut_298: >-
  'opened > half the modulator travel' to '>=' at full lift: differs only with the reference
  exactly 1.5 rad below full lift.
motoabs_ros.ecu.monitor.xǁMonitorǁscreen__mutmut_8: >-
  the period before the first sample 0 to 1 s: with no sample before, every held reading and the
  last pressures are None, so the period enters no bound that is read (each bound is taken only
  against a held reading).
motoabs_ros.ecu.monitor.xǁMonitorǁscreen__mutmut_30: *fastpath
motoabs_ros.ecu.monitor.xǁMonitorǁscreen__mutmut_31: *fastpath
motoabs_ros.ecu.monitor.xǁMonitorǁscreen__mutmut_32: *fastpath
motoabs_ros.ecu.monitor.xǁMonitorǁscreen__mutmut_33: *fastpath
motoabs_ros.ecu.monitor.xǁMonitorǁscreen__mutmut_34: *fastpath
motoabs_ros.ecu.monitor.xǁMonitorǁscreen__mutmut_35: *fastpath
motoabs_ros.model.sensors.xǁSensorSuiteǁread__mutmut_10: >-
  the master transmitter's noise subtracted instead of added, z standard normal: the same
  distribution, independent of the other draws (as faults' _corrupt__mutmut_37); no test may
  pin a seeded draw's value.
motoabs_ros.model.sensors.xǁSensorSuiteǁread__mutmut_13: >-
  the caliper transmitter's noise subtracted instead of added: as read__mutmut_10.
motoabs_ros.model.plant.x_step_motion__mutmut_6: >-
  'floor if floor > v' to 'floor >= v' for the slip's speed floor: at v exactly the floor both
  give the floor.
motoabs_ros.model.plant.x_step_motion__mutmut_60: >-
  'return False' to 'True' after the body's step ends the stop (a tip-over): substeps then hands
  back at once saying the next segment was reached; the plant enters a segment only while the
  distance has passed it (not the case: the distance was short of it before this sub-step and a
  tip-over adds none) and calls substeps again for the rest of the tick, which steps the
  modulator alone, as the sub-steps it skipped would have.
motoabs_ros.model.plant.x_step_motion__mutmut_71: >-
  'floor if floor > v_new' to 'floor >= v_new': at v_new exactly the floor both give the floor.
motoabs_ros.model.plant.x_step_motion__mutmut_100: >-
  'jac if jac < 0 else 0' to 'jac <= 0': a Jacobian of exactly 0 gives 0 either way.
motoabs_ros.ecu.monitor.xǁMonitorǁscreen__mutmut_36: *fastpath
motoabs_ros.ecu.monitor.xǁMonitorǁscreen__mutmut_37: *fastpath
motoabs_ros.ecu.monitor.xǁMonitorǁscreen__mutmut_38: *fastpath
motoabs_ros.ecu.monitor.xǁMonitorǁscreen__mutmut_39: *fastpath
motoabs_ros.ecu.monitor.xǁMonitorǁscreen__mutmut_40: *fastpath
motoabs_ros.ecu.monitor.xǁMonitorǁscreen__mutmut_41: *fastpath
motoabs_ros.ecu.monitor.xǁMonitorǁscreen__mutmut_42: *fastpath
motoabs_ros.ecu.monitor.xǁMonitorǁscreen__mutmut_43: *fastpath
motoabs_ros.ecu.monitor.xǁMonitorǁscreen__mutmut_44: *fastpath
motoabs_ros.ecu.monitor.xǁMonitorǁscreen__mutmut_49: >-
  'f - held <= spin bound' to 'f + held' on the healthy path: wheel readings are >= 0 there, so
  the sum is no less than the difference; the path only narrows, and what it no longer takes
  the slow path judges the same (as the *fastpath entries).
motoabs_ros.ecu.monitor.xǁMonitorǁscreen__mutmut_50: *fastpath
motoabs_ros.ecu.monitor.xǁMonitorǁscreen__mutmut_58: >-
  'slowing' at 'f - held < -margin' to '<=': with the drop exactly the margin, the pressure
  bound it then applies, drop >= -(k P gap + margin), holds for any pressure, so ok is unchanged.
motoabs_ros.ecu.monitor.xǁMonitorǁscreen__mutmut_59: >-
  'slowing' at 'f - held < -margin' to '< +margin': the change within the margin also takes the
  pressure bound, drop >= -(k P gap + margin), which any change of at least -margin meets, so
  ok is unchanged.
motoabs_ros.ecu.monitor.xǁMonitorǁscreen__mutmut_70: *fastpath
motoabs_ros.ecu.monitor.xǁMonitorǁscreen__mutmut_71: *fastpath
motoabs_ros.ecu.monitor.xǁMonitorǁscreen__mutmut_72: *fastpath
motoabs_ros.ecu.monitor.xǁMonitorǁscreen__mutmut_74: *fastpath
motoabs_ros.ecu.monitor.xǁMonitorǁscreen__mutmut_75: *fastpath
motoabs_ros.ecu.monitor.xǁMonitorǁscreen__mutmut_78: *fastpath
motoabs_ros.ecu.monitor.xǁMonitorǁscreen__mutmut_81: *fastpath
motoabs_ros.ecu.monitor.xǁMonitorǁscreen__mutmut_86: *fastpath
motoabs_ros.ecu.monitor.xǁMonitorǁscreen__mutmut_89: *fastpath
motoabs_ros.ecu.monitor.xǁMonitorǁscreen__mutmut_90: *fastpath
motoabs_ros.ecu.monitor.xǁMonitorǁscreen__mutmut_97: *fastpath
motoabs_ros.ecu.monitor.xǁMonitorǁscreen__mutmut_99: *fastpath
motoabs_ros.ecu.monitor.xǁMonitorǁscreen__mutmut_100: >-
  'r - hr' to 'r + hr' on the rear wheel's rate bound of the healthy path: it narrows that path
  (a sample it no longer takes falls to _screen_slow, as the *fastpath entries): where r + hr
  stays under the rise bound, r - hr does too (hr >= 0), and r - hr >= -hr >= -(rise bound) >=
  -(drop bound) because rear_drop_max (10000 rad/s^2) is above rear_rise_max (200).
motoabs_ros.ecu.monitor.xǁMonitorǁscreen__mutmut_101: *fastpath
motoabs_ros.ecu.monitor.xǁMonitorǁscreen__mutmut_102: *fastpath
motoabs_ros.ecu.monitor.xǁMonitorǁscreen__mutmut_108: *fastpath
motoabs_ros.ecu.monitor.xǁMonitorǁscreen__mutmut_109: *fastpath
motoabs_ros.ecu.monitor.xǁMonitorǁscreen__mutmut_116: *fastpath
motoabs_ros.ecu.monitor.xǁMonitorǁscreen__mutmut_118: *fastpath
motoabs_ros.ecu.monitor.xǁMonitorǁscreen__mutmut_119: >-
  'ha < 0.0' to 'ha <= 0.0' in the rest band's lower end: the two differ only at ha == 0, where
  both give 0 (the reading itself or the constant), so the band is the same.
motoabs_ros.ecu.monitor.xǁMonitorǁscreen__mutmut_120: *fastpath
motoabs_ros.ecu.monitor.xǁMonitorǁscreen__mutmut_121: *fastpath
motoabs_ros.ecu.monitor.xǁMonitorǁscreen__mutmut_122: *fastpath
motoabs_ros.ecu.monitor.xǁMonitorǁscreen__mutmut_123: *fastpath
motoabs_ros.ecu.monitor.xǁMonitorǁscreen__mutmut_124: *fastpath
motoabs_ros.ecu.monitor.xǁMonitorǁscreen__mutmut_128: *fastpath
motoabs_ros.ecu.monitor.xǁMonitorǁscreen__mutmut_127: >-
  'ha > 0.0' to 'ha >= 0.0' in the rest band's upper end: the two differ only at ha == 0, where
  both give 0, so the band is the same (as screen__mutmut_119 at the lower end).
motoabs_ros.ecu.monitor.xǁMonitorǁscreen__mutmut_77: *fastpath
motoabs_ros.model.plant.x_substeps__mutmut_15: >-
  'duty > 1.0' to '>=' in the sub-step's drive: at a duty of exactly 1 both branches give 1.
motoabs_ros.model.plant.x_substeps__mutmut_19: >-
  'duty > 0.0' to '>=' in the sub-step's drive: at a duty of exactly 0 both branches give 0.
motoabs_ros.model.plant.x_substeps__mutmut_81: &reached >-
  the hand-back says the road's next segment was reached when it was not: the caller
  (Plant.advance) enters segments only while the distance is at or past the next one, so a
  wrong True changes nothing.
motoabs_ros.model.plant.x_substeps__mutmut_82: *reached
motoabs_ros.model.plant.xǁPlantǁadvance__mutmut_67: >-
  'distance >= next segment' to '>' in entering the road's segments: differs only with the
  integrated distance landing exactly on a segment's start (a sum of the sub-steps' floats).
motoabs_ros.model.plant.xǁPlantǁdrive__mutmut_40: >-
  '< watchdog_home_s - 1e-9' to '<=': the time since the trip is a whole number of ticks, and the
  1e-9 keeps it off the bound, so it is never exactly equal.
motoabs_ros.model.plant.x_step_motion__mutmut_113: >-
  'w_new > 0.0' to '>=' in the front wheel's floor at 0: the two differ only for a wheel speed of
  exactly zero, kept as it is (0.0, or -0.0, which every later sum and product treats alike).
motoabs_ros.model.plant.x_step_motion__mutmut_116: >-
  'v_new <= 0.0' to '<' in ending the stop: differs only with the speed landing exactly on 0 at
  a sub-step's end, and then the next sub-step ends the stop at the same time and distance
  (its fraction 0 of a sub-step from a speed of 0).
motoabs_ros.model.hydraulics.x_lever_pressure__mutmut_11: >-
  't_s < ramp_s' to '<=': at the ramp's end the ramp gives plateau x ramp / ramp, the peak the
  next branch gives (test_a_lever_s_instants_belong_to_what_follows_the_release_and_to_the_peak_the_ease
  reads it there).
motoabs_ros.model.plant.x_step_motion__mutmut_167: >-
  'rear > 0.0' to '>=' in the lifted rear's floor: at exactly 0 both keep 0.
motoabs_ros.model.plant.x_step_motion__mutmut_175: >-
  'distance >= next segment' to '>' in reaching the road's next segment: differs only with the
  integrated distance landing exactly on a segment's start (as Plant.advance__mutmut_67).
