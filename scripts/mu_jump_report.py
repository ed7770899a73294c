"""mu-jump stops: what each law does when the grip steps down or up under the front wheel.

Prints, for every law, the stop across a high-to-low and a low-to-high step 6 m into a 65 km/h
stop (the rider of the asphalt SMC-PWM row): distance, the longest lock in the second after the
step, the ABS cycle (median time between releases) before the step, the slip-band share after
it; then the longest lock after the step over every high-to-low stop of
config/campaigns/mu_jump.yaml. Draws docs/mu_jump_high_to_low.png and docs/mu_jump_low_to_high.png.
Usage: python scripts/mu_jump_report.py [--out docs]
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from motoabs_ros.config import config_dir
from motoabs_ros.ecu.ecu import load_ecu_config
from motoabs_ros.model.plant import load_plant_config
from motoabs_ros.sim.campaign import load_campaign
from motoabs_ros.sim.closedloop import Run, ending, run_stop
from motoabs_ros.sim.metrics import GOOD_SLIP_BAND, longest_lock_s, release_period_s
from motoabs_ros.sim.scenario import apply

RIDER = "t4_asphalt_65_smc_pwm_moderate"
ROADS = {"high_to_low": "asphalt:6,slippery", "low_to_high": "slippery:6,asphalt"}
LAWS = ("smc_pwm", "p1r4", "off")
#: The response to a step is judged over this long after it (the stop's end is another matter).
AFTER_S = 1.0


def jump_s(run: Run) -> float | None:
    """When the front wheel crossed onto the next segment."""
    return next((e.stamp_s for e in run.events if e.name.startswith("road ")), None)


def band_after(run: Run, t0: float) -> float:
    """Share of the ABS samples after ``t0`` with slip in the band."""
    t = run.array("truths", "stamp_s")[:-1]
    slip = run.array("truths", "slip")[:-1]
    act = run.array("outputs", "abs_active").astype(bool) & (t >= t0)
    s = slip[act]
    return float(((s >= GOOD_SLIP_BAND[0]) & (s <= GOOD_SLIP_BAND[1])).mean()) if s.size else 0.0


def response(run: Run, t0: float) -> str:
    """What a law did after the step: the slip's peak in the second after it, the caliper at the
    step and its least in the 0.15 s after, the wheel's largest deceleration in the 0.1 s after."""
    t = run.array("truths", "stamp_s")
    slip = run.array("truths", "slip")
    pc = run.array("truths", "caliper_pressure_pa") / 1e6
    wr = run.array("truths", "front_wheel_radps") * run.wheel_radius_m
    i = int(np.searchsorted(t, t0))
    one, short = (t >= t0) & (t <= t0 + AFTER_S), (t >= t0) & (t <= t0 + 0.15)
    k = int(np.argmax(np.where(one, slip, -1.0)))
    low = int(np.argmax(np.where(short, -pc, -np.inf)))
    decel = -np.diff(wr) / np.diff(t)
    near = (t[:-1] >= t0) & (t[:-1] <= t0 + 0.1)
    return (
        f"slip peak {slip[k]:.2f} at {t[k]:.2f} s; caliper {pc[i]:.1f} MPa at the step, "
        f"{pc[low]:.1f} MPa at {t[low]:.2f} s; wheel deceleration up to "
        f"{decel[near].max():.0f} m/s^2"
    )


def plot(runs: dict[str, Run], title: str, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(3, 1, figsize=(7.5, 7.5), sharex=True)
    colours = {"smc_pwm": "C0", "p1r4": "C1", "off": "C2"}
    for law, run in runs.items():
        t = run.array("truths", "stamp_s")
        v = run.array("truths", "speed_mps")
        wr = run.array("truths", "front_wheel_radps") * run.wheel_radius_m
        axes[0].plot(t, v, color=colours[law], lw=1.0, label=f"{law}: vehicle")
        axes[0].plot(t, wr, color=colours[law], lw=0.7, ls="--", label=f"{law}: wheel x R")
        axes[1].plot(t, run.array("truths", "slip"), color=colours[law], lw=0.9, label=law)
        axes[2].plot(
            t, run.array("truths", "caliper_pressure_pa") / 1e6, color=colours[law], lw=0.9
        )
        j = jump_s(run)
        if j is not None:
            for ax in axes:
                ax.axvline(j, color=colours[law], lw=0.6, ls=":")
    axes[0].set_ylabel("speed, m/s")
    axes[0].legend(fontsize=7, ncol=3)
    axes[1].set_ylabel("front slip")
    axes[1].axhspan(*GOOD_SLIP_BAND, color="0.9")
    axes[1].legend(fontsize=7)
    axes[2].set_ylabel("caliper, MPa")
    axes[2].set_xlabel("time, s (dotted: the front wheel reaches the step)")
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="docs", help="folder of the two figures")
    args = ap.parse_args()
    plant, ecu = load_plant_config(), load_ecu_config()
    for direction, road in ROADS.items():
        runs = {}
        print(f"{direction} ({road}, 65 km/h):")
        for law in LAWS:
            cfg = plant.with_scenario(road=road, v0_kmh=65.0, lever=RIDER)
            run = runs[law] = run_stop(cfg, ecu.make(law))
            j = jump_s(run)
            assert j is not None
            cycle = release_period_s(run, to_s=j)
            cycle_text = "-" if cycle is None else f"{cycle * 1e3:.0f} ms"
            end = ending(run.outcome, run.distance_m, run.tip_over_s)
            print(
                f"  {law:8s} {end}; step at {j:.2f} s; longest lock in the "
                f"{AFTER_S:.0f} s after it {longest_lock_s(run, j, j + AFTER_S):.2f} s; ABS cycle "
                f"before it {cycle_text}; slip in band after "
                f"it {100 * band_after(run, j):.0f} %"
            )
            print(f"           {response(run, j)}")
        path = Path(args.out) / f"mu_jump_{direction}.png"
        plot(runs, f"grip step {road.replace(':', ' for ').replace(',', ' m, then ')}", path)
        print(f"  figure {path}")
    camp = load_campaign(config_dir() / "campaigns" / "mu_jump.yaml", plant, ecu)
    worst: list[tuple[float, str]] = []
    for stop in camp.stops(plant, ecu):
        if not stop["road"].startswith("asphalt") or stop["controller"] == "off":
            continue
        values = {k: v for k, v in stop.items() if k not in ("stop", "repeat")}
        cfg, machine, law = apply(plant, ecu, values)
        run = run_stop(cfg, machine)
        j = jump_s(run)
        if j is None:  # stopped before the step
            continue
        lock = longest_lock_s(run, j, j + AFTER_S)
        worst.append((lock, f"{law} {stop['road']} {stop['v0_kmh']:.0f} km/h"))
    for law in ("smc_pwm", "p1r4"):
        mine = sorted(w for w in worst if w[1].startswith(law))
        locks = np.array([w[0] for w in mine])
        print(
            f"high-to-low stops of mu_jump.yaml, {law}: {len(mine)} stops, longest lock in the "
            f"second after the step {locks.max():.2f} s ({mine[-1][1]}), "
            f"{int((locks > 0).sum())} with a lock"
        )


if __name__ == "__main__":
    main()
