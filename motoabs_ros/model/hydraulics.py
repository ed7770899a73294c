"""Brake hydraulics: the rider's lever, the motor-and-cam modulator and the check-valve orifice.

Sign of the motor command U0 (docs/model.md s. 6): +1 turns the motor in the compression
direction (cam returns, caliper pressure rises back toward the master pressure), -1 in
the decompression direction (cam lifts the piston, the caliper-side volume grows and
the pressure falls). PWM: the motor is driven for |U0| of the sample period.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from typing import Any, NamedTuple

from ..config import param
from ..errors import ConfigError
from .bike import GRAVITY_MPS2
from .jit import Slot, kernel, python_of, state


class LeverK(NamedTuple):
    """A lever programme as the compiled kernel takes it (LeverProgramme's fields)."""

    plateau_pa: float
    ramp_s: float
    ease_at_s: float
    hold_pa: float
    ease_s: float
    pulse_period_s: float
    pulse_release_s: float


def lever_pressure(p: LeverK, t_s: float) -> float:
    """Master pressure at time ``t_s`` after the rider starts to brake, Pa."""
    if t_s <= 0.0:
        return 0.0
    if p.pulse_period_s > 0.0:
        t_s = t_s % p.pulse_period_s  # t_s > 0 here: the same as C fmod
        if t_s >= p.pulse_period_s - p.pulse_release_s:
            return 0.0
    if t_s < p.ramp_s:
        return p.plateau_pa * t_s / p.ramp_s
    if p.ease_at_s <= 0.0 or t_s <= p.ease_at_s:
        return p.plateau_pa
    if t_s >= p.ease_at_s + p.ease_s:
        return p.hold_pa
    share = (t_s - p.ease_at_s) / p.ease_s
    return p.plateau_pa + (p.hold_pa - p.plateau_pa) * share


lever_pressure = kernel(lever_pressure)


@dataclass(frozen=True)
class LeverProgramme:
    """Master-cylinder pressure the rider applies: a ramp to a peak, held, or eased off to a lower
    hold level after a while (a rider who feels the front tyre go, or simply squeezes less).

    With ``pulse_period_s`` > 0 the rider squeezes and lets go again and again (the tyre
    identification test: the wheel locks, is released and spins back up, so the samples sweep
    the slip from 0 to 1 and back at every speed the bike passes): each cycle ramps to the peak,
    holds it, and drops to zero for the cycle's last ``pulse_release_s``."""

    plateau_pa: float = param("peak master-cylinder pressure the squeeze reaches", 0.0, 3e7)
    ramp_s: float = param("time from first touch to the peak (0 = a step)", 0.0, 5.0)
    ease_at_s: float = param(
        "time from first touch when the rider starts to ease off (0: holds the peak)", 0.0, 30.0
    )
    hold_pa: float = param("master pressure the rider eases off to", 0.0, 3e7)
    ease_s: float = param("time the easing-off takes (0 = at once)", 0.0, 5.0)
    pulse_period_s: float = param(
        "squeeze-and-release cycle of an identification test (0: one squeeze, no release)",
        0.0,
        10.0,
    )
    pulse_release_s: float = param("time the rider lets go in each cycle", 0.0, 10.0)

    def validate(self, where: str) -> None:
        """Easing off comes after the peak and goes down to the hold level."""
        if self.ease_at_s > 0.0 and self.ease_at_s < self.ramp_s:
            raise ConfigError(
                f"{where}ease_at_s: {self.ease_at_s} comes before the peak at ramp_s "
                f"{self.ramp_s}; ease off after the ramp (or 0: never)"
            )
        if self.ease_at_s > 0.0 and self.hold_pa > self.plateau_pa:
            raise ConfigError(
                f"{where}hold_pa: {self.hold_pa} exceeds plateau_pa {self.plateau_pa}; "
                "easing off lowers the pressure"
            )
        if self.pulse_period_s > 0.0:
            if self.ease_at_s > 0.0:
                raise ConfigError(
                    f"{where}ease_at_s: {self.ease_at_s} with pulse_period_s "
                    f"{self.pulse_period_s}; a pulsing rider lets go instead of easing off "
                    "(set one of them to 0)"
                )
            if not 0.0 < self.pulse_release_s < self.pulse_period_s - self.ramp_s:
                raise ConfigError(
                    f"{where}pulse_release_s: {self.pulse_release_s} leaves no squeeze in a "
                    f"cycle of {self.pulse_period_s} s with ramp_s {self.ramp_s}; give "
                    "0 < pulse_release_s < pulse_period_s - ramp_s"
                )

    @functools.cached_property
    def packed(self) -> LeverK:
        """This programme as the kernel takes it."""
        return LeverK(*(float(getattr(self, name)) for name in LeverK._fields))

    def pressure_pa(self, t_s: float) -> float:
        """Master pressure at time ``t_s`` after the rider starts to brake, Pa
        (:func:`lever_pressure`)."""
        return _lever_pressure(self.packed, t_s)


#: :func:`lever_pressure` as Python runs it (for one call, cheaper than entering the kernel).
_lever_pressure = python_of(lever_pressure)

CAM_LAWS = ("harmonic", "linear")


@dataclass(frozen=True)
class ModulatorParams:
    """DC motor, plate cam, spool and the two master-to-caliper paths."""

    cam_travel_rad: float = param("cam angle from idle to full lift", 0.1, 2 * math.pi)
    cam_lift_m: float = param("cam lift h at full travel", 1e-4, 0.05)
    cam_law: str = param(
        "cam profile: harmonic (zero slope at both ends: the first release starts slowly) or "
        "linear (constant slope: the pressure falls at once when the motor turns)",
        choices=CAM_LAWS,
    )
    spool_area_m2: float = param("spool/piston area Ah", 1e-6, 1e-2)
    caliper_compliance_m3_per_pa: float = param(
        "caliper-side fluid volume per pascal", 1e-16, 1e-10
    )
    valve_open_lift_m: float = param(
        "lift below which the spool connects master and caliper", 0.0, 0.05
    )
    valve_time_const_s: float = param(
        "caliper pressure follows master with this lag when connected", 1e-4, 1.0
    )
    orifice_coeff_m3_per_s_sqrt_pa: float = param(
        "check-valve orifice flow q = k*sqrt(Pm - Ps)", 0.0, 1e-6
    )
    cam_no_load_speed_radps: float = param(
        "cam speed of the unloaded motor (after the gearbox)", 1.0, 1000.0
    )
    cam_stall_torque_nm: float = param("motor stall torque referred to the cam", 0.01, 1000.0)
    motor_time_const_s: float = param("motor speed lag", 1e-4, 1.0)
    member_mass_kg: float = param("driven member (spool and follower) mass mc", 0.0, 10.0)
    member_damping_ns_per_m: float = param("driven member viscous damping cc", 0.0, 1e5)

    def validate(self, where: str) -> None:
        """The spool must reconnect before the cam reaches full lift."""
        if self.valve_open_lift_m >= self.cam_lift_m:
            raise ConfigError(
                f"{where}valve_open_lift_m: {self.valve_open_lift_m} must be below "
                f"cam_lift_m {self.cam_lift_m}"
            )


class ModK(NamedTuple):
    """The modulator's parameters as the compiled kernel takes them, with the cam law's
    constants."""

    cam_travel_rad: float
    cam_lift_m: float
    linear: bool
    spool_area_m2: float
    caliper_compliance_m3_per_pa: float
    valve_open_lift_m: float
    orifice_coeff_m3_per_s_sqrt_pa: float
    cam_no_load_speed_radps: float
    cam_stall_torque_nm: float
    member_damping_ns_per_m: float
    k_lift: float
    k_angle: float
    weight_n: float


def packed(p: ModulatorParams) -> ModK:
    """``p`` as the kernel takes it."""
    values: dict[str, Any] = {
        "linear": p.cam_law == "linear",
        "k_lift": p.cam_lift_m * 0.5,
        "k_angle": math.pi / p.cam_travel_rad,
        "weight_n": p.member_mass_kg * GRAVITY_MPS2,
    }
    for name in ModK._fields:
        if name not in values:
            values[name] = float(getattr(p, name))
    return ModK(**values)


#: Where the modulator's state sits in its array (the kernel steps it in place).
CAM, CAM_RATE, FLUID, CALIPER, TORQUE = range(5)


def lift_m(p: ModK, cam_rad: float) -> float:
    """Cam lift h(theta): harmonic law (zero slope at both ends) or linear, m."""
    if p.linear:
        return p.cam_lift_m * cam_rad / p.cam_travel_rad
    return p.k_lift * (1.0 - math.cos(p.k_angle * cam_rad))


lift_m = kernel(lift_m)


def lift_slope(p: ModK, cam_rad: float) -> float:
    """dh/dtheta at cam angle ``cam_rad``, m/rad."""
    if p.linear:
        return p.cam_lift_m / p.cam_travel_rad
    return p.k_lift * p.k_angle * math.sin(p.k_angle * cam_rad)


lift_slope = kernel(lift_slope)


def modulator_step(
    p: ModK,
    x: Any,
    drive: float,
    master_pa: float,
    dt_s: float,
    motor_gain: float,
    valve_decay: float,
) -> float:
    """Advance the state ``x`` (indexed by CAM...TORQUE) by ``dt_s`` with motor drive in [-1, 1]
    (sign of U0); ``motor_gain`` and ``valve_decay`` are the relaxations over ``dt_s``
    (:meth:`Modulator.factors`). Returns the caliper pressure, Pa."""
    # Eq. 1-3 without the inertia term: force on the driven member and the torque it takes at
    # the cam.
    dlift = lift_slope(p, x[CAM])
    member_mps = dlift * x[CAM_RATE]
    force_n = p.weight_n + p.member_damping_ns_per_m * member_mps + x[CALIPER] * p.spool_area_m2
    x[TORQUE] = force_n * dlift
    if drive == 0.0 and x[CAM] == 0.0 and x[CAM_RATE] == 0.0:
        # At home, still and unpowered: the gearbox holds the cam there (the motor part below
        # would leave both exactly 0); only the fluid moves.
        lift = 0.0
    else:
        # DC motor: lifting (drive < 0) works against the load, returning is helped by it; the
        # gearbox is not back-drivable, so an idle motor holds the cam.
        direction = -drive
        load = x[TORQUE] / p.cam_stall_torque_nm
        speed = 1.0 + (-load if direction > 0.0 else load)
        speed = 1.5 if speed > 1.5 else speed if speed > 0.0 else 0.0
        target = direction * p.cam_no_load_speed_radps * speed
        x[CAM_RATE] += (target - x[CAM_RATE]) * motor_gain
        x[CAM] += x[CAM_RATE] * dt_s
        if x[CAM] <= 0.0:
            x[CAM], x[CAM_RATE] = 0.0, max(x[CAM_RATE], 0.0)
        elif x[CAM] >= p.cam_travel_rad:
            x[CAM], x[CAM_RATE] = p.cam_travel_rad, min(x[CAM_RATE], 0.0)
        lift = lift_m(p, x[CAM])
    displaced = p.spool_area_m2 * lift
    c = p.caliper_compliance_m3_per_pa
    # Check-valve orifice: master -> caliper only, always open (the fail-safe path).
    gap = master_pa - x[CALIPER]
    fluid = x[FLUID]
    if gap > 0.0:
        fluid += p.orifice_coeff_m3_per_s_sqrt_pa * math.sqrt(gap) * dt_s
    relieved = master_pa * c + displaced
    if lift <= p.valve_open_lift_m:
        # Connected through the spool: exact first-order relaxation toward master pressure.
        fluid = relieved + (fluid - relieved) * valve_decay
    # The spool relieves back to the master cylinder: the caliper never exceeds master
    # pressure.
    fluid = relieved if relieved < fluid else fluid
    x[FLUID] = fluid
    pa = (fluid - displaced) / c
    x[CALIPER] = pa if pa > 0.0 else 0.0
    return x[CALIPER]  # type: ignore[no-any-return]


modulator_step = kernel(modulator_step)


class Modulator:
    """State of the modulator: cam angle, cam speed and the fluid held on the caliper side (an
    array the kernel steps in place; the attributes read and write it)."""

    cam_rad = Slot("x", CAM)
    cam_radps = Slot("x", CAM_RATE)
    fluid_m3 = Slot("x", FLUID)  # above the zero-pressure volume with the piston at idle
    caliper_pa = Slot("x", CALIPER)
    cam_torque_nm = Slot("x", TORQUE)

    def __init__(self, p: ModulatorParams) -> None:
        self.p = p
        self.k = packed(p)
        self.x = state(5)
        self._dt_s = math.nan  # the step the factors below are for (none yet)
        self._motor_gain = self._valve_decay = math.nan

    def lift_m(self) -> float:
        """Cam lift h(theta) at the present cam angle, m."""
        return python_of(lift_m)(self.k, self.cam_rad)

    def lift_slope_m_per_rad(self) -> float:
        """dh/dtheta at the present cam angle."""
        return python_of(lift_slope)(self.k, self.cam_rad)

    def state_name(self) -> str:
        """idle (connected to master), decompress or compress, as in docs/model.md s. 1."""
        if self.cam_radps > 1e-6:
            return "decompress"
        if self.cam_radps < -1e-6:
            return "compress"
        return "idle" if self.lift_m() <= self.p.valve_open_lift_m else "hold"

    def factors(self, dt_s: float) -> tuple[float, float]:
        """The motor's and the valve's relaxation over ``dt_s`` (the plant's step never changes,
        so they are computed once)."""
        if dt_s != self._dt_s:
            p = self.p
            self._dt_s = dt_s
            self._motor_gain = 1.0 - math.exp(-dt_s / p.motor_time_const_s)
            self._valve_decay = math.exp(-dt_s / p.valve_time_const_s)
        return self._motor_gain, self._valve_decay

    def step(self, drive: float, master_pa: float, dt_s: float) -> float:
        """Advance by ``dt_s`` with motor drive in [-1, 1] (sign of U0); return caliper pressure,
        Pa."""
        gain, decay = self.factors(dt_s)
        return float(modulator_step(self.k, self.x, drive, master_pa, dt_s, gain, decay))
