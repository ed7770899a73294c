# mu-jump tests, as ABS homologation runs them: the grip steps down (dry asphalt onto the slippery
# floor, high to low) or up (low to high) under the front wheel part-way through the stop.
# Three jump points (3, 6 and 10 m after the lever is gripped: in the first cycle, at about a
# third, at about half of a 65 km/h stop) x three start speeds x every controller. The rider
# squeezes as in the asphalt SMC-PWM row (10.4 MPa in 94 ms: enough to lock either surface).
# Run: motoabs campaign config/campaigns/mu_jump.yaml
campaign:
  name: mu_jump
  description: high-to-low and low-to-high grip steps at three points, three speeds, every law
  base:
    rider: t4_asphalt_65_smc_pwm_moderate
    seed: 1
  grid:
    road:
      - "asphalt:3,slippery"
      - "asphalt:6,slippery"
      - "asphalt:10,slippery"
      - "slippery:3,asphalt"
      - "slippery:6,asphalt"
      - "slippery:10,asphalt"
    v0_kmh: [50.0, 65.0, 80.0]
    controller: [smc_pwm, p1r4, none]
  summary:
    group_by: [road, controller]
    bins: 10
