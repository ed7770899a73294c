"""``motoabs``: run stops in-process, compare with the paper, draw the figures.

Exit status: 0 on success, 2 on bad input (one line on stderr naming the field and
what is accepted), 1 when ``paper --check`` finds a row outside its bounds.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Sequence

from .ecu.ecu import EcuConfig, load_ecu_config
from .errors import ConfigError, MotoabsError
from .model.plant import PlantConfig, load_plant_config


def _configs(args: argparse.Namespace) -> tuple[PlantConfig, EcuConfig]:
    """Plant and ECU parameter files, with the scenario options applied."""
    plant = load_plant_config(args.plant_config)
    ecu = load_ecu_config(args.ecu_config)
    changes = {k: getattr(args, k, None) for k in ("surface", "v0_kmh", "lever", "seed")}
    if getattr(args, "no_noise", False):
        changes["noise"] = False
    return plant.with_scenario(**changes), ecu


def _add_scenario(p: argparse.ArgumentParser) -> None:
    p.add_argument("--surface", help="road surface (keys of tyre.* in the plant config: asphalt, slippery)")
    p.add_argument("--v0-kmh", type=float, dest="v0_kmh", help="speed when the lever is gripped, km/h")
    p.add_argument("--lever", help="lever level (keys of lever.*: low, moderate, high, locked)")
    p.add_argument("--controller", help="smc_pwm, p1r4 or off (default: the ECU config's)")
    p.add_argument("--seed", type=int, help="sensor-noise seed")
    p.add_argument("--no-noise", action="store_true", help="exact (still quantised) sensor readings")


def cmd_simulate(args: argparse.Namespace) -> int:
    """One stop in-process; print its summary."""
    from .sim.closedloop import run_stop
    from .sim.metrics import summarise
    plant, ecu_cfg = _configs(args)
    run = run_stop(plant, ecu_cfg.make(args.controller))
    s = summarise(run)
    sc = plant.scenario
    if args.plot:
        from .sim.plots import plot_run
        plot_run(run, args.plot, f"{sc.surface}, {sc.v0_kmh:.0f} km/h, {sc.lever} lever, "
                                 f"{args.controller or ecu_cfg.controller}")
    if args.json:
        out = {"surface": sc.surface, "v0_kmh": sc.v0_kmh, "lever": sc.lever,
               "controller": args.controller or ecu_cfg.controller, **s.as_dict()}
        print(json.dumps(out))
        return 0
    print(f"{sc.surface}, {sc.v0_kmh:.1f} km/h, {sc.lever} lever, controller {args.controller or ecu_cfg.controller}")
    print(f"  braking time       {s.time_s:8.3f} s" + ("" if s.stopped else "  (did not stop)"))
    print(f"  stopping distance  {s.distance_m:8.3f} m")
    print(f"  mean deceleration  {s.decel_mps2:8.3f} m/s^2")
    print(f"  ABS active         {100 * s.abs_active_share:8.1f} % of the stop")
    print(f"  slip in 0.08-0.30  {100 * s.slip_in_band_share:8.1f} % of the ABS phase")
    print(f"  rear lift-offs     {s.lift_off_events:8d}")
    print(f"  speed estimate err {s.speed_est_err_max_mps:8.3f} m/s max, {s.speed_est_err_rms_mps:.3f} m/s rms")
    return 0


def cmd_paper(args: argparse.Namespace) -> int:
    """Tables 3 and 4: the paper's rows beside ours."""
    from .sim.paper import compare, format_table
    plant = load_plant_config(args.plant_config)
    ecu = load_ecu_config(args.ecu_config)
    results = compare(plant, ecu)
    if args.json:
        print(json.dumps(results, indent=1))
    else:
        print(format_table(results))
    bad = [r for r in results if not r["within_bounds"] and not r.get("inconsistent")]
    if bad and not args.json:
        print(f"{len(bad)} row(s) outside the bounds (3 % distance, 0.05 s time) and not shown inconsistent")
    return 1 if bad and args.check else 0


def cmd_plot(args: argparse.Namespace) -> int:
    """The README figures: adhesion curves per surface and one SMC-PWM stop."""
    from .sim.closedloop import run_stop
    from .sim.plots import plot_adhesion, plot_run
    plant, ecu_cfg = _configs(args)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    print(plot_adhesion(plant.surfaces, out / "adhesion.png"))
    sc = plant.scenario
    name = args.controller or ecu_cfg.controller
    run = run_stop(plant, ecu_cfg.make(name))
    print(plot_run(run, out / f"stop_{sc.surface}_{name}.png",
                   f"{sc.surface}, {sc.v0_kmh:.0f} km/h, {sc.lever} lever, {name}"))
    return 0


def build_parser() -> argparse.ArgumentParser:
    """The ``motoabs`` argument parser."""
    parser = argparse.ArgumentParser(prog="motoabs", description=__doc__.splitlines()[0])
    parser.add_argument("--plant-config", help="plant parameter file (default: config/plant.yaml)")
    parser.add_argument("--ecu-config", help="ECU parameter file (default: config/ecu.yaml)")
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser("simulate", help="one stop in-process")
    _add_scenario(p)
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--plot", metavar="PNG", help="also draw the stop's time history")
    p.set_defaults(func=cmd_simulate)
    p = sub.add_parser("paper", help="Tables 3 and 4 of the paper beside ours")
    p.add_argument("--json", action="store_true", help="print a JSON list of rows")
    p.add_argument("--check", action="store_true",
                   help="exit 1 if a row misses its bound without a stated inconsistency")
    p.set_defaults(func=cmd_paper)
    p = sub.add_parser("plot", help="adhesion curves and one stop's time history (PNG)")
    _add_scenario(p)
    p.add_argument("--out", default="docs", help="output folder (default: docs)")
    p.set_defaults(func=cmd_plot)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``motoabs`` console script."""
    args = build_parser().parse_args(argv)
    try:
        return args.func(args)
    except ConfigError as exc:
        print(f"motoabs: error: {exc}", file=sys.stderr)
        return 2
    except MotoabsError as exc:
        print(f"motoabs: error: {exc}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
