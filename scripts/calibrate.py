"""Fit the values the paper leaves out to Tables 3-4 by random-perturbation search (a developer
tool).

Objective, summed over the rows of Tables 3 and 4 (rows that ``motoabs paper`` shows
inconsistent are left out; they cannot be met without breaking the others):

- each row's distance error / 3 % and time error / 0.05 s, squared, plus a steep hinge
  past 85 % of the bound, so the search settles inside the bounds, not on them;
- SMC-PWM rows: a steep penalty below 75 % of the ABS phase in the 0.08-0.30 slip band;
- P1R4 rows: a penalty below three release/apply cycles (a law stuck in one long release
  can hit a distance by accident), and, with ``--robust``, the worst of the P1R4 rows
  again with each P1R4 gain moved by 1 % (the law is very sensitive to its gains).

Prints each improvement as one JSON object (flat parameter names) and the final rows;
write the result into config/*.yaml with its reason. ``--start`` continues from a JSON
object printed by an earlier run; ``--only`` restricts the search to some parameters.

    python scripts/calibrate.py --seed 1 --iterations 1000 [--start best.json] [--only p1r4.]
    [--robust]
"""

from __future__ import annotations

import argparse
import json
import random
from pathlib import Path

import numpy as np

from motoabs_ros.config import load_param_file
from motoabs_ros.ecu.ecu import ECU_NODE, ecu_config_from_params
from motoabs_ros.errors import ConfigError
from motoabs_ros.model.plant import PLANT_NODE, plant_config_from_params
from motoabs_ros.sim.closedloop import run_stop
from motoabs_ros.sim.metrics import summarise
from motoabs_ros.sim.paper import DISTANCE_TOL, ROWS, TIME_TOL_S, compare

#: name -> (low, high, lives in the plant file)
SPACE = {
    "tyre.asphalt.mu_max": (1.2, 1.5, True),
    "tyre.asphalt.mu_s": (0.9, 1.5, True),
    "tyre.asphalt.slip_peak": (0.1, 0.35, True),
    "tyre.asphalt.slip_stiffness": (5.0, 30.0, True),
    "tyre.slippery.mu_max": (0.85, 1.1, True),
    "tyre.slippery.mu_s": (0.6, 1.1, True),
    "tyre.slippery.slip_peak": (0.1, 0.35, True),
    "tyre.slippery.slip_stiffness": (5.0, 30.0, True),
    "lever.low.plateau_pa": (2e6, 6e6, True),
    "lever.low.ramp_s": (0.0, 0.6, True),
    "lever.moderate.plateau_pa": (4e6, 9e6, True),
    "lever.moderate.ramp_s": (0.0, 0.3, True),
    "modulator.cam_no_load_speed_radps": (6.0, 40.0, True),
    "smc_pwm.lambda_s": (0.0, 0.1, False),
    "smc_pwm.boundary": (0.05, 1.0, False),
    "p1r4.k1_mps2": (2.0, 40.0, False),
    "p1r4.min_slip": (0.0, 0.35, False),
    "p1r4.release_duty": (0.1, 1.0, False),
    "p1r4.apply_duty": (0.1, 1.0, False),
    "ecu.accel_filter_s": (0.0, 0.05, False),
}
P1R4_GAINS = ("p1r4.k1_mps2", "p1r4.min_slip", "p1r4.release_duty", "p1r4.apply_duty")
BAND_SHARE = 0.75
MIN_CYCLES = 3
STEEP = 30.0


def hinge(z: float) -> float:
    """Squared normalised error, steep past 85 % of the bound."""
    return z * z + STEEP * max(0.0, abs(z) - 0.85) ** 2


class Objective:
    """The rows to fit and how each parameter choice scores against them."""

    def __init__(self, plant_flat: dict, ecu_flat: dict, robust: bool) -> None:
        self.plant_flat, self.ecu_flat, self.robust = plant_flat, ecu_flat, robust
        pc, ec = plant_config_from_params(plant_flat), ecu_config_from_params(ecu_flat)
        flagged = {
            (r["table"], r["surface"], r["control"], r["lever"], r["v0_kmh"])
            for r in compare(pc, ec)
            if r.get("inconsistent")
        }
        self.rows = [
            r for r in ROWS if (r.table, r.surface, r.control, r.lever, r.v0_kmh) not in flagged
        ]

    def configs(self, x: dict[str, float]):
        fp, fe = dict(self.plant_flat), dict(self.ecu_flat)
        for k, v in x.items():
            (fp if SPACE[k][2] else fe)[k] = v
        return plant_config_from_params(fp), ecu_config_from_params(fe)

    def row_error(self, x: dict[str, float], row, verbose: bool = False) -> float:
        pc, ec = self.configs(x)
        record = row.control in ("smc_pwm", "p1r4")
        run = run_stop(
            pc.with_scenario(surface=row.surface, v0_kmh=row.v0_kmh, lever=row.lever),
            ec.make(row.control),
            record=record,
        )
        err = hinge((run.distance_m / row.distance_m - 1.0) / DISTANCE_TOL)
        if row.time_s is not None:
            err += hinge((run.stop_time_s - row.time_s) / TIME_TOL_S)
        extra = ""
        if row.control == "smc_pwm":
            share = summarise(run).slip_in_band_share
            err += STEEP * max(0.0, (BAND_SHARE - share) / 0.05) ** 2
            extra = f" band {share:.2f}"
        if row.control == "p1r4":
            u = run.array("outputs", "command")[run.array("outputs", "abs_active").astype(bool)]
            cycles = int(np.sum((u[1:] < 0) & (u[:-1] > 0)))
            err += STEEP * max(0, MIN_CYCLES - cycles)
            extra = f" cycles {cycles}"
        if verbose:
            print(
                f"{row.table} {row.surface:9s}{row.v0_kmh:5.0f} {row.lever:9s}{row.control:8s} "
                f"d {run.distance_m:6.3f} vs {row.distance_m:6.2f}  t {run.stop_time_s:5.3f} vs "
                f"{row.time_s}{extra}"
            )
        return err

    def __call__(self, x: dict[str, float], verbose: bool = False) -> float:
        try:
            total = sum(self.row_error(x, row, verbose) for row in self.rows)
            if self.robust:
                p1r4 = [r for r in self.rows if r.control == "p1r4"]
                worst = 0.0
                for k in P1R4_GAINS:
                    for f in (0.99, 1.01):
                        y = dict(x)
                        y[k] = min(SPACE[k][1], y[k] * f)
                        worst = max(worst, sum(self.row_error(y, r) for r in p1r4))
                total += worst
            return total
        except ConfigError:
            return float("inf")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--iterations", type=int, default=1000)
    ap.add_argument(
        "--start", help="JSON file of parameter values to start from (default: config/)"
    )
    ap.add_argument(
        "--only", nargs="*", default=[], help="search only parameters with these name prefixes"
    )
    ap.add_argument(
        "--robust", action="store_true", help="also score P1R4 with each gain moved by 1 %%"
    )
    ap.add_argument(
        "--step", type=float, default=0.1, help="perturbation, as a share of each range"
    )
    args = ap.parse_args()
    plant_flat = load_param_file("config/plant.yaml", PLANT_NODE)
    ecu_flat = load_param_file("config/ecu.yaml", ECU_NODE)
    x = {
        k: min(SPACE[k][1], max(SPACE[k][0], (plant_flat if SPACE[k][2] else ecu_flat)[k]))
        for k in SPACE
    }
    if args.start:
        x.update(json.loads(Path(args.start).read_text()))
    keys = [k for k in SPACE if not args.only or k.startswith(tuple(args.only))]
    objective = Objective(plant_flat, ecu_flat, args.robust)
    rng = random.Random(args.seed)
    best = objective(x)
    print("start", round(best, 3), flush=True)
    for i in range(args.iterations):
        y = dict(x)
        for k in rng.sample(keys, rng.randint(1, min(3, len(keys)))):
            lo, hi, _ = SPACE[k]
            y[k] = min(hi, max(lo, y[k] + rng.gauss(0.0, args.step) * (hi - lo)))
        e = objective(y)
        if e < best:
            best, x = e, y
            print(i, round(best, 3), json.dumps(x), flush=True)
    objective(x, verbose=True)


if __name__ == "__main__":
    main()
