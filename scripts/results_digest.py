"""Every number a set of stops produces, written to a file or compared with one written before.

A refactoring of the plant or the ECU that must not change any result (the compiled kernel, a
faster loop) is checked with it: write the digest on the old code, change the code, compare.
The stops: the three shipped campaigns (every row), and full time histories (every sample, command
and ground-truth field of every tick) of stops chosen to pass every branch of the plant: both
surfaces and every law, a grip jump each way, faults and the watchdog, the linear and the harmonic
cam, the pulsing identification rider, a rider who eases off, the rear lifting with and without
the pitch model, and a tip-over.

Usage: python scripts/results_digest.py --out FILE | --compare FILE [--tolerance 1e-12]
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import sys
from typing import Any

from motoabs_ros.config import config_dir
from motoabs_ros.ecu.ecu import load_ecu_config
from motoabs_ros.model.hydraulics import LeverProgramme
from motoabs_ros.model.plant import PlantConfig, load_plant_config
from motoabs_ros.sim.campaign import execute, load_campaign
from motoabs_ros.sim.closedloop import run_stop

#: (name, scenario changes, law, plant variant) of the time-history stops.
HISTORIES: tuple[tuple[str, dict[str, Any], str, str], ...] = (
    ("default", {}, "smc_pwm", ""),
    ("slippery_smc", {"surface": "slippery", "v0_kmh": 45.0}, "smc_pwm", ""),
    ("asphalt_p1r4", {"surface": "asphalt", "lever": "moderate"}, "p1r4", ""),
    ("slippery_none_locked", {"surface": "slippery", "lever": "locked"}, "none", ""),
    ("asphalt_none_locked", {"surface": "asphalt", "lever": "locked"}, "none", ""),
    ("jump_high_low", {"road": "asphalt:6,slippery*0.6", "v0_kmh": 80.0}, "smc_pwm", ""),
    ("jump_low_high", {"road": "slippery*0.5:5,asphalt", "v0_kmh": 70.0}, "p1r4", ""),
    ("many_segments", {"road": "asphalt:0.3,slippery:0.01,asphalt*0.9:2,slippery"}, "smc_pwm", ""),
    ("fault_wheel", {"faults": "front_wheel:zero@0.3"}, "smc_pwm", ""),
    ("fault_motor", {"faults": "modulator:motor_open@0.4;accel:dropout@0.6"}, "smc_pwm", ""),
    ("no_noise", {"noise": False, "v0_kmh": 100.0}, "smc_pwm", ""),
    ("harmonic_cam", {}, "smc_pwm", "harmonic"),
    ("no_pitch", {"lever": "locked", "v0_kmh": 90.0}, "none", "no_pitch"),
    ("tip_over", {"lever": "locked", "v0_kmh": 130.0, "mu_scale": 1.3}, "none", ""),
    ("pulse", {"lever": "pulse"}, "none", "pulse"),
    ("ease", {"lever": "ease"}, "none", "ease"),
    ("watchdog", {}, "smc_pwm", "watchdog"),
)


def variant(cfg: PlantConfig, name: str) -> PlantConfig:
    """The plant with one of the variants the histories use."""
    p = cfg.params
    if name == "harmonic":
        mod = dataclasses.replace(p.modulator, cam_law="harmonic")
        return dataclasses.replace(cfg, params=dataclasses.replace(p, modulator=mod))
    if name == "no_pitch":
        return cfg.with_bike(pitch_dof=False)
    levers = dict(cfg.levers)
    levers["pulse"] = LeverProgramme(9e6, 0.03, 0.0, 9e6, 0.0, 0.6, 0.2)
    levers["ease"] = LeverProgramme(1.2e7, 0.05, 0.4, 5e6, 0.1, 0.0, 0.0)
    return dataclasses.replace(cfg, levers=levers)


def histories() -> dict[str, Any]:
    """Every field of every tick of the time-history stops."""
    base, ecu = load_plant_config(), load_ecu_config()
    out: dict[str, Any] = {}
    for name, changes, law, var in HISTORIES:
        cfg = variant(base, var).with_scenario(**changes)
        if var == "watchdog":
            run = _watchdog_stop(cfg, ecu.make(law))
        else:
            run = run_stop(cfg, ecu.make(law), max_duration_s=8.0)
        out[name] = {
            "samples": [dataclasses.astuple(s) for s in run.samples],
            "outputs": [dataclasses.astuple(o) for o in run.outputs],
            "truths": [dataclasses.astuple(t) for t in run.truths],
            "events": [[e.stamp_s, e.name] for e in run.events],
            "end": [
                run.stop_time_s,
                run.outcome,
                run.tip_over_s,
                run.pitch_max_rad,
                run.rear_lifted_s,
                run.distance_m,
            ],
        }
    return out


def _watchdog_stop(cfg: PlantConfig, ecu: Any) -> Any:
    """A stop whose commands stop arriving at 0.35 s (the watchdog trips, the cam goes home)."""
    from motoabs_ros.model.plant import Plant
    from motoabs_ros.sim.closedloop import Run

    plant, run = Plant(cfg), Run()
    while not plant.ended and plant.time_s < 8.0:
        sample = plant.sample()
        out = ecu.step(sample)
        run.truths.append(plant.truth())
        run.samples.append(sample)
        run.outputs.append(out)
        plant.advance(out.command if plant.time_s < 0.35 else None)
    run.truths.append(plant.truth())
    run.stop_time_s, run.outcome, run.tip_over_s = (
        plant.stop_time_s,
        plant.outcome,
        plant.tip_over_s,
    )
    run.pitch_max_rad, run.rear_lifted_s = plant.pitch_max_rad, plant.lifted_s
    run.distance_m, run.events = plant.distance_m, list(plant.events)
    return run


def campaigns() -> dict[str, Any]:
    """Every row of the shipped campaigns."""
    plant, ecu = load_plant_config(), load_ecu_config()
    out = {}
    for name in ("robustness", "mu_jump", "repeatability"):
        camp = load_campaign(config_dir() / "campaigns" / f"{name}.yaml", plant, ecu)
        out[name] = execute(plant, ecu, camp.stops(plant, ecu), 2)
    return out


def compare(a: Any, b: Any, tol: float, where: str, bad: list[str]) -> None:
    """Collect where ``a`` and ``b`` differ by more than ``tol`` (relative to 1 and |a|)."""
    if isinstance(a, dict) and isinstance(b, dict):
        for k in sorted(set(a) | set(b)):
            if k not in a or k not in b:
                bad.append(f"{where}/{k}: only in one")
            else:
                compare(a[k], b[k], tol, f"{where}/{k}", bad)
    elif isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            bad.append(f"{where}: {len(a)} against {len(b)} entries")
        for i, (x, y) in enumerate(zip(a, b)):
            compare(x, y, tol, f"{where}[{i}]", bad)
    elif isinstance(a, float) and isinstance(b, (int, float)):
        if not (math.isnan(a) and math.isnan(b)) and abs(a - b) > tol * max(1.0, abs(a)):
            bad.append(f"{where}: {a!r} against {b!r}")
    elif a != b:
        bad.append(f"{where}: {a!r} against {b!r}")


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", help="write the digest here")
    ap.add_argument("--compare", help="compare with the digest in this file")
    ap.add_argument("--tolerance", type=float, default=1e-12)
    ap.add_argument("--histories-only", action="store_true", help="skip the campaigns")
    args = ap.parse_args()
    if not (args.out or args.compare):
        ap.error("give --out FILE or --compare FILE")
    digest = {"histories": histories()}
    if not args.histories_only:
        digest["campaigns"] = campaigns()
    digest = json.loads(json.dumps(digest))  # tuples as lists, as read back
    if args.out:
        with open(args.out, "w") as f:
            json.dump(digest, f)
        print(f"wrote {args.out}")
    if args.compare:
        with open(args.compare) as f:
            old = json.load(f)
        if args.histories_only:
            old.pop("campaigns", None)
        bad: list[str] = []
        compare(old, digest, args.tolerance, "", bad)
        print(f"{len(bad)} differences beyond {args.tolerance:g}")
        for line in bad[:20]:
            print("  " + line)
        return 1 if bad else 0
    return 0


if __name__ == "__main__":
    sys.exit(main())
