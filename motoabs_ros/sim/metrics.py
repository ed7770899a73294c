"""Figures of merit of one stop, the same whether it ran in-process or through the ROS graph."""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field
from typing import Any

import numpy as np

from ..ecu.monitor import IMPLICATED
from .closedloop import Run

GOOD_SLIP_BAND = (0.08, 0.30)
#: A front wheel at or above this slip counts as locked (it turns at a tenth of the road speed).
LOCK_SLIP = 0.9
#: Locks are counted above the paper's ABS speed: below it no law acts and the wheel may lock.
LOCK_MIN_SPEED_MPS = 5.0 / 3.6


@dataclass(frozen=True)
class StopSummary:
    """What a braking test reports (the paper's Table 4 columns plus slip, pitch and estimation
    quality). A stop that went over the front wheel has no braking time, distance or mean
    deceleration (None): its outcome says what happened, and when."""

    time_s: float | None
    distance_m: float | None
    decel_mps2: float | None
    stopped: bool
    outcome: str  # "stopped", "tipped over" or "cut off"
    tip_over_s: float | None
    abs_active_share: float
    slip_in_band_share: float
    slip_mean_abs: float
    lock_share: float  # of the samples above LOCK_MIN_SPEED_MPS: front slip at or above LOCK_SLIP
    lock_longest_s: float  # the longest the front wheel stayed locked above LOCK_MIN_SPEED_MPS
    lift_off_events: int
    pitch_max_deg: float
    rear_lifted_s: float
    speed_est_err_max_mps: float
    speed_est_err_rms_mps: float
    faults: list[dict[str, Any]] = field(default_factory=list)
    lamp_on_s: float | None = None
    failsafe_s: float | None = None
    watchdog_trips: int = 0
    detections: list[dict[str, Any]] = field(default_factory=list)

    def as_dict(self) -> dict[str, Any]:
        """Plain dict for JSON output (full precision: runs are compared to 1e-9)."""
        return asdict(self)


def fault_rows(run: Run) -> list[dict[str, Any]]:
    """Each injected fault with when it first acted, the ECU's first detection that points to it,
    the first confirmation of one, and the code that confirmed (else the first detected).

    A detection points to a fault when its code names the fault's sensor (or, for a check that
    compares several signals, when that sensor is one it implicates) and it came no earlier. A
    code first seen before the fault (a transient: in realtime a message that came after the
    sample timeout on a loaded host) and confirmed after it was confirmed by the fault: its
    confirmation counts; its detection does not, the memory keeping only the first."""
    injected = {
        e.name[len("fault ") :]: e.stamp_s for e in run.events if e.name.startswith("fault ")
    }
    rows = []
    for spec in run.faults:
        at = injected.get(spec.label())
        pointing = [
            d
            for d in run.detections
            if at is not None
            and (d.signal == spec.target or spec.target in IMPLICATED.get(d.code, ()))
        ]
        since = (at or 0.0) - 1e-6  # (nothing points to a fault that never acted)
        hits = sorted((d for d in pointing if d.detected_s >= since), key=lambda d: d.detected_s)
        confirmed = sorted(
            (d for d in pointing if d.confirmed_s is not None and d.confirmed_s >= since),
            key=lambda d: d.confirmed_s or 0.0,
        )
        named = (
            confirmed[0] if confirmed else hits[0] if hits else None
        )  # the code that lit the lamp, if any
        rows.append(
            {
                "sensor": spec.target,
                "kind": spec.kind,
                "arg": spec.arg,
                "injected_s": at,
                "detected_s": hits[0].detected_s if hits else None,
                "confirmed_s": confirmed[0].confirmed_s if confirmed else None,
                "code": named.code if named else None,
            }
        )
    return rows


def fault_detected(row: dict[str, Any]) -> bool:
    """Whether the ECU found the fault of a ``fault_rows`` row: detected, or confirmed by a code
    first seen before it (then the row has no detection time)."""
    return row["detected_s"] is not None or row["confirmed_s"] is not None


def summarise(run: Run) -> StopSummary:
    """Braking time, distance, mean deceleration, slip statistics of the ABS phase, lift-offs."""
    stopped = run.stop_time_s is not None
    t: float = (
        run.stop_time_s
        if run.stop_time_s is not None
        else (run.truths[-1].stamp_s if run.truths else 0.0)
    )
    active = run.array("outputs", "abs_active").astype(bool)
    slip = run.array("truths", "slip")[: len(active)]
    moving = run.array("truths", "speed_mps")[: len(active)] >= LOCK_MIN_SPEED_MPS
    locked = slip >= LOCK_SLIP
    in_abs = slip[active]
    band = (in_abs >= GOOD_SLIP_BAND[0]) & (in_abs <= GOOD_SLIP_BAND[1])
    err = run.array("outputs", "speed_est_mps") - run.array("truths", "speed_mps")[: len(active)]
    tipped = run.outcome == "tipped over"
    return StopSummary(
        time_s=None if tipped else t,
        distance_m=None if tipped else run.distance_m,
        decel_mps2=None if tipped else run.v0_mps / t if t > 0 else 0.0,
        stopped=stopped,
        outcome="stopped" if stopped else "tipped over" if tipped else "cut off",
        tip_over_s=run.tip_over_s,
        abs_active_share=float(active.mean()) if active.size else 0.0,
        slip_in_band_share=float(band.mean()) if in_abs.size else math.nan,
        slip_mean_abs=float(in_abs.mean()) if in_abs.size else math.nan,
        lock_share=float(locked[moving].mean()) if moving.any() else 0.0,
        lock_longest_s=longest_lock_s(run),
        lift_off_events=sum(e.name == "rear_lift_off" for e in run.events),
        pitch_max_deg=math.degrees(run.pitch_max_rad),
        rear_lifted_s=run.rear_lifted_s,
        speed_est_err_max_mps=float(np.abs(err).max()) if err.size else 0.0,
        speed_est_err_rms_mps=float(np.sqrt(np.mean(err**2))) if err.size else 0.0,
        faults=fault_rows(run),
        lamp_on_s=run.lamp_on_s,
        failsafe_s=run.failsafe_s,
        watchdog_trips=sum(e.name == "watchdog_trip" for e in run.events),
        detections=[d.as_dict() for d in sorted(run.detections, key=lambda d: d.detected_s)],
    )


def _longest(flags: np.ndarray) -> int:
    """The longest run of True in ``flags``."""
    best = run = 0
    for f in flags.tolist():
        run = run + 1 if f else 0
        best = max(best, run)
    return best


def longest_lock_s(run: Run, from_s: float = 0.0, to_s: float = math.inf) -> float:
    """The longest the front wheel stayed locked (slip >= LOCK_SLIP above LOCK_MIN_SPEED_MPS)
    between ``from_s`` and ``to_s``: how a law answers a grip step, apart from the stop's end."""
    t = run.array("truths", "stamp_s")
    slip, speed = run.array("truths", "slip"), run.array("truths", "speed_mps")
    inside = (t >= from_s) & (t <= to_s) & (speed >= LOCK_MIN_SPEED_MPS)
    tick_s = float(t[1] - t[0]) if t.size > 1 else 0.0
    return _longest(inside & (slip >= LOCK_SLIP)) * tick_s


def release_period_s(run: Run, to_s: float = math.inf) -> float | None:
    """The median time between the starts of successive pressure releases (a decompress command
    of at least half the tick) up to ``to_s``: the length of one ABS cycle. None with fewer than
    three releases."""
    t = run.array("outputs", "stamp_s")
    release = (run.array("outputs", "command") <= -0.5) & (t <= to_s)
    starts = t[1:][release[1:] & ~release[:-1]]
    return float(np.median(np.diff(starts))) if starts.size >= 3 else None


def _at(t: float | None) -> str:
    return "off" if t is None else f"at {t:.2f} s"


def _band_line(share: float | None) -> str:
    """The slip-band line; a stop in which ABS never acted has no ABS phase to share."""
    if share is None or not math.isfinite(share):
        return "  slip in 0.08-0.30         - (ABS never acted)"
    return f"  slip in 0.08-0.30  {100 * share:8.1f} % of the ABS phase"


def summary_lines(s: dict[str, Any], misses: int | None = None) -> list[str]:
    """The summary a stop prints (``simulate`` and ``run``): figures, then faults, lamp and
    watchdog."""
    if s["outcome"] == "tipped over":
        lines = [
            f"  TIPPED OVER        at {s['tip_over_s']:.3f} s: the bike went over the front wheel"
        ]
    else:
        lines = [
            f"  braking time       {s['time_s']:8.3f} s"
            + ("" if s["stopped"] else "  (did not stop)"),
            f"  stopping distance  {s['distance_m']:8.3f} m",
            f"  mean deceleration  {s['decel_mps2']:8.3f} m/s^2",
        ]
    lines += [
        f"  ABS active         {100 * s['abs_active_share']:8.1f} % of the stop",
        _band_line(s["slip_in_band_share"]),
        f"  rear lift-offs     {s['lift_off_events']:8d}, in the air {s['rear_lifted_s']:.3f} s, "
        f"pitch at most {s['pitch_max_deg']:.1f} deg",
    ]
    if misses is not None:
        lines.append(f"  missed commands    {misses:8d}")
    lines.append(f"  watchdog trips     {s['watchdog_trips']:8d}")
    lines.append(
        f"  warning lamp       {_at(s['lamp_on_s']):>8}"
        + (f", ABS off (fail-safe) {_at(s['failsafe_s'])}" if s["failsafe_s"] is not None else "")
    )
    for f in s["faults"]:
        arg = f":{f['arg']}" if f["arg"] is not None else ""
        what = f"{f['sensor']}:{f['kind']}{arg}"
        if f["injected_s"] is None:
            lines.append(f"  fault {what}: never acted (the stop ended first)")
        elif f["detected_s"] is None and f["confirmed_s"] is not None:  # seen before it too
            lines.append(
                f"  fault {what} from {f['injected_s']:.2f} s: confirmed at "
                f"{f['confirmed_s']:.2f} s ({f['code']}, first seen before the fault)"
            )
        elif f["detected_s"] is None:
            lines.append(f"  fault {what} from {f['injected_s']:.2f} s: not detected")
        else:
            lines.append(
                f"  fault {what} from {f['injected_s']:.2f} s: detected at {f['detected_s']:.2f} "
                "s "
                f"({f['code']}"
                + (", confirmed" if f["confirmed_s"] is not None else ", not confirmed")
                + ")"
            )
    return lines
