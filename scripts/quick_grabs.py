"""Quick hard grabs on dry asphalt with ABS: which stops stay on their wheels (a developer tool).

The paper rows' squeezes with their ramp cut to what a quick hand does (30, 40 and 60 ms), from
40, 65, 90 and 120 km/h, under SMC-PWM and P1R4 (seed 1): each stop's outcome, whether the lamp
lit, and the largest change of the accelerometer reading in one tick while the bike moves (what
``monitor.accel_jerk_max_mps3`` must allow). README, "Reproducing the paper".

``--faults SPEC`` gives every stop that fault schedule (README, Faults): with
``caliper_pressure:dropout@0`` the ECU degrades at once and its rear-lift guard regulates
without a caliper reading (README, "Pitch and the rear lift"); the lamp is then expected.

Usage: python scripts/quick_grabs.py [--plant-config F ...] [--ecu-config F] [--faults SPEC]
"""

from __future__ import annotations

import argparse
import dataclasses

import numpy as np

from motoabs_ros.ecu.ecu import load_ecu_config
from motoabs_ros.errors import ConfigError
from motoabs_ros.model.faults import parse_schedule
from motoabs_ros.model.plant import PlantConfig, load_plant_config
from motoabs_ros.sim.closedloop import Run, run_stop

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
LAST_S = 0.1  # a stop's last tenth of a second over the front wheel is the flip, not the brake


def full_travel(run: Run, plant: PlantConfig) -> str:
    """Since when the cam stood at full travel without a break until just before the stop's end
    (the last LAST_S, the body flipping, left out), and the caliper then and at the end (a
    modulator whose stroke has run out can take no more pressure away)."""
    t = run.array("truths", "stamp_s")
    before = t <= t[-1] - LAST_S
    cam = run.array("truths", "cam_rad")[before]
    pc = run.array("truths", "caliper_pressure_pa") / 1e6
    below = np.nonzero(cam < plant.params.modulator.cam_travel_rad - 1e-9)[0]
    i = int(below[-1]) + 1 if below.size else 0
    if i >= cam.size:
        return f"the cam short of full travel {LAST_S:.1f} s before the end"
    return (
        f"cam at full travel from {t[i]:.2f} s, the caliper {pc[i]:.1f} MPa then, "
        f"{pc[-1]:.1f} MPa at the end ({run.tip_over_s:.2f} s)"
    )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--plant-config", action="append")
    ap.add_argument("--ecu-config")
    ap.add_argument("--faults", default="", help="a fault schedule for every stop")
    args = ap.parse_args()
    try:
        parse_schedule(args.faults)
    except ConfigError as e:
        ap.error(f"--faults: {e}")
    plant, ecu = load_plant_config(args.plant_config), load_ecu_config(args.ecu_config)
    stops, over, lamps, worst = 0, [], [], (0.0, "")
    for name in RIDERS:
        for ramp in RAMPS_S:
            lever = dataclasses.replace(plant.levers[name], ramp_s=ramp)
            cfg = dataclasses.replace(plant, levers={**plant.levers, name: lever})
            for v0 in SPEEDS_KMH:
                for law in LAWS:
                    run = run_stop(
                        cfg.with_scenario(
                            surface="asphalt", v0_kmh=v0, lever=name, faults=args.faults
                        ),
                        ecu.make(law),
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
                        over.append(f"{what}: {full_travel(run, plant)}")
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
