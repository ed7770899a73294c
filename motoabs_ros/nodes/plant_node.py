"""``plant_node``: the motorcycle. Publishes one sensor sample per tick, applies the motor
commands.

Two clocks (``run.clock``):

- ``lockstep``: simulated time. The node publishes ``/clock`` and sample k, then waits for
  the command that answers k (``run.command_timeout_s``: past it a miss is counted and the
  driver's watchdog decides) before integrating to k+1. With ``run.pace_window_ticks`` > 0
  it also never runs more than that many ticks ahead of what the logger has written, so
  the recording loses nothing at full speed.
- ``realtime``: a 100 Hz wall-clock timer; each tick applies the command that answered the
  previous sample (or, without one, the watchdog's choice).

A tick without a fresh command is passed to the plant as such: the modulator driver's
watchdog (``driver.watchdog_ticks``) holds the last command that long, then switches the
motor off. Injected faults (``scenario.faults``) change what is published: a missing
reading is not sent at all.

When the bike is at rest it reports the stop on ``/diagnostics`` and, with
``run.exit_after_stop`` (the default), ends once the logger says it has the report (at most
``run.exit_linger_s`` later): a run ends with its stop.
"""

from __future__ import annotations

import math
import sys
import time
from collections import Counter
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from nav_msgs.msg import Odometry
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from rosgraph_msgs.msg import Clock as ClockMsg
from sensor_msgs.msg import FluidPressure, Imu, JointState
from std_msgs.msg import Header
from std_srvs.srv import Trigger

from ..config import Layout, build, config_dir, load_param_file
from ..errors import ConfigError
from ..model.plant import (
    PLANT_FILE_LAYOUT,
    PLANT_NODE,
    Plant,
    PlantConfig,
    RunParams,
    load_kernel,
    plant_config_from_params,
)
from . import topics as T
from .common import CountingPublisher, main_for, make_executor, publish_summary
from .convert import (
    NS,
    SampleEncoder,
    StatusEncoder,
    TruthEncoder,
    command_value,
    event_array,
    stamp_ns,
    time_msg,
)
from .params import NODE_OPTIONS, NodeParams
from .plant_run import DiagnosticsSchedule, StopCycle, StopLedger, plant_report, plant_warns
from .stamps import AwakeClock, TickStamps

STATUS_NAME = T.PLANT_STATUS
#: The line the plant prints at the stop with its wall-clock figures (JSON), for the launcher.


LAYOUT: Layout = PLANT_FILE_LAYOUT


@dataclass(frozen=True)
class NodeConfig:
    """Everything the plant node reads from its parameters."""

    plant: PlantConfig
    run: RunParams


def build_config(flat: dict) -> NodeConfig:
    """Check the plant node's parameters as a whole."""
    return NodeConfig(plant_config_from_params(flat), build(RunParams, flat, "run."))


class PlantNode(Node):
    """Owns one :class:`~motoabs_ros.model.plant.Plant` and runs it on one of the two clocks."""

    def __init__(self) -> None:
        super().__init__(PLANT_NODE, **NODE_OPTIONS)
        self.published: Counter[str] = Counter()
        self.cycle = StopCycle()  # braking starts once the graph is up (run)
        self.run_index = 0
        self.params = NodeParams(
            self,
            LAYOUT,
            load_param_file(config_dir() / "plant.yaml", PLANT_NODE),
            self._build_config,
            self._apply_params,
        )
        cfg = self.params.config
        self.run_params = cfg.run
        load_kernel(cfg.plant)  # before any clock runs
        self.plant = Plant(cfg.plant)
        self.events_sent = 0  # the plant's events published so far (publish_events)
        self.tick_ns = int(round(cfg.plant.params.integration.tick_s * NS))
        self.lockstep = cfg.run.clock == "lockstep"
        # Stamps: lockstep, simulated time t0 + k ticks from 0; realtime, the node clock when the
        # sample was taken (nodes/stamps.py). The ECU counts its time in whole ticks between them.
        self.t0_ns = 0 if self.lockstep else self._now_ns()
        self.stamps = self._tick_stamps()
        pub = lambda typ, topic: CountingPublisher(self, typ, topic, self.published)  # noqa: E731
        self.pub_clock = pub(ClockMsg, T.CLOCK)
        self.pub_wheels = pub(JointState, T.WHEEL_SPEEDS)
        self.pub_imu = pub(Imu, T.IMU)
        self.pub_master = pub(FluidPressure, T.MASTER_PRESSURE)
        self.pub_caliper = pub(FluidPressure, T.CALIPER_PRESSURE)
        self.pub_truth = pub(Odometry, T.GROUND_TRUTH)
        self.pub_diag = pub(DiagnosticArray, T.DIAGNOSTICS)
        self.pub_state = pub(Header, T.RUN_STATE)
        self.create_subscription(
            JointState, T.MOTOR_COMMAND.ros_name, self._on_command, T.qos(T.MOTOR_COMMAND)
        )
        self.create_subscription(
            Header, T.LOGGER_PROGRESS.ros_name, self._on_progress, T.qos(T.LOGGER_PROGRESS)
        )
        self.ledger = StopLedger()  # commands by tick, misses, wall-clock figures
        self.sample_encoder, self.truth_encoder = SampleEncoder(), TruthEncoder()
        self.status_encoder = StatusEncoder(STATUS_NAME, "motoabs_bike")
        self.logger_closing = False
        self.logger_tick: int | None = (
            None  # last tick the logger has written (-1: ready, nothing yet)
        )
        self.create_service(Trigger, T.START_SERVICE, self._on_start)
        self.executor_ = make_executor()
        self.executor_.add_node(self)
        self.diag_schedule = self._diag_schedule()
        sc = cfg.plant.scenario
        self.get_logger().info(
            f"{sc.surface}, {sc.v0_kmh} km/h, {sc.lever} lever, clock {cfg.run.clock}"
        )

    # --- parameters and the next stop --------------------------------------------------------
    def _build_config(self, flat: dict) -> NodeConfig:
        """The node's parameters checked as a whole; a change is refused while a stop runs and
        for how the node runs (run.*), which is fixed at start."""
        cfg = build_config(flat)
        if self.cycle.running:
            raise ConfigError(
                "a stop is running: plant parameters change between stops (after its report "
                "on bike/run_state)"
            )
        current = getattr(self, "run_params", None)
        if current is not None and cfg.run != current:
            raise ConfigError("run.*: fixed once the node has started; restart the node")
        return cfg

    def _apply_params(self, cfg: NodeConfig, changed: set[str]) -> None:
        """An accepted change between stops: the next stop (bike/start) brakes with it."""
        self.get_logger().info(f"parameters for the next stop: {', '.join(sorted(changed))}")

    def _on_start(self, request: Trigger.Request, response: Trigger.Response) -> Any:
        """bike/start: brake the next stop with the current parameters (refused while one runs
        or before the first has been reported)."""
        if not self.cycle.ask():
            response.success = False
            response.message = (
                f"a stop is running (tick {self.plant.tick}); call bike/start after its report "
                "on bike/run_state"
            )
            return response
        sc = self.params.config.plant.scenario
        response.success = True
        response.message = (
            f"stop {self.run_index + 1}: {self.params.config.plant.road.text()}, "
            f"{sc.v0_kmh} km/h, lever {sc.lever}, seed {sc.seed}"
        )
        return response

    # --- callbacks -------------------------------------------------------------------------
    def _now_ns(self) -> int:
        return int(self.get_clock().now().nanoseconds)

    def _tick_stamps(self) -> TickStamps:
        return TickStamps(self.t0_ns, self.tick_ns, None if self.lockstep else self._now_ns)

    def _diag_schedule(self) -> DiagnosticsSchedule:
        return DiagnosticsSchedule.every(self.run_params.diagnostics_period_s, self.plant.tick_s)

    def _tick_of(self, stamp: int) -> int:
        """The tick a stamp belongs to (an answer carries its sample's stamp)."""
        return self.stamps.tick(stamp)

    def _on_command(self, msg: JointState) -> None:
        tick = self._tick_of(stamp_ns(msg.header.stamp))
        self.ledger.answered(tick, command_value(msg), time.perf_counter())

    def _on_progress(self, msg: Header) -> None:
        if msg.frame_id == "closing":  # the logger has the stop report and is closing the bag
            self.logger_closing = True
            return
        self.logger_tick = -1 if msg.frame_id == "ready" else self._tick_of(stamp_ns(msg.stamp))

    # --- publishing ------------------------------------------------------------------------
    def _stamp(self, tick: int) -> int:
        """A tick's stamp (lockstep: t0 + tick periods; realtime: when its sample was taken)."""
        return self.stamps.stamp(tick)

    def publish_tick(self, with_sample: bool = True) -> None:
        """``/clock`` (lockstep), the sensor sample and the ground truth of the current tick."""
        plant, k = self.plant, self.plant.tick
        stamp = time_msg(self._stamp(k))
        if self.lockstep:
            self.pub_clock.publish(ClockMsg(clock=stamp))
        if with_sample:
            wheels, imu, master, caliper = self.sample_encoder.encode(plant.sample(), stamp)
            self.ledger.sent(k, time.perf_counter())
            for p, m in (
                (self.pub_wheels, wheels),
                (self.pub_imu, imu),
                (self.pub_master, master),
                (self.pub_caliper, caliper),
            ):
                if m is not None:  # a dropped-out sensor sends nothing
                    p.publish(m)
        self.pub_truth.publish(self.truth_encoder.encode(plant.truth(), stamp))
        event = len(plant.events) > self.events_sent
        if self.diag_schedule.due(k, event):
            self.publish_diagnostics(plant.events[-1].name if event else "braking", full=event)
        if event:
            self.publish_events()

    def publish_events(self) -> None:
        """The events not yet sent, a status each (``topics.EVENT_STATUS``), at this tick."""
        new = self.plant.events[self.events_sent :]
        self.events_sent += len(new)
        stamp = time_msg(self._stamp(self.plant.tick))
        self.pub_diag.publish(
            event_array([(e.name, e.stamp_s) for e in new], DiagnosticStatus.OK, stamp)
        )

    def report(self, full: bool = False, final: bool = False) -> dict[str, str]:
        """The figures the plant reports on its diagnostics (``plant_run.plant_report``);
        ``final`` adds the wall-clock statistics in realtime (lockstep payloads must repeat
        exactly: no wall-clock figures there)."""
        values = plant_report(
            self.plant,
            self.ledger.misses,
            full,
            self.run_params.clock,
            self.run_index,
            self.t0_ns / NS,
        )
        if final and not self.lockstep:
            values.update({k: repr(v) for k, v in self.timing().items()})
        return values

    def timing(self) -> dict[str, float]:
        """Wall-clock figures of the stop so far: rate, sample-to-command latency, jitter."""
        return self.ledger.timing(self.plant, self.lockstep)

    def publish_diagnostics(self, message: str, full: bool = True) -> None:
        """One status of the bike: OK; WARN while the rear wheel is lifted, a fault acts or the
        watchdog holds the motor off.

        The per-tick status refills one message (its keys never change); a full report, with
        other keys, is a message of its own."""
        level = DiagnosticStatus.WARN if plant_warns(self.plant) else DiagnosticStatus.OK
        values = self.report(full, message in T.STOP_MESSAGES)
        stamp = time_msg(self._stamp(self.plant.tick))
        self.pub_diag.publish(self.status_encoder.encode(values, level, message, stamp))

    # --- running ---------------------------------------------------------------------------
    def spin_for(self, timeout_s: float) -> None:
        """Handle whatever arrives within ``timeout_s``."""
        self.executor_.spin_once(timeout_sec=timeout_s)

    def wait_until(self, ready: Callable[[], bool], timeout_s: float) -> bool:
        """Spin until ``ready()`` or the timeout (wall-clock seconds this node was awake: a
        frozen host does not use it up, ``AwakeClock``); True if ready."""
        clock = AwakeClock()
        deadline = clock() + timeout_s
        while not ready():
            left = deadline - clock()
            if left <= 0.0:
                return False
            self.spin_for(min(left, 0.05))
        return True

    def wait_for_graph(self) -> None:
        """Hold tick 0 until the ECU (and the logger, when pacing; and ``run.report_to``) listen:
        no sample and no report is lost."""
        logger = self.run_params.wait_for_logger
        need = 2 if logger else 1
        timeout = self.run_params.start_timeout_s
        report_to = self.run_params.report_to

        def reported() -> bool:
            return not report_to or any(
                info.node_name == report_to
                for info in self.get_subscriptions_info_by_topic(self.pub_state.topic)
            )

        def ready() -> bool:
            subs = all(
                p.get_subscription_count() >= need
                for p in (self.pub_wheels, self.pub_imu, self.pub_master, self.pub_caliper)
            )
            return subs and reported() and (not logger or self.logger_tick is not None)

        if not self.wait_until(ready, timeout):
            missing = (
                "the logger (no ready on /logger/progress)"
                if logger and self.logger_tick is None
                else f"{report_to} (run.report_to) to subscribe to bike/run_state"
                if not reported()
                else "ecu_node (no subscriber on the sensor topics)"
            )
            raise ConfigError(
                f"waited {timeout} s for {missing}; start it, or check ROS_DOMAIN_ID"
            )
        self.publish_diagnostics("ready")
        # Sample 0 goes out now and its answer is awaited: the whole loop is connected before the
        # clock starts (discovery is not symmetric: the ECU may not yet know this node's reader).
        self.publish_tick()
        if not self.wait_until(lambda: 0 in self.ledger.commands, timeout):
            raise ConfigError(
                f"waited {timeout} s for the command answering sample 0; is ecu_node running?"
            )
        self.ledger.ticked(time.perf_counter())

    def run(self) -> None:
        """Wait for the graph, brake to rest on the configured clock, report the stop, end; or,
        without ``run.exit_after_stop``, brake the next stop each time bike/start is called."""
        self.cycle.begin()  # the first stop is this configuration's
        self.wait_for_graph()
        self.get_logger().info("graph connected: braking")
        self.brake()
        while not self.run_params.exit_after_stop:
            self.wait_until(lambda: self.cycle.requested, math.inf)
            self.next_stop()
            self.brake()
        # at rest: stay up until every subscriber has the stop report: the logger says so, else
        # exit_linger_s
        # (on the awake clock: a host that froze the whole graph here must not end the linger
        # before the others, frozen too, took the report: seen once as a launcher that never
        # got it)
        awake = AwakeClock()
        linger = awake() + self.run_params.exit_linger_s
        logger = self.run_params.wait_for_logger
        while awake() < linger and not (logger and self.logger_closing):
            self.spin_for(0.05)
        self.wait_until(lambda: False, 0.2)  # what is still in flight to the logger
        # and the report itself, to every subscriber (the launcher follows the run on it)
        self.pub_state.wait_for_all_acked(max(0.0, linger - awake()))

    def brake(self) -> None:
        """One stop on the configured clock, to its report."""
        self.cycle.begin()
        try:
            if self.lockstep:
                self.run_lockstep()
            else:
                self.run_realtime()
        finally:
            self.cycle.end()
        self.report_stop()

    def next_stop(self) -> None:
        """A fresh bike with the current parameters, its stamps a second after the last stop's
        (the ECU takes the jump for a new run), handshake on its sample 0 as at the start."""
        self.cycle.begin()
        self.run_index += 1
        cfg = self.params.config
        last = self._stamp(self.plant.tick)
        self.plant = Plant(cfg.plant)
        self.events_sent = 0
        self.t0_ns = (last // NS + 1 + T.STOP_GAP_S) * NS
        if not self.lockstep:  # the node clock, at least the gap after the last stop's stamps
            while self._now_ns() < self.t0_ns:
                self.spin_for(0.01)
            self.t0_ns = self._now_ns()
        self.stamps = self._tick_stamps()
        self.ledger = StopLedger()
        self.diag_schedule = self._diag_schedule()
        self.logger_tick = -1 if self.logger_tick is not None else None
        sc = cfg.plant.scenario
        self.get_logger().info(
            f"stop {self.run_index}: {cfg.plant.road.text()}, {sc.v0_kmh} km/h, {sc.lever} lever"
        )
        self.pub_state.publish(Header(stamp=time_msg(self.t0_ns), frame_id="started"))
        self.publish_diagnostics("started")
        self.publish_tick()
        timeout = self.run_params.start_timeout_s
        if not self.wait_until(lambda: 0 in self.ledger.commands, timeout):
            raise ConfigError(
                f"waited {timeout} s for the command answering sample 0 of stop "
                f"{self.run_index}; is ecu_node running?"
            )
        self.ledger.ticked(time.perf_counter())

    def _apply(self, tick: int) -> None:
        """Integrate the tick (``StopLedger.apply``: a miss is counted and the driver's watchdog
        decides) and log what it says of a miss."""
        warning = self.ledger.apply(self.plant, tick)
        if warning is not None:
            self.get_logger().warning(warning)

    def _done(self) -> bool:
        return self.plant.ended or self.plant.time_s >= self.run_params.max_duration_s

    def run_lockstep(self) -> None:
        """Sample k, wait for its command, integrate to k+1; as fast as the graph answers."""
        window = self.run_params.pace_window_ticks
        timeout = self.run_params.command_timeout_s
        while not self._done():
            k = self.plant.tick
            if k > 0:  # sample 0 went out with the start-up handshake
                if window > 0:

                    def logged(k: int = k) -> bool:
                        return self.logger_tick is not None and k - self.logger_tick <= window

                    self.wait_until(logged, timeout)
                self.publish_tick()
            self.ledger.ticked(time.perf_counter())

            def answered(k: int = k) -> bool:
                return k in self.ledger.commands

            self.wait_until(answered, timeout)
            self._apply(k)
        self.publish_tick(with_sample=False)

    def run_realtime(self) -> None:
        """A wall-clock timer at the tick rate; each tick applies the command answering the last
        sample."""
        wall = Clock(clock_type=ClockType.STEADY_TIME)
        timer = self.create_timer(self.plant.tick_s, self._realtime_tick, clock=wall)
        while not self._done():
            self.spin_for(0.1)
        timer.cancel()
        self.publish_tick(with_sample=False)

    def _realtime_tick(self) -> None:
        """Apply the command that answered the previous sample (or the latest one: a miss),
        publish the next."""
        if self._done():
            return
        self.ledger.ticked(time.perf_counter())
        k = self.plant.tick  # sample k went out last tick (sample 0 with the handshake)
        self._apply(k)
        if not self._done():
            self.publish_tick()

    def report_stop(self) -> None:
        """The stop's diagnostics (once) and one log line."""
        stopped, cut_off, tipped = T.STOP_MESSAGES
        word = stopped if self.plant.stopped else tipped if self.plant.ended else cut_off
        self.publish_diagnostics(word)
        if len(self.plant.events) > self.events_sent:
            self.publish_events()
        self.cycle.report()
        stamp = time_msg(self._stamp(self.plant.tick))
        self.pub_state.publish(Header(stamp=stamp, frame_id=word))
        p = self.plant
        timing = self.timing()
        # held until the logger has it only when the node ends next (a graph kept up goes on)
        wait_s = 1.0 if self.run_params.exit_after_stop else 0.0
        publish_summary(PLANT_NODE, self.pub_diag, self.published, timing, stamp, wait_s)
        self.get_logger().info(
            f"{word} after {p.time_s:.2f} s, "
            f"{p.distance_m:.3f} m, misses {self.ledger.misses}, "
            f"{timing['realtime_factor']:.1f}x real time"
        )

    def close(self) -> None:
        """Nothing to flush: the summary went out with the stop report."""


def main(args: list[str] | None = None) -> int:
    """Console script ``plant_node``."""
    return main_for(PLANT_NODE, PlantNode, args)


if __name__ == "__main__":
    sys.exit(main())
