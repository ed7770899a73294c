"""The figures the README quotes for the closed-loop tests (a developer tool): the median ABS
stop over 11 seeds at the sub-step, half and a quarter of it (test/test_convergence.py), and the
ECU that dies mid-release with and without its motor (test/test_faults.py).

Usage: python scripts/closed_loop_figures.py
"""

from __future__ import annotations

import statistics

from motoabs_ros.ecu.ecu import load_ecu_config
from motoabs_ros.model.plant import load_plant_config
from motoabs_ros.sim.closedloop import run_stop
from motoabs_ros.sim.faultcampaign import STOPS, ecu_dies
from motoabs_ros.sim.paper import ROWS, row_scenario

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
    print("the ECU silent 30 ms into its first release (noise off)")
    for surface in STOPS:
        for motor in (False, True):
            d = ecu_dies(plant, ecu, surface, motor)
            end = (
                f"{d.plant.distance_m:.2f} m"
                if d.plant.outcome == "stopped"
                else f"over the front wheel at {d.plant.tip_over_s:.2f} s"
            )
            print(
                f"  {surface:9s} {'motor dead too' if motor else 'watchdog home '}: {end} "
                f"(no ABS {d.no_abs.distance_m:.2f} m), caliper refill "
                f"{d.refill_pa_per_s(d.died_s + 0.05, 0.45) / 1e6:.1f} MPa/s"
            )


if __name__ == "__main__":
    main()
