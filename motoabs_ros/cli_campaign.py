"""``motoabs campaign``: every stop of a campaign file, on all cores or a Dask cluster."""

from __future__ import annotations

import argparse
import dataclasses
import sys
import time
from pathlib import Path
from typing import Any

from .errors import ConfigError
from .output import json_text

#: Where a campaign writes when no --out is given (under the working directory; git-ignored).
DEFAULT_ROOT = Path("campaigns")


def _out_folder(value: str | None, name: str) -> Path:
    from .cli import _writable_folder

    if value is not None:
        path = Path(value)
        if path.is_dir() and any(path.iterdir()):
            raise ConfigError(f"--out: folder {value!r} exists and is not empty; pick a new one")
        return _writable_folder("--out", value)
    stamp = time.strftime("%Y%m%d_%H%M%S")
    path, n = DEFAULT_ROOT / f"{name}_{stamp}", 1
    while path.exists():
        path, n = DEFAULT_ROOT / f"{name}_{stamp}_{n}", n + 1
    return _writable_folder("--out", str(path))


def cmd_campaign(args: argparse.Namespace) -> int:
    """Run a campaign file; write the table, the summary and the figures; print the summary."""
    from .ecu.ecu import load_ecu_config
    from .model.plant import load_plant_config
    from .sim import campaign_report as report
    from .sim.campaign import (
        MAX_STOPS,
        connect,
        default_workers,
        execute,
        load_campaign,
        parse_bins,
    )

    if args.workers is not None and args.scheduler is not None:
        raise ConfigError(
            "--workers and --scheduler: the cluster's workers run the stops; give one of them"
        )
    if args.workers is not None and not 1 <= args.workers <= 512:
        raise ConfigError(f"--workers: {args.workers} is out of range; give 1 to 512")
    plant = load_plant_config(args.plant_config)
    ecu = load_ecu_config(args.ecu_config)
    camp = load_campaign(args.file, plant, ecu)
    if args.bins is not None:
        camp = dataclasses.replace(camp, bins=parse_bins(args.bins))
    if camp.size > MAX_STOPS and not args.yes:
        raise ConfigError(
            f"{args.file}: {camp.size} stops is more than {MAX_STOPS}; pass --yes to run them "
            "all, or shrink the grid or repeat"
        )
    existed = args.out is not None and Path(args.out).exists()
    out = _out_folder(args.out, camp.name)
    try:
        client = connect(args.scheduler) if args.scheduler is not None else None
    except ConfigError:  # refused before anything ran: leave no folder of ours behind
        if not existed:
            out.rmdir()
        raise
    workers = args.workers if args.workers is not None else default_workers()
    stops = camp.stops(plant, ecu)
    bar: Any = None
    if sys.stderr.isatty() and not args.json:
        from tqdm import tqdm

        bar = tqdm(total=len(stops), unit="stop", file=sys.stderr, desc=camp.name)
    started = time.perf_counter()
    try:
        rows = execute(plant, ecu, stops, workers, client, bar.update if bar else None)
    finally:
        if bar is not None:
            bar.close()
        if client is not None:
            client.close()
    wall_s = time.perf_counter() - started
    report.write_table(rows, out / "stops.csv")
    s = report.summary(camp, rows)
    s["run"] = {
        "out": str(out),
        "executor": "dask" if client is not None else "pool" if workers > 1 else "serial",
        "workers": None if client is not None else workers,
        "scheduler": args.scheduler,
        "wall_s": wall_s,
        "stops_per_s": len(rows) / wall_s if wall_s > 0 else None,
    }
    (out / "campaign.yaml").write_text(Path(args.file).read_text(encoding="utf-8"))
    width = camp.bin_width_m if args.bins is None else None  # --bins overrides the file's
    figures = [
        report.plot_histograms(rows, camp.bins, out / "histogram_distance.png", camp.name, width)
    ]
    for fig in ("distance_m", "slip_in_band_share"):
        path = report.plot_heatmaps(camp, rows, fig, out / f"heatmap_{fig}.png")
        if path is not None:
            figures.append(path)
    s["run"]["figures"] = [str(p) for p in figures]
    (out / "summary.json").write_text(json_text(s, indent=1))
    if args.json:
        print(json_text(s))
    else:
        print(
            f"motoabs campaign {camp.name}: {len(rows)} stops in {wall_s:.1f} s "
            f"({s['run']['executor']}), {s['failed']} failed, {s['tipped_over']} tipped over"
        )
        print("\n".join(report.summary_lines(s)))
        written = f"table {out / 'stops.csv'}, summary {out / 'summary.json'}"
        print(f"  {written}, {len(figures)} figure(s)")
    if s["failed"]:
        print(
            f"motoabs campaign: {s['failed']} of {len(rows)} stops failed (their rows hold the "
            f"error), e.g. {s['errors'][0]}",
            file=sys.stderr,
        )
        return 1
    return 0


def add_campaign_commands(sub: Any) -> None:
    """The ``campaign`` subcommand."""
    p = sub.add_parser(
        "campaign",
        help="many stops from one campaign file (grid, random, repeat) on all cores or a Dask "
        "cluster: a table, a summary and figures",
    )
    p.add_argument("file", help="campaign file (YAML; config/campaigns/ has examples)")
    p.add_argument(
        "--workers",
        type=int,
        help="processes to run the stops on (default: every core; 1: serial)",
    )
    p.add_argument(
        "--scheduler",
        metavar="ADDR",
        help="run on the Dask cluster of this scheduler (tcp://HOST:8786) instead",
    )
    p.add_argument(
        "--out",
        help="folder to write stops.csv, summary.json and the figures (default: "
        "campaigns/NAME_TIME)",
    )
    p.add_argument(
        "--bins",
        help="histogram bins: a count or comma-separated edges in m (default: the file's)",
    )
    p.add_argument(
        "--yes", action="store_true", help="run a campaign larger than the maximum without asking"
    )
    p.add_argument("--json", action="store_true", help="print the summary as one JSON object")
    p.set_defaults(func=cmd_campaign)
