"""``logger_node``: records the graph's topics as raw CDR into a rosbag2 MCAP bag.

Messages are written as received (never re-encoded), log time = receive time on the
node's clock (simulated in lockstep). The bag is finished on SIGINT, SIGTERM and normal
exit, and flushed every ``flush_interval_s`` of wall time, so a logger killed outright
loses at most that much (``motoabs bag recover`` rewrites the rest as a valid bag). Every
``progress_every`` motor commands it publishes ``/logger/progress`` (the stamp
of the last command written); a lockstep plant paces on it, so the queues stay short and
nothing is dropped however fast the graph runs.
"""

from __future__ import annotations

import functools
import struct
import sys
import time
from collections import Counter
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from std_msgs.msg import Header

from ..bag.writer import FLUSH_INTERVAL_S, BagWriter
from ..config import STRINGS, Layout, build, config_dir, load_param_file, param
from ..errors import ConfigError
from . import topics as T
from .common import CountingPublisher, StopFlag, main_for, make_executor
from .params import NODE_OPTIONS, NodeParams
from .stamps import AwakeClock

LOGGER_NODE = "logger_node"
#: A CDR header then builtin_interfaces/Time: the stamp of any message that starts with a Header.
_STAMP = struct.Struct("<iI")
#: On SIGINT/SIGTERM or the stop's report: keep taking queued messages until none came for this
#: long (at most DRAIN_MAX_S), both on the awake clock: a host that froze the whole graph during
#: the drain must not end it before the other nodes, frozen too, sent their last messages. After
#: the stop's report the drain also waits (within DRAIN_MAX_S) for the summary of every node
#: whose diagnostics it recorded: on a loaded host a node starved for more than DRAIN_QUIET_S
#: sends its summary later than that.
DRAIN_QUIET_S = 0.3
DRAIN_MAX_S = 5.0
#: The nodes whose end-of-stop summaries the drain waits for: how their status names begin, and
#: their summary's status name.
SUMMARISED = tuple(
    ((n + ": ").encode(), T.summary_name(n).encode()) for n in ("plant_node", "ecu_node")
)


def note_summaries(data: bytes, reporting: set[bytes], summarised: set[bytes]) -> None:
    """From one raw /diagnostics message: which SUMMARISED nodes reported, and which sent their
    summary (the status names are CDR strings, verbatim in the serialised message)."""
    for node, summary in SUMMARISED:
        if node in data:
            reporting.add(node)
            if summary in data:
                summarised.add(node)


def qos_dict(q: QoSProfile) -> dict[str, Any]:
    """A QoS profile as rosbag2 writes it in ``offered_qos_profiles``."""

    def dur(d: Any) -> dict[str, int]:
        ns = d.nanoseconds
        return {"sec": ns // 1_000_000_000, "nsec": ns % 1_000_000_000}

    return {
        "history": int(q.history),
        "depth": q.depth,
        "reliability": int(q.reliability),
        "durability": int(q.durability),
        "deadline": dur(q.deadline),
        "lifespan": dur(q.lifespan),
        "liveliness": int(q.liveliness),
        "liveliness_lease_duration": dur(q.liveliness_lease_duration),
        "avoid_ros_namespace_conventions": q.avoid_ros_namespace_conventions,
    }


@dataclass(frozen=True)
class LoggerParams:
    """The logger's parameters (config/logger.yaml; ``bag_path`` from the launcher), read-only."""

    bag_path: str = param("folder of the bag to write (must not exist or be empty)")
    topics: STRINGS = param(
        "topics to record (relative names follow the node's namespace and remaps; the bag holds "
        "them as resolved); '*' adds every other topic that appears"
    )
    close_after_stop: bool = param(
        "close the bag and end once the plant reports the stop on bike/run_state"
    )
    progress_every: int = param(
        "motor commands between two logger/progress messages (the plant paces on them)", 1, 10**6
    )
    flush_interval_s: float = param(
        "longest wall time between two flushes of the bag: what a killed logger can lose at most",
        0.01,
        60.0,
    )

    def validate(self, where: str) -> None:
        """A bag folder is required."""
        if not self.bag_path:
            raise ConfigError(f"{where}bag_path: missing; pass -p bag_path:=<new folder>")


LOGGER_LAYOUT: Layout = (("", LoggerParams),)


def logger_defaults() -> dict[str, Any]:
    """What the logger runs with when no file or override says otherwise: the shipped
    config/logger.yaml, recording every topic of the graph, closing after the stop."""
    return {
        "bag_path": "",
        "topics": [t.ros_name for t in T.RECORDED],
        "close_after_stop": True,
        "progress_every": 5,
        "flush_interval_s": FLUSH_INTERVAL_S,
        **load_param_file(config_dir() / "logger.yaml", LOGGER_NODE),
    }


class LoggerNode(Node):
    """Subscribes each configured topic raw and writes what arrives."""

    def __init__(self, stop: StopFlag) -> None:
        super().__init__(LOGGER_NODE, **NODE_OPTIONS)
        self.stop = stop
        self.awake = AwakeClock()
        self.last_rx = self.awake()
        self.published: Counter[str] = Counter()
        self.params = NodeParams(
            self, LOGGER_LAYOUT, logger_defaults(), lambda flat: build(LoggerParams, flat)
        )
        cfg: LoggerParams = self.params.config
        bag, names, close_after_stop = cfg.bag_path, cfg.topics, cfg.close_after_stop
        self.every, flush_s = cfg.progress_every, cfg.flush_interval_s
        self.bag = BagWriter(Path(bag), flush_interval_s=flush_s)
        self.pub_progress = CountingPublisher(self, Header, T.LOGGER_PROGRESS, self.published)
        self.wildcard = "*" in names
        # What to record, by the resolved name (namespace and remaps applied): the bag holds that.
        self.wanted: dict[str, T.Topic | None] = {
            self.resolve_topic_name(n): T.BY_ROS_NAME.get(n) or T.BY_NAME.get(n)
            for n in names
            if n != "*"
        }
        self.clock_name = self.resolve_topic_name(T.CLOCK.ros_name)
        self.diag_name = self.resolve_topic_name(T.DIAGNOSTICS.ros_name)
        self.reporting: set[bytes] = set()  # nodes whose diagnostics came (SUMMARISED)
        self.summarised: set[bytes] = set()  # ... and whose summary came
        self.reported = False  # the plant reported the stop
        self.command_name = self.resolve_topic_name(T.MOTOR_COMMAND.ros_name)
        self.subs: dict[str, Any] = {}
        self.sim_time = bool(self.get_parameter("use_sim_time").value)
        self.clock_from_raw = self.sim_time and self.clock_name in self.wanted
        self.sim_now_ns = 0
        self.commands = 0
        self.ready = False
        for name, topic in self.wanted.items():
            if topic is not None:
                self._record(name, topic.msgtype, T.qos(topic))
        wall = Clock(clock_type=ClockType.STEADY_TIME)
        self.create_timer(0.05, self._check_graph, clock=wall)
        if close_after_stop:
            self.create_subscription(
                Header, T.RUN_STATE.ros_name, self._on_state, T.qos(T.RUN_STATE)
            )
        self.get_logger().info(f"recording to {bag}")

    def _record(self, name: str, msgtype: str, q: QoSProfile) -> None:
        """Subscribe one topic (its resolved name) raw and register it in the bag."""
        self.bag.add_topic(name, msgtype, [qos_dict(q)])
        is_command = name == self.command_name
        self.subs[name] = self.create_subscription(
            T.message_class(msgtype),
            name,
            functools.partial(self._on_message, name, is_command=is_command),
            q,
            raw=True,
        )

    def _on_message(self, name: str, data: bytes, *, is_command: bool) -> None:
        # Log time is the node's clock: with use_sim_time that is the last /clock, read here from
        # the raw /clock being recorded (the same value the node's time source holds, without a
        # call into rclpy per message); otherwise the system clock, which ROS time then is.
        if self.clock_from_raw:
            if name == self.clock_name:
                sec, nanosec = _STAMP.unpack_from(data, 4)
                self.sim_now_ns = sec * 1_000_000_000 + nanosec
            now = self.sim_now_ns
        elif self.sim_time:
            now = self.get_clock().now().nanoseconds
        else:
            now = time.time_ns()
        self.bag.write(
            name, data, now
        )  # publish time = log time: raw callbacks get no message info
        self.last_rx = self.awake()
        if name == self.diag_name:
            note_summaries(data, self.reporting, self.summarised)
        if is_command:
            self.commands += 1
            if self.commands % self.every == 0:
                sec, nanosec = _STAMP.unpack_from(data, 4)
                msg = Header(frame_id="written")
                msg.stamp.sec, msg.stamp.nanosec = sec, nanosec
                self.pub_progress.publish(msg)

    def _matching_qos(self, name: str) -> QoSProfile:
        """A reader QoS every current publisher of a foreign topic is compatible with."""
        offered = [i.qos_profile for i in self.get_publishers_info_by_topic(name)]
        q = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=T.DEPTH)
        reliable = all(o.reliability == ReliabilityPolicy.RELIABLE for o in offered)
        latched = all(o.durability == DurabilityPolicy.TRANSIENT_LOCAL for o in offered)
        q.reliability = ReliabilityPolicy.RELIABLE if reliable else ReliabilityPolicy.BEST_EFFORT
        q.durability = DurabilityPolicy.TRANSIENT_LOCAL if latched else DurabilityPolicy.VOLATILE
        return q

    def _check_graph(self) -> None:
        """Pick up topics that appear later; say ready once every recorded topic has its
        publishers."""
        if self.ready and not self.wildcard and len(self.subs) == len(self.wanted):
            return  # nothing left to look for: spare the CPU the graph query costs
        known = dict(self.get_topic_names_and_types())
        for name, types in known.items():
            if name in self.subs or name == self.pub_progress.topic or not types:
                continue
            if (
                name in self.wanted
                or self.wildcard
                and not name.startswith("/rosout")
                and not name.startswith("/parameter_events")
            ):
                self._record(name, types[0], self._matching_qos(name))
        if not self.ready and all(
            n in self.subs
            and self.subs[n].get_publisher_count() >= (t.publishers if t is not None else 1)
            for n, t in self.wanted.items()
        ):
            self.ready = True
            self.pub_progress.publish(Header(frame_id="ready"))
            self.get_logger().info("ready: every recorded topic has its publishers")

    def _on_state(self, msg: Header) -> None:
        """The plant's stop ends the recording (with ``close_after_stop``)."""
        if msg.frame_id in T.STOP_MESSAGES:
            self.get_logger().info("the plant reported the stop: closing the bag")
            self.pub_progress.publish(Header(frame_id="closing"))
            self.reported = True
            self.stop.set = True

    def run(self) -> None:
        """Record until SIGINT/SIGTERM or the plant's stop report, then take what is still
        queued."""
        executor = make_executor()
        executor.add_node(self)
        while not self.stop.set:
            executor.spin_once(timeout_sec=0.1)
        deadline = self.awake() + DRAIN_MAX_S
        while self.awake() < deadline and (
            self.awake() - self.last_rx < DRAIN_QUIET_S or self.summaries_missing()
        ):
            executor.spin_once(timeout_sec=0.02)

    def summaries_missing(self) -> bool:
        """After the stop's report: a node whose diagnostics were recorded has not yet sent its
        summary."""
        return self.reported and not self.reporting <= self.summarised

    def close(self) -> None:
        """Finish the bag (summary and metadata.yaml)."""
        self.bag.close()
        counts = ", ".join(f"{k} {v}" for k, v in sorted(self.bag_counts().items()))
        print(
            f"{LOGGER_NODE}: bag {self.bag.path} finished at "
            f"{time.strftime('%H:%M:%S')}: {counts}",
            flush=True,
        )

    def bag_counts(self) -> dict[str, int]:
        """Messages written per topic."""
        return {t.name: t.count for t in self.bag.topics.values()}


def main(args: list[str] | None = None) -> int:
    """Console script ``logger_node``."""
    return main_for(LOGGER_NODE, LoggerNode, args, own_signals=True)


if __name__ == "__main__":
    sys.exit(main())
