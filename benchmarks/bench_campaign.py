"""Campaign throughput: stops per second serially, on a process pool of 2 workers, and on a Dask
LocalCluster of 2 workers, measured in one run on the same stops; then the whole robustness
grid (config/campaigns/robustness.yaml) on the pool.

The three executors must give the same table (checked here cell by cell, as in the tests).
Targets: pool >= 1.8x serial on 2 cores; Dask within 15 % of the pool; the robustness grid
(1080 stops) in under 10 s.
Usage: python benchmarks/bench_campaign.py [--stops N] [--repeat N] [--skip-grid]
"""

from __future__ import annotations

import argparse
import math
import time
from typing import Any

from motoabs_ros.config import config_dir
from motoabs_ros.ecu.ecu import load_ecu_config
from motoabs_ros.model.plant import load_plant_config
from motoabs_ros.sim.campaign import execute, load_campaign


def timed(label: str, fn: Any, n: int) -> tuple[float, list[dict[str, Any]]]:
    t0 = time.perf_counter()
    rows = fn()
    dt = time.perf_counter() - t0
    print(f"{label:<28}: {n:5d} stops in {dt:6.2f} s -> {n / dt:7.1f} stops/s", flush=True)
    return dt, rows


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--stops", type=int, default=240, help="stops of the robustness grid to time")
    ap.add_argument("--skip-grid", action="store_true", help="skip the whole-grid run")
    ap.add_argument("--repeat", type=int, default=3, help="pool and Dask runs, the best kept")
    args = ap.parse_args()
    plant, ecu = load_plant_config(), load_ecu_config()
    camp = load_campaign(config_dir() / "campaigns" / "robustness.yaml", plant, ecu)
    every = camp.stops(plant, ecu)
    # every k-th stop: the same mix of speeds, grips and laws as the whole grid
    step = max(1, len(every) // args.stops)
    stops = every[::step][: args.stops]
    n = len(stops)
    print(f"{n} stops of {camp.name} (every {step}th), {sum(1 for _ in stops)} in each run")
    serial_s, serial = timed("serial", lambda: execute(plant, ecu, stops, 1), n)
    # best of --repeat each (the machine is shared); the pool before the cluster starts (an idle
    # cluster's processes take some of the two cores too)
    pool_s = dask_s = math.inf
    for _ in range(args.repeat):
        dt, pool = timed("process pool, 2 workers", lambda: execute(plant, ecu, stops, 2), n)
        pool_s = min(pool_s, dt)
    import dask
    from distributed import Client, LocalCluster

    # Dask's statistical profiler samples each worker's stack every 10 ms, a cost beside
    # compute-bound stops of a few ms; a campaign cluster is better off without it (README)
    with (
        dask.config.set({"distributed.worker.profile.enabled": False}),
        LocalCluster(
            n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
        ) as c,
        Client(c) as client,
    ):
        execute(plant, ecu, stops[:4], client=client)  # workers import the package once
        for _ in range(args.repeat):
            dt, dask = timed(
                "dask LocalCluster, 2 workers",
                lambda: execute(plant, ecu, stops, client=client),
                n,
            )
            dask_s = min(dask_s, dt)
    print(f"best of {args.repeat}: pool {pool_s:.2f} s, dask {dask_s:.2f} s")
    same = repr(serial) == repr(pool) == repr(dask)  # repr: NaN (no ABS phase) equals itself
    print(f"tables identical (serial, pool, dask): {same}")
    print(f"pool / serial speed-up : {serial_s / pool_s:5.2f}  (target >= 1.8)")
    print(f"dask / pool time       : {dask_s / pool_s:5.2f}  (target <= 1.15)")
    if not args.skip_grid:
        grid_s, rows = timed(
            "whole robustness grid, pool 2", lambda: execute(plant, ecu, every, 2), len(every)
        )
        sim_s = sum((r["time_s"] or r["tip_over_s"] or 0.0) for r in rows)
        print(
            f"robustness grid        : {grid_s:5.1f} s for {len(rows)} stops, {sim_s:.0f} s "
            f"simulated (target < 10 s)"
        )


if __name__ == "__main__":
    main()
