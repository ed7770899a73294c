"""Brake hydraulics: the rider's lever, the motor-and-cam modulator and the check-valve orifice.

Sign of the motor command U0 (docs/model.md s. 6): +1 turns the motor in the compression
direction (cam returns, caliper pressure rises back toward the master pressure), -1 in
the decompression direction (cam lifts the piston, the caliper-side volume grows and
the pressure falls). PWM: the motor is driven for |U0| of the sample period.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..config import param
from ..errors import ConfigError
from .bike import GRAVITY_MPS2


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

    def pressure_pa(self, t_s: float) -> float:
        """Master pressure at time ``t_s`` after the rider starts to brake."""
        if t_s <= 0.0:
            return 0.0
        if self.pulse_period_s > 0.0:
            t_s = math.fmod(t_s, self.pulse_period_s)
            if t_s >= self.pulse_period_s - self.pulse_release_s:
                return 0.0
        if t_s < self.ramp_s:
            return self.plateau_pa * t_s / self.ramp_s
        if self.ease_at_s <= 0.0 or t_s <= self.ease_at_s:
            return self.plateau_pa
        if t_s >= self.ease_at_s + self.ease_s:
            return self.hold_pa
        share = (t_s - self.ease_at_s) / self.ease_s
        return self.plateau_pa + (self.hold_pa - self.plateau_pa) * share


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


class Modulator:
    """State of the modulator: cam angle, cam speed and the fluid held on the caliper side."""

    def __init__(self, p: ModulatorParams) -> None:
        self.p = p
        self.cam_rad = 0.0
        self.cam_radps = 0.0
        self.fluid_m3 = 0.0  # above the zero-pressure volume with the piston at idle
        self.caliper_pa = 0.0
        self.cam_torque_nm = 0.0
        self._k_lift = p.cam_lift_m * 0.5
        self._k_angle = math.pi / p.cam_travel_rad
        self._linear = p.cam_law == "linear"
        self._weight_n = p.member_mass_kg * GRAVITY_MPS2
        self._dt_s = math.nan  # the step the factors below are for (none yet)
        self._motor_gain = self._valve_decay = math.nan

    def lift_m(self) -> float:
        """Cam lift h(theta): harmonic law (zero slope at both ends) or linear."""
        if self._linear:
            return self.p.cam_lift_m * self.cam_rad / self.p.cam_travel_rad
        return self._k_lift * (1.0 - math.cos(self._k_angle * self.cam_rad))

    def lift_slope_m_per_rad(self) -> float:
        """dh/dtheta at the present cam angle."""
        if self._linear:
            return self.p.cam_lift_m / self.p.cam_travel_rad
        return self._k_lift * self._k_angle * math.sin(self._k_angle * self.cam_rad)

    def state_name(self) -> str:
        """idle (connected to master), decompress or compress, as in docs/model.md s. 1."""
        if self.cam_radps > 1e-6:
            return "decompress"
        if self.cam_radps < -1e-6:
            return "compress"
        return "idle" if self.lift_m() <= self.p.valve_open_lift_m else "hold"

    def _factors(self, dt_s: float) -> None:
        """The motor's and the valve's relaxation over ``dt_s`` (the plant's step never changes,
        so they are computed once)."""
        p = self.p
        self._dt_s = dt_s
        self._motor_gain = 1.0 - math.exp(-dt_s / p.motor_time_const_s)
        self._valve_decay = math.exp(-dt_s / p.valve_time_const_s)

    def step(self, drive: float, master_pa: float, dt_s: float) -> float:
        """Advance by ``dt_s`` with motor drive in [-1, 1] (sign of U0); return caliper pressure,
        Pa."""
        p = self.p
        if dt_s != self._dt_s:
            self._factors(dt_s)
        # Eq. 1-3 without the inertia term: force on the driven member and the torque it takes at
        # the cam.
        dlift = self.lift_slope_m_per_rad()
        member_mps = dlift * self.cam_radps
        force_n = (
            self._weight_n
            + p.member_damping_ns_per_m * member_mps
            + self.caliper_pa * p.spool_area_m2
        )
        self.cam_torque_nm = force_n * dlift
        if drive == 0.0 and self.cam_rad == 0.0 and self.cam_radps == 0.0:
            # At home, still and unpowered: the gearbox holds the cam there (the motor part below
            # would leave both exactly 0); only the fluid moves.
            lift = 0.0
        else:
            # DC motor: lifting (drive < 0) works against the load, returning is helped by it; the
            # gearbox is not back-drivable, so an idle motor holds the cam.
            direction = -drive
            load = self.cam_torque_nm / p.cam_stall_torque_nm
            speed = 1.0 + (-load if direction > 0.0 else load)
            speed = 1.5 if speed > 1.5 else speed if speed > 0.0 else 0.0
            target = direction * p.cam_no_load_speed_radps * speed
            self.cam_radps += (target - self.cam_radps) * self._motor_gain
            self.cam_rad += self.cam_radps * dt_s
            if self.cam_rad <= 0.0:
                self.cam_rad, self.cam_radps = 0.0, max(self.cam_radps, 0.0)
            elif self.cam_rad >= p.cam_travel_rad:
                self.cam_rad, self.cam_radps = p.cam_travel_rad, min(self.cam_radps, 0.0)
            lift = self.lift_m()
        displaced = p.spool_area_m2 * lift
        c = p.caliper_compliance_m3_per_pa
        # Check-valve orifice: master -> caliper only, always open (the fail-safe path).
        gap = master_pa - self.caliper_pa
        fluid = self.fluid_m3
        if gap > 0.0:
            fluid += p.orifice_coeff_m3_per_s_sqrt_pa * math.sqrt(gap) * dt_s
        relieved = master_pa * c + displaced
        if lift <= p.valve_open_lift_m:
            # Connected through the spool: exact first-order relaxation toward master pressure.
            fluid = relieved + (fluid - relieved) * self._valve_decay
        # The spool relieves back to the master cylinder: the caliper never exceeds master
        # pressure.
        fluid = relieved if relieved < fluid else fluid
        self.fluid_m3 = fluid
        pa = (fluid - displaced) / c
        self.caliper_pa = pa if pa > 0.0 else 0.0
        return self.caliper_pa
