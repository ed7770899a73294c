"""``ecu_node``: the ABS ECU. Gathers each tick's sensor messages by stamp, answers with a command.

It never reads ground truth. ``controller`` and every gain can be changed while it runs
(``ros2 param set /ecu_node controller p1r4``): the next sample is answered by the new law.

A tick is answered when all its messages are in, or, by a timeout, with what has come: a
sensor that stops sending is a fault the ECU's monitor detects, not a reason to fall
silent. While the bike moves the ECU answers every tick, also one whose messages all
failed to come, and publishes its diagnostics (lamp, fault memory) with every answer. In
realtime it also watches its own loop: a gap of ``node.overrun_s`` means the ECU itself
stalled (``ECU_OVERRUN``: fail-safe, lamp).
"""

from __future__ import annotations

import functools
import sys
import time
from collections import Counter
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from sensor_msgs.msg import FluidPressure, Imu, JointState
from std_msgs.msg import Header, String

from ..config import Layout, build, config_dir, load_param_file
from ..ecu.ecu import ECU_FILE_LAYOUT, ECU_NODE, EcuConfig, EcuNodeParams, ecu_config_from_params
from ..signals import EcuOutput
from . import topics as T
from .common import CountingPublisher, main_for, make_executor, publish_summary, spin_while_up
from .convert import NS, OutputEncoder, StatusEncoder, sample_from_msgs, stamp_ns, time_msg
from .params import NODE_OPTIONS, NodeParams
from .stamps import AwakeClock

STATUS_NAME = T.ECU_STATUS
#: Incomplete ticks older than this many newer ones are dropped (a sensor message lost).
PENDING_LIMIT = 100
#: Which monitored signals each sensor topic carries (slot order: wheels, imu, master, caliper).
SLOT_SIGNALS = (
    ("front_wheel", "rear_wheel"),
    ("accel",),
    ("master_pressure",),
    ("caliper_pressure",),
)


LAYOUT: Layout = ECU_FILE_LAYOUT


@dataclass(frozen=True)
class NodeConfig:
    """Everything the ECU node reads from its parameters."""

    ecu: EcuConfig
    node: EcuNodeParams


def build_config(flat: dict) -> NodeConfig:
    """Check the ECU node's parameters as a whole."""
    return NodeConfig(ecu_config_from_params(flat), build(EcuNodeParams, flat, "node."))


class EcuNode(Node):
    """Wraps one :class:`~motoabs_ros.ecu.ecu.Ecu`."""

    def __init__(self) -> None:
        super().__init__(ECU_NODE, **NODE_OPTIONS)
        self.published: Counter[str] = Counter()
        self.params = NodeParams(
            self,
            LAYOUT,
            load_param_file(config_dir() / "ecu.yaml", ECU_NODE),
            build_config,
            self._apply,
        )
        cfg = self.params.config
        self.ecu = cfg.ecu.make()
        self.node_params = cfg.node
        self.lockstep = bool(self.get_parameter("use_sim_time").value)
        # the wall time of the timeouts: in lockstep only while this node ran (a frozen host is
        # not a lost message); in realtime the plain clock, whose stalls are overruns
        self.wall: Callable[[], float] = AwakeClock() if self.lockstep else time.monotonic
        self.pub_command = CountingPublisher(self, JointState, T.MOTOR_COMMAND, self.published)
        self.pub_estimate = CountingPublisher(self, JointState, T.ESTIMATE, self.published)
        self.pub_controller = CountingPublisher(self, String, T.CONTROLLER, self.published)
        self.pub_diag = CountingPublisher(self, DiagnosticArray, T.DIAGNOSTICS, self.published)
        self.pending: dict[int, list[Any]] = {}
        self.first_seen: dict[int, float] = {}
        self.encoder = OutputEncoder()
        self.answered = 0
        self.incomplete = 0  # ticks answered by the timeout, with messages missing
        self.late = 0  # messages of ticks already answered
        # the monitors whose lamp and fail-safe the console has been told of (one ECU a stop)
        self.said_lamp: object | None = None
        self.said_failsafe: object | None = None
        self.own_count_ticks = 0  # ticks answered from the ECU's own count, no message come
        self.last_answered: int | None = None  # stamp, ns
        # the newest tick answered with a sample's stamp, ns: stamps strictly increase and all
        # of a tick's messages share one, so any message stamped at or before it is late
        self.last_sample: int | None = None
        # ticks answered from the ECU's own count since that sample, whose sample has not come
        self.unmatched: list[int] = []
        self.run_start: int | None = None  # stamp of the stop's first sample, ns
        self.run_ticks = 0  # ticks answered since
        self.last_answer_wall = self.wall()
        self.last_output: EcuOutput | None = None
        self.status_encoder = StatusEncoder(STATUS_NAME, "motoabs_ecu")
        self._last_watch: float | None = None
        self.tick_ns = int(round(cfg.node.tick_s * NS))
        slots = {
            T.WHEEL_SPEEDS.ros_name: 0,
            T.IMU.ros_name: 1,
            T.MASTER_PRESSURE.ros_name: 2,
            T.CALIPER_PRESSURE.ros_name: 3,
        }
        for topic, typ in zip(T.SENSOR_TOPICS, (JointState, Imu, FluidPressure, FluidPressure)):
            self.create_subscription(
                typ,
                topic.ros_name,
                functools.partial(self._on_part, slots[topic.ros_name]),
                T.qos(topic),
            )
        self.pub_controller.publish(String(data=self.ecu.controller.name))
        self.plant_stopped = False  # the plant reported the stop: no sample is due any more
        self.summary_due: tuple[Any, float] | None = None  # (the report's stamp, when it came)
        self.create_subscription(Header, T.RUN_STATE.ros_name, self._on_state, T.qos(T.RUN_STATE))
        wall = Clock(clock_type=ClockType.STEADY_TIME)
        self.create_timer(
            min(cfg.node.sample_timeout_s, 0.002) if not self.lockstep else 0.005,
            self._watch,
            clock=wall,
        )
        self.executor_ = make_executor()
        self.executor_.add_node(self)

    def _apply(self, cfg: NodeConfig, changed: set[str]) -> None:
        """Take accepted parameter changes between two samples."""
        if any(n.startswith(("ecu.", "monitor.", "lift.")) for n in changed):
            self.ecu.retune(cfg.ecu.params, cfg.ecu.monitor, cfg.ecu.lift)
        if any(n.startswith("node.") for n in changed):
            self.node_params = cfg.node
        active = cfg.ecu.controller
        if "controller" in changed or any(n.startswith(f"{active}.") for n in changed):
            self.ecu.select(cfg.ecu.make_controller(active))
            self.pub_controller.publish(String(data=active))
            self.get_logger().info(f"controller {active}")

    def _new_run(self, key: int) -> None:
        """Samples resume after a gap in the stamps: the plant brakes a new stop (bike/start).
        A fresh ECU with the current parameters answers it, as at power-on."""
        self._summarise_when_done(now=True)
        self.ecu = self.params.config.ecu.make()
        self.plant_stopped = False
        self.last_output = None
        self.run_start = None
        self.last_sample, self.unmatched = None, []
        for old in [k for k in self.pending if k < key]:
            self.pending.pop(old)
            self.first_seen.pop(old, None)
        self.get_logger().info(f"new stop from {key / NS:.2f} s: ECU reset")

    def _on_state(self, msg: Header) -> None:
        """The plant's run state: once it has stopped, no sample is due any more."""
        if msg.frame_id in T.STOP_MESSAGES:
            self.plant_stopped = True
            self.summary_due = (msg.stamp, self.wall())
            self._summarise_when_done()

    def _summarise_when_done(self, now: bool = False) -> None:
        """The ECU's account of the stop (``topics.summary_values``), once it has answered the
        last sample, half a second after the report, or ``now`` (the next stop begins).

        The last sample: in lockstep the tick before the report's; in realtime the report is
        stamped when the plant ended, a tick or more after its last sample was taken (a late
        timer makes it more), so there it is the last one come before the report: done once
        no tick waits. (Waiting the half second there lost the summary: the logger closes
        after 0.3 s without a message.)"""
        if self.summary_due is None:
            return
        stamp, since = self.summary_due
        if self.lockstep:
            last = stamp_ns(stamp) - self.tick_ns
            done = now or self.last_answered is not None and self.last_answered >= last
        else:
            done = now or self.last_answered is not None and not self.pending
        if not done and self.wall() - since < 0.5:
            return
        self.summary_due = None
        figures = {
            "answered": float(self.answered),
            "incomplete_ticks": float(self.incomplete),
            "late_messages": float(self.late),
            "own_count_ticks": float(self.own_count_ticks),
        }
        publish_summary(ECU_NODE, self.pub_diag, self.published, figures, stamp, wait_s=0.0)

    # --- gathering ---------------------------------------------------------------------------
    def _expected(self) -> list[int]:
        """The slots a tick waits for: none whose signals are all confirmed faulty."""
        bad = self.ecu.monitor.bad_signals
        return [i for i, sig in enumerate(SLOT_SIGNALS) if not all(s in bad for s in sig)]

    def _is_late(self, key: int) -> bool:
        """Whether a message stamped ``key`` belongs to a tick already answered: one answered
        with a sample's stamp at or after it, or the oldest tick the watch answered from its own
        count since, whose stamp the true stamp of a realtime sample may pass by a little (then
        that sample is the tick's, and the next one is answered as usual).

        Not by the distance to the last answer alone: a realtime stamp is when the reading was
        taken, so after a late timer two samples may lie less than half a tick apart."""
        if self.last_sample is not None and key <= self.last_sample:
            return True
        if (
            self.unmatched
            and key not in self.pending
            and key <= self.unmatched[0] + self.tick_ns // 2
        ):
            self.unmatched.pop(0)
            self.last_sample = key
            return True
        return False

    def _on_part(self, slot: int, msg: Any) -> None:
        """Collect one sensor message; answer the tick once all expected ones are in."""
        key = stamp_ns(msg.header.stamp)
        if self._is_late(key):
            self.late += 1
            return
        if self.last_answered is not None and key - self.last_answered > T.STOP_GAP_NS:
            self._new_run(key)
        parts = self.pending.get(key)
        if parts is None:
            parts = self.pending[key] = [None] * 4
            self.first_seen[key] = self.wall()
        parts[slot] = msg
        if all(parts[i] is not None for i in self._expected()):
            self._answer(key)
        elif len(self.pending) > PENDING_LIMIT:
            self._answer(min(self.pending))

    def _timeout_s(self) -> float:
        p = self.node_params
        return p.lockstep_sample_timeout_s if self.lockstep else p.sample_timeout_s

    def _watch(self) -> None:
        """Wall-clock watch: answer ticks whose messages did not all come, and ticks with none."""
        now = self.wall()
        if (
            not self.lockstep
            and self._last_watch is not None
            and now - self._last_watch > self.node_params.overrun_s
        ):
            gap = now - self._last_watch
            # when, in sample time: if the samples that queued up during the stall were answered
            # before this watch ran, the newest of them; otherwise the last one before the stall
            # plus the gap
            last = self.last_answered or 0
            if now - self.last_answer_wall > gap / 2:
                last += int(gap * NS) // self.tick_ns * self.tick_ns
            if "ECU_OVERRUN" not in self.ecu.monitor.memory:
                self.get_logger().error(
                    f"the ECU loop stalled for {gap:.3f} s: fail-safe, ABS off, lamp on"
                )
            self.ecu.monitor.report("ECU_OVERRUN", "ecu", max([last, *self.pending]) / NS)
        self._last_watch = now
        timeout = self._timeout_s()
        for key in sorted(self.pending):
            if now - self.first_seen[key] > timeout:
                self._answer(key)
        self._summarise_when_done()
        moving = (
            self.last_output is not None
            and self.last_output.speed_est_mps * 3.6 >= self.ecu.p.abs_min_speed_kmh
        )
        if self.pending or self.last_answered is None or not moving or self.plant_stopped:
            return  # nothing has come at all: answer the tick that is due, while the bike moves
        if self.last_sample == self.run_start:
            # and once the ticks run: after the stop's first sample (held for its answer in the
            # start-up handshake) the plant starts its clock, a wait that is no tick (on a
            # loaded host it passed the timeout and a tick: every signal timed out at 0.01 s)
            return
        if self.lockstep:
            due = self.get_clock().now().nanoseconds
            if due > self.last_answered and now - self.last_answer_wall > timeout:
                self._answer(due)
        elif now - self.last_answer_wall > timeout + self.tick_ns / NS:
            self._answer(self.last_answered + self.tick_ns)

    # --- answering ---------------------------------------------------------------------------
    def _answer(self, key: int) -> None:
        """Answer tick ``key`` (and any older one still waiting) with what has come."""
        for old in sorted(k for k in self.pending if k < key):
            self._answer_one(old)
        self._answer_one(key)

    def _answer_one(self, key: int) -> None:
        from_sample = key in self.pending
        parts = self.pending.pop(key, None) or [None] * 4
        self.first_seen.pop(key, None)
        if from_sample:  # the ticks answered from the count before it have no sample to wait for
            self.last_sample = key
            self.unmatched = [k for k in self.unmatched if k > key]
        else:
            self.own_count_ticks += 1
            self.unmatched.append(key)
        if any(parts[i] is None for i in self._expected()):
            self.incomplete += 1
        if self.run_start is None:
            self.run_start, self.run_ticks = key, 0
        # The ECU's own time counts the ticks it has answered since the stop's first sample (each
        # tick is answered once): a realtime stamp is when the reading was taken, the wall gap
        # before the first tick includes the start-up handshake, and a control loop integrates
        # over its fixed period.
        nominal = self.run_start + self.run_ticks * self.tick_ns
        self.run_ticks += 1
        out = self.ecu.step(sample_from_msgs(nominal / NS, *parts))
        stamp = time_msg(key)
        command, estimate = self.encoder.encode(out, stamp)
        self.pub_command.publish(command)
        self.pub_estimate.publish(estimate)
        self.last_answered, self.last_answer_wall, self.last_output = key, self.wall(), out
        self.answered += 1
        self.publish_diagnostics(out, stamp)

    def _say_lamp(self, mon: Any) -> None:
        """Tell the console once a stop when the warning lamp lights and when ABS goes off, with
        the codes that did it (sensor timeouts among them): /diagnostics says it every tick,
        but a user watching the node's output saw nothing."""
        codes = ", ".join(mon.active_codes()) or "an unconfirmed fault"
        if mon.failsafe and self.said_failsafe is not mon:
            self.said_failsafe = self.said_lamp = mon
            self.get_logger().error(
                f"fail-safe at {mon.failsafe_s:.2f} s: ABS off, warning lamp on ({codes})"
            )
        elif mon.lamp and self.said_lamp is not mon:
            self.said_lamp = mon
            self.get_logger().warning(
                f"warning lamp on at {mon.lamp_on_s:.2f} s: ABS degraded ({codes})"
            )

    def publish_diagnostics(self, out: EcuOutput, stamp: Any) -> None:
        """The ABS status every tick, as a workshop tester reads it: level, lamp, ABS state, the
        fault
        memory (code -> signal, first detection, confirmation, count). OK, WARN (degraded, or a
        detection not confirmed), ERROR (fail-safe)."""
        mon = self.ecu.monitor
        self._say_lamp(mon)
        if mon.failsafe:
            level, message = (
                DiagnosticStatus.ERROR,
                f"ABS off (fail-safe): {', '.join(mon.active_codes())}",
            )
        elif mon.lamp:
            level, message = (
                DiagnosticStatus.WARN,
                f"ABS degraded: {', '.join(mon.active_codes())}",
            )
        else:
            level = DiagnosticStatus.WARN if mon.memory else DiagnosticStatus.OK
            message = "ABS active" if out.abs_active else "ABS standby"
        values = {
            "controller": self.ecu.controller.name,
            "answered": str(self.answered),
            "incomplete_ticks": str(self.incomplete),
            "late_messages": str(self.late),
            "own_count_ticks": str(self.own_count_ticks),
            "warning_lamp": str(mon.lamp),
            "lamp_on_s": repr(mon.lamp_on_s),
            "failsafe_s": repr(mon.failsafe_s),
            "degraded_s": repr(mon.degraded_s),
            "active_codes": ",".join(mon.active_codes()),
        }
        for rec in mon.memory.values():
            key, value = T.fault_entry(rec)
            values[key] = value
        self.pub_diag.publish(self.status_encoder.encode(values, level, message, stamp))

    def run(self) -> None:
        """Answer samples until shutdown."""
        spin_while_up(self, self.executor_)

    def close(self) -> None:
        """Nothing to flush."""


def main(args: list[str] | None = None) -> int:
    """Console script ``ecu_node``."""
    return main_for(ECU_NODE, EcuNode, args)


if __name__ == "__main__":
    sys.exit(main())
