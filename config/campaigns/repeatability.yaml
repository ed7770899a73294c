# The paper's repeatability test (its Table 5): the SMC-PWM stop repeated 50 times a surface.
# Road tests cannot repeat their start exactly ("the braking conditions, such as initial velocity
# and initial braking pressure, at each of the road experiments are difficult to keep the same"),
# so each stop draws its own:
#   - start speed: the paper's 65 / 45 km/h plus a normal offset of sd 1.5 km/h, within +-4 km/h
#     (a rider aiming at a speed on a speedometer of 2 km/h marks; the paper's own road tests
#     started between 45 and 50 km/h on the slippery floor);
#   - squeeze: the row's lever pressures times a normal factor of sd 0.10, within 0.75-1.25 (a
#     hand repeats a grip to about a tenth), and its ramp time times a normal factor of sd 0.2,
#     within 0.6-1.5 (a quick grab or a slower squeeze);
#   - sensor noise: seed 1 + repeat.
# Run: motoabs campaign config/campaigns/repeatability.yaml
campaign:
  name: repeatability
  description: 50 SMC-PWM stops a surface, start speed and squeeze varying as in road tests
  base:
    controller: smc_pwm
    seed: 1
  cases:
    - {road: asphalt, v0_kmh: 65.0, rider: t4_asphalt_65_smc_pwm_moderate}
    - {road: slippery, v0_kmh: 45.0, rider: t4_slippery_45_smc_pwm_moderate}
  repeat: 50
  seed: 2004
  random:
    v0_kmh: {dist: normal, mean: 0.0, sd: 1.5, min: -4.0, max: 4.0, op: add}
    rider_scale: {dist: normal, mean: 1.0, sd: 0.1, min: 0.75, max: 1.25}
    rider_programme.ramp_s: {dist: normal, mean: 1.0, sd: 0.2, min: 0.6, max: 1.5, op: scale}
  summary:
    group_by: [road]
    bin_width_m: 0.5          # the summary prints each surface's stopping-distance histogram in 0.5 m bins (and draws it)
