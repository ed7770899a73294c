"""Speed of the ROS 2 graph beside the bare message pattern, measured in one run.

Prints figures and ratios (no pass/fail: these machines are shared and noisy):

1. lockstep: ticks per second through the full graph with the logger recording, and the
   real-time factor, next to ``bare_graph.py`` (same topics, types and QoS per tick, no
   physics, no MCAP) with and without its logger;
   (the bare nodes follow /clock in lockstep too, as use_sim_time makes the graph's do);
2. realtime at 100 Hz: tick jitter, sample-to-command latency (p50/p99/max) and misses,
   full graph beside the bare pattern;
3. logger: the message rate it records without loss.

    python benchmarks/bench_graph.py            # about 6 minutes
    python benchmarks/bench_graph.py --quick    # shorter runs, about 2 minutes
"""

from __future__ import annotations

import argparse
import json
import os
import signal
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
REPO = HERE.parent
sys.path.insert(0, str(REPO))

from motoabs_ros.bag.reader import read_metadata  # noqa: E402
from motoabs_ros.config import field_specs
from motoabs_ros.launcher import run_graph  # noqa: E402
from motoabs_ros.model.hydraulics import LeverProgramme
from motoabs_ros.nodes.common import EXECUTOR_ENV  # noqa: E402

#: A lever that never squeezes: the bike coasts, so a run lasts exactly as long as asked.
COAST = {
    **{f"lever.coast.{name}": 0.0 for name, _, _ in field_specs(LeverProgramme)},
    "scenario.lever": "coast",
}
DOMAIN = 90 + os.getpid() % 10


def graph(seconds: float, clock: str, tmp: Path, name: str, executor: str = "events") -> dict:
    """The full graph coasting for ``seconds`` of simulated time; the plant's timing figures."""
    os.environ[EXECUTOR_ENV] = executor  # the node processes inherit it
    g = run_graph(
        plant_overrides={**COAST, "run.max_duration_s": seconds},
        ecu_overrides={},
        clock=clock,
        bag=tmp / name,
        domain_id=DOMAIN,
        timeout_s=seconds * 3 + 60,
    )
    t = g.timing()
    meta = read_metadata(g.bag)
    published = sum(sum(c.values()) for n, c in g.published().items() if n != "logger_node")
    t["recorded"], t["published"] = meta["message_count"], published
    return t


def bare(ticks: int, clock: str, with_logger: bool, executor: str = "events") -> dict:
    """The bare pattern: three processes, the same messages, nothing else."""
    env = dict(os.environ, ROS_DOMAIN_ID=str(DOMAIN))
    script = [sys.executable, str(HERE / "bare_graph.py")]
    ex = ["--executor", executor] + (["--sim-time"] if clock == "lockstep" else [])
    helpers = [subprocess.Popen(script + ["ecu"] + ex, env=env, stdout=subprocess.PIPE, text=True)]
    if with_logger:
        helpers.append(
            subprocess.Popen(script + ["logger"] + ex, env=env, stdout=subprocess.PIPE, text=True)
        )
    args = ["plant", "--clock", clock, "--ticks", str(ticks), *ex] + (
        [] if with_logger else ["--no-logger"]
    )
    res = subprocess.run(
        script + args, env=env, capture_output=True, text=True, timeout=ticks / 50 + 120
    )
    for h in helpers:
        h.send_signal(signal.SIGINT)
    outs = [json.loads(h.communicate(timeout=30)[0].strip().splitlines()[-1]) for h in helpers]
    if res.returncode != 0:
        raise SystemExit(f"bare pattern failed: {res.stderr.strip().splitlines()[-1:]}")
    out = json.loads(res.stdout.strip().splitlines()[-1])
    if with_logger:
        out["logged"] = sum(outs[1].values())
    return out


def logger_rate(rate_hz: float, seconds: float, tmp: Path) -> tuple[int, int]:
    """Blast JointState at ``rate_hz`` into a logger_node; (published, recorded)."""
    env = dict(os.environ, ROS_DOMAIN_ID=str(DOMAIN))
    bag = tmp / f"blast_{int(rate_hz)}"
    log = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "motoabs_ros.nodes.logger_node",
            "--ros-args",
            "-p",
            f"bag_path:={bag}",
            "-p",
            "topics:=['/bike/wheel_speeds']",
        ],
        env=env,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    code = f"""
import time, rclpy
from sensor_msgs.msg import JointState
from motoabs_ros.nodes import topics as T
rclpy.init()
n = rclpy.create_node('blaster')
p = n.create_publisher(JointState, T.WHEEL_SPEEDS.name, T.qos(T.WHEEL_SPEEDS))
while p.get_subscription_count() < 1:
    rclpy.spin_once(n, timeout_sec=0.05)
time.sleep(0.5)
m = JointState(name=['front_wheel', 'rear_wheel'], velocity=[1.0, 2.0])
period, t0, k = 1.0 / {rate_hz}, time.perf_counter(), 0
while k < {int(rate_hz * seconds)}:
    if time.perf_counter() - t0 >= k * period:
        m.header.stamp.sec, m.header.stamp.nanosec = k // 1000, (k % 1000) * 1000000
        p.publish(m)
        k += 1
print(k, time.perf_counter() - t0)
time.sleep(1.0)
"""
    res = subprocess.run(
        [sys.executable, "-c", code],
        env=env,
        capture_output=True,
        text=True,
        timeout=seconds * 5 + 60,
    )
    log.send_signal(signal.SIGINT)
    log.wait(timeout=60)
    sent = int(res.stdout.split()[0]) if res.stdout else 0
    return sent, read_metadata(bag)["message_count"]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="shorter runs")
    args = parser.parse_args()
    lock_s = 10.0 if args.quick else 20.0
    rt_s = 10.0 if args.quick else 60.0
    with tempfile.TemporaryDirectory() as tmpdir:
        tmp = Path(tmpdir)
        print(
            f"1. lockstep, {lock_s:.0f} s simulated ({int(lock_s * 100)} ticks), median of 3 runs "
            "each"
        )
        ticks = int(lock_s * 100)
        for executor in ("single", "events"):
            runs = [
                graph(lock_s, "lockstep", tmp, f"lock_{executor}{i}", executor) for i in range(3)
            ]
            full = statistics.median(r["ticks_per_s"] for r in runs)
            with_log = statistics.median(
                bare(ticks, "lockstep", True, executor)["ticks_per_s"] for _ in range(3)
            )
            no_log = statistics.median(
                bare(ticks, "lockstep", False, executor)["ticks_per_s"] for _ in range(3)
            )
            lost = sum(r["published"] - r["recorded"] for r in runs)
            print(f"   {executor} executor")
            print(
                f"     full graph, recording     {full:7.0f} ticks/s  {full / 100:5.1f}x real "
                "time   "
                f"messages lost {lost}"
            )
            print(
                f"     bare pattern, with logger {with_log:7.0f} ticks/s  {with_log / 100:5.1f}x "
                "real time"
            )
            print(
                f"     bare pattern, no logger   {no_log:7.0f} ticks/s  {no_log / 100:5.1f}x real "
                "time"
            )
            print(f"     full / bare with logger   {full / with_log:7.2f}")
        os.environ[EXECUTOR_ENV] = "events"

        print(f"2. realtime, 100 Hz, {rt_s:.0f} s")
        g = graph(rt_s, "realtime", tmp, "rt")
        b = bare(int(rt_s * 100), "realtime", True)
        for label, r in (("full graph  ", g), ("bare pattern", b)):
            print(
                f"   {label}  latency p50 {r['latency_p50_ms']:5.2f} p99 "
                f"{r['latency_p99_ms']:5.2f} "
                f"max {r['latency_max_ms']:6.2f} ms   jitter p50 {r['jitter_p50_ms']:5.2f} "
                f"p99 {r['jitter_p99_ms']:5.2f} max {r['jitter_max_ms']:6.2f} ms"
            )
        print(f"   full graph misses {graph_misses(tmp / 'rt')}, bare misses {b['misses']}")
        print(f"   latency p99 full / bare   {g['latency_p99_ms'] / b['latency_p99_ms']:7.2f}")

        print("3. logger alone, JointState for 3 s")
        for rate in (5000, 10000, 20000, 40000):
            sent, got = logger_rate(rate, 3.0, tmp)
            print(
                f"   {rate:6d} msg/s offered: {sent} published, {got} recorded, lost {sent - got}"
            )


def graph_misses(bag: Path) -> int:
    """Misses the plant reported for the run in ``bag``."""
    log = (bag.with_name(bag.name + ".logs") / "plant_node.log").read_text()
    return sum("no command for tick" in ln for ln in log.splitlines())


if __name__ == "__main__":
    main()
