"""Tables 3 and 4 through the ROS graph: `motoabs paper --graph --seeds 1` (one graph, every row's
stop braked in turn through `bike/start`, one bag) beside 14 separate `motoabs run`s of the
same stops (one graph each), measured in one run; then the in-process `motoabs paper --seeds 1`.

Target: the whole table, one stop a row, through the graph in under 10 s on this machine.
Usage: python benchmarks/bench_paper_graph.py [--domain-id N]
"""

from __future__ import annotations

import argparse
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from motoabs_ros.sim.paper import ROWS


def motoabs(*args: str) -> tuple[float, str]:
    """Wall seconds of one motoabs command (which must succeed) and what it printed."""
    t0 = time.perf_counter()
    res = subprocess.run(
        [sys.executable, "-m", "motoabs_ros.cli", *args],
        check=True,
        capture_output=True,
        text=True,
    )
    return time.perf_counter() - t0, res.stdout


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--domain-id", default="97")
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        graph, out = motoabs(
            "paper",
            "--graph",
            "--seeds",
            "1",
            "--bag",
            f"{tmp}/all",
            "--domain-id",
            args.domain_id,
        )
        inside = re.search(r"(\d+) stops in ([0-9.]+) s", out)
        assert inside is not None, out
        print(
            f"paper --graph --seeds 1 : {graph:6.1f} s the command, {float(inside[2]):.1f} s the "
            f"graph (start-up and {inside[1]} stops; target < 10 s)",
            flush=True,
        )
        separate = 0.0
        for i, row in enumerate(ROWS):
            separate += motoabs(
                "run",
                "--surface",
                row.surface,
                "--v0-kmh",
                f"{row.v0_kmh}",
                "--lever",
                row.programme,
                "--controller",
                row.control,
                "--seed",
                "1",
                "--no-plot",
                "--bag",
                str(Path(tmp) / f"row{i}"),
                "--domain-id",
                args.domain_id,
            )[0]
        print(f"14 separate motoabs run : {separate:6.1f} s")
        print(f"separate / one command  : {separate / graph:6.2f}")
    inproc = motoabs("paper", "--seeds", "1")[0]
    print(f"paper --seeds 1 (in-process): {inproc:6.1f} s")


if __name__ == "__main__":
    main()
