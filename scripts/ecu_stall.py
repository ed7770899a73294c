"""Stall the ECU process in a realtime run (SIGSTOP, then SIGCONT) and print what the stop became.

Starts ``motoabs run --clock realtime``, waits for the plant's "graph connected" line, lets
the stop run ``--at-s``, stops the ECU process for ``--stall-s`` and lets it go on; prints
the run's summary and, beside it, the in-process stop without ABS from the same start.
Usage: python scripts/ecu_stall.py [--at-s 0.3] [--stall-s 0.5] [--v0-kmh 65] [--plant-config F]
       [--domain-id N] [--bag DIR]
"""

from __future__ import annotations

import argparse
import json
import os
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument(
        "--at-s", type=float, default=0.3, help="wall time into the stop when the ECU is stopped"
    )
    ap.add_argument("--stall-s", type=float, default=0.5, help="how long it stays stopped")
    ap.add_argument("--v0-kmh", type=float, default=65.0)
    ap.add_argument(
        "--plant-config", help="plant parameter file (e.g. one with driver.watchdog_home_s: 0.0)"
    )
    ap.add_argument("--domain-id", type=int, default=90)
    ap.add_argument("--bag", help="bag folder (default: a new temporary folder)")
    args = ap.parse_args()
    bag = Path(args.bag) if args.bag else Path(tempfile.mkdtemp(prefix="motoabs-stall-")) / "bag"
    cmd = [sys.executable, "-m", "motoabs_ros.cli"]
    if args.plant_config:
        cmd += ["--plant-config", args.plant_config]
    proc = subprocess.Popen(
        [
            *cmd,
            "run",
            "--bag",
            str(bag),
            "--domain-id",
            str(args.domain_id),
            "--clock",
            "realtime",
            "--v0-kmh",
            str(args.v0_kmh),
            "--json",
            "--no-plot",
        ],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    log = bag.with_name(bag.name + ".logs") / "plant_node.log"
    deadline = time.monotonic() + 60
    while not (log.exists() and "graph connected" in log.read_text()):
        if time.monotonic() > deadline or proc.poll() is not None:
            print(
                f"ecu_stall: the run did not start: {proc.communicate()[1].strip()}",
                file=sys.stderr,
            )
            return 1
        time.sleep(0.002)
    from motoabs_ros.launcher import node_pids

    pids = node_pids("ecu_node", args.domain_id)
    if len(pids) != 1:
        print(
            f"ecu_stall: expected one ecu_node on domain {args.domain_id}, found {pids}",
            file=sys.stderr,
        )
        proc.send_signal(signal.SIGINT)
        proc.communicate()
        return 1
    time.sleep(args.at_s)
    os.kill(pids[0], signal.SIGSTOP)
    time.sleep(args.stall_s)
    os.kill(pids[0], signal.SIGCONT)
    out, err = proc.communicate(timeout=300)
    lines = out.strip().splitlines()
    start = next((i for i, ln in enumerate(lines) if ln.startswith("{")), None)  # --json summary
    if start is None:
        print(f"ecu_stall: the run printed no summary (exit {proc.returncode}): {err.strip()}")
        return 1
    print("\n".join(lines[:start]))
    print(
        f"  exit status        {proc.returncode:8d}"
        + ("  (3: degraded)" if proc.returncode == 3 else "")
    )
    summary = json.loads("\n".join(lines[start:]))
    from motoabs_ros.ecu.ecu import load_ecu_config
    from motoabs_ros.model.plant import load_plant_config
    from motoabs_ros.sim.closedloop import run_stop
    from motoabs_ros.sim.metrics import summarise

    plant = load_plant_config(args.plant_config).with_scenario(v0_kmh=args.v0_kmh)
    no_abs = summarise(run_stop(plant, load_ecu_config().make("off")))
    codes = [d["code"] for d in summary["detections"] if d["confirmed_s"] is not None]
    print(f"  confirmed codes    {', '.join(codes) or '-'}")
    if no_abs.distance_m is None or summary["distance_m"] is None:
        print(f"  no-ABS stop        {no_abs.outcome}; this stop {summary['outcome']}")
    else:
        print(
            f"  no-ABS stop        {no_abs.distance_m:8.3f} m from the same start (in-process): "
            "this stop is "
            f"{100 * (summary['distance_m'] / no_abs.distance_m - 1):+.1f} %"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
