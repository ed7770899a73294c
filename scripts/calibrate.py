"""Fit the values the paper leaves out to Tables 3-4 by random-perturbation search (a developer tool).

Objective: the squared, bound-normalised errors of every row (distance / 3 %, time / 0.05 s);
no-ABS Table 3 rows and the low-lever rows get a robust cap so a row that contradicts the
others cannot drag them; a penalty keeps SMC-PWM's slip in the 0.08-0.30 band. Prints each
improvement as JSON (flat parameter names) and the final table; write the result into
config/*.yaml by hand, with its reason.
Usage: python scripts/calibrate.py --seed 1 --iterations 1000
"""

from __future__ import annotations

import argparse
import json
import random

from motoabs_ros.config import load_param_file
from motoabs_ros.ecu.ecu import ECU_NODE, ecu_config_from_params
from motoabs_ros.errors import ConfigError
from motoabs_ros.model.plant import PLANT_NODE, plant_config_from_params
from motoabs_ros.sim.closedloop import run_stop
from motoabs_ros.sim.metrics import summarise
from motoabs_ros.sim.paper import DISTANCE_TOL, ROWS, TIME_TOL_S

#: name -> (low, high, lives in the plant file)
SPACE = {
    "tyre.asphalt.mu_max": (1.2, 1.5, True), "tyre.asphalt.mu_s": (0.9, 1.5, True),
    "tyre.asphalt.slip_peak": (0.1, 0.35, True), "tyre.asphalt.slip_stiffness": (5.0, 30.0, True),
    "tyre.slippery.mu_max": (0.85, 1.1, True), "tyre.slippery.mu_s": (0.6, 1.1, True),
    "tyre.slippery.slip_peak": (0.1, 0.35, True), "tyre.slippery.slip_stiffness": (5.0, 30.0, True),
    "lever.low.plateau_pa": (2e6, 6e6, True), "lever.low.ramp_s": (0.0, 0.6, True),
    "lever.moderate.plateau_pa": (4e6, 9e6, True), "lever.moderate.ramp_s": (0.0, 0.3, True),
    "modulator.cam_no_load_speed_radps": (12.0, 40.0, True),
    "smc_pwm.lambda_s": (0.0, 0.1, False), "smc_pwm.boundary": (0.05, 1.0, False),
    "p1r4.k1_mps2": (5.0, 40.0, False), "p1r4.min_slip": (0.0, 0.35, False),
    "p1r4.release_duty": (0.1, 1.0, False), "p1r4.apply_duty": (0.1, 1.0, False),
    "ecu.accel_filter_s": (0.0, 0.05, False),
}
BAND_SHARE = 0.8


def evaluate(x: dict[str, float], plant_flat: dict, ecu_flat: dict, verbose: bool = False) -> float:
    """Objective value of one parameter choice (lower is better)."""
    fp, fe = dict(plant_flat), dict(ecu_flat)
    for k, v in x.items():
        (fp if SPACE[k][2] else fe)[k] = v
    try:
        pc, ec = plant_config_from_params(fp), ecu_config_from_params(fe)
    except ConfigError:
        return float("inf")
    total = 0.0
    for row in ROWS:
        smc = row.control == "smc_pwm"
        run = run_stop(pc.with_scenario(surface=row.surface, v0_kmh=row.v0_kmh, lever=row.lever),
                       ec.make(row.control), record=smc)
        err = ((run.distance_m / row.distance_m - 1.0) / DISTANCE_TOL) ** 2
        if row.time_s is not None:
            err += ((run.stop_time_s - row.time_s) / TIME_TOL_S) ** 2
        if row.time_s is None or row.lever == "low":
            err = min(err, 4.0 + 0.1 * err)
        if smc:
            share = summarise(run).slip_in_band_share
            err += max(0.0, (BAND_SHARE - share) / 0.05) ** 2
        total += err
        if verbose:
            print(f"{row.surface:9s}{row.v0_kmh:5.0f} {row.lever:9s}{row.control:8s} d {run.distance_m:6.2f} "
                  f"vs {row.distance_m:6.2f}  t {run.stop_time_s:5.2f} vs {row.time_s}")
    return total


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--iterations", type=int, default=1000)
    args = ap.parse_args()
    plant_flat = load_param_file("config/plant.yaml", PLANT_NODE)
    ecu_flat = load_param_file("config/ecu.yaml", ECU_NODE)
    rng = random.Random(args.seed)
    x = {k: min(SPACE[k][1], max(SPACE[k][0], (plant_flat if SPACE[k][2] else ecu_flat)[k])) for k in SPACE}
    best = evaluate(x, plant_flat, ecu_flat)
    for i in range(args.iterations):
        y = dict(x)
        for k in rng.sample(list(SPACE), rng.randint(1, 4)):
            lo, hi, _ = SPACE[k]
            y[k] = min(hi, max(lo, y[k] + rng.gauss(0.0, 0.15) * (hi - lo)))
        e = evaluate(y, plant_flat, ecu_flat)
        if e < best:
            best, x = e, y
            print(i, round(best, 3), json.dumps(x), flush=True)
    evaluate(x, plant_flat, ecu_flat, verbose=True)


if __name__ == "__main__":
    main()
