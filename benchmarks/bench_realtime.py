"""Real-time factor of one complete 65 km/h stop in-process, beside a bare loop of the same equations.

Prints simulated seconds per wall second for (a) the full closed loop (plant with
hydraulics and sensors, ECU with SMC-PWM) and (b) a bare loop of only the tyre and
wheel/body equations at the same step, measured in the same run, and their ratio.
Usage: python benchmarks/bench_realtime.py [--repeat N]
"""

from __future__ import annotations

import argparse
import time

from motoabs_ros.ecu.ecu import load_ecu_config
from motoabs_ros.model.bike import loads
from motoabs_ros.model.plant import load_plant_config
from motoabs_ros.model.tyre import adhesion_and_slope, coefficients
from motoabs_ros.sim.closedloop import run_stop


def bare_loop(cfg, sim_s: float) -> None:
    """The tyre and wheel equations alone: a constant brake torque, no ECU, no sensors, no hydraulics."""
    b, tyre = cfg.params.bike, cfg.surfaces[cfg.scenario.surface]
    h = cfg.params.integration.step_s
    r = b.wheel_radius_m
    v = cfg.scenario.v0_kmh / 3.6
    w = v / r
    tb = 300.0
    for _ in range(int(sim_s / h)):
        vs = max(v, 0.1)
        mu, dmu = adhesion_and_slope((v - w * r) / vs, coefficients(tyre, v))
        ld = loads(b, v, mu, 0.01)
        rate = (ld.front_n * mu * r - tb) / b.front_inertia_kgm2
        jac = min(0.0, -ld.front_n * r * r * dmu / (b.front_inertia_kgm2 * vs))
        w = max(0.0, w + h * rate / (1.0 - h * jac))
        v = max(0.0, v - ld.decel_mps2 * h)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args()
    plant = load_plant_config().with_scenario(surface="asphalt", v0_kmh=65.0, lever="moderate")
    ecu_cfg = load_ecu_config()
    full, bare, sim_s = [], [], 0.0
    for _ in range(args.repeat):
        t0 = time.perf_counter()
        run = run_stop(plant, ecu_cfg.make("smc_pwm"), record=False)
        full.append(time.perf_counter() - t0)
        sim_s = run.stop_time_s
        t0 = time.perf_counter()
        bare_loop(plant, sim_s)
        bare.append(time.perf_counter() - t0)
    f, b = min(full), min(bare)
    print(f"stop: {sim_s:.3f} s simulated, best of {args.repeat}")
    print(f"full closed loop   : {f * 1e3:7.2f} ms wall  -> {sim_s / f:7.1f}x real time")
    print(f"bare tyre+wheel    : {b * 1e3:7.2f} ms wall  -> {sim_s / b:7.1f}x real time")
    print(f"full / bare cost   : {f / b:7.2f}")
    print(f"target >= 100x     : {'met' if sim_s / f >= 100 else 'NOT met'}")


if __name__ == "__main__":
    main()
