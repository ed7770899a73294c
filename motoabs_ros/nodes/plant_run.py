"""The plant node's bookkeeping of one stop, without rclpy (tested on its own): the commands that
answered each tick, the wall-clock figures, and the report the plant puts on its diagnostics.

The node wires these to topics and timers; what a missing command does to the bike is the core's
rule (``Plant.advance(None)``: the motor driver's watchdog).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..model.plant import Plant


def percentiles_ms(values_s: list[float]) -> dict[str, float]:
    """p50, p99 and max of a list of durations, in ms."""
    if not values_s:
        return {"p50_ms": math.nan, "p99_ms": math.nan, "max_ms": math.nan}
    a = np.asarray(values_s) * 1e3
    return {
        "p50_ms": float(np.percentile(a, 50)),
        "p99_ms": float(np.percentile(a, 99)),
        "max_ms": float(a.max()),
    }


@dataclass
class StopLedger:
    """Commands by tick and the wall-clock figures of one stop (wall times in seconds of any
    monotonic clock)."""

    commands: dict[int, float] = field(default_factory=dict)
    misses: int = 0
    sent_wall: dict[int, float] = field(default_factory=dict)
    latency_s: list[float] = field(default_factory=list)
    tick_wall: list[float] = field(default_factory=list)

    def sent(self, tick: int, wall_s: float) -> None:
        """Sample ``tick`` went out."""
        self.sent_wall[tick] = wall_s

    def answered(self, tick: int, command: float, wall_s: float) -> None:
        """The command answering ``tick`` came (its latency counted once)."""
        if tick in self.sent_wall:
            self.latency_s.append(wall_s - self.sent_wall.pop(tick))
        self.commands[tick] = command

    def take(self, tick: int) -> float | None:
        """The command for ``tick``, or None (a miss, counted), and older ones forgotten."""
        command = self.commands.pop(tick, None)
        for old in [t for t in self.commands if t < tick]:
            del self.commands[old]
        if command is None:
            self.misses += 1
        return command

    def ticked(self, wall_s: float) -> None:
        """A tick began."""
        self.tick_wall.append(wall_s)

    def timing(self, plant: Plant, lockstep: bool) -> dict[str, float]:
        """Rate, sample-to-command latency and (realtime) tick-period jitter so far."""
        walls = self.tick_wall
        wall = walls[-1] - walls[0] if len(walls) > 1 else math.nan
        out = {
            "wall_s": wall,
            "ticks": float(plant.tick),
            "ticks_per_s": plant.tick / wall,
            "realtime_factor": plant.time_s / wall,
        }
        out.update({f"latency_{k}": v for k, v in percentiles_ms(self.latency_s).items()})
        if not lockstep:
            periods = np.diff(walls) if len(walls) > 1 else np.array([])
            jitter = list(np.abs(periods - plant.tick_s))
            out.update({f"jitter_{k}": v for k, v in percentiles_ms(jitter).items()})
        return out


def plant_report(
    plant: Plant, misses: int, full: bool, clock: str, run_index: int, t0_s: float
) -> dict[str, str]:
    """What the plant reports on its diagnostics: a few figures every tick; all of them when
    ``full`` (start, events, the stop), as strings (floats with ``repr``: read back exactly)."""
    p = plant
    values: dict[str, object] = {
        "tick": p.tick,
        "speed_mps": p.speed_mps,
        "distance_m": p.distance_m,
        "lifted": p.lifted,
        "misses": misses,
        "stopped": p.stopped,
        "outcome": p.outcome or "",
        "pitch_rad": p.pitch_rad,
        "watchdog_trips": p.watchdog_trips,
        "watchdog_holds_motor": p.stale_ticks > p.watchdog_ticks,
        "faults_acting": ";".join(p.faults.injected_s),
    }
    if full:
        sc = p.config.scenario
        values.update(
            {
                "time_s": p.time_s,
                "stop_time_s": p.stop_time_s if p.stopped else "",
                "lift_off_events": sum(e.name == "rear_lift_off" for e in p.events),
                "tip_over_s": p.tip_over_s if p.tip_over_s is not None else "",
                "pitch_max_rad": p.pitch_max_rad,
                "rear_lifted_s": p.lifted_s,
                "clock": clock,
                "run_index": run_index,
                "t0_s": t0_s,
                "v0_mps": sc.v0_kmh / 3.6,
                "surface": sc.surface,
                "road": p.road.text(),
                "lever": sc.lever,
                "faults": sc.faults,
            }
        )
    return {k: repr(v) if isinstance(v, float) else str(v) for k, v in values.items()}
