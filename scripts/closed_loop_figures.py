"""The figures the README quotes for the closed-loop tests (a developer tool): the median ABS
stop over 11 seeds at the sub-step, half and a quarter of it (test/test_convergence.py), and the
ECU that dies mid-release with and without its motor (test/test_faults.py).

Usage: python scripts/closed_loop_figures.py
"""

from __future__ import annotations

import statistics

from motoabs_ros.ecu.ecu import load_ecu_config
from motoabs_ros.model.plant import load_plant_config
from motoabs_ros.sim.closedloop import ending, run_stop
from motoabs_ros.sim.faultcampaign import STOPS, ecu_dies
from motoabs_ros.sim.paper import ROWS, PaperRow, row_scenario
from motoabs_ros.sim.scenario import configure

SEEDS = range(1, 12)


def main() -> None:
    plant, ecu = load_plant_config(), load_ecu_config()
    print("median stop over 11 seeds (m) at the sub-step / half / quarter, and the moves")
    for row in (r for r in ROWS if r.control != "off"):
        medians = []
        for divisor in (1, 2, 4):
            stops = []
            for seed in SEEDS:
                cfg = plant.with_scenario(**row_scenario(row, seed))
                cfg = cfg.with_step(cfg.params.integration.step_s / divisor)
                stops.append(run_stop(cfg, ecu.make(row.control), record=False).distance_m)
            medians.append(statistics.median(stops))
        moves = " ".join(f"{100 * (m / medians[0] - 1):+.2f} %" for m in medians[1:])
        print(f"  {row.programme:34s} {' '.join(f'{m:.3f}' for m in medians)}  {moves}")
    print("median of 7 seeds along start speed (v0-5..v0+5 by 1) and rider squeeze (x0.9..1.1)")
    for row in (r for r in ROWS if r.control != "off"):
        base = {"road": row.surface, "v0_kmh": row.v0_kmh, "rider": row.programme}

        def med(base: dict = base, row: PaperRow = row, **vary: float) -> float:
            out = []
            for seed in SEEDS[:7]:
                values = {**base, "controller": row.control, "seed": seed, **vary}
                cfg, e = configure(plant, ecu, values)
                out.append(run_stop(cfg, e.make(row.control), record=False).distance_m)
            return statistics.median(out)

        by_v0 = [med(v0_kmh=row.v0_kmh + dv) for dv in range(-5, 6)]
        by_hand = [med(rider_scale=1.0 + ds / 100.0) for ds in range(-10, 11, 2)]
        steps = [b - a for a, b in zip(by_v0, by_v0[1:])]
        mean = sum(steps) / len(steps)
        jumps = [abs(b - a) / by_hand[5] for a, b in zip(by_hand, by_hand[1:])]
        print(
            f"  {row.programme:34s} v0: largest step {max(steps) / mean:.2f}x the mean, "
            f"least {min(steps):+.2f} m; squeeze: largest step {100 * max(jumps):.1f} %, "
            f"range {100 * (max(by_hand) - min(by_hand)) / by_hand[5]:.1f} %"
        )
    print("the ECU silent 30 ms into its first release (noise off)")
    for surface in STOPS:
        for motor in (False, True):
            d = ecu_dies(plant, ecu, surface, motor)
            end, no_abs = (
                ending(s.outcome, s.distance_m, s.tip_over_s) for s in (d.plant, d.no_abs)
            )
            print(
                f"  {surface:9s} {'motor dead too' if motor else 'watchdog home '}: {end} "
                f"(no ABS {no_abs}), caliper refill "
                f"{d.refill_pa_per_s(d.died_s + 0.05, 0.45) / 1e6:.1f} MPa/s"
            )


if __name__ == "__main__":
    main()
