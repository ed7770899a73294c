# A refit in progress (README, "Reproducing the paper"): the dry-asphalt and slippery tyres, the
# paper rows' rider inputs and four shared ECU gains (with ecu.yaml beside this file), which brings
# every row the bike can reach within 1 % and 0.03 s, the two locked-wheel rows too. Not shipped
# in config/ yet: it changes every stop on both surfaces. From scripts/calibrate.py: stage 0 on
# asphalt (the locked row with the SMC-PWM row's bounds), stage 1 from a slippery tyre with a lower
# large-slip grip, stage 2 for the other rows. Laid over the shipped file:
#   motoabs --plant-config config/plant.yaml --plant-config scripts/refits/plant.yaml \
#     --ecu-config scripts/refits/ecu.yaml paper
/**/plant_node:
  ros__parameters:
    lever:
      t3_asphalt_65_off_high:
        ease_at_s: 0.8945479898402025
        hold_pa: 3727845.5427663857
        plateau_pa: 12000000.0
        ramp_s: 0.03153700989562597
      t3_asphalt_65_off_moderate:
        plateau_pa: 5313610.36116927
      t3_asphalt_70_off_moderate:
        plateau_pa: 5313608.497586085
      t3_slippery_45_off_high:
        ease_at_s: 0.5943136957880745
        hold_pa: 1858489.318996915
        plateau_pa: 11878542.798536617
        ramp_s: 0.5943136957880745
      t3_slippery_45_off_moderate:
        plateau_pa: 8663343.736035127
        ramp_s: 0.19176786939364782
      t3_slippery_50_off_moderate:
        plateau_pa: 3476185.2736428212
        ramp_s: 0.039200385234084346
      t4_asphalt_65_off_locked:
        plateau_pa: 11894281.776838865
        ramp_s: 0.03319444092729929
      t4_asphalt_65_off_low:
        plateau_pa: 4671118.30026236
      t4_asphalt_65_p1r4_moderate:
        plateau_pa: 8634792.379457504
        ramp_s: 0.03
      t4_asphalt_65_smc_pwm_moderate:
        plateau_pa: 10432122.521568684
        ramp_s: 0.09431237510015049
      t4_slippery_45_off_locked:
        plateau_pa: 7812060.009429237
        ramp_s: 0.10407366755267898
      t4_slippery_45_off_low:
        plateau_pa: 2334065.911735416
      t4_slippery_45_p1r4_moderate:
        plateau_pa: 4428453.408183548
      t4_slippery_45_smc_pwm_moderate:
        plateau_pa: 3802242.0637098937
        ramp_s: 0.1595867368183992
    tyre:
      asphalt:
        mu_max: 1.3549147295605035
        mu_s: 1.0995996097066734
        slip_peak: 0.3496821561480832
        slip_stiffness: 6.504358639918912
      slippery:
        mu_max: 0.9861191214639955
        mu_s: 0.7648794677491053
        slip_peak: 0.31041000552418185
        slip_stiffness: 9.006831751735211
