"""The graph's topics, their types and who publishes them: the graph's contract in one place.

Importable without rclpy (the bag-to-run reader and the identification use the names); only
:func:`qos` needs it."""

from __future__ import annotations

import importlib
from collections.abc import Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from ..ecu.monitor import FaultRecord

if TYPE_CHECKING:
    from rclpy.qos import QoSProfile


@dataclass(frozen=True)
class Topic:
    """One topic of the graph. ``name`` is the name it has in the root namespace (what a bag of
    one bike records); the nodes use :attr:`ros_name`, relative, so that a namespace
    (``-r __ns:=/bike2``) and remaps move it. ``/clock`` stays global, as ROS has it."""

    name: str
    msgtype: str  # pkg/msg/Name
    publishers: int  # how many nodes publish it in the full graph
    latched: bool = False  # transient local: late joiners get the last value
    global_name: bool = False  # absolute in every namespace

    @property
    def ros_name(self) -> str:
        """The name the nodes publish and subscribe: relative unless the topic is global."""
        return self.name if self.global_name else self.name.lstrip("/")

    def under(self, namespace: str) -> str:
        """The name in ``namespace`` (``/bike2``), remaps aside."""
        return self.name if self.global_name else f"{namespace.rstrip('/')}{self.name}"


WHEEL_SPEEDS = Topic("/bike/wheel_speeds", "sensor_msgs/msg/JointState", 1)
IMU = Topic("/bike/imu", "sensor_msgs/msg/Imu", 1)
MASTER_PRESSURE = Topic("/bike/brake/master_pressure", "sensor_msgs/msg/FluidPressure", 1)
CALIPER_PRESSURE = Topic("/bike/brake/caliper_pressure", "sensor_msgs/msg/FluidPressure", 1)
GROUND_TRUTH = Topic("/bike/ground_truth", "nav_msgs/msg/Odometry", 1)
MOTOR_COMMAND = Topic("/abs/motor_command", "sensor_msgs/msg/JointState", 1)
ESTIMATE = Topic("/abs/estimate", "sensor_msgs/msg/JointState", 1)
CONTROLLER = Topic("/abs/controller", "std_msgs/msg/String", 1, latched=True)
#: Relative like the rest: two bikes in one domain keep their diagnostics apart (remap it to
#: /diagnostics for an aggregator).
DIAGNOSTICS = Topic("/diagnostics", "diagnostic_msgs/msg/DiagnosticArray", 2)
#: Global by ROS convention. A lockstep bike in a namespace has its own simulated time, so the
#: launcher remaps it to NS/clock for that bike's nodes (two bikes step at their own pace).
CLOCK = Topic("/clock", "rosgraph_msgs/msg/Clock", 1, global_name=True)
#: The plant's run state, latched: ``frame_id`` "stopped", "cut off" or "tipped over" once the stop
#: is over, the stamp that of its last tick. ECU and logger end their part of the run on it.
RUN_STATE = Topic("/bike/run_state", "std_msgs/msg/Header", 1, latched=True)
#: The logger's progress: the stamp of the last motor command it wrote (the plant paces on it).
LOGGER_PROGRESS = Topic("/logger/progress", "std_msgs/msg/Header", 1)

#: The plant's service (std_srvs/srv/Trigger) that brakes the next stop with its current
#: parameters, on a graph that stays up (``run.exit_after_stop`` false).
START_SERVICE = "bike/start"

#: Whole seconds the plant leaves between the last stamp of one stop and the first of the next
#: on a graph that brakes many; a jump in the stamps longer than STOP_GAP_NS is a new stop (to
#: the ECU, which starts fresh, and to the bag reader, which splits there). Within a stop stamps
#: are a tick apart, but for the realtime start-up handshake (a few hundred ms at most).
STOP_GAP_S = 1
STOP_GAP_NS = 900_000_000

#: The plant's status on /diagnostics, and the words of its stop report (also on RUN_STATE).
PLANT_STATUS = "plant_node: bike"
#: The ECU's status on /diagnostics (its fault memory, lamp and fail-safe).
ECU_STATUS = "ecu_node: abs"
STOP_MESSAGES = ("stopped", "cut off", "tipped over")
#: Each event of the plant (rear lift-off and touch-down, a fault acting for the first time, a road
#: segment entered, the driver's watchdog, the stop) is a status of its own on /diagnostics,
#: published at the tick it happened in: name EVENT_STATUS, message the event's name, values
#: :func:`event_values`. Read back with :func:`event_from_values`.
EVENT_STATUS = "plant_node: event"


def event_values(name: str, stamp_s: float) -> dict[str, str]:
    """The key-values of one event's status (the stamp with ``repr``: read back exactly)."""
    return {"event": name, "stamp_s": repr(stamp_s)}


def event_from_values(values: Mapping[str, str]) -> tuple[str, float]:
    """(name, stamp in s of the stop's own time) of one event's status."""
    return values["event"], float(values["stamp_s"])


def fault_entry(record: FaultRecord) -> tuple[str, str]:
    """One record of the ECU's fault memory as a key-value of its status: ``fault.CODE`` ->
    ``signal=S;detected_s=T;confirmed_s=T|None;count=N`` (times with ``repr``: read back
    exactly). Read back with :func:`fault_from_entry`."""
    fields = record.as_dict()
    code = fields.pop("code")
    text = ";".join(
        f"{k}={v!r}" if isinstance(v, float) else f"{k}={v}" for k, v in fields.items()
    )
    return f"fault.{code}", text


def fault_from_entry(key: str, value: str) -> FaultRecord:
    """The record of one ``fault.CODE`` key-value (:func:`fault_entry`)."""
    f = dict(item.split("=", 1) for item in value.split(";"))
    confirmed = f["confirmed_s"]
    return FaultRecord(
        key[len("fault.") :],
        f["signal"],
        float(f["detected_s"]),
        None if confirmed in ("", "None") else float(confirmed),
        int(f["count"]),
    )


#: A node's account of its run so far, a status of its own on /diagnostics at the end of each
#: stop (the plant after its stop report, the ECU when it reads it): name "<node>: summary",
#: values :func:`summary_values` (what it published per topic, this status included, and its
#: figures: the plant's wall-clock rate and latency, the ECU's answered ticks). The launcher
#: reads the last of each node from the bag. Wall-clock figures: left out of the lockstep
#: comparisons of payloads.
SUMMARY_SUFFIX = ": summary"


def summary_name(node: str) -> str:
    """The status name of ``node``'s summary."""
    return node + SUMMARY_SUFFIX


def summary_values(published: Mapping[str, int], figures: Mapping[str, float]) -> dict[str, str]:
    """The key-values of one summary: ``published.TOPIC`` counts and ``figure.NAME`` values."""
    out = {f"published.{k}": str(v) for k, v in sorted(published.items())}
    out.update({f"figure.{k}": repr(float(v)) for k, v in figures.items()})
    return out


def summary_from_values(values: Mapping[str, str]) -> tuple[dict[str, int], dict[str, float]]:
    """(published per topic, figures) of one summary's key-values."""
    published = {k[10:]: int(v) for k, v in values.items() if k.startswith("published.")}
    figures = {k[7:]: float(v) for k, v in values.items() if k.startswith("figure.")}
    return published, figures


SENSOR_TOPICS = (WHEEL_SPEEDS, IMU, MASTER_PRESSURE, CALIPER_PRESSURE)
#: What the logger records by default: every topic of the graph.
RECORDED = (
    *SENSOR_TOPICS,
    GROUND_TRUTH,
    MOTOR_COMMAND,
    ESTIMATE,
    CONTROLLER,
    DIAGNOSTICS,
    CLOCK,
    RUN_STATE,
)
BY_NAME = {t.name: t for t in (*RECORDED, LOGGER_PROGRESS)}
#: The same, by the name the nodes use (relative, or global).
BY_ROS_NAME = {t.ros_name: t for t in BY_NAME.values()}


def resolve(name: str, namespace: str = "") -> str:
    """``name`` as a node in ``namespace`` resolves it (remaps aside): absolute stays."""
    return name if name.startswith("/") else f"{namespace.rstrip('/')}/{name}"


def split_namespace(resolved: str) -> tuple[str, Topic] | None:
    """(namespace, topic) of a resolved name of the graph (``/bike2/bike/imu`` -> ("/bike2",
    IMU)); None for a name that is not one of the graph's topics under any namespace."""
    for t in BY_NAME.values():
        if t.global_name:
            if resolved == t.name:
                return "", t
        elif resolved.endswith(t.name):
            ns = resolved[: -len(t.name)]
            if ns == "" or ns.startswith("/") and not ns.endswith("/"):
                return ns, t
    return None


#: Deep enough for a logger that falls a few hundred ticks behind; the plant's pacing keeps it far
#: shorter.
DEPTH = 1000


def qos(topic: Topic) -> QoSProfile:
    """Reliable, transient local, deep KEEP_LAST (latched topics: the last value only).

    Transient local closes the start-up gap: discovery is not symmetric, so a writer may
    not yet know a reader that already knows it, and what it publishes meanwhile would not
    reach that reader. Kept in the writer's history, it is delivered once the match completes.
    """
    from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

    return QoSProfile(  # type: ignore[no-untyped-call]
        history=HistoryPolicy.KEEP_LAST,
        depth=1 if topic.latched else DEPTH,
        reliability=ReliabilityPolicy.RELIABLE,
        durability=DurabilityPolicy.TRANSIENT_LOCAL,
    )


def message_class(msgtype: str) -> Any:
    """The Python class of ``pkg/msg/Name`` (the installed message package must be importable)."""
    pkg, _, name = msgtype.split("/")
    try:
        return getattr(importlib.import_module(f"{pkg}.msg"), name)
    except (ImportError, AttributeError):
        from ..errors import ConfigError

        raise ConfigError(
            f"message type {msgtype} is not installed; install its package"
        ) from None
