# A robustness map: stopping distance and slip-band share over start speed and grip, on both
# surfaces, for every controller. v0 20-130 km/h in 10 km/h steps x grip scale 0.5-1.2 in steps
# of 0.05 (the whole curve of the surface times the scale: a wet or worn road below 1, a grippier
# compound above) x 2 surfaces x 3 controllers = 1080 stops. The rider squeezes as in the asphalt
# SMC-PWM row (10.4 MPa in 94 ms), hard enough to lock every case without ABS; without ABS on
# high grip and at low speed that squeeze pitches the bike over its front wheel: the map marks it.
# Run: motoabs campaign config/campaigns/robustness.yaml
campaign:
  name: robustness
  description: v0 20-130 km/h x grip scale 0.5-1.2, both surfaces, every controller
  base:
    rider: t4_asphalt_65_smc_pwm_moderate
    seed: 1
  grid:
    road: [asphalt, slippery]
    controller: [smc_pwm, p1r4, none]
    v0_kmh: [20.0, 30.0, 40.0, 50.0, 60.0, 70.0, 80.0, 90.0, 100.0, 110.0, 120.0, 130.0]
    mu_scale: [0.5, 0.55, 0.6, 0.65, 0.7, 0.75, 0.8, 0.85, 0.9, 0.95, 1.0, 1.05, 1.1, 1.15, 1.2]
  summary:
    group_by: [road, controller]
    bins: 20
