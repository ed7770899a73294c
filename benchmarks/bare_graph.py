"""The graph's message pattern with nothing else: the transport's ceiling for the benchmarks.

Three processes publish exactly the topics, types and QoS of the real graph per tick, with
no physics, no control law and no MCAP writing: ``plant`` (``/clock``, four sensor topics,
ground truth; waits for the command), ``ecu`` (gathers the four samples by stamp, answers
with command and estimate) and ``logger`` (subscribes every topic raw and only counts; it
publishes the same progress the plant paces on). Run by ``bench_graph.py``::

    python benchmarks/bare_graph.py plant --clock lockstep --ticks 2000 [--no-logger]
"""

from __future__ import annotations

import argparse
import json
import signal
import struct
import sys
import time
from collections import Counter

import numpy as np
import rclpy
import rclpy.signals
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from nav_msgs.msg import Odometry
from rclpy.clock import Clock, ClockType
from rclpy.executors import SingleThreadedExecutor
from rosgraph_msgs.msg import Clock as ClockMsg
from sensor_msgs.msg import FluidPressure, Imu, JointState
from std_msgs.msg import Header, String

from motoabs_ros.nodes import topics as T
from motoabs_ros.nodes.convert import NS, stamp_ns, time_msg

TICK_NS = 10_000_000
WINDOW = 50
EVERY = 5


def plant(args: argparse.Namespace) -> dict:
    """Publish a tick, wait for its command; lockstep as fast as possible or realtime at 100 Hz."""
    node = make_node("bare_plant", args)
    ex = make_executor(args.executor)
    ex.add_node(node)
    pubs = {
        t.name: node.create_publisher(typ, t.name, T.qos(t))
        for t, typ in (
            (T.CLOCK, ClockMsg),
            (T.WHEEL_SPEEDS, JointState),
            (T.IMU, Imu),
            (T.MASTER_PRESSURE, FluidPressure),
            (T.CALIPER_PRESSURE, FluidPressure),
            (T.GROUND_TRUTH, Odometry),
            (T.DIAGNOSTICS, DiagnosticArray),
            (T.RUN_STATE, Header),  # the plant's stop, published once at the end like the plant
        )
    }
    got: dict[int, float] = {}
    sent: dict[int, float] = {}
    latency: list[float] = []
    progress = [None]

    def on_command(m: JointState) -> None:
        k = stamp_ns(m.header.stamp) // TICK_NS
        if k in sent:
            latency.append(time.perf_counter() - sent.pop(k))
        got[k] = m.effort[0]

    def on_progress(m: Header) -> None:
        progress[0] = -1 if m.frame_id == "ready" else stamp_ns(m.stamp) // TICK_NS

    node.create_subscription(JointState, T.MOTOR_COMMAND.name, on_command, T.qos(T.MOTOR_COMMAND))
    node.create_subscription(Header, T.LOGGER_PROGRESS.name, on_progress, T.qos(T.LOGGER_PROGRESS))
    need = 1 if args.no_logger else 2
    deadline = time.monotonic() + 30
    while not (
        pubs[T.WHEEL_SPEEDS.name].get_subscription_count() >= need
        and (args.no_logger or progress[0] is not None)
    ):
        if time.monotonic() > deadline:
            raise SystemExit("bare plant: the ecu/logger did not come up")
        ex.spin_once(timeout_sec=0.05)

    # messages made once and refilled, as the graph's nodes do: the ceiling is the transport's
    js = JointState(name=["front_wheel", "rear_wheel"], velocity=[1.0, 1.0])
    imu = Imu()
    p1, p2 = FluidPressure(fluid_pressure=1.0), FluidPressure(fluid_pressure=2.0)
    odo = Odometry()
    clock_msg = ClockMsg()
    diag_msg = DiagnosticArray(
        status=[
            DiagnosticStatus(
                name="bare",
                values=[
                    KeyValue(key=k, value="0.0")
                    for k in ("tick", "speed_mps", "distance_m", "lifted", "misses", "stopped")
                ],
            )
        ]
    )

    def publish(k: int) -> None:
        stamp = time_msg(k * TICK_NS)
        if args.clock == "lockstep":
            clock_msg.clock = stamp
            pubs[T.CLOCK.name].publish(clock_msg)
        js.header.stamp = imu.header.stamp = p1.header.stamp = p2.header.stamp = (
            odo.header.stamp
        ) = stamp
        sent[k] = time.perf_counter()
        for name, m in (
            (T.WHEEL_SPEEDS.name, js),
            (T.IMU.name, imu),
            (T.MASTER_PRESSURE.name, p1),
            (T.CALIPER_PRESSURE.name, p2),
            (T.GROUND_TRUTH.name, odo),
        ):
            pubs[name].publish(m)
        diag_msg.header.stamp = stamp  # the bike's status every tick, as the plant node's
        pubs[T.DIAGNOSTICS.name].publish(diag_msg)

    def spin_until(cond, timeout_s: float) -> bool:
        end = time.monotonic() + timeout_s
        while not cond():
            if time.monotonic() > end:
                return False
            ex.spin_once(timeout_sec=0.05)
        return True

    misses = 0
    ticks_wall: list[float] = []
    if args.clock == "lockstep":
        t0 = time.perf_counter()
        for k in range(args.ticks):
            if not args.no_logger:
                spin_until(lambda k=k: progress[0] is not None and k - progress[0] <= WINDOW, 1.0)
            publish(k)
            if not spin_until(lambda k=k: k in got, 1.0):
                misses += 1
            got.pop(k, None)
        wall = time.perf_counter() - t0
    else:
        publish(0)
        spin_until(lambda: 0 in got, 10.0)
        state = {"k": 0}

        def tick() -> None:
            ticks_wall.append(time.perf_counter())
            k = state["k"]
            if k not in got:
                nonlocal misses
                misses += 1
            got.pop(k, None)
            state["k"] = k + 1
            publish(k + 1)

        timer = node.create_timer(
            TICK_NS / NS, tick, clock=Clock(clock_type=ClockType.STEADY_TIME)
        )
        t0 = time.perf_counter()
        while state["k"] < args.ticks:
            ex.spin_once(timeout_sec=0.1)
        timer.cancel()
        wall = time.perf_counter() - t0
    pubs[T.RUN_STATE.name].publish(Header(frame_id="stopped"))
    lat = np.array(latency) * 1e3
    jit = (
        np.abs(np.diff(ticks_wall) - TICK_NS / NS) * 1e3
        if len(ticks_wall) > 1
        else np.array([np.nan])
    )
    return {
        "ticks": args.ticks,
        "wall_s": wall,
        "ticks_per_s": args.ticks / wall,
        "misses": misses,
        "latency_p50_ms": float(np.percentile(lat, 50)),
        "latency_p99_ms": float(np.percentile(lat, 99)),
        "latency_max_ms": float(lat.max()),
        "jitter_p50_ms": float(np.percentile(jit, 50)),
        "jitter_p99_ms": float(np.percentile(jit, 99)),
        "jitter_max_ms": float(np.max(jit)),
    }


def ecu(args: argparse.Namespace) -> dict:
    """Answer every complete tick with a command and an estimate."""
    node = make_node("bare_ecu", args)
    cmd = node.create_publisher(JointState, T.MOTOR_COMMAND.name, T.qos(T.MOTOR_COMMAND))
    est = node.create_publisher(JointState, T.ESTIMATE.name, T.qos(T.ESTIMATE))
    ctl = node.create_publisher(String, T.CONTROLLER.name, T.qos(T.CONTROLLER))
    diag = node.create_publisher(DiagnosticArray, T.DIAGNOSTICS.name, T.qos(T.DIAGNOSTICS))
    ctl.publish(String(data="bare"))
    pending: dict[int, int] = {}
    answered = [0]
    c = JointState(name=["modulator_motor"], effort=[0.0])
    e = JointState(name=["a", "b", "c", "d"], position=[0.0, 0.0, 0.0, 0.0])
    d = DiagnosticArray()

    def on_part(m) -> None:
        k = stamp_ns(m.header.stamp)
        pending[k] = pending.get(k, 0) + 1
        if pending[k] < 4:
            return
        del pending[k]
        c.header.stamp = e.header.stamp = m.header.stamp
        cmd.publish(c)
        est.publish(e)
        if answered[0] % 100 == 0:
            d.header.stamp = m.header.stamp
            diag.publish(d)
        answered[0] += 1

    for t, typ in zip(T.SENSOR_TOPICS, (JointState, Imu, FluidPressure, FluidPressure)):
        node.create_subscription(typ, t.name, on_part, T.qos(t))
    spin_forever(node, args.executor)
    return {"answered": answered[0]}


def logger(args: argparse.Namespace) -> dict:
    """Subscribe every recorded topic raw and count; publish progress like the real logger."""
    node = make_node("bare_logger", args)
    counts: Counter[str] = Counter()
    prog = node.create_publisher(Header, T.LOGGER_PROGRESS.name, T.qos(T.LOGGER_PROGRESS))
    stamp = struct.Struct("<iI")

    def on_raw(name: str, data: bytes) -> None:
        counts[name] += 1
        if name == T.MOTOR_COMMAND.name and counts[name] % EVERY == 0:
            sec, nsec = stamp.unpack_from(data, 4)
            h = Header(frame_id="written")
            h.stamp.sec, h.stamp.nanosec = sec, nsec
            prog.publish(h)

    for t in T.RECORDED:
        node.create_subscription(
            T.message_class(t.msgtype),
            t.name,
            lambda d, n=t.name: on_raw(n, d),
            T.qos(t),
            raw=True,
        )
    ready = [False]

    def check() -> None:
        if not ready[0] and all(node.count_publishers(t.name) >= t.publishers for t in T.RECORDED):
            ready[0] = True
            prog.publish(Header(frame_id="ready"))

    node.create_timer(0.05, check, clock=Clock(clock_type=ClockType.STEADY_TIME))
    spin_forever(node, args.executor)
    return dict(counts)


def make_node(name: str, args: argparse.Namespace):
    """A plain node; with ``--sim-time`` it follows /clock like the graph's nodes
    (use_sim_time)."""
    from rclpy.parameter import Parameter

    return rclpy.create_node(
        name, parameter_overrides=[Parameter("use_sim_time", value=args.sim_time)]
    )


def make_executor(kind: str):
    """rclpy's SingleThreadedExecutor or the (experimental, C++) EventsExecutor."""
    if kind == "events":
        from rclpy.experimental import EventsExecutor

        return EventsExecutor()
    return SingleThreadedExecutor()


def spin_forever(node, kind: str) -> None:
    """Spin until SIGINT/SIGTERM (then take what is queued for a moment)."""
    stop = [False]
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, lambda *_: stop.__setitem__(0, True))
    ex = make_executor(kind)
    ex.add_node(node)
    while not stop[0]:
        ex.spin_once(timeout_sec=0.1)
    end = time.monotonic() + 0.5
    while time.monotonic() < end:
        ex.spin_once(timeout_sec=0.05)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("role", choices=("plant", "ecu", "logger"))
    parser.add_argument("--clock", choices=("lockstep", "realtime"), default="lockstep")
    parser.add_argument("--ticks", type=int, default=2000)
    parser.add_argument("--no-logger", action="store_true")
    parser.add_argument("--executor", choices=("single", "events"), default="single")
    parser.add_argument(
        "--sim-time", action="store_true", help="use_sim_time on the node (lockstep graph)"
    )
    args = parser.parse_args()
    rclpy.init(signal_handler_options=rclpy.signals.SignalHandlerOptions.NO)
    import gc

    gc.freeze()
    out = {"plant": plant, "ecu": ecu, "logger": logger}[args.role](args)
    print(json.dumps(out), flush=True)
    rclpy.try_shutdown()


if __name__ == "__main__":
    sys.exit(main())
