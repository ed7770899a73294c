# Compiled-path mutants (scripts/mutation_compiled.py) that no test can see, with the reason.
# Each is the same edit as an interpreted mutant mutmut scored equivalent; the name after "as"
# is that mutant in scripts/mutation_equivalents.yaml, where the reason is given in full.
bike.loads_k:116:13:0.0->1.0: >-
  'den > 0' to 'den > 1' in eq. 4's closed form: with den in (0, 1] the front load comes out
  above the weight and the code falls through to the lift-off loads, where the mutant goes
  directly (as motoabs_ros.model.bike.x_loads_k__mutmut_21).
bike.pitched_k:156:11:<=-><: >-
  'den <= 0' to '< 0' on the rigid pitch's divergence: differs only with the pitch inertia
  exactly equal to a product of the state's floats (as x_pitched_k__mutmut_32).
hydraulics.modulator_step:238:16:0.0->1.0: >-
  the at-rest fast path taken for 'drive == 1.0' instead of 'drive == 0.0': the motor part
  leaves the cam at home, still, with no lift, as the fast path does (as
  x_modulator_step__mutmut_18).
hydraulics.modulator_step:252:18:<=-><: >-
  '<= 0' to '< 0' at home: differs only with the cam landing exactly on 0, and then the clamp
  acts the same (as x_modulator_step__mutmut_58).
plant.step_motion:456:31:>->>=: >-
  'rear > 0.0' to '>=' in the lifted rear's floor: at exactly 0 both keep 0 (as
  x_step_motion__mutmut_167).
plant.step_motion:442:13:<=-><: >-
  'v_new <= 0.0' to '<' in ending the stop: differs only with the speed landing exactly on 0 at
  a sub-step's end, and the next sub-step then ends the stop at the same time and distance (as
  x_step_motion__mutmut_116).
plant.substeps:497:36:>->>=: >-
  'duty > 1.0' to '>=' in the sub-step's drive: at a duty of exactly 1 both branches give 1 (as
  x_substeps__mutmut_15).
plant.substeps:497:60:>->>=: >-
  'duty > 0.0' to '>=' in the sub-step's drive: at a duty of exactly 0 both branches give 0 (as
  x_substeps__mutmut_19).
