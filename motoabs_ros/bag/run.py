"""A recorded stop read back from its bag as a :class:`~motoabs_ros.sim.closedloop.Run`.

The summary and the figure of a graph run come from here, so they show what the bag
holds, computed by the same code as an in-process run; so do the tyre identification's points
(``identify/points.py``). Pure: the CDR messages are decoded by rosbags' type store (the
Jazzy message definitions), so no rclpy is needed to read a run back.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from collections import defaultdict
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
from .reader import ScanReport, read_messages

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
    out = []
    for key, value in report.items():
        if not key.startswith("fault."):
            continue
        f = dict(item.split("=", 1) for item in value.split(";"))
        out.append(
            FaultRecord(
                key[len("fault.") :],
                f["signal"],
                float(f["detected_s"]),
                _optional_float(f["confirmed_s"]),
                int(f["count"]),
            )
        )
    return out


def read_run(bag: str | Path, plant_cfg: PlantConfig) -> BagRun:
    """Rebuild samples, ECU outputs and ground truth of the stop in ``bag``."""
    sensors: dict[int, list[Any]] = defaultdict(lambda: [None] * 4)
    commands: dict[int, Any] = {}
    estimates: dict[int, Any] = {}
    truths: list[Any] = []
    controller = ""
    report: dict[str, str] = {}
    ecu_report: dict[str, str] = {}
    counts: dict[str, int] = defaultdict(int)
    slot = {t.name: i for i, t in enumerate(T.SENSOR_TOPICS)}
    scanned = ScanReport()
    lags: list[int] = []
    for m in read_messages(bag, report=scanned):
        counts[m.topic] += 1
        if m.topic not in T.BY_NAME:
            continue
        msg = decode(m.data, m.msgtype)
        if m.topic in slot:
            sensors[stamp_ns(msg.header.stamp)][slot[m.topic]] = msg
            lags.append(m.log_time_ns - stamp_ns(msg.header.stamp))
        elif m.topic == T.MOTOR_COMMAND.name:
            commands[stamp_ns(msg.header.stamp)] = msg
        elif m.topic == T.ESTIMATE.name:
            estimates[stamp_ns(msg.header.stamp)] = msg
        elif m.topic == T.GROUND_TRUTH.name:
            truths.append(msg)
        elif m.topic == T.CONTROLLER.name:
            controller = str(msg.data)
        elif m.topic == T.DIAGNOSTICS.name:
            status = _report(msg, PLANT_STATUS)
            if (
                status and "v0_mps" in status
            ):  # a full report (start, event, stop); the last is the stop's
                report = status
            ecu = _report(msg, ECU_STATUS)
            if ecu:  # every tick; the last one holds the whole fault memory
                ecu_report = ecu
    if not scanned.intact:  # a run is never read from part of a bag
        raise BagError(f"{bag}: {scanned.problems()[0]}")
    if not report:
        raise BagError(f"{bag}: no plant diagnostics; was the plant recorded?")
    run = Run(v0_mps=float(report["v0_mps"]), wheel_radius_m=plant_cfg.params.bike.wheel_radius_m)
    # every tick the ECU answered, with whatever sensor messages it had (a dropped-out sensor sends
    # none)
    ticks = {stamp_ns(msg.header.stamp) for msg in truths}
    stamps = sorted(k for k in commands if k in estimates and k in ticks)
    run.samples = [sample_from_msgs(k / NS, *sensors.get(k, [None] * 4)) for k in stamps]
    run.outputs = [
        output_from_msgs(commands[k], estimates[k], controller)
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
            truth_from_odometry(
                msg, slip, math.nan if pm is None else pm, math.nan if pc is None else pc
            )
        )
    run.distance_m = float(report["distance_m"])
    run.stop_time_s = float(report["stop_time_s"]) if report.get("stopped") == "True" else None
    run.outcome = report.get("outcome") or None
    run.tip_over_s = _optional_float(report.get("tip_over_s"))
    run.pitch_max_rad = float(report.get("pitch_max_rad", 0.0))
    run.rear_lifted_s = float(report.get("rear_lifted_s", 0.0))
    for item in filter(None, report.get("events", "").split(";")):
        name, _, at = item.rpartition("@")  # a fault's name holds an '@' of its own
        run.events.append(Event(float(at), name))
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
    return BagRun(run, report, dict(counts), ecu_report, stamp_lag)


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
    for m in read_messages(bag, report=scanned):
        counts[m.topic] += 1
        if m.topic in slot:
            msg = decode(m.data, m.msgtype)
            sensors[stamp_ns(msg.header.stamp)][slot[m.topic]] = msg
        elif m.topic == T.DIAGNOSTICS.name:
            status = _report(decode(m.data, m.msgtype), PLANT_STATUS)
            if status and "v0_mps" in status:
                report = status
    if not scanned.intact:
        raise BagError(f"{bag}: {scanned.problems()[0]}")
    samples = [sample_from_msgs(k / NS, *sensors[k]) for k in sorted(sensors)]
    return SensorRecord(samples, report, dict(counts))
