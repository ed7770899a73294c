"""Whether one rider input can meet both the distance and the time of a paper row.

A stop of distance d and time t from v0 has the shape d / (v0 t / 2): 1 for a constant
deceleration from the first instant, above 1 when the deceleration builds up (a ramp) or rises
as the bike slows (a tyre whose grip grows at low speed). The paper's Table 4 rows satisfy
d = v0 t / 2 to the centimetre; the bounds (distance within 1 %, time within 0.03 s) allow a
band of shapes, printed here, beside the shapes this model gives over the rider's ramp time
and peak pressure (seed 1, or the median over seeds for an ABS row).

    python scripts/row_shape.py t4_slippery_45_off_locked
    python scripts/row_shape.py t4_slippery_45_smc_pwm_moderate --seeds 20
    python scripts/row_shape.py t4_asphalt_65_off_locked \
        --plant-config config/plant.yaml --plant-config my_tyre.yaml   # a tyre laid over

It also prints the row's tyre at full slip over the stop's speeds, which a locked wheel brakes
with.
"""

from __future__ import annotations

import argparse
import dataclasses
import sys

import numpy as np

from motoabs_ros.ecu.ecu import EcuConfig, load_ecu_config
from motoabs_ros.model.plant import PlantConfig, load_plant_config
from motoabs_ros.model.tyre import adhesion
from motoabs_ros.sim.paper import DISTANCE_TOL, ROWS, TIME_TOL_S, PaperRow, row_stops, stop_figures

RAMPS_S = (0.03, 0.06, 0.1, 0.15, 0.2)
#: the lowest speed the locked-wheel grip is read at (the stop's end, above standstill)
NEAR_REST_MPS = 0.3
PEAKS_PA = (None, 1.2e7)  # the row's own peak, the most a hand gives


def shapes(
    row: PaperRow,
    plant: PlantConfig,
    ecu: EcuConfig,
    seeds: int = 1,
    ramps_s: tuple[float, ...] = RAMPS_S,
    peaks_pa: tuple[float | None, ...] = PEAKS_PA,
) -> list[tuple[float, float, float | None, float | None]]:
    """(ramp s, peak Pa, distance m, time s) of the row's stop for each ramp and peak (a peak of
    None: the row's own), as ``motoabs paper`` reports a row (:func:`stop_figures`: medians of
    the stops that end at rest); distance and time None where none does."""
    base = plant.levers[row.programme]
    out: list[tuple[float, float, float | None, float | None]] = []
    for ramp in ramps_s:
        for peak in peaks_pa:
            p = base.plateau_pa if peak is None else peak
            lever = dataclasses.replace(base, ramp_s=ramp, plateau_pa=p, hold_pa=p, ease_at_s=0.0)
            levers = {**plant.levers, row.programme: lever}
            runs = row_stops(row, dataclasses.replace(plant, levers=levers), ecu, seeds)
            fig = stop_figures(runs)
            out.append((ramp, p, fig.get("distance_m"), fig.get("time_s")))
    return out


def locked_grip(row: PaperRow, plant: PlantConfig) -> tuple[float, float, float, float]:
    """The row's tyre at full slip over the stop's speeds (eq. 7 at S = 1): (at v0, lowest,
    highest, near rest). A locked wheel brakes with it; where it rises as the bike slows the stop
    decelerates harder at its end (shape above 1), where it falls the stop loses its end."""
    v0 = row.v0_kmh / 3.6
    mu = adhesion(plant.surfaces[row.surface], 1.0, np.linspace(NEAR_REST_MPS, v0, 200))
    return float(mu[-1]), float(mu.min()), float(mu.max()), float(mu[0])


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("programme", help="a paper row's rider input, e.g. t4_slippery_45_off_locked")
    ap.add_argument("--seeds", type=int, default=1, help="an ABS row's median over these seeds")
    ap.add_argument(
        "--plant-config",
        action="append",
        help="plant file (default config/plant.yaml); repeat it to lay further files over it",
    )
    ap.add_argument("--ecu-config", help="ECU file (default config/ecu.yaml)")
    args = ap.parse_args()
    row = next((r for r in ROWS if r.programme == args.programme), None)
    if row is None or row.time_s is None:
        print(
            f"row_shape: {args.programme!r} is no paper row with a time; one of "
            + ", ".join(r.programme for r in ROWS if r.time_s is not None),
            file=sys.stderr,
        )
        return 2
    plant, ecu = load_plant_config(args.plant_config), load_ecu_config(args.ecu_config)
    v0 = row.v0_kmh / 3.6
    base = plant.levers[row.programme]
    # the shapes within the bounds: d in d_p (1 +- 1 %), t in t_p +- 0.03 s
    lo = row.distance_m * (1 - DISTANCE_TOL) / (v0 * (row.time_s + TIME_TOL_S) / 2)
    hi = row.distance_m * (1 + DISTANCE_TOL) / (v0 * (row.time_s - TIME_TOL_S) / 2)
    print(
        f"{row.programme}: paper {row.distance_m} m in {row.time_s} s, shape "
        f"{row.distance_m / (v0 * row.time_s / 2):.4f}; within the bounds {lo:.4f}-{hi:.4f}"
    )
    print(f"fitted: peak {base.plateau_pa / 1e6:.2f} MPa, ramp {base.ramp_s:.3f} s")
    at_v0, low, high, rest = locked_grip(row, plant)
    print(
        f"{row.surface} tyre at full slip: {at_v0:.3f} at {row.v0_kmh:.0f} km/h, {rest:.3f} at "
        f"{NEAR_REST_MPS} m/s, {low:.3f}-{high:.3f} over the stop"
    )
    for ramp, p, d, t in shapes(row, plant, ecu, args.seeds):
        if d is None or t is None:
            print(f"ramp {ramp:.3f} s, peak {p / 1e6:5.2f} MPa: no stop at rest")
            continue
        print(
            f"ramp {ramp:.3f} s, peak {p / 1e6:5.2f} MPa: {d:6.3f} m "
            f"({d / row.distance_m - 1:+.2%}), {t:.3f} s ({t - row.time_s:+.3f}), "
            f"shape {d / (v0 * t / 2):.4f}"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
