"""``motoabs identify-test`` and ``motoabs identify``: record braking tests through the graph,
and identify the tyre from them (README, "Identifying a tyre")."""

from __future__ import annotations

import argparse
import signal
import sys
from pathlib import Path
from typing import Any

from .errors import ConfigError, IdentifyError
from .output import json_text


def _add_graph_options(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--domain-id",
        type=int,
        default=None,
        help="ROS_DOMAIN_ID of the graph, 0-232 (default: $ROS_DOMAIN_ID or 0)",
    )
    p.add_argument(
        "--timeout", type=float, default=120.0, help="give up a test without a stop after this"
    )


def add_identify_commands(sub: Any) -> None:
    """The two sub-commands, on ``motoabs``'s sub-parsers."""
    p = sub.add_parser(
        "identify-test",
        help="record a surface's tyre identification tests through the ROS 2 graph (one bag a "
        "start speed)",
    )
    p.add_argument("--surface", required=True, help="surface of the plant config to test on")
    p.add_argument("--out", required=True, help="new folder for the bags")
    p.add_argument(
        "--speeds", type=int, help="how many start speeds (default: test.SURFACE.speeds)"
    )
    p.add_argument("--v0-kmh", type=float, dest="v0_kmh", help="first start speed, km/h")
    p.add_argument("--step-kmh", type=float, dest="step_kmh", help="each further test slower by")
    p.add_argument("--identify-config", help="default: config/identify.yaml")
    p.add_argument("--json", action="store_true", help="print the bags as one JSON object")
    _add_graph_options(p)
    p.set_defaults(func=cmd_identify_test, clock="lockstep")
    p = sub.add_parser(
        "identify",
        help="identify a tyre (eq. 7's eleven values) from braking-test bags or a CSV of points",
    )
    p.add_argument("bags", nargs="*", metavar="BAG_OR_DIR", help="bag folders, or folders of them")
    p.add_argument("--points", help="a CSV of points instead (columns slip, speed_mps, mu)")
    p.add_argument("--surface-name", required=True, help="name of the tyre section written")
    p.add_argument("--out", required=True, help="tyre file to write (.yaml)")
    p.add_argument("--method", default="ga", help="ga (default: the paper's) or lsq")
    p.add_argument("--seed", type=int, help="GA seed (default: ga.seed of the config)")
    p.add_argument("--identify-config", help="default: config/identify.yaml")
    p.add_argument("--save-points", metavar="CSV", help="also write the points made from the bags")
    p.add_argument("--figures", metavar="DIR", help="also draw the points and curves (PNG)")
    p.add_argument(
        "--truth-seeds",
        type=int,
        default=5,
        help="noise seeds of the Table 4 SMC-PWM stop on both tyres (bags of this plant only)",
    )
    p.add_argument("--json", action="store_true", help="print the result as one JSON object")
    p.set_defaults(func=cmd_identify)


def cmd_identify_test(args: argparse.Namespace) -> int:
    """Record a surface's identification tests: one stop through the graph per start speed."""
    from .cli import (
        Terminated,
        _domain_id,
        _terminate,
        _writable_folder,
        check_timeout,
        graph_stop,
    )
    from .identify.config import load_identify_config
    from .model.plant import load_plant_config

    cfg = load_identify_config(args.identify_config)
    plant = load_plant_config(args.plant_config)
    if args.surface not in cfg.tests:
        raise ConfigError(
            f"--surface: no identification test for {args.surface!r} in {cfg.source}; accepted: "
            f"{', '.join(cfg.tests)} (or add test.{args.surface}.*)"
        )
    test = cfg.tests[args.surface]
    n = test.speeds if args.speeds is None else args.speeds
    if not 1 <= n <= 100:
        raise ConfigError(f"--speeds: {n} is out of range; give 1 to 100")
    v0 = test.v0_kmh if args.v0_kmh is None else args.v0_kmh
    step = test.step_kmh if args.step_kmh is None else args.step_kmh
    speeds = [v0 - j * step for j in range(n)]
    if min(speeds) <= cfg.points.min_speed_kmh or max(speeds) > 144.0:
        raise ConfigError(
            f"--speeds: the tests would start from {min(speeds):.1f} to {max(speeds):.1f} km/h; "
            f"keep them above {cfg.points.min_speed_kmh} km/h (no point is made below) and at "
            "most 144 km/h (fewer or closer speeds)"
        )
    domain_id = _domain_id(args.domain_id)
    check_timeout(args.timeout)
    out = Path(args.out)
    if out.is_dir() and any(out.iterdir()):
        raise ConfigError(f"--out: folder {args.out!r} exists and is not empty; pick a new one")
    tests = [(v, lever) for v in speeds for lever in test.lever_names()]
    scenarios = [
        plant.with_scenario(
            surface=args.surface, v0_kmh=float(v), lever=lever, seed=j + 1, noise=True
        )
        for j, (v, lever) in enumerate(tests)
    ]  # every scenario is checked before the first test starts
    _writable_folder("--out", args.out)
    signal.signal(signal.SIGINT, signal.default_int_handler)
    signal.signal(signal.SIGTERM, _terminate)
    recorded = []
    for j, ((v, lever), sc_plant) in enumerate(zip(tests, scenarios)):
        bag = out / f"{args.surface}_{v:05.1f}kmh_{lever}"
        print(
            f"motoabs identify-test: {args.surface}, {v:.1f} km/h, lever {lever} "
            f"({j + 1}/{len(tests)}) -> {bag}",
            flush=True,
        )
        try:
            graph_stop(sc_plant, "off", bag, args, domain_id)
        except KeyboardInterrupt:
            print(f"motoabs identify-test: interrupted; {j} bag(s) complete", file=sys.stderr)
            return 130
        except Terminated:
            print(f"motoabs identify-test: terminated; {j} bag(s) complete", file=sys.stderr)
            return 143
        recorded.append(str(bag))
    print(
        f"  {len(tests)} bag(s) in {out}; identify the tyre with: motoabs identify {out} "
        f"--surface-name {args.surface} --out tyre_{args.surface}.yaml"
    )
    if args.json:
        print(json_text({"surface": args.surface, "bags": recorded, "v0_kmh": speeds}))
    return 0


def cmd_identify(args: argparse.Namespace) -> int:
    """Points from bags (or a CSV), the fit, the tyre file, and the score against the plant."""
    from .cli import _writable_file, _writable_folder
    from .ecu.ecu import load_ecu_config
    from .identify.chain import (
        bag_folders,
        check_name,
        clean,
        identify,
        points_from_bags,
        summary,
        tyre_document,
    )
    from .identify.config import load_identify_config
    from .identify.points import read_points_csv, write_points_csv
    from .model.plant import load_plant_config

    out = _writable_file("--out", args.out, ".yaml")  # refused before any work
    if args.save_points:
        _writable_file("--save-points", args.save_points, ".csv")
    if args.figures:
        _writable_folder("--figures", args.figures)
    if args.method not in ("ga", "lsq"):
        raise ConfigError(f"--method: unknown value {args.method!r}; accepted: ga, lsq")
    if args.seed is not None and not 0 <= args.seed < 2**31:
        raise ConfigError(f"--seed: {args.seed} is out of range; give 0 to {2**31 - 1}")
    if not 1 <= args.truth_seeds <= 100:
        raise ConfigError(f"--truth-seeds: {args.truth_seeds} is out of range; give 1 to 100")
    if bool(args.bags) == bool(args.points):
        raise IdentifyError(
            "give either bag folders or --points CSV (one source of points); see 'motoabs "
            "identify --help'"
        )
    cfg = load_identify_config(args.identify_config)
    plant = load_plant_config(args.plant_config)
    check_name(args.surface_name, None, plant)  # the spelling now, the surface once read
    recorded: str | None = None
    if args.points:
        points = read_points_csv(args.points)
        source = str(args.points)
    else:
        bags = bag_folders(args.bags)
        points, recorded = points_from_bags(bags, plant, cfg)
        source = f"{len(bags)} bag(s)"
    name = check_name(args.surface_name, recorded, plant)
    fit = identify(points, cfg, args.method, args.seed)
    truth = plant.surfaces.get(recorded) if recorded else None
    result = summary(fit, points, cfg, truth)
    result.update({"surface_name": name, "source": source, "recorded_on": recorded})
    if truth is not None and recorded is not None:
        from .identify.compare import table4_stops

        result["against_truth"]["table4_stops"] = table4_stops(
            plant, load_ecu_config(args.ecu_config), recorded, fit.tyre, args.truth_seeds
        )
    out.write_text(tyre_document(name, fit, points, source), encoding="utf-8")
    if args.save_points:
        write_points_csv(points, args.save_points)
    if args.figures:
        from .identify.plots import plot_identified

        result["figures"] = [
            str(f) for f in plot_identified(points, fit.tyre, truth, name, Path(args.figures))
        ]
    result = clean(result)
    if args.json:
        print(json_text(result))
    else:
        print("\n".join(summary_lines(result, out)))
    return 0


def summary_lines(r: dict[str, Any], out: Path) -> list[str]:
    """The human-readable summary of ``motoabs identify``."""
    pts = r["points"]
    left = sum(pts["left_out"].values())
    region = r["region"]
    lines = [
        f"motoabs identify: {r['surface_name']} from {r['source']} ({r['method']}, "
        f"seed {r['seed']}) -> {out}",
        f"  points          {pts['used']} used, {left} left out"
        + "".join(f"\n    {n:5d}  {why}" for why, n in pts["left_out"].items()),
        f"  covered         slip {region['slip'][0]:.2f} to {region['slip'][1]:.2f}, speed "
        f"{3.6 * region['speed_mps'][0]:.1f} to {3.6 * region['speed_mps'][1]:.1f} km/h; "
        f"{region['covered_cells']} of {region['cells_in_span']} cells hold points",
        f"  eq. 8 error     {r['error']['eq8_sum']:.4f} (rms {r['error']['rms']:.4f}) in "
        f"{r['seconds']:.1f} s, {r['evaluations']} curve evaluations",
        "  values          " + ", ".join(f"{k} {v:.6g}" for k, v in r["values"].items()),
    ]
    truth = r.get("against_truth")
    if truth:
        lines.append(
            f"  against truth   max |d mu| {truth['max_abs']:.4f}, rms {truth['rms']:.4f} over "
            "the covered cells"
        )
        for row in truth.get("table4_stops", []):
            # a stop that goes over the front wheel has no stopping distance: where it went over
            true, ident = (
                "over the front wheel at" if tipped else "stopped in"
                for tipped in row["tipped_over"]  # [true tyre, identified tyre]
            )
            lines.append(
                f"  Table 4 {row['row']:8s} {ident} {row['identified_tyre_m']:.2f} m on the "
                f"identified tyre, {true} {row['true_tyre_m']:.2f} m on the true one"
                + ("" if any(row["tipped_over"]) else f" ({100 * row['relative']:+.2f} %)")
            )
    return lines
