"""The paper's rows with the pitch model and the ECU's rear-lift guard on and off (README, "Pitch
and the rear lift").

For each row: the stop as configured (pitch on, guard on), with the guard off, without the
pitch model, and without either (the paper's own model: no pitch, nothing to guard); outcome,
stopping distance (median over the noise seeds for ABS rows), the largest
pitch and the time with the rear in the air. Then, for each asphalt row of Table 4, the
shortest stop any ABS could make from that row's squeeze with the rear down
(``lift_limited_distance_m``) beside the stop as configured, and how much higher than Table 1's
the rider's centre of mass may sit before that bound, at the lower lift limit of the higher
seat, reaches the locked-wheel stop (an ABS that must keep the rear down for a rider that much
higher can then not beat the locked wheel, however well it rides its limit).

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


def higher_rider(plant: PlantConfig, rise_m: float) -> PlantConfig:
    """The plant with the centre of mass ``rise_m`` higher (a rider sitting up)."""
    return plant.with_bike(cg_height_m=plant.params.bike.cg_height_m + rise_m)


def rise_to_reach_m(plant: PlantConfig, row: PaperRow, distance_m: float) -> float:
    """The rise of the centre of mass at which the lift-limited bound from ``row``'s squeeze
    reaches ``distance_m`` (bisection to 0.1 mm; 0 if it already does, 0.1 m at most)."""
    lo, hi = 0.0, 0.1
    if lift_limited_distance_m(plant, row) >= distance_m:
        return 0.0
    while hi - lo > 1e-4:
        mid = 0.5 * (lo + hi)
        if lift_limited_distance_m(higher_rider(plant, mid), row) >= distance_m:
            hi = mid
        else:
            lo = mid
    return hi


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
    locked = next(r for r in TABLE4 if r.surface == "asphalt" and r.lever == "locked")
    d_locked = stop_figures(row_stops(locked, plant, ecu, 1))["distance_m"]
    print(
        "\nthe rider's centre of mass higher by this, and the bound reaches the locked wheel's "
        f"{d_locked:.2f} m:"
    )
    for row in TABLE4:
        if row.surface == "asphalt" and row.control != "off":
            rise = rise_to_reach_m(plant, row, d_locked)
            hg = plant.params.bike.cg_height_m
            print(
                f"  {row.programme:32} {rise * 1e3:4.1f} mm "
                f"({rise / hg * 100:.1f} % of HG = {hg:.2f} m)"
            )


if __name__ == "__main__":
    main()
