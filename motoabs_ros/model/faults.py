"""Faults injected into the plant's sensors and modulator motor, scheduled in simulated time.

A fault is written ``TARGET:KIND[:ARG]@T_S`` (``front_wheel:zero@0.3``,
``accel:offset:2.0@0.5``, ``modulator:motor_open@0.3``) and acts on every sample
stamped at or after ``T_S``. Sensor faults change what the sensors report (the
truth is untouched); modulator faults change what the motor does with a command.

Sensor kinds:

- ``dropout``: no reading at all (``None`` in the sample; in the graph the topic, or the
  wheel's entry of the wheel-speed message, is not published);
- ``stuck``: frozen at the value it read at ``T_S``;
- ``zero``; ``offset:X`` (reading + X, SI units of the sensor); ``gain:X`` (reading * X);
  ``noise:SIGMA`` (white noise of that standard deviation added, its own seeded stream);
- ``spike``: one absurd reading (the first sample at or after ``T_S`` only, half the
  sensor's full scale added), then healthy again;
- ``nan``; ``out_of_range``: a reading past the sensor's full scale (1.5 times it).

Modulator kinds: ``motor_open`` (an open motor circuit: the motor no longer turns,
whatever it is commanded) and ``motor_stuck`` (the driver keeps the duty it had at ``T_S``).
"""

from __future__ import annotations

import math
import re
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

import numpy as np

from ..errors import ConfigError
from ..signals import SensorSample

#: Sensor name -> the SensorSample field it fills.
SENSOR_FIELDS = {
    "front_wheel": "front_wheel_radps",
    "rear_wheel": "rear_wheel_radps",
    "accel": "accel_x_mps2",
    "master_pressure": "master_pressure_pa",
    "caliper_pressure": "caliper_pressure_pa",
}
SENSORS = tuple(SENSOR_FIELDS)
_FIELD_ORDER = tuple(SENSOR_FIELDS.values())  # as SensorSample lists them after its stamp
MODULATOR = "modulator"
SENSOR_KINDS = (
    "dropout",
    "stuck",
    "zero",
    "offset",
    "gain",
    "noise",
    "spike",
    "nan",
    "out_of_range",
)
MODULATOR_KINDS = ("motor_open", "motor_stuck")
#: Kinds that need a number after them, and what the number means.
ARG_KINDS = {
    "offset": "X, added in the sensor's SI unit",
    "gain": "X, a factor",
    "noise": "SIGMA, a standard deviation in the sensor's SI unit",
}
#: Full scale of each sensor (wheel encoders: the speed the ECU's range check accepts; the pressure
#: transmitters' full scale is the plant's ``sensors.pressure_range_pa`` and is filled in by the
#: plant).
FULL_SCALE = {"front_wheel": 500.0, "rear_wheel": 500.0, "accel": 40.0}

_SYNTAX = "write TARGET:KIND[:ARG]@T_S, e.g. front_wheel:zero@0.3 or accel:offset:2.0@0.5"
_PATTERN = re.compile(r"^\s*([a-z_]+):([a-z_]+)(?::([^@]+))?@([^@]+?)\s*$")


@dataclass(frozen=True)
class FaultSpec:
    """One scheduled fault."""

    target: str  # a sensor name or "modulator"
    kind: str
    at_s: float  # simulated time from which it acts
    arg: float | None = None

    def label(self) -> str:
        """The spec as written on the command line (``front_wheel:offset:2.0@0.3``)."""
        arg = f":{self.arg!r}" if self.arg is not None else ""
        return f"{self.target}:{self.kind}{arg}@{self.at_s!r}"


def parse_fault(text: str) -> FaultSpec:
    """``TARGET:KIND[:ARG]@T_S`` -> FaultSpec; a one-line ConfigError naming what is accepted."""
    m = _PATTERN.match(text)
    if m is None:
        raise ConfigError(f"fault {text!r}: malformed; {_SYNTAX}")
    target, kind, arg_text, at_text = m.groups()
    kinds: tuple[str, ...]
    if target in SENSORS:
        kinds = SENSOR_KINDS
    elif target == MODULATOR:
        kinds = MODULATOR_KINDS
    else:
        raise ConfigError(
            f"fault {text!r}: unknown target {target!r}; accepted: {', '.join(SENSORS)}, "
            f"{MODULATOR}"
        )
    if kind not in kinds:
        raise ConfigError(
            f"fault {text!r}: unknown kind {kind!r} for {target}; accepted: {', '.join(kinds)}"
        )
    try:
        at_s = float(at_text)
    except ValueError:
        raise ConfigError(
            f"fault {text!r}: time {at_text!r} is not a number of seconds; {_SYNTAX}"
        ) from None
    if not math.isfinite(at_s) or at_s < 0.0:
        raise ConfigError(
            f"fault {text!r}: time {at_text!r} must be a finite number of seconds >= 0"
        )
    arg: float | None = None
    if kind in ARG_KINDS:
        if arg_text is None:
            raise ConfigError(
                f"fault {text!r}: {kind} needs a number ({ARG_KINDS[kind]}), "
                f"e.g. {target}:{kind}:0.5@{at_text}"
            )
        try:
            arg = float(arg_text)
        except ValueError:
            raise ConfigError(
                f"fault {text!r}: {kind} argument {arg_text!r} is not a number ({ARG_KINDS[kind]})"
            ) from None
        if not math.isfinite(arg) or (kind == "noise" and arg < 0.0):
            raise ConfigError(
                f"fault {text!r}: {kind} argument {arg_text!r} must be a finite number"
                + (" >= 0" if kind == "noise" else "")
            )
    elif arg_text is not None:
        raise ConfigError(
            f"fault {text!r}: {kind} takes no argument; write {target}:{kind}@{at_text}"
        )
    return FaultSpec(target, kind, at_s, arg)


def parse_schedule(text: str, max_duration_s: float | None = None) -> tuple[FaultSpec, ...]:
    """A schedule written as specs separated by ``;`` or whitespace (``""``: none)."""
    specs = tuple(parse_fault(t) for t in re.split(r"[;\s]+", text.strip()) if t)
    if max_duration_s is not None:
        check_times(specs, max_duration_s)
    return specs


def check_times(specs: Iterable[FaultSpec], max_duration_s: float) -> None:
    """Every fault must act inside the run."""
    for s in specs:
        if s.at_s >= max_duration_s:
            raise ConfigError(
                f"fault {s.label()!r}: time {s.at_s} s is outside the run (0 to "
                f"{max_duration_s} s); pick an earlier time"
            )
    seen: set[str] = set()
    for s in specs:
        if s.target in seen:
            raise ConfigError(
                f"fault {s.label()!r}: {s.target} already has a fault; one fault per sensor"
            )
        seen.add(s.target)


def schedule_text(specs: Sequence[FaultSpec]) -> str:
    """The schedule as one parameter string (the inverse of :func:`parse_schedule`)."""
    return ";".join(s.label() for s in specs)


class FaultInjector:
    """Applies a schedule to each sample and motor command; remembers when each fault began."""

    def __init__(self, specs: Sequence[FaultSpec], seed: int, pressure_range_pa: float) -> None:
        self.specs = tuple(specs)
        self._sensor = {s.target: s for s in self.specs if s.target in SENSOR_FIELDS}
        self._motor = next((s for s in self.specs if s.target == MODULATOR), None)
        self._full_scale = dict(
            FULL_SCALE, master_pressure=pressure_range_pa, caliper_pressure=pressure_range_pa
        )
        self._rng = np.random.default_rng(
            [seed, 0xFA17]
        )  # its own stream: sensor noise is unchanged
        self._frozen: dict[str, float | None] = {}
        self._spiked: set[str] = set()
        self._held_command: float | None = None
        #: Simulated time at which each fault first acted (label -> s).
        self.injected_s: dict[str, float] = {}

    def apply_sample(self, s: SensorSample) -> SensorSample:
        """The sample as the faulty sensors report it."""
        if not self._sensor:
            return s
        changes: dict[str, float | None] = {}
        for name, spec in self._sensor.items():
            if s.stamp_s < spec.at_s - 1e-9:
                continue
            self.injected_s.setdefault(spec.label(), s.stamp_s)
            field = SENSOR_FIELDS[name]
            value = getattr(s, field)
            changes[field] = self._corrupt(name, spec, value)
        if not changes:
            return s
        return SensorSample(
            s.stamp_s, *(changes[f] if f in changes else getattr(s, f) for f in _FIELD_ORDER)
        )

    def _corrupt(self, name: str, spec: FaultSpec, value: float | None) -> float | None:
        kind = spec.kind
        if kind == "dropout" or value is None:
            return None
        if kind == "stuck":
            return self._frozen.setdefault(name, value)
        if kind == "zero":
            return 0.0
        if kind == "offset":
            return value + float(spec.arg or 0.0)
        if kind == "gain":
            return value * float(spec.arg if spec.arg is not None else 1.0)
        if kind == "noise":
            return value + float(spec.arg or 0.0) * float(self._rng.standard_normal())
        if kind == "spike":
            if name in self._spiked:
                return value
            self._spiked.add(name)
            return value + 0.5 * self._full_scale[name]
        if kind == "nan":
            return math.nan
        return 1.5 * self._full_scale[name]  # out_of_range

    def apply_command(self, t_s: float, command: float) -> float:
        """What the motor does with ``command`` at ``t_s`` (drive in [-1, 1])."""
        spec = self._motor
        if spec is None or t_s < spec.at_s - 1e-9:
            self._held_command = command
            return command
        self.injected_s.setdefault(spec.label(), t_s)
        if spec.kind == "motor_open":
            return 0.0
        if self._held_command is None:
            self._held_command = command
        return self._held_command  # motor_stuck
