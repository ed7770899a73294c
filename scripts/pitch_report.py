"""The paper's rows with the pitch model and the ECU's rear-lift guard on and off (README, "Pitch
and the rear lift").

For each row: the stop as configured (pitch on, guard on), with the guard off, without the
pitch model, and without either (the paper's own model: no pitch, nothing to guard); outcome,
stopping distance (median over the noise seeds for ABS rows), the largest
pitch and the time with the rear in the air. Then, for each asphalt row of Table 4, the
shortest stop any ABS could make from that row's squeeze with the rear down
(``lift_limited_distance_m``) beside the stop as configured.

    python scripts/pitch_report.py [--seeds 20]
"""

from __future__ import annotations

import argparse

from motoabs_ros.ecu.ecu import ecu_config_from_params, load_ecu_config
from motoabs_ros.model.plant import PlantConfig, load_plant_config
from motoabs_ros.sim.paper import (
    ROWS,
    TABLE4,
    PaperRow,
    lift_limited_distance_m,
    row_stops,
    stop_figures,
    sustained_limit_mps2,
    without_pitch,
)


def _cell(plant: PlantConfig, ecu, row: PaperRow, seeds: int) -> str:
    f = stop_figures(row_stops(row, plant, ecu, seeds))
    dist = f"{f['distance_m']:6.2f}" if "distance_m" in f else f"{'TIP':>6}"
    tip = f" tip {f['tipped_over']}/{f['stops']}" if f["tipped_over"] else ""
    return f"{dist} {f['pitch_max_deg']:5.1f} {f['rear_lifted_s']:5.2f}{tip:9}"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument(
        "--seeds", type=int, default=20, help="noise seeds an ABS row is the median of"
    )
    args = ap.parse_args()
    plant, ecu = load_plant_config(), load_ecu_config()
    off = ecu_config_from_params({**ecu.flat, "lift.enabled": False})
    flat = without_pitch(plant)
    print(
        f"{'row':34} {'limit':>5} | {'pitch + guard':^26} | {'pitch, no guard':^26} | "
        f"{'no pitch (+ guard)':^26} | {'no pitch, no guard':^26}"
    )
    print(f"{'':34} {'m/s2':>5} | " + " | ".join(["  d m   deg   air s         "] * 4))
    for row in ROWS:
        limit = sustained_limit_mps2(plant.params.bike, row.v0_kmh)
        cells = (
            _cell(plant, ecu, row, args.seeds),
            _cell(plant, off, row, args.seeds),
            _cell(flat, ecu, row, args.seeds),
            _cell(flat, off, row, args.seeds),
        )
        print(f"{row.programme:34} {limit:5.2f} | " + " | ".join(cells))
    print(
        f"d: stopping distance (median over {args.seeds} seeds for ABS rows; TIP: over the front "
        "wheel in every stop), deg: largest pitch, air s: time with the rear lifted"
    )
    print("\nthe lift limit's bound on an ABS stop from each asphalt Table 4 squeeze (rear down):")
    for row in TABLE4:
        if row.surface != "asphalt":
            continue
        bound = lift_limited_distance_m(plant, row)
        f = stop_figures(row_stops(row, plant, ecu, args.seeds))
        d = f.get("distance_m")
        ours = f"{d:6.2f} m ({(d / bound - 1.0) * 100:+5.1f} %)" if d else "   TIP"
        print(f"  {row.programme:32} bound {bound:6.2f} m   as configured {ours}")


if __name__ == "__main__":
    main()
