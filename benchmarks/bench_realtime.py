"""Real-time factor of one complete 65 km/h stop in-process, beside a bare loop of the same
equations,
and what the ECU's monitoring costs of it.

Prints simulated seconds per wall second for (a) the full closed loop (plant with
hydraulics and sensors, ECU with SMC-PWM and its monitor) and (b) a bare loop of only the
tyre and wheel/body equations at the same step, measured in the same run, and their ratio.
Then the monitor's cost, three ways: (1) the time spent inside its two calls per sample
(``Monitor.screen`` and ``Monitor.cross_check``, timed around each call in the full stop) as
a share of that stop; (2) the same stop with ``monitor.enabled`` false, run in pairs with
the full one (alternating which goes first, median of the pair ratios: the machines are
shared and drift), which also counts what the monitor costs the rest of the loop (caches);
(3) where valgrind is installed, the ratio of (2) in instructions (callgrind counts
instructions, not seconds: it repeats to the last digit).
Usage: python benchmarks/bench_realtime.py [--repeat N] [--pairs N] [--no-callgrind]
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import os
import re
import shutil
import statistics
import subprocess
import sys
import time

from motoabs_ros.ecu.ecu import EcuConfig, load_ecu_config
from motoabs_ros.model import bike as bike_model
from motoabs_ros.model import jit
from motoabs_ros.model import tyre as tyre_model
from motoabs_ros.model.bike import loads_k
from motoabs_ros.model.plant import load_plant_config
from motoabs_ros.model.tyre import adhesion_and_slope, coefficients_k
from motoabs_ros.sim.closedloop import run_stop


def make_bare(coefficients, adhesion, loads):  # type: ignore[no-untyped-def]
    """The tyre and wheel equations alone, over the given functions: a constant brake torque, no
    ECU, no sensors, no hydraulics."""

    def bare(b, tyre, h, v0, steps):  # type: ignore[no-untyped-def]
        r = b.wheel_radius_m
        v = v0
        w = v / r
        tb = 300.0
        for _ in range(steps):
            vs = max(v, 0.1)
            mu, dmu = adhesion((v - w * r) / vs, coefficients(tyre, v))
            ld = loads(b, v, mu, 0.01)
            rate = (ld.front_n * mu * r - tb) / b.front_inertia_kgm2
            jac = min(0.0, -ld.front_n * r * r * dmu / (b.front_inertia_kgm2 * vs))
            w = max(0.0, w + h * rate / (1.0 - h * jac))
            v = max(0.0, v - ld.decel_mps2 * h)
        return v

    return bare


#: The bare loop interpreted (the baseline: the same equations as Python runs them) and compiled.
BARE = make_bare(*(jit.python_of(f) for f in (coefficients_k, adhesion_and_slope, loads_k)))
BARE_COMPILED = (
    jit.numba.njit(make_bare(coefficients_k, adhesion_and_slope, loads_k)) if jit.ENABLED else None
)


def bare_loop(cfg, sim_s: float, compiled: bool = False) -> None:  # type: ignore[no-untyped-def]
    """The bare loop for ``sim_s`` of the scenario of ``cfg``."""
    b = bike_model.packed(cfg.params.bike)
    tyre = tyre_model.packed(cfg.surfaces[cfg.scenario.surface])
    h = cfg.params.integration.step_s
    fn = BARE_COMPILED if compiled else BARE
    fn(b, tyre, h, cfg.scenario.v0_kmh / 3.6, int(sim_s / h))


def breakdown(plant, ecu_cfg: EcuConfig, n: int) -> None:  # type: ignore[no-untyped-def]
    """Where the full stop's time goes: the ECU alone over the stop's recorded samples, the
    sensors alone, the plant's sub-steps alone (commands replayed), best of ``n`` each."""
    from motoabs_ros.model.plant import Plant

    run = run_stop(plant, ecu_cfg.make("smc_pwm"))
    commands = [o.command for o in run.outputs]
    ticks = len(commands)
    steps = ticks * round(plant.params.integration.tick_s / plant.params.integration.step_s)

    def best(fn) -> float:  # type: ignore[no-untyped-def]
        out = math.inf
        for _ in range(n):
            t0 = time.perf_counter()
            fn()
            out = min(out, time.perf_counter() - t0)
        return out

    def ecu_only() -> None:
        ecu = ecu_cfg.make("smc_pwm")
        for s in run.samples:
            ecu.step(s)

    def sensors_only() -> None:
        p = Plant(plant)
        for _ in range(ticks):
            p.sample()

    def substeps_only() -> None:
        p = Plant(plant)
        for c in commands:
            p.advance(c)

    e, s_, a = (
        best(f) / k * 1e6
        for f, k in ((ecu_only, ticks), (sensors_only, ticks), (substeps_only, steps))
    )
    print(
        f"breakdown          : ECU {e:.1f} us a tick, sensors {s_:.1f} us a tick, plant "
        f"{a:.2f} us a sub-step ({ticks} ticks, {steps} sub-steps)"
    )
    if not jit.ENABLED:
        print("plant, interpreted : the kernel is off (MOTOABS_JIT=0 or no numba): as above")
        return
    with jit.interpreted():  # the compiled plant's state arrays, read by the interpreter
        a_py = best(substeps_only) / steps * 1e6
    print(
        f"plant, interpreted : {a_py:.2f} us a sub-step on arrays -> the compiled kernel "
        f"{a_py / a:.1f}x faster (per-tick Python included; MOTOABS_JIT=0 runs on lists)"
    )


def without_monitor(ecu: EcuConfig) -> EcuConfig:
    """The same ECU with its monitoring switched off."""
    return dataclasses.replace(ecu, monitor=dataclasses.replace(ecu.monitor, enabled=False))


def stops(monitor: bool, n: int) -> None:
    """``n`` stops in this process (the callgrind child)."""
    plant = load_plant_config().with_scenario(surface="asphalt", v0_kmh=65.0, lever="moderate")
    ecu = load_ecu_config() if monitor else without_monitor(load_ecu_config())
    for _ in range(n):
        run_stop(plant, ecu.make("smc_pwm"), record=False)


def instructions(monitor: bool, n: int) -> int:
    """Instructions of a child that runs ``n`` stops, counted by callgrind."""
    # the interpreter itself (callgrind follows no venv shim), with this one's path and the
    # repository (an editable install is found through a .pth file, which PYTHONPATH entries do not
    # read)
    repo = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([repo, *(p for p in sys.path if p)]))
    python = os.path.realpath(sys.executable)
    res = subprocess.run(
        [
            "valgrind",
            "--tool=callgrind",
            "--callgrind-out-file=/dev/null",
            python,
            __file__,
            "--child",
            "on" if monitor else "off",
            str(n),
        ],
        capture_output=True,
        text=True,
        env=env,
    )
    m = re.search(r"Collected : (\d+)", res.stderr)
    if m is None or res.returncode != 0:
        raise RuntimeError(f"callgrind gave no count: {res.stderr[-300:]}")
    return int(m.group(1))


def time_inside_monitor(plant, ecu_cfg: EcuConfig, n: int) -> tuple[float, float]:
    """(seconds inside the monitor's calls, seconds of the whole stop) of the fastest of ``n``
    stops."""
    from motoabs_ros.ecu import monitor

    clock = time.perf_counter
    spent = [0.0]
    screen, cross = monitor.Monitor.screen, monitor.Monitor.cross_check

    def timed_screen(self, s):  # type: ignore[no-untyped-def]
        t0 = clock()
        out = screen(self, s)
        spent[0] += clock() - t0
        return out

    def timed_cross(self, *a):  # type: ignore[no-untyped-def]
        t0 = clock()
        cross(self, *a)
        spent[0] += clock() - t0

    monitor.Monitor.screen, monitor.Monitor.cross_check = timed_screen, timed_cross  # type: ignore[method-assign]
    try:
        best = (0.0, float("inf"))
        for _ in range(n):
            spent[0] = 0.0
            t0 = clock()
            run_stop(plant, ecu_cfg.make("smc_pwm"), record=False)
            total = clock() - t0
            if total < best[1]:
                best = (spent[0], total)
        return best
    finally:
        monitor.Monitor.screen, monitor.Monitor.cross_check = screen, cross  # type: ignore[method-assign]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument(
        "--pairs", type=int, default=40, help="paired stops for the monitor's wall-clock cost"
    )
    ap.add_argument("--no-callgrind", action="store_true", help="skip the instruction count")
    ap.add_argument("--child", nargs=2, help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.child:
        stops(args.child[0] == "on", int(args.child[1]))
        return
    plant = load_plant_config().with_scenario(surface="asphalt", v0_kmh=65.0, lever="moderate")
    ecu_cfg = load_ecu_config()
    full, bare, bare_c, sim_s = [], [], [], 0.0
    run_stop(plant, ecu_cfg.make("smc_pwm"), record=False)  # the kernel loaded (or compiled)
    if BARE_COMPILED is not None:
        bare_loop(plant, 0.01, compiled=True)
    for _ in range(args.repeat):
        t0 = time.perf_counter()
        run = run_stop(plant, ecu_cfg.make("smc_pwm"), record=False)
        full.append(time.perf_counter() - t0)
        sim_s = run.stop_time_s
        t0 = time.perf_counter()
        bare_loop(plant, sim_s)
        bare.append(time.perf_counter() - t0)
        if BARE_COMPILED is not None:
            t0 = time.perf_counter()
            bare_loop(plant, sim_s, compiled=True)
            bare_c.append(time.perf_counter() - t0)
    f, b = min(full), min(bare)
    print(f"stop: {sim_s:.3f} s simulated, best of {args.repeat}; kernel compiled: {jit.ENABLED}")
    print(f"full closed loop   : {f * 1e3:7.2f} ms wall  -> {sim_s / f:7.1f}x real time")
    print(f"bare tyre+wheel    : {b * 1e3:7.2f} ms wall  -> {sim_s / b:7.1f}x real time (Python)")
    print(f"full / bare cost   : {f / b:7.2f}  (target <= 1.5)")
    if bare_c:
        c = min(bare_c)
        print(
            f"bare, compiled     : {c * 1e3:7.2f} ms wall  -> {sim_s / c:7.1f}x real time; "
            f"full / compiled bare {f / c:.1f}"
        )
    print(f"target >= 100x     : {'met' if sim_s / f >= 100 else 'NOT met'}")
    print(
        f"bare loop          : {b / (sim_s / plant.params.integration.step_s) * 1e6:.2f} us a step"
    )
    breakdown(plant, ecu_cfg, args.repeat)

    inside = time_inside_monitor(plant, ecu_cfg, args.repeat * 4)
    print(
        f"monitor, inside its calls: {inside[0] * 1e3:.3f} ms of a {inside[1] * 1e3:.2f} ms stop"
        f" -> monitoring costs {100 * inside[0] / inside[1]:.1f} % of the stop (best stop of "
        f"{args.repeat * 4})"
    )
    off = without_monitor(ecu_cfg)
    ratios, on_s, off_s = [], [], []
    for i in range(args.pairs):
        pair = {}
        for cfg in (ecu_cfg, off) if i % 2 else (off, ecu_cfg):
            t0 = time.perf_counter()
            run_stop(plant, cfg.make("smc_pwm"), record=False)
            pair[cfg is ecu_cfg] = time.perf_counter() - t0
        ratios.append(pair[True] / pair[False])
        on_s.append(pair[True])
        off_s.append(pair[False])
    q1, med, q3 = statistics.quantiles(ratios, n=4)
    print(
        f"monitor, wall clock: with {statistics.median(on_s) * 1e3:.2f} ms, "
        f"without {statistics.median(off_s) * 1e3:.2f} ms (medians of {args.pairs} pairs); "
        f"pair ratio median {med:.3f} (quartiles {q1:.3f}-{q3:.3f})"
        f" -> monitoring costs {100 * (med - 1):+.1f} % of the stop"
    )
    if not args.no_callgrind and shutil.which("valgrind"):
        n = 3
        on = (instructions(True, n + 1) - instructions(True, 1)) / n
        no = (instructions(False, n + 1) - instructions(False, 1)) / n
        print(
            f"monitor, instructions per stop (callgrind): with {on / 1e6:.2f} M, without "
            f"{no / 1e6:.2f} M"
            f" -> monitoring costs {100 * (on / no - 1):+.1f} % of the stop"
        )
    else:
        print(
            "monitor, instructions: skipped (--no-callgrind, or valgrind not installed: apt "
            "install valgrind)"
        )
    print("target <= 5 %      : see the two figures above")


if __name__ == "__main__":
    main()
