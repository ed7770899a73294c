"""Quick hard grabs on dry asphalt with ABS: which stops stay on their wheels (a developer tool).

The paper rows' squeezes with their ramp cut to what a quick hand does (30, 40 and 60 ms), from
40, 65, 90 and 120 km/h, under SMC-PWM and P1R4 (seed 1): each stop's outcome, whether the lamp
lit, and the largest change of the accelerometer reading in one tick while the bike moves (what
``monitor.accel_jerk_max_mps3`` must allow). README, "Reproducing the paper".

Usage: python scripts/quick_grabs.py [--plant-config F ...] [--ecu-config F]
"""

from __future__ import annotations

import argparse
import dataclasses

import numpy as np

from motoabs_ros.ecu.ecu import load_ecu_config
from motoabs_ros.model.plant import load_plant_config
from motoabs_ros.sim.closedloop import run_stop

RIDERS = (
    "t4_asphalt_65_smc_pwm_moderate",
    "t4_asphalt_65_p1r4_moderate",
    "t4_asphalt_65_off_locked",
    "t3_asphalt_65_off_high",
    "moderate",
    "high",
)
RAMPS_S = (0.03, 0.04, 0.06)
SPEEDS_KMH = (40.0, 65.0, 90.0, 120.0)
LAWS = ("smc_pwm", "p1r4")
MOVING_MPS = 1.0  # the change at the stop's very end (the deceleration ends at once) is left out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--plant-config", action="append")
    ap.add_argument("--ecu-config")
    args = ap.parse_args()
    plant, ecu = load_plant_config(args.plant_config), load_ecu_config(args.ecu_config)
    stops, over, lamps, worst = 0, [], [], (0.0, "")
    for name in RIDERS:
        for ramp in RAMPS_S:
            lever = dataclasses.replace(plant.levers[name], ramp_s=ramp)
            cfg = dataclasses.replace(plant, levers={**plant.levers, name: lever})
            for v0 in SPEEDS_KMH:
                for law in LAWS:
                    run = run_stop(
                        cfg.with_scenario(surface="asphalt", v0_kmh=v0, lever=name), ecu.make(law)
                    )
                    stops += 1
                    what = f"{name} {ramp * 1e3:.0f} ms {v0:g} km/h {law}"
                    a = run.array("samples", "accel_x_mps2")
                    v = run.array("truths", "speed_mps")[: a.size]
                    moving = (v[1:] > MOVING_MPS) & (v[:-1] > MOVING_MPS)
                    step = np.abs(np.diff(a))[moving]
                    if step.size and np.nanmax(step) > worst[0]:
                        worst = (float(np.nanmax(step)), what)
                    if run.lamp_on_s is not None:
                        lamps.append(f"{what} (at {run.lamp_on_s:.2f} s)")
                    if run.outcome != "stopped":
                        over.append(what)
    print(f"{stops} stops: over the front wheel {len(over)}, lamp lit {len(lamps)}")
    for w in over:
        print(f"  over: {w}")
    for w in lamps:
        print(f"  lamp: {w}")
    print(
        f"largest accelerometer change in a tick while moving: {worst[0]:.1f} m/s^2 ({worst[1]})"
    )


if __name__ == "__main__":
    main()
