"""The ABS ECU: estimates speed and slip from the sensors, runs the selected control law.

It sees only :class:`~motoabs_ros.signals.SensorSample` (never ground truth) and
answers each with one :class:`~motoabs_ros.signals.EcuOutput`. The controller can be
swapped between samples (:meth:`Ecu.select`); the estimator carries on untouched.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..config import Layout, build, check_value, choose, load_param_file, param, param_files
from ..errors import ConfigError
from ..signals import EcuOutput, SensorSample
from .controllers import (
    ACCEPTED,
    CONTROLLERS,
    ControlInputs,
    Controller,
    canonical,
    make_controller,
)
from .lift import LiftGuard, LiftParams
from .monitor import Monitor, MonitorParams

ECU_NODE = "ecu_node"


@dataclass(frozen=True)
class EcuParams:
    """ECU settings that do not depend on the control law."""

    wheel_radius_m: float = param("tyre rolling radius the ECU is calibrated for", 0.05, 1.0)
    abs_min_speed_kmh: float = param("ABS does not act below this estimated speed", 0.0, 100.0)
    rear_gain: float = param("share of the rear-wheel speed error corrected per tick", 0.0, 1.0)
    rear_gate_mps: float = param(
        "rear-wheel readings further than this from the estimate are ignored", 0.01, 50.0
    )
    accel_filter_s: float = param("time constant of the front-wheel acceleration filter", 0.0, 1.0)


class SpeedEstimator:
    """Vehicle speed from accelerometer integration, pulled toward the rear encoder when it agrees.

    A lifted rear wheel spins on and reads too fast: the gate rejects it, and the
    estimate then rests on the accelerometer alone.
    """

    def __init__(self, p: EcuParams) -> None:
        self.p = p
        self.speed_mps: float | None = None
        #: The rear wheel's pull on the estimate in the last update, m/s (None: not taken).
        self.correction_mps: float | None = None

    def update(self, s: SensorSample, dt_s: float, use_rear: bool = True) -> float:
        """New speed estimate, m/s, after one (screened) sample; a missing reading is skipped."""
        rear = s.rear_wheel_radps if use_rear else None
        self.correction_mps = None
        if self.speed_mps is None:
            first = rear if rear is not None else s.front_wheel_radps
            if first is None:
                return 0.0
            self.speed_mps = first * self.p.wheel_radius_m
            return self.speed_mps
        if s.accel_x_mps2 is None:
            # no accelerometer (missing, or confirmed faulty): the rear wheel, if trusted, is the
            # best speed there is; without it the estimate holds
            if rear is not None:
                self.speed_mps = rear * self.p.wheel_radius_m
            return self.speed_mps
        predicted = self.speed_mps + s.accel_x_mps2 * dt_s
        if rear is not None:
            rear_mps = rear * self.p.wheel_radius_m
            if abs(rear_mps - predicted) < self.p.rear_gate_mps:
                self.correction_mps = self.p.rear_gain * (rear_mps - predicted)
                predicted += self.correction_mps
        self.speed_mps = max(0.0, predicted)
        return self.speed_mps


class Ecu:
    """One ECU: monitor, estimator, wheel-acceleration filter, the active control law and the
    rear-lift guard."""

    def __init__(
        self, p: EcuParams, controller: Controller, monitor: MonitorParams, lift: LiftParams
    ) -> None:
        self.p = p
        self.controller = controller
        self.estimator = SpeedEstimator(p)
        self.monitor = Monitor(monitor)
        self.lift = LiftGuard(lift)
        self._last_stamp: float | None = None
        self._last_wheel: float | None = None
        self._wheel_accel = 0.0
        self._active = False
        self._last_command = 0.0
        self._last_decel = 0.0  # the deceleration the lift guard last took, m/s^2

    def retune(
        self, p: EcuParams, monitor: MonitorParams | None = None, lift: LiftParams | None = None
    ) -> None:
        """Take new estimator (and monitor, lift-guard) settings; estimate, filters and fault
        memory carry on."""
        self.p = p
        self.estimator.p = p
        if monitor is not None:
            self.monitor.p = monitor
        if lift is not None:
            self.lift.p = lift

    def select(self, controller: Controller) -> None:
        """Swap the control law; the next sample is answered by it."""
        controller.reset()
        self.controller = controller

    def step(self, s: SensorSample) -> EcuOutput:
        """Answer one sample with a motor command."""
        p = self.p
        dt = 0.0 if self._last_stamp is None else s.stamp_s - self._last_stamp
        self._last_stamp = s.stamp_s
        mon = self.monitor
        clean = mon.screen(s)
        speed = self.estimator.update(clean, dt, use_rear=mon.rear_trusted)
        wheel_mps = (clean.front_wheel_radps or 0.0) * p.wheel_radius_m
        slip = (speed - wheel_mps) / speed if speed > 0.1 else 0.0
        if self._last_wheel is not None and dt > 0.0:
            raw = (wheel_mps - self._last_wheel) / dt
            alpha = 1.0 if p.accel_filter_s <= 0.0 else 1.0 - math.exp(-dt / p.accel_filter_s)
            self._wheel_accel += alpha * (raw - self._wheel_accel)
        self._last_wheel = wheel_mps
        mon.cross_check(
            clean,
            speed,
            slip,
            p.wheel_radius_m,
            p.abs_min_speed_kmh / 3.6,
            self._last_command,
            dt,
            self.estimator.correction_mps,
        )
        active = (
            not mon.failsafe and not self.controller.passive and speed * 3.6 >= p.abs_min_speed_kmh
        )
        if active and not self._active:
            self.controller.reset()
            self.lift.reset()
        self._active = active
        decel = -(clean.accel_x_mps2 or 0.0)
        if mon.suspect("ACCEL_IMPLAUSIBLE"):
            # a deceleration that fell with no cause (a spike): the guard keeps the last one
            decel = self._last_decel
        self._last_decel = decel
        rear = clean.rear_wheel_radps if mon.rear_trusted else None
        self.lift.update(
            decel,
            None if rear is None else rear * p.wheel_radius_m,
            speed,
            dt,
            clean.caliper_pressure_pa,
            clean.master_pressure_pa,
        )
        self.lift.acted = False
        if mon.failsafe:
            command = mon.command(s.stamp_s)
        elif active and dt > 0.0:
            command = self.controller.command(ControlInputs(dt, slip, speed, self._wheel_accel))
            command = self.lift.limit(command, decel)
        else:
            # Not acting: the motor returns the cam to idle so the rider's lever acts directly.
            command = 0.0 if self.controller.passive else 1.0
        self._last_command = command
        return EcuOutput(
            s.stamp_s,
            command,
            speed,
            slip,
            self.controller.sliding if active else math.nan,
            active,
            self.controller.name,
            mon.lamp,
            mon.failsafe,
            self.lift.acted,
        )


@dataclass(frozen=True)
class Selection:
    """Which control law answers the samples."""

    controller: str = param(
        "active control law (smc_pwm, p1r4, none; 'off' is none's earlier name); can be "
        "changed while running",
        choices=ACCEPTED,
    )


#: Where each ECU parameter lives in the ECU node's flat parameter names.
ECU_LAYOUT: Layout = (
    ("", Selection),
    ("ecu.", EcuParams),
    ("monitor.", MonitorParams),
    ("lift.", LiftParams),
    *((f"{name}.", cls.Gains) for name, cls in CONTROLLERS.items()),
)


@dataclass(frozen=True)
class EcuNodeParams:
    """How the ECU node waits for samples and watches itself (not the ECU's logic)."""

    sample_timeout_s: float = param(
        "realtime: wall time after a tick's first message before it is answered with "
        "what has come",
        0.0005,
        0.5,
    )
    lockstep_sample_timeout_s: float = param(
        "lockstep: the same wait (long: the graph is paced by the answers, "
        "and a slow machine must not look like a lost message; counted while the node runs)",
        0.001,
        10.0,
    )
    overrun_s: float = param(
        "realtime: a gap in the ECU's own loop longer than this is an overrun (fail-safe)",
        0.02,
        10.0,
    )
    tick_s: float = param("the sample period the ECU expects", 1e-4, 1.0)


#: Everything an ECU parameter file may hold: the ECU and how its node waits for samples.
ECU_FILE_LAYOUT: Layout = (*ECU_LAYOUT, ("node.", EcuNodeParams))


@dataclass(frozen=True)
class EcuConfig:
    """The ECU's parameters as read from its parameter file."""

    params: EcuParams
    controller: str
    flat: Mapping[str, Any]
    monitor: MonitorParams
    lift: LiftParams
    source: str = ""

    def make(self, controller: str | None = None) -> Ecu:
        """A fresh ECU with ``controller`` (or the configured one)."""
        return Ecu(
            self.params,
            self.make_controller(controller or self.controller),
            self.monitor,
            self.lift,
        )

    def make_controller(self, name: str) -> Controller:
        """Controller ``name`` with the gains of this configuration."""
        where = f"{self.source}: " if self.source else ""
        return make_controller(name, self.flat, where)


def ecu_config_from_params(flat: Mapping[str, Any], source: str = "") -> EcuConfig:
    """Build and check an EcuConfig (every controller's gains included) from flat parameters."""
    where = f"{source}: " if source else ""
    if "controller" not in flat:
        raise ConfigError(
            f"{where}controller: missing; add it (accepted: {', '.join(CONTROLLERS)})"
        )
    name = check_value(f"{where}controller", flat["controller"], str, {})
    cfg = EcuConfig(
        build(EcuParams, flat, "ecu.", where),
        canonical(choose(f"{where}controller", name, ACCEPTED)),
        dict(flat),
        build(MonitorParams, flat, "monitor.", where),
        build(LiftParams, flat, "lift.", where),
        source,
    )
    for n in CONTROLLERS:
        cfg.make_controller(n)
    return cfg


def load_ecu_config(path: str | Path | Sequence[str | Path] | None = None) -> EcuConfig:
    """Read ``config/ecu.yaml`` (or ``path``) into a checked EcuConfig.

    Several files: the first is a whole ECU config, each further one is laid over it (as ROS 2
    reads several ``--params-file``), e.g. other gains over the shipped file."""
    paths = param_files(path, "ecu.yaml")
    flat: dict[str, Any] = {}
    for p in paths:
        flat.update(load_param_file(p, ECU_NODE, ECU_FILE_LAYOUT))
    source = " + ".join(str(p) for p in paths)
    build(EcuNodeParams, flat, "node.", f"{source}: ")  # the node's part too: checked whole
    return ecu_config_from_params(flat, source)
