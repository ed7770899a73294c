"""A recorded stop read back from its bag as a :class:`~motoabs_ros.sim.closedloop.Run`.

The summary and the figure of a graph run come from here, so they show what the bag
holds, computed by the same code as an in-process run; so do the tyre identification's points
(``identify/points.py``). Pure: the CDR messages are decoded by rosbags' type store (the
Jazzy message definitions), so no rclpy is needed to read a run back.
"""

from __future__ import annotations

import bisect
import dataclasses
import functools
import math
from collections import defaultdict
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..ecu.monitor import FaultRecord
from ..errors import BagError
from ..model.faults import parse_schedule
from ..model.plant import Event, PlantConfig, true_slip
from ..nodes import topics as T
from ..nodes.convert import (
    NS,
    output_from_msgs,
    sample_from_msgs,
    stamp_ns,
    truth_from_odometry,
)
from ..signals import SensorSample
from ..sim.closedloop import Run
from .reader import ScanReport, check, read_messages

PLANT_STATUS, ECU_STATUS = T.PLANT_STATUS, T.ECU_STATUS


@functools.cache
def _typestore() -> Any:
    """rosbags' store of the Jazzy message definitions (built once: it generates the decoders)."""
    from rosbags.typesys import Stores, get_typestore

    return get_typestore(Stores.ROS2_JAZZY)


def decode(data: bytes, msgtype: str) -> Any:
    """One CDR message of type ``pkg/msg/Name`` as an object with the message's fields."""
    try:
        return _typestore().deserialize_cdr(data, msgtype)
    except Exception as exc:  # noqa: BLE001 - rosbags raises several kinds on bad bytes
        raise BagError(
            f"a {msgtype} message cannot be decoded ({exc}); is the bag damaged?"
        ) from None


@dataclass
class BagRun:
    """The stop a bag recorded, and what the plant reported at its end."""

    run: Run
    plant_report: dict[str, str] = field(default_factory=dict)
    counts: dict[str, int] = field(default_factory=dict)
    ecu_report: dict[str, str] = field(default_factory=dict)
    #: how long after its stamp each sensor message reached the bag (the logger's receive time), ms
    stamp_lag_ms: dict[str, float] = field(default_factory=dict)


def _report(msg: Any, name: str) -> dict[str, str] | None:
    """The key-values of status ``name`` in one DiagnosticArray, if it holds it."""
    for status in msg.status:
        if status.name == name:
            return {kv.key: kv.value for kv in status.values}
    return None


def _optional_float(text: str | None) -> float | None:
    return None if text in (None, "", "None") else float(text)


def fault_memory(report: dict[str, str]) -> list[FaultRecord]:
    """The ECU's fault memory as its diagnostics carry it (``fault.CODE`` entries)."""
    return [T.fault_from_entry(k, v) for k, v in report.items() if k.startswith("fault.")]


class _Names:
    """The graph's topic (by its root name) of each recorded name, under whichever namespace
    the bike ran: a bag holds one bike, so all its graph topics share one namespace."""

    def __init__(self, renamed: Mapping[str, str] | None = None) -> None:
        self.root: dict[str, str | None] = {}
        self.namespaces: set[str] = set()
        self.renamed = dict(renamed or {})

    def __call__(self, recorded: str) -> str | None:
        if recorded not in self.root:
            found = T.split_namespace(self.renamed.get(recorded, recorded))
            self.root[recorded] = None if found is None else found[1].name
            if found is not None and not found[1].global_name:
                self.namespaces.add(found[0])
        return self.root[recorded]

    def check(self, bag: str | Path) -> None:
        """One bike a bag: a bag with the topics of several namespaces is refused."""
        if len(self.namespaces) > 1:
            names = ", ".join(sorted(n or "/" for n in self.namespaces))
            raise BagError(
                f"{bag}: holds the topics of several bikes (namespaces {names}); record each "
                "bike in its own bag"
            )


@dataclass
class _Stop:
    """The decoded messages of one stop, by kind."""

    sensors: dict[int, list[Any]] = field(default_factory=lambda: defaultdict(lambda: [None] * 4))
    commands: dict[int, Any] = field(default_factory=dict)
    estimates: dict[int, Any] = field(default_factory=dict)
    truths: list[Any] = field(default_factory=list)
    controller: str = ""
    report: dict[str, str] = field(default_factory=dict)
    ecu_report: dict[str, str] = field(default_factory=dict)
    lags: list[int] = field(default_factory=list)
    events: list[Event] = field(default_factory=list)


def read_runs(
    bag: str | Path, plant_cfg: PlantConfig, renamed: Mapping[str, str] | None = None
) -> list[BagRun]:
    """Every stop in ``bag``, in order: one for a run of ``motoabs run``, several for a graph
    that braked many (``bike/start``; their stamps are a second apart). Recorded under any
    namespace; ``renamed``: recorded name -> the graph's name, for topics that were remapped."""
    counts: dict[str, int] = defaultdict(int)
    slot = {t.name: i for i, t in enumerate(T.SENSOR_TOPICS)}
    scanned = ScanReport()
    names = _Names(renamed)
    decoded: list[tuple[str, int, Any]] = []  # (topic, stamp or log time, message)
    for m in read_messages(bag, report=scanned):
        counts[m.topic] += 1
        topic = names(m.topic)
        if topic is None or topic == T.CLOCK.name:
            continue
        msg = decode(m.data, m.msgtype)
        header = getattr(msg, "header", None)
        at = stamp_ns(header.stamp) if header is not None else m.log_time_ns
        decoded.append((topic, at, (msg, m.log_time_ns)))
    if not scanned.intact:  # a run is never read from part of a bag
        raise BagError(f"{bag}: {scanned.problems()[0]}")
    names.check(bag)
    ticks = sorted({at for topic, at, _ in decoded if topic == T.GROUND_TRUTH.name})
    starts = ticks[:1] + [b for a, b in zip(ticks, ticks[1:]) if b - a > T.STOP_GAP_NS]
    stops = [_Stop() for _ in starts] or [_Stop()]
    for topic, at, (msg, log_ns) in decoded:
        st = stops[max(0, bisect.bisect_right(starts, at) - 1)]
        if topic in slot:
            st.sensors[at][slot[topic]] = msg
            st.lags.append(log_ns - at)
        elif topic == T.MOTOR_COMMAND.name:
            st.commands[at] = msg
        elif topic == T.ESTIMATE.name:
            st.estimates[at] = msg
        elif topic == T.GROUND_TRUTH.name:
            st.truths.append(msg)
        elif topic == T.CONTROLLER.name:
            st.controller = str(msg.data)
        elif topic == T.DIAGNOSTICS.name:
            status = _report(msg, PLANT_STATUS)
            if status and "v0_mps" in status:  # a full report (start, event, stop): the last
                st.report = status
            ecu = _report(msg, ECU_STATUS)
            if ecu:  # every tick; the last one holds the whole fault memory
                st.ecu_report = ecu
            for status in msg.status:
                if status.name == T.EVENT_STATUS:
                    name, event_s = T.event_from_values({kv.key: kv.value for kv in status.values})
                    st.events.append(Event(event_s, name))
    controller = ""
    out = []
    for st in stops:
        # the ECU's status, stamped every tick, names the law of each stop; the latched
        # controller topic (no stamp) is the fallback for a bag without it
        controller = st.ecu_report.get("controller") or st.controller or controller
        st.controller = controller
        out.append(_run_of(st, plant_cfg, bag, dict(counts)))
    return out


def read_run(
    bag: str | Path, plant_cfg: PlantConfig, renamed: Mapping[str, str] | None = None
) -> BagRun:
    """Rebuild samples, ECU outputs and ground truth of the stop in ``bag`` (recorded under any
    namespace; ``renamed``: recorded name -> the graph's name, for topics that were remapped).
    A bag of several stops is read with :func:`read_runs`."""
    runs = read_runs(bag, plant_cfg, renamed)
    if len(runs) > 1:
        raise BagError(f"{bag}: holds {len(runs)} stops; read them with read_runs")
    return runs[0]


def _run_of(st: _Stop, plant_cfg: PlantConfig, bag: str | Path, counts: dict[str, int]) -> BagRun:
    """One stop's run, its stamps from its own start (0 s), as the in-process run has them."""
    sensors, commands, estimates, truths = st.sensors, st.commands, st.estimates, st.truths
    controller, report, ecu_report, lags = st.controller, st.report, st.ecu_report, st.lags
    if not report:
        raise BagError(f"{bag}: no plant diagnostics; was the plant recorded?")
    run = Run(v0_mps=float(report["v0_mps"]), wheel_radius_m=plant_cfg.params.bike.wheel_radius_m)
    # every tick the ECU answered, with whatever sensor messages it had (a dropped-out sensor sends
    # none)
    ticks = {stamp_ns(msg.header.stamp) for msg in truths}
    stamps = sorted(k for k in commands if k in estimates and k in ticks)
    # a stop after the first of a graph starts at a later stamp: shift it back to 0 s (lockstep);
    # realtime stamps keep the node clock's time, as they were recorded
    base = min(ticks) if ticks and report.get("clock") == "lockstep" else 0
    run.samples = [sample_from_msgs((k - base) / NS, *sensors.get(k, [None] * 4)) for k in stamps]
    run.outputs = [
        _shifted(output_from_msgs(commands[k], estimates[k], controller), base)
        for k in stamps
        if k in commands and k in estimates
    ]
    by_stamp = dict(zip(stamps, run.samples))
    floor = plant_cfg.params.integration.slip_speed_floor_mps
    for msg in truths:
        k = stamp_ns(msg.header.stamp)
        s = by_stamp.get(k)
        slip = true_slip(
            msg.twist.twist.linear.x, msg.twist.twist.angular.y, run.wheel_radius_m, floor
        )
        pm = s.master_pressure_pa if s is not None else None
        pc = s.caliper_pressure_pa if s is not None else None
        run.truths.append(
            _shifted(
                truth_from_odometry(
                    msg, slip, math.nan if pm is None else pm, math.nan if pc is None else pc
                ),
                base,
            )
        )
    run.distance_m = float(report["distance_m"])
    run.stop_time_s = float(report["stop_time_s"]) if report.get("stopped") == "True" else None
    run.outcome = report.get("outcome") or None
    run.tip_over_s = _optional_float(report.get("tip_over_s"))
    run.pitch_max_rad = float(report.get("pitch_max_rad", 0.0))
    run.rear_lifted_s = float(report.get("rear_lifted_s", 0.0))
    run.events = list(st.events)
    run.faults = parse_schedule(report.get("faults", ""))
    # The ECU times its faults by the samples' stamps; in realtime those count from the plant's
    # start.
    t0 = min(ticks) / NS if ticks else 0.0
    tick = plant_cfg.params.integration.tick_s

    def since(
        t: float,
    ) -> float:  # on the tick: a wall stamp in float seconds carries ~0.2 us of rounding
        return round(round((t - t0) / tick) * tick, 9)

    def since_opt(t: float | None) -> float | None:
        return None if t is None else since(t)

    run.detections = [
        dataclasses.replace(
            d, detected_s=since(d.detected_s), confirmed_s=since_opt(d.confirmed_s)
        )
        for d in fault_memory(ecu_report)
    ]
    run.lamp_on_s = since_opt(_optional_float(ecu_report.get("lamp_on_s")))
    run.failsafe_s = since_opt(_optional_float(ecu_report.get("failsafe_s")))
    lag = np.asarray(lags, dtype=float) / 1e6
    stamp_lag = (
        {
            "p50_ms": float(np.percentile(lag, 50)),
            "p99_ms": float(np.percentile(lag, 99)),
            "max_ms": float(lag.max()),
        }
        if lag.size
        else {}
    )
    return BagRun(run, report, counts, ecu_report, stamp_lag)


def _shifted(x: Any, base_ns: int) -> Any:
    """A signal record with its stamp moved back by ``base_ns`` (unchanged for 0)."""
    return x if base_ns == 0 else dataclasses.replace(x, stamp_s=x.stamp_s - base_ns / NS)


@dataclass
class SensorRecord:
    """What the sensors of a recorded stop read, tick by tick, and the plant's stop report (empty
    when the bag holds none: a bag from a real bike with the same topics)."""

    samples: list[SensorSample]
    plant_report: dict[str, str]
    counts: dict[str, int]


def read_sensors(bag: str | Path) -> SensorRecord:
    """The sensor samples of ``bag`` in stamp order, from the four sensor topics alone (never the
    ground truth: the tyre identification makes its points from these)."""
    sensors: dict[int, list[Any]] = defaultdict(lambda: [None] * 4)
    slot = {t.name: i for i, t in enumerate(T.SENSOR_TOPICS)}
    counts: dict[str, int] = defaultdict(int)
    report: dict[str, str] = {}
    scanned = ScanReport()
    names = _Names()
    for m in read_messages(bag, report=scanned):
        counts[m.topic] += 1
        topic = names(m.topic)
        if topic in slot:
            msg = decode(m.data, m.msgtype)
            sensors[stamp_ns(msg.header.stamp)][slot[topic]] = msg
        elif topic == T.DIAGNOSTICS.name:
            status = _report(decode(m.data, m.msgtype), PLANT_STATUS)
            if status and "v0_mps" in status:
                report = status
    if not scanned.intact:
        raise BagError(f"{bag}: {scanned.problems()[0]}")
    names.check(bag)
    samples = [sample_from_msgs(k / NS, *sensors[k]) for k in sorted(sensors)]
    return SensorRecord(samples, report, dict(counts))


@dataclass
class NodeSummary:
    """A node's last account of its run in a bag (``topics.summary_values``)."""

    published: dict[str, int]
    figures: dict[str, float]


def read_summaries(bag: str | Path) -> dict[str, NodeSummary]:
    """The last summary each node put on /diagnostics, by node name (``plant_node``, ...)."""
    out: dict[str, NodeSummary] = {}
    names = _Names()
    for m in read_messages(bag):
        if names(m.topic) != T.DIAGNOSTICS.name:
            continue
        for status in decode(m.data, m.msgtype).status:
            if status.name.endswith(T.SUMMARY_SUFFIX):
                published, figures = T.summary_from_values(
                    {kv.key: kv.value for kv in status.values}
                )
                out[status.name[: -len(T.SUMMARY_SUFFIX)]] = NodeSummary(published, figures)
    return out


def published_problems(bag: str | Path, counts: Mapping[str, int]) -> tuple[list[str], list[str]]:
    """Each topic a node's own summary in the bag says it published, against the messages the
    bag holds of it (``counts``, by recorded name): one line per topic short of it, a topic
    missing whole among them; and the nodes whose summaries were compared. A bag without
    summaries (its logger killed before the nodes' last account) has nothing to compare."""
    problems = []
    summaries = read_summaries(bag)
    for node, summary in sorted(summaries.items()):
        for topic, n in sorted(summary.published.items()):
            held = counts.get(topic, 0)
            if held < n:
                what = "none of them" if held == 0 else f"{held}"
                problems.append(
                    f"{topic}: {node} says it published {n} messages, the bag holds {what}"
                )
    return problems, sorted(summaries)


def check_bag(bag: str | Path) -> tuple[ScanReport, list[str], list[str]]:
    """``motoabs bag check``'s verdict: the file sound (:func:`reader.check`: every chunk's
    CRC, the footer, metadata.yaml) and every topic holding what its node says it published
    (:func:`published_problems`). Returns the scan, one line per problem, and the nodes whose
    published counts were compared."""
    report, problems = check(bag)
    compared: list[str] = []
    try:
        short, compared = published_problems(bag, report.topics)
        problems += short
    except BagError:  # unreadable where the summaries are: the file's problems say so already
        if not problems:
            raise
    return report, problems, compared
