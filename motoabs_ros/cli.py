"""``motoabs``: run stops in-process, compare with the paper, draw the figures.

Exit status: 0 on success, 2 on bad input (one line on stderr naming the field and
what is accepted), 1 when a node fails or ``paper --check`` finds a row outside its
bounds, 3 when a stop (``simulate``, ``run``) completed degraded: the ABS warning lamp
lit or the modulator driver's watchdog switched the motor off.
"""

from __future__ import annotations

import argparse
import math
import os
import re
import signal
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any, NoReturn

from .ecu.ecu import EcuConfig, load_ecu_config
from .errors import ConfigError, IdentifyError, MotoabsError
from .model.faults import check_times, parse_fault, schedule_text
from .model.plant import PlantConfig, load_plant_config
from .output import json_text
from .sim.closedloop import MAX_DURATION_S

if TYPE_CHECKING:
    from .launcher import GraphRun


def _configs(args: argparse.Namespace) -> tuple[PlantConfig, EcuConfig]:
    """Plant and ECU parameter files, with the scenario options applied."""
    plant = load_plant_config(args.plant_config)
    ecu = load_ecu_config(args.ecu_config)
    if getattr(args, "scenario", None) is not None:
        from .sim.scenario import configure, load_scenario

        values = load_scenario(args.scenario, ecu)
        plant, ecu = configure(plant, ecu, values, f"{args.scenario}: ")
    keys = ("surface", "road", "mu_scale", "v0_kmh", "lever", "seed")
    changes = {k: getattr(args, k, None) for k in keys}
    if changes["road"] is not None and not changes["road"].strip():
        raise ConfigError(
            "--road: empty; give segments such as asphalt:8,slippery, or leave --road out "
            "for the surface alone"
        )
    if changes["surface"] is not None and changes["road"] is not None:
        raise ConfigError(
            "--surface and --road: give one (--road SURFACE is the surface for the whole stop)"
        )
    if getattr(args, "no_noise", False):
        changes["noise"] = False
    if getattr(args, "fault", None):
        specs = [parse_fault(f) for f in args.fault]
        check_times(specs, MAX_DURATION_S)
        changes["faults"] = schedule_text(specs)
    controller = getattr(args, "controller", None)
    if controller is not None:
        ecu.make_controller(
            controller
        )  # an empty or unknown name is refused, never replaced by the default
    return plant.with_scenario(**changes), ecu


def _writable_file(option: str, value: str, suffix: str) -> Path:
    """A file path a command will write: refused now (one line) if it cannot be, before any
    work."""
    path = Path(value)
    if not value or value.endswith("/") or path.is_dir():
        raise ConfigError(
            f"{option}: {value!r} is a folder or empty; give a file path ending in {suffix}"
        )
    if path.suffix.lower() != suffix:
        raise ConfigError(
            f"{option}: {value!r} does not end in {suffix}; give a file path ending in {suffix}"
        )
    parent = path.parent if str(path.parent) else Path(".")
    if not parent.is_dir() or not os.access(parent, os.W_OK):
        raise ConfigError(
            f"{option}: cannot write {value!r} (no writable folder {str(parent)!r}); pick another "
            "path"
        )
    return path


def check_name_length(option: str, value: str, longest_suffix: str = "") -> None:
    """Every part of the path ``value`` (its last with ``longest_suffix``, a sibling file the
    command also writes) within the file system's name limit, or one line naming it."""
    path = Path(os.path.abspath(value))
    probe = path  # the nearest part that exists: its file system's limit applies
    while probe != probe.parent:
        try:
            if probe.exists():
                break
        except OSError:  # a name too long to look up
            pass
        probe = probe.parent
    try:
        name_max = os.pathconf(probe, "PC_NAME_MAX")
    except (OSError, ValueError):
        name_max = 255
    for i, part in enumerate(path.parts[1:], start=2):
        size = len(os.fsencode(part))
        beside = longest_suffix if i == len(path.parts) else ""
        if size + len(os.fsencode(beside)) > name_max:
            also = f" ({size + len(beside)} for the {beside} beside it)" if beside else ""
            raise ConfigError(
                f"{option}: the name {part[:40]!r}... is {size} bytes{also}; this file system "
                f"takes {name_max} at most a name; pick a shorter one"
            )


def _writable_folder(option: str, value: str, longest_suffix: str = "") -> Path:
    """A folder a command will write into: made now, or refused in one line."""
    path = Path(value)
    if not value:
        raise ConfigError(f"{option}: empty; give a folder")
    check_name_length(option, value, longest_suffix)
    if path.exists() and not path.is_dir():
        raise ConfigError(f"{option}: {value!r} exists and is not a folder; pick a new folder")
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise ConfigError(
            f"{option}: cannot create {value!r} ({exc.strerror}); pick a writable place"
        ) from None
    if not os.access(path, os.W_OK):
        raise ConfigError(f"{option}: {value!r} is not writable; pick a writable place")
    return path


def _add_scenario(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--scenario",
        metavar="FILE",
        help="a scenario file (road, v0, rider, controller, gains, faults, seed; README "
        "'Campaigns'); the options below override it",
    )
    p.add_argument(
        "--surface", help="road surface (keys of tyre.* in the plant config: asphalt, slippery)"
    )
    p.add_argument(
        "--road",
        metavar="SURFACE[*SCALE][:LENGTH_M],...",
        help="a road whose grip changes, e.g. 'asphalt:8,slippery' (asphalt for 8 m, then the "
        "slippery floor); the tyre follows the segment under the front wheel",
    )
    p.add_argument(
        "--mu-scale",
        type=float,
        dest="mu_scale",
        help="grip scale: the adhesion of every segment times this (default 1.0)",
    )
    p.add_argument(
        "--v0-kmh", type=float, dest="v0_kmh", help="speed when the lever is gripped, km/h"
    )
    p.add_argument("--lever", help="lever level (keys of lever.*: low, moderate, high, locked)")
    p.add_argument(
        "--controller",
        help="smc_pwm, p1r4 or none (no ABS; 'off' is accepted too; default: the ECU config's)",
    )
    p.add_argument("--seed", type=int, help="sensor-noise seed")
    p.add_argument(
        "--no-noise", action="store_true", help="exact (still quantised) sensor readings"
    )
    p.add_argument(
        "--fault",
        action="append",
        metavar="TARGET:KIND[:ARG]@T_S",
        help="inject a fault (repeatable), e.g. front_wheel:zero@0.3, accel:offset:2.0@0.5, "
        "modulator:motor_open@0.3 (README, Faults)",
    )


def cmd_simulate(args: argparse.Namespace) -> int:
    """One stop in-process; print its summary."""
    from .sim.closedloop import run_stop
    from .sim.metrics import summarise, summary_lines

    plant, ecu_cfg = _configs(args)
    if args.plot is not None:
        _writable_file("--plot", args.plot, ".png")
    run = run_stop(plant, ecu_cfg.make(args.controller))
    s = summarise(run)
    sc = plant.scenario
    if args.plot:
        from .sim.plots import plot_run

        plot_run(
            run,
            args.plot,
            f"{sc.surface}, {sc.v0_kmh:.0f} km/h, {sc.lever} lever, "
            f"{args.controller or ecu_cfg.controller}",
        )
    if args.json:
        out = {
            "surface": sc.surface,
            "road": plant.road.text(),
            "mu_scale": sc.mu_scale,
            "v0_kmh": sc.v0_kmh,
            "lever": sc.lever,
            "controller": args.controller or ecu_cfg.controller,
            **s.as_dict(),
        }
        print(json_text(out))
        return degraded_status(s.as_dict())
    print(
        f"{plant.road.text()}, {sc.v0_kmh:.1f} km/h, {sc.lever} lever, controller "
        f"{args.controller or ecu_cfg.controller}"
    )
    print("\n".join(summary_lines(s.as_dict())))
    print(
        f"  speed estimate err {s.speed_est_err_max_mps:8.3f} m/s max, "
        f"{s.speed_est_err_rms_mps:.3f} m/s rms"
    )
    return degraded_status(s.as_dict())


#: Exit status of a stop that completed degraded (lamp lit or watchdog tripped).
DEGRADED = 3


def degraded_status(s: dict) -> int:
    """0, or :data:`DEGRADED` when the lamp lit or the motor driver's watchdog tripped."""
    return DEGRADED if s["lamp_on_s"] is not None or s["watchdog_trips"] > 0 else 0


def cmd_paper(args: argparse.Namespace) -> int:
    """Tables 3 and 4: the paper's rows beside ours."""
    from .sim.paper import DISTANCE_TOL, TIME_TOL_S, compare, format_table

    check_seeds(args.seeds)
    plant = load_plant_config(args.plant_config)
    ecu = load_ecu_config(args.ecu_config)
    graph_note = ""
    if args.graph:
        runner, graph_note = _paper_graph(plant, args)
        results = compare(plant, ecu, seeds=args.seeds, runner=runner)
    else:
        results = compare(plant, ecu, seeds=args.seeds)
    if args.json:
        print(json_text(results, indent=1))
    else:
        print(format_table(results))
    bad = [r for r in results if not r["within_bounds"] and not r["beyond_tip_over"]]
    if graph_note and not args.json:
        print(graph_note)
    if bad and not args.json:
        print(
            f"{len(bad)} row(s) outside the bounds ({100 * DISTANCE_TOL:.0f} % distance, "
            f"{TIME_TOL_S} s time) whose paper figures the bike can reach without tipping; "
            f"ABS rows are medians over {args.seeds} noise seed(s)"
        )
    return 1 if bad and args.check else 0


def _paper_graph(plant: PlantConfig, args: argparse.Namespace) -> tuple[Any, str]:
    """Every stop of the paper's rows through one ROS graph (one bag holds them all, a second
    apart), read back: a runner for :func:`sim.paper.compare` and a line saying what it took."""
    import time

    from .bag.run import read_runs
    from .ecu.controllers import canonical
    from .launcher import run_graph
    from .sim.paper import ROWS, PaperRow, row_scenario, row_seeds

    domain_id = _domain_id(args.domain_id)
    check_timeout(args.timeout)
    stops = [(row, seed) for row in ROWS for seed in row_seeds(row, args.seeds)]
    params: list[tuple[dict[str, object], dict[str, object]]] = [
        (
            {f"scenario.{k}": v for k, v in row_scenario(row, seed).items()},
            {"controller": canonical(row.control)},
        )
        for row, seed in stops
    ]
    bag = Path(args.bag) if args.bag else Path("bags") / time.strftime("paper-%Y%m%d-%H%M%S")
    if bag.exists() and (not bag.is_dir() or any(bag.iterdir())):
        raise ConfigError(f"--bag: {str(bag)!r} exists and is not an empty folder; pick a new one")
    _writable_folder("--bag", str(bag))
    started = time.perf_counter()
    run_graph(
        plant_overrides=params[0][0],
        ecu_overrides=params[0][1],
        clock="lockstep",
        bag=bag,
        domain_id=domain_id,
        plant_config=_files(args.plant_config),
        ecu_config=_files(args.ecu_config),
        timeout_s=args.timeout,
        next_stops=params[1:],
    )
    wall_s = time.perf_counter() - started
    runs = read_runs(bag, plant)
    if len(runs) != len(stops):
        raise MotoabsError(f"{bag}: {len(runs)} stops recorded, {len(stops)} braked")
    by_row: dict[PaperRow, list[Any]] = {}
    for (row, _), recorded in zip(stops, runs, strict=True):
        by_row.setdefault(row, []).append(recorded.run)

    def runner(row: PaperRow, plant: PlantConfig, ecu: EcuConfig, seeds: int) -> list[Any]:
        return by_row[row]

    note = (
        f"through one ROS graph: {len(stops)} stops in {wall_s:.1f} s (start-up included), "
        f"bag {bag}; the nopitch column in-process"
    )
    return runner, note


def cmd_plot(args: argparse.Namespace) -> int:
    """The README figures: adhesion curves per surface and one SMC-PWM stop."""
    from .sim.closedloop import run_stop
    from .sim.plots import plot_adhesion, plot_run

    plant, ecu_cfg = _configs(args)
    out = _writable_folder("--out", args.out)
    print(plot_adhesion(plant.surfaces, out / "adhesion.png"))
    sc = plant.scenario
    name = args.controller or ecu_cfg.controller
    run = run_stop(plant, ecu_cfg.make(name))
    faults = "".join("_" + re.sub(r"[^a-z0-9]+", "_", f.label()).strip("_") for f in run.faults)
    print(
        plot_run(
            run,
            out / f"stop_{sc.surface}_{name}{faults}.png",
            f"{sc.surface}, {sc.v0_kmh:.0f} km/h, {sc.lever} lever, {name}"
            + "".join(f", {f.label()}" for f in run.faults),
        )
    )
    return 0


#: ROS 2 domain ids that give valid DDS ports on Linux.
DOMAIN_IDS = (0, 232)


def _domain_id(value: int | None) -> int:
    """--domain-id, else $ROS_DOMAIN_ID, else 0; refused in one line outside 0-232."""
    if value is None:
        text = os.environ.get("ROS_DOMAIN_ID", "").strip()
        if not text:
            return 0
        try:
            value = int(text)
        except ValueError:
            raise ConfigError(
                f"ROS_DOMAIN_ID={text!r} is not an integer; set it to 0-232 or pass --domain-id"
            ) from None
    lo, hi = DOMAIN_IDS
    if not lo <= value <= hi:
        raise ConfigError(
            f"--domain-id: {value} is out of range; accepted {lo} to {hi} (0-101 on most machines)"
        )
    return value


class Terminated(Exception):
    """SIGTERM arrived: end the graph in order, as for Ctrl-C."""


def _terminate(signum: int, frame: object) -> None:
    raise Terminated


def graph_stop(
    plant: PlantConfig,
    controller: str,
    bag: Path,
    args: argparse.Namespace,
    domain_id: int,
    ecu: EcuConfig | None = None,
) -> GraphRun:
    """One stop of ``plant``'s scenario through the ROS graph, recorded to ``bag``; a rider input
    or ECU gains (``ecu``) that differ from the parameter files are passed as overrides."""
    from .launcher import run_graph

    sc = plant.scenario
    files = load_plant_config(args.plant_config)
    plant_overrides: dict[str, object] = {
        f"scenario.{k}": getattr(sc, k) for k in sc.__dataclass_fields__
    }
    for name, prog in plant.levers.items():  # a scenario's own rider input
        if files.levers.get(name) != prog:
            plant_overrides.update(
                {f"lever.{name}.{k}": getattr(prog, k) for k in prog.__dataclass_fields__}
            )
    ecu_overrides: dict[str, object] = {"controller": controller}
    if ecu is not None:  # a scenario's gains
        shipped = load_ecu_config(args.ecu_config).flat
        ecu_overrides.update({k: v for k, v in ecu.flat.items() if shipped.get(k) != v})
        ecu_overrides["controller"] = controller
    return run_graph(
        plant_overrides=plant_overrides,
        ecu_overrides=ecu_overrides,
        clock=args.clock,
        bag=bag,
        domain_id=domain_id,
        plant_config=_files(args.plant_config),
        ecu_config=_files(args.ecu_config),
        timeout_s=args.timeout,
        namespace=check_namespace(getattr(args, "namespace", None)),
        remaps=check_remaps(getattr(args, "remap", None)),
    )


_NAME_TOKEN = r"[A-Za-z_][A-Za-z0-9_]*"
_NAMESPACE = re.compile(rf"^/?{_NAME_TOKEN}(/{_NAME_TOKEN})*$")
_REMAP = re.compile(rf"^/?{_NAME_TOKEN}(/{_NAME_TOKEN})*:=/?{_NAME_TOKEN}(/{_NAME_TOKEN})*$")


def check_namespace(value: str | None) -> str:
    """--namespace: a ROS 2 namespace (``bike2``, ``/fleet/bike2``), returned absolute; "" for
    none."""
    if value is None:
        return ""
    if not _NAMESPACE.match(value):
        raise ConfigError(
            f"--namespace: {value!r} is not a ROS 2 namespace; use letters, digits and '_' "
            "in tokens separated by '/', not starting with a digit (e.g. /bike2)"
        )
    ns = value if value.startswith("/") else f"/{value}"
    from rclpy.exceptions import InvalidNamespaceException, InvalidTopicNameException
    from rclpy.validate_full_topic_name import validate_full_topic_name
    from rclpy.validate_namespace import validate_namespace

    from .nodes import topics as T

    longest = max((t.ros_name for t in T.BY_NAME.values() if not t.global_name), key=len)
    try:
        validate_namespace(ns)
        validate_full_topic_name(f"{ns}/{longest}")
    except (InvalidNamespaceException, InvalidTopicNameException):
        raise ConfigError(
            f"--namespace: {len(ns)} characters is too long: ROS 2 refuses its topic names "
            f"(e.g. {ns[:20]}.../{longest}); pick a shorter namespace"
        ) from None
    return ns


def check_remaps(values: list[str] | None) -> list[str]:
    """--remap FROM:=TO, each a pair of topic names."""
    for v in values or []:
        if not _REMAP.match(v):
            raise ConfigError(
                f"--remap: {v!r} is not FROM:=TO with two topic names; e.g. bike/imu:=bike/imu_raw"
            )
    return list(values or [])


def check_seeds(value: int) -> int:
    """--seeds: 1 to 1000 noise seeds (a median over none is no figure)."""
    if not 1 <= value <= 1000:
        raise ConfigError(f"--seeds: {value} is out of range; give 1 to 1000")
    return value


def check_timeout(value: float) -> float:
    """--timeout: a positive number of seconds."""
    if not math.isfinite(value) or value <= 0.0:
        raise ConfigError(
            f"--timeout: {value!r} is not a positive number of seconds; e.g. --timeout 120"
        )
    return value


def cmd_run(args: argparse.Namespace) -> int:
    """The main job: one stop through the ROS graph, recorded, summarised from the bag."""
    from .launcher import default_bag
    from .sim.metrics import summarise, summary_lines

    plant, ecu_cfg = _configs(args)  # bad options end here, before anything starts
    controller = args.controller if args.controller is not None else ecu_cfg.controller
    domain_id = _domain_id(args.domain_id)
    check_timeout(args.timeout)
    namespace = check_namespace(args.namespace)
    check_remaps(args.remap)
    from .launcher import check_param_files

    check_param_files(
        _files(args.plant_config),
        _files(args.ecu_config),
        None,
        namespace,
    )
    sc = plant.scenario
    if args.bag is not None:
        bag = Path(args.bag)
        if not args.bag:
            raise ConfigError(
                "--bag: empty; give a new folder, or leave --bag out for one under bags/"
            )
        check_name_length("--bag", args.bag, ".logs")  # beside it: <bag>.logs, .json, .png
        if bag.exists() and not bag.is_dir():
            raise ConfigError(f"--bag: {args.bag!r} exists and is not a folder; pick a new folder")
        if bag.is_dir() and any(bag.iterdir()):
            raise ConfigError(
                f"--bag: folder {args.bag!r} exists and is not empty; pick a new one"
            )
    else:
        bag = default_bag(re.sub(r"[^A-Za-z0-9_.]+", "-", plant.road.text()), controller)
    _writable_folder(
        "--bag", str(bag), ".logs"
    )  # made now (empty), so that a place it cannot be is one line
    title = (
        f"{plant.road.text()}, {sc.v0_kmh:.1f} km/h, {sc.lever} lever, controller {controller}, "
        f"{args.clock} clock" + (f", namespace {namespace}" if namespace else "")
    )
    print(f"motoabs run: {title}\n  bag {bag}", flush=True)
    # Ctrl-C and SIGTERM end the graph in order; a SIGINT ignored by whoever started us (``&`` in a
    # script) is restored, so there is always a clean way to stop a run.
    signal.signal(signal.SIGINT, signal.default_int_handler)
    signal.signal(signal.SIGTERM, _terminate)
    try:
        graph = graph_stop(plant, controller, bag, args, domain_id, ecu_cfg)
    except KeyboardInterrupt:
        print(f"motoabs run: interrupted; nodes ended, bag finished in {bag}", file=sys.stderr)
        return 130
    except Terminated:
        print(f"motoabs run: terminated; nodes ended, bag finished in {bag}", file=sys.stderr)
        return 143
    from .bag.run import read_run
    from .nodes import topics as T

    renamed = {  # a remapped topic is recorded under its new name: read it as the one it was
        T.resolve(new, namespace): T.resolve(old, namespace)
        for old, _, new in (r.partition(":=") for r in check_remaps(args.remap))
    }
    recorded = read_run(graph.bag, plant, renamed)
    s = summarise(recorded.run).as_dict()
    misses = int(recorded.plant_report.get("misses", "0"))
    print("\n".join(summary_lines(s, misses)))
    timing = graph.timing()
    print(
        f"  graph speed        {timing.get('realtime_factor', float('nan')):8.1f} x real time "
        f"({timing.get('ticks_per_s', float('nan')):.0f} ticks/s)"
    )
    lag = recorded.stamp_lag_ms
    if args.clock == "realtime" and lag:  # stamps are the node clock when the sample was taken
        print(f"  stamp to bag       {lag['p99_ms']:8.2f} ms p99 ({lag['p50_ms']:.2f} ms p50)")
    out = {
        "surface": sc.surface,
        "road": plant.road.text(),
        "mu_scale": sc.mu_scale,
        "v0_kmh": sc.v0_kmh,
        "lever": sc.lever,
        "controller": controller,
        "clock": args.clock,
        "namespace": namespace,
        "bag": str(graph.bag),
        "misses": misses,
        **s,
        "published": graph.published(),
        "recorded": recorded.counts,
        "timing": graph.timing(),
        "stamp_lag_ms": lag,
    }
    bag.with_name(bag.name + ".json").write_text(json_text(out, indent=1))
    if not args.no_plot:
        from .sim.plots import plot_run

        print(f"  figure {plot_run(recorded.run, bag.with_name(bag.name + '.png'), title)}")
    if args.json:
        print(json_text(out))
    return degraded_status(s)


def cmd_faults(args: argparse.Namespace) -> int:
    """The fault campaign, and the healthy stops that must pass without a false alarm."""
    from .sim.faultcampaign import (
        STOPS,
        false_alarms,
        format_campaign,
        healthy_stops,
        run_campaign,
    )

    check_seeds(args.seeds)
    plant = load_plant_config(args.plant_config)
    ecu = load_ecu_config(args.ecu_config)
    surfaces = (args.surface,) if args.surface else tuple(STOPS)
    for s in surfaces:
        if s not in STOPS:
            raise ConfigError(f"--surface: unknown value {s!r}; accepted: {', '.join(STOPS)}")
    rows = run_campaign(plant, ecu, surfaces)
    stops = [st for st in healthy_stops(args.seeds) if st["surface"] in surfaces]
    tipped: list[dict[str, Any]] = []
    alarms = false_alarms(plant, ecu, stops, tipped)
    lamps = [a for a in alarms if a["lamp_on_s"] is not None or a["failsafe_s"] is not None]
    if args.json:
        print(
            json_text(
                {
                    "rows": rows,
                    "healthy_stops": len(stops),
                    "false_alarms": lamps,
                    "unconfirmed_detections": [a for a in alarms if a not in lamps],
                    "tipped_over": tipped,
                },
                indent=1,
            )
        )
        return 0
    print(format_campaign(rows))
    if stops:
        print(
            f"healthy stops: {len(stops)} ({args.seeds} noise seeds a surface and law, the "
            "paper's rows with every "
            f"law, 10-130 km/h with every lever and law): lamp or fail-safe in {len(lamps)}, "
            f"a single unconfirmed detection in {len(alarms) - len(lamps)}"
        )
        with_abs = [t for t in tipped if t["controller"] not in ("off", "none")]
        print(
            f"over the front wheel (not counted as healthy): {len(tipped)}, "
            f"{len(tipped) - len(with_abs)} without ABS, {len(with_abs)} with"
            + "".join(
                f"; {t['surface']} {t['v0_kmh']:g} km/h {t['lever']} {t['controller']}"
                for t in with_abs
            )
        )
    return 0


def cmd_bag(args: argparse.Namespace) -> int:
    """Bag tools: ``check`` verifies a bag (exit 1, a line per problem), ``recover`` makes the bag
    of
    a killed logger (or a damaged one) readable again."""
    from .bag.reader import recover
    from .bag.run import check_bag

    path = Path(args.path)
    if not path.is_dir():  # bad input: one line, exit 2
        what = (
            "no such folder"
            if not path.exists()
            else "not a folder (pass the bag folder, not a file in it)"
        )
        raise ConfigError(f"bag {args.action} {args.path}: {what}")
    if args.action == "check":
        report, problems, compared = check_bag(args.path)
        for line in problems:
            print(f"{args.path}: {line}", file=sys.stderr)
        if problems:
            return 1
        print(
            f"{args.path}: ok, {report.messages} messages in {report.chunks} chunks, every CRC "
            "and the footer verified, metadata.yaml agrees, "
            + (
                f"every topic holds what {' and '.join(compared)} "
                f"{'says it' if len(compared) == 1 else 'say they'} published"
                if compared
                else "no node's account in the bag to check the topics' counts against"
            )
        )
        return 0
    r = recover(args.path)
    meta = r.metadata
    if not r.rewritten:
        print(
            f"{args.path}: the file was intact; metadata.yaml rebuilt, {meta['message_count']} "
            "messages on "
            f"{len(meta['topics_with_message_count'])} topics"
        )
        return 0
    lost = []
    if r.damaged_chunks:
        lost.append(
            f"{r.damaged_chunks} damaged chunk(s) skipped, at least {r.damaged_messages} messages"
        )
    if r.dropped_bytes:
        lost.append(
            f"a torn tail of {r.dropped_bytes} bytes (at most the last flush interval) could not "
            "be read"
        )
    print(
        f"{args.path}: rewritten with {r.kept} messages on "
        f"{len(meta['topics_with_message_count'])} topics "
        f"from the intact chunks; {'; '.join(lost) or 'nothing lost'}; the original is kept as "
        f"{r.original}"
    )
    return 0


class _Parser(argparse.ArgumentParser):
    """argparse, with a usage error in one line (and exit 2) like every other bad input."""

    def error(self, message: str) -> NoReturn:
        print(f"{self.prog}: error: {message}; see '{self.prog} --help'", file=sys.stderr)
        sys.exit(2)


def _files(given: list[str] | None) -> list[Path] | None:
    """The parameter files a repeated ``--plant-config`` / ``--ecu-config`` named (None: the
    shipped one)."""
    return [Path(f) for f in given] if given else None


def build_parser() -> argparse.ArgumentParser:
    """The ``motoabs`` argument parser."""
    parser = _Parser(prog="motoabs", description=__doc__.splitlines()[0])
    parser.add_argument(
        "--plant-config",
        action="append",
        metavar="FILE",
        help="plant parameter file (default: config/plant.yaml); repeat it to lay further files "
        "over the first, e.g. an identified tyre: --plant-config config/plant.yaml "
        "--plant-config tyre.yaml",
    )
    parser.add_argument(
        "--ecu-config",
        action="append",
        metavar="FILE",
        help="ECU parameter file (default: config/ecu.yaml); repeat it to lay further files "
        "over the first, e.g. other gains: --ecu-config config/ecu.yaml --ecu-config gains.yaml",
    )
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser("simulate", help="one stop in-process")
    _add_scenario(p)
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--plot", metavar="PNG", help="also draw the stop's time history")
    p.set_defaults(func=cmd_simulate)
    p = sub.add_parser(
        "run", help="the main job: one stop through the ROS 2 graph, recorded to a bag"
    )
    _add_scenario(p)
    p.add_argument(
        "--clock",
        choices=("lockstep", "realtime"),
        default="lockstep",
        help="lockstep: simulated time, deterministic, fast (default); "
        "realtime: 100 Hz wall clock",
    )
    p.add_argument("--bag", help="bag folder to write (default: a new folder under bags/)")
    p.add_argument(
        "--domain-id",
        type=int,
        default=None,
        help="ROS_DOMAIN_ID of the graph, 0-232 (default: $ROS_DOMAIN_ID or 0)",
    )
    p.add_argument(
        "--timeout", type=float, default=120.0, help="give up if no stop within this many seconds"
    )
    p.add_argument(
        "--namespace",
        metavar="NS",
        help="run this bike's nodes and topics under NS (as -r __ns:=/NS): several bikes share "
        "a domain, each recorded alone",
    )
    p.add_argument(
        "--remap",
        action="append",
        metavar="FROM:=TO",
        help="remap a topic for every node (repeatable); the bag records the remapped name",
    )
    p.add_argument("--no-plot", action="store_true", help="skip the PNG beside the bag")
    p.add_argument("--json", action="store_true", help="also print the summary as one JSON object")
    p.set_defaults(func=cmd_run)
    p = sub.add_parser("bag", help="bag tools")
    p.add_argument(
        "action",
        choices=("check", "recover"),
        help="check: verify CRCs, footer and metadata (exit 1 on a problem); recover: rewrite an "
        "unfinished or damaged bag from its intact chunks",
    )
    p.add_argument("path", help="bag folder")
    p.set_defaults(func=cmd_bag)
    p = sub.add_parser("paper", help="Tables 3 and 4 of the paper beside ours")
    p.add_argument("--json", action="store_true", help="print a JSON list of rows")
    p.add_argument(
        "--check",
        action="store_true",
        help="exit 1 if a row misses its bound while its paper figures lie within the "
        "tip-over limit",
    )
    p.add_argument(
        "--seeds",
        type=int,
        default=20,
        help="noise seeds each ABS row is the median of (1: the single stop of seed 1; "
        "default 20)",
    )
    p.add_argument(
        "--graph",
        action="store_true",
        help="brake every stop through one ROS graph (lockstep, one bag with all of them) "
        "instead of in-process",
    )
    p.add_argument("--bag", help="with --graph: the bag folder (default: bags/paper-TIME)")
    p.add_argument(
        "--domain-id", type=int, default=None, help="with --graph: ROS_DOMAIN_ID (0-232)"
    )
    p.add_argument(
        "--timeout", type=float, default=120.0, help="with --graph: seconds a stop may take"
    )
    p.set_defaults(func=cmd_paper)
    p = sub.add_parser(
        "faults",
        help="the fault campaign: every sensor x kind injected at 0.3 s, and the "
        "healthy stops that must raise no alarm",
    )
    p.add_argument("--surface", help="one surface only (asphalt: 65 km/h, slippery: 45 km/h)")
    p.add_argument(
        "--seeds",
        type=int,
        default=100,
        help="noise seeds a surface and law in the healthy sweep (1-1000; default 100)",
    )
    p.add_argument("--json", action="store_true", help="print the rows and the sweep as JSON")
    p.set_defaults(func=cmd_faults)
    p = sub.add_parser("plot", help="adhesion curves and one stop's time history (PNG)")
    _add_scenario(p)
    p.add_argument("--out", default="docs", help="output folder (default: docs)")
    p.set_defaults(func=cmd_plot)
    from .cli_campaign import add_campaign_commands
    from .cli_identify import add_identify_commands

    add_identify_commands(sub)
    add_campaign_commands(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``motoabs`` console script."""
    args = build_parser().parse_args(argv)
    try:
        return args.func(args)
    except (ConfigError, IdentifyError) as exc:
        print(f"motoabs: error: {exc}", file=sys.stderr)
        return 2
    except MotoabsError as exc:
        print(f"motoabs: error: {exc}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
