"""The plant node's bookkeeping, without rclpy (tested on its own): where the node is between
stops, the commands that answered each tick and what a tick without one does, the wall-clock
figures, when diagnostics are due and the report and level they carry.

The node wires these to topics, timers and its log; what a missing command does to the bike is
the core's rule (``Plant.advance(None)``: the motor driver's watchdog).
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
class StopCycle:
    """Where the node is between stops: braking one, its report out (a next stop may be asked
    for on bike/start), or the next one asked for. Plant parameters change only between stops."""

    running: bool = False  # braking a stop: plant parameters wait for its end
    reported: bool = False
    requested: bool = False

    def ask(self) -> bool:
        """A next stop is asked for: True if taken (refused while one runs, before the first is
        reported, or when one is asked for already)."""
        if self.running or not self.reported or self.requested:
            return False
        self.requested = True
        return True

    def begin(self) -> None:
        """A stop starts braking."""
        self.running, self.requested, self.reported = True, False, False

    def end(self) -> None:
        """The stop's braking is over (at rest, over the front wheel, or cut off)."""
        self.running = False

    def report(self) -> None:
        """Its report is out."""
        self.reported = True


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

    def apply(self, plant: Plant, tick: int) -> str | None:
        """Integrate ``tick`` with the command that answered it, or without one (a miss: the
        driver's watchdog decides). Returns what the node should log of a miss: the watchdog's
        trip always, a plain miss the first ten times and every hundredth after; else None."""
        command = self.take(tick)
        if command is not None:
            plant.advance(command)
            return None
        trips = plant.watchdog_trips
        plant.advance(None)
        if plant.watchdog_trips > trips:
            return (
                f"no command for {plant.stale_ticks} ticks (tick {tick}): "
                "watchdog switched the motor off"
            )
        if self.misses <= 10 or self.misses % 100 == 0:
            return f"no command for tick {tick} in time ({self.misses} missed so far)"
        return None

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


@dataclass
class DiagnosticsSchedule:
    """When the plant's status goes out: every ``period_ticks`` ticks, and at once with an
    event."""

    period_ticks: int
    next_tick: int = 0

    @classmethod
    def every(cls, period_s: float, tick_s: float) -> DiagnosticsSchedule:
        """A status every ``period_s`` of simulated time (at least every tick)."""
        return cls(max(1, round(period_s / tick_s)))

    def due(self, tick: int, event: bool) -> bool:
        """True if a status goes out at ``tick`` (the next one then a period later)."""
        if tick >= self.next_tick or event:
            self.next_tick = tick + self.period_ticks
            return True
        return False


def plant_warns(plant: Plant) -> bool:
    """The bike's status is WARN while the rear wheel is lifted, an injected fault acts or the
    watchdog holds the motor off; OK otherwise."""
    return (
        plant.lifted or bool(plant.faults.injected_s) or plant.stale_ticks > plant.watchdog_ticks
    )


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
