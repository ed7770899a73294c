"""The paper's rows with the pitch model and the ECU's rear-lift guard on and off (README, "Pitch
and the rear lift").

For each row: the stop as configured (pitch on, guard on), with the guard off, and without the
pitch model; outcome, stopping distance (median over the noise seeds for ABS rows), the largest
pitch and the time with the rear in the air.

    python scripts/pitch_report.py [--seeds 20]
"""

from __future__ import annotations

import argparse
import math
import statistics

from motoabs_ros.ecu.ecu import ecu_config_from_params, load_ecu_config
from motoabs_ros.model.plant import PlantConfig, load_plant_config
from motoabs_ros.sim.paper import ROWS, PaperRow, row_stops, sustained_limit_mps2, without_pitch


def _cell(plant: PlantConfig, ecu, row: PaperRow, seeds: int) -> str:
    runs = row_stops(row, plant, ecu, seeds)
    n = len(runs)
    tipped = sum(r.outcome == "tipped over" for r in runs)
    done = [r.distance_m for r in runs if r.outcome == "stopped"]
    dist = f"{statistics.median(done):6.2f}" if done else f"{'TIP':>6}"
    pitch = max(math.degrees(r.pitch_max_rad) for r in runs)
    lifted = statistics.median(r.rear_lifted_s for r in runs)
    tip = f" tip {tipped}/{n}" if tipped else ""
    return f"{dist} {pitch:5.1f} {lifted:5.2f}{tip:9}"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument(
        "--seeds", type=int, default=20, help="noise seeds an ABS row is the median of"
    )
    args = ap.parse_args()
    plant, ecu = load_plant_config(), load_ecu_config()
    off = ecu_config_from_params({**ecu.flat, "lift.enabled": False})
    print(
        f"{'row':34} {'limit':>5} | {'pitch + guard':^26} | {'pitch, no guard':^26} | "
        f"{'no pitch (+ guard)':^26}"
    )
    print(f"{'':34} {'m/s2':>5} | " + " | ".join(["  d m   deg   air s         "] * 3))
    for row in ROWS:
        limit = sustained_limit_mps2(plant.params.bike, row.v0_kmh)
        cells = (
            _cell(plant, ecu, row, args.seeds),
            _cell(plant, off, row, args.seeds),
            _cell(without_pitch(plant), ecu, row, args.seeds),
        )
        print(f"{row.programme:34} {limit:5.2f} | " + " | ".join(cells))
    print(
        f"d: stopping distance (median over {args.seeds} seeds for ABS rows; TIP: over the front "
        "wheel in every stop), deg: largest pitch, air s: time with the rear lifted"
    )


if __name__ == "__main__":
    main()
