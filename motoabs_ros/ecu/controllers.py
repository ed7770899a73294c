"""ABS control laws behind one interface, found by name in :data:`CONTROLLERS`.

Adding a controller: write a class with a ``Gains`` dataclass and a ``command``
method, then add one line to :data:`CONTROLLERS`. Commands follow the motor sign
convention: +1 compress (pressure up), -1 decompress (pressure down).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, ClassVar, Protocol

from ..config import build, choose, param


@dataclass(frozen=True)
class ControlInputs:
    """What a control law may use at one tick (all estimated from sensors)."""

    dt_s: float
    slip: float
    speed_mps: float
    wheel_accel_mps2: float  # filtered R * d(omega)/dt of the front wheel (negative when slowing)


class Controller(Protocol):
    """One ABS law: a command in [-1, 1] per tick while ABS is active."""

    name: ClassVar[str]
    passive: ClassVar[bool]  # True: no ABS at all (the motor stays idle, ECU never activates)
    Gains: type[Any]  # its gains parameter dataclass (a class attribute)
    sliding: float

    def __init__(self, gains: Any) -> None:
        """Take the gains (an instance of ``Gains``)."""

    def reset(self) -> None:
        """Forget history (called when ABS becomes active)."""

    def command(self, x: ControlInputs) -> float:
        """U0 for this tick."""


@dataclass(frozen=True)
class SmcGains:
    """Sliding-mode PWM slip control, eqs. 9-10 with a boundary layer."""

    target_slip: float = param("target slip S*", 0.01, 0.9)
    lambda_s: float = param("sliding-surface weight lambda on dE/dt, s", 0.0, 1.0)
    boundary: float = param("boundary-layer width Phi: U0 = sat(S_slide / Phi)", 1e-4, 10.0)


class SmcPwm:
    """S_slide = E + lambda dE/dt, E = S* - S; U0 = sat(S_slide / Phi)."""

    name: ClassVar[str] = "smc_pwm"
    passive: ClassVar[bool] = False
    Gains = SmcGains

    def __init__(self, gains: SmcGains) -> None:
        self.gains = gains
        self.sliding = math.nan
        self._last_error: float | None = None

    def reset(self) -> None:
        """Forget the previous error (its difference would span the inactive time)."""
        self._last_error = None
        self.sliding = math.nan

    def command(self, x: ControlInputs) -> float:
        """Eq. 9 with eq. 10's backward difference, saturated over the boundary layer."""
        g = self.gains
        error = g.target_slip - x.slip
        d_error = 0.0 if self._last_error is None else (error - self._last_error) / x.dt_s
        self._last_error = error
        self.sliding = error + g.lambda_s * d_error
        return max(-1.0, min(1.0, self.sliding / g.boundary))


@dataclass(frozen=True)
class P1R4Gains:
    """Wheel-deceleration rules after Guntur and Ouwerkerk."""

    k1_mps2: float = param(
        "P1: release when the wheel's circumferential deceleration exceeds this (above the "
        "vehicle's own deceleration: a wheel slowing faster than the bike is heading for lock)",
        0.1,
        200.0,
    )
    release_duty: float = param("PWM duty of the decrease command (U0 = -duty)", 0.0, 1.0)
    apply_duty: float = param("PWM duty of the increase command (U0 = +duty)", 0.0, 1.0)


class P1R4:
    """P1: -domega/dt * R > k1 -> decrease pressure; R4: d2omega/dt2 < 0 -> increase; nothing
    else (MODEL.md s. 6).

    P1 wins when both hold; when neither does the last decision holds, so the law cycles:
    apply until the wheel decelerates too hard, release until its re-acceleration peaks,
    apply again. Which tick a threshold law switches on depends on the encoder's quantisation
    and noise, so its stops are reported as medians over noise seeds.
    """

    name: ClassVar[str] = "p1r4"
    passive: ClassVar[bool] = False
    Gains = P1R4Gains

    def __init__(self, gains: P1R4Gains) -> None:
        self.gains = gains
        self.sliding = math.nan
        self.releasing = False
        self._last_accel: float | None = None

    def reset(self) -> None:
        """Start in the apply phase."""
        self.releasing = False
        self._last_accel = None

    def command(self, x: ControlInputs) -> float:
        """-release_duty while releasing, +apply_duty while applying."""
        g = self.gains
        accel = x.wheel_accel_mps2
        falling = self._last_accel is not None and accel < self._last_accel  # d2omega/dt2 < 0
        self._last_accel = accel
        if -accel > g.k1_mps2:  # P1
            self.releasing = True
        elif falling:  # R4
            self.releasing = False
        return -g.release_duty if self.releasing else g.apply_duty


@dataclass(frozen=True)
class OffGains:
    """No ABS: nothing to tune."""


class Off:
    """No ABS: the motor stays idle and the lever acts on the caliper directly."""

    name: ClassVar[str] = "none"
    passive: ClassVar[bool] = True
    Gains = OffGains

    def __init__(self, gains: OffGains) -> None:
        self.gains = gains
        self.sliding = math.nan

    def reset(self) -> None:
        """Nothing to forget."""

    def command(self, x: ControlInputs) -> float:
        """Always idle."""
        return 0.0


#: The control laws by name: the one registry the ECU, its node and the CLI choose from.
CONTROLLERS: dict[str, type[Controller]] = {cls.name: cls for cls in (SmcPwm, P1R4, Off)}
#: Earlier names, still accepted: ``off`` became ``none`` because a bare ``off`` is YAML's false,
#: so ``ros2 param set /ecu_node controller off`` was refused as a bool.
ALIASES: dict[str, str] = {"off": "none"}
#: Every name a controller may be asked for by.
ACCEPTED: tuple[str, ...] = (*CONTROLLERS, *ALIASES)


def canonical(name: str) -> str:
    """The registry's name of ``name`` (an alias resolved; anything else as it is)."""
    return ALIASES.get(name, name)


def make_controller(name: str, flat: Mapping[str, Any], where: str = "") -> Controller:
    """Build the controller ``name`` (or an alias) with its gains read from ``<name>.*``
    parameters."""
    name = canonical(choose("controller", name, ACCEPTED))
    cls = CONTROLLERS[name]
    return cls(build(cls.Gains, flat, f"{name}.", where))
