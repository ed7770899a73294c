"""Longitudinal motorcycle body: eq. 4 load transfer with wind, front-only braking, and the pitch
about the front contact patch once the rear unloads (docs/model.md s. 3)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, NamedTuple

from ..config import param
from ..errors import ConfigError
from .jit import kernel, python_of

GRAVITY_MPS2 = 9.81


@dataclass(frozen=True)
class BikeParams:
    """Table 1 plus the values the paper leaves out (chosen in config/plant.yaml)."""

    mass_kg: float = param("mass of bike and rider M", 1.0, 2000.0)
    wheel_radius_m: float = param("rolling radius R of both wheels", 0.05, 1.0)
    cg_height_m: float = param("height HG of the centre of gravity", 0.0, 3.0)
    wheelbase_m: float = param("wheelbase L", 0.2, 5.0)
    cg_to_rear_m: float = param("distance Lb from the CG to the rear axle", 0.0, 5.0)
    wind_coeff_n_per_m2s2: float = param("wind load Fw = k*Vv^2 (0.5*rho*cw*Aw)", 0.0, 10.0)
    wind_height_m: float = param("height Hw where the wind load acts", 0.0, 3.0)
    front_inertia_kgm2: float = param("front wheel spin inertia Iw", 0.01, 10.0)
    brake_gain_nm_per_pa: float = param("brake torque gain Kb: Tb = Kb*Ps", 1e-7, 1e-2)
    rear_spin_down_radps2: float = param(
        "rear wheel spin-down while lifted (bearing drag)", 0.0, 100.0
    )
    pitch_dof: bool = param(
        "the bike pitches about the front contact patch once the rear unloads (false: the "
        "front load is clamped at the weight and the body does not rotate)"
    )
    pitch_inertia_kgm2: float = param("pitch inertia of bike and rider about the CG", 1.0, 500.0)

    def validate(self, where: str) -> None:
        """The CG must lie between the axles."""
        if self.cg_to_rear_m > self.wheelbase_m:
            raise ConfigError(
                f"{where}cg_to_rear_m: {self.cg_to_rear_m} exceeds wheelbase_m "
                f"{self.wheelbase_m}; the CG must lie between the axles"
            )

    @property
    def cg_to_front_m(self) -> float:
        """La = L - Lb, the CG's distance behind the front axle."""
        return self.wheelbase_m - self.cg_to_rear_m

    def unload_decel_mps2(self, speed_mps: float) -> float:
        """The deceleration at which the rear unloads at ``speed_mps``: M a HG = M g La + Fw Hw
        (moments about the front contact patch), a = g La / HG + k v^2 Hw / (M HG)."""
        wind_n = self.wind_coeff_n_per_m2s2 * speed_mps * speed_mps
        return (GRAVITY_MPS2 * self.cg_to_front_m + wind_n * self.wind_height_m / self.mass_kg) / (
            self.cg_height_m
        )

    @property
    def tip_over_rad(self) -> float:
        """Pitch at which the CG stands over the front contact patch: past it gravity no longer
        brings the rear back (the bike goes over the front wheel)."""
        return math.atan2(self.cg_to_front_m, self.cg_height_m)


class BikeK(NamedTuple):
    """The bike's parameters as the compiled kernel takes them (BikeParams' fields, the CG's
    distance behind the front axle and the tip-over pitch)."""

    mass_kg: float
    wheel_radius_m: float
    cg_height_m: float
    wheelbase_m: float
    cg_to_rear_m: float
    wind_coeff_n_per_m2s2: float
    wind_height_m: float
    front_inertia_kgm2: float
    brake_gain_nm_per_pa: float
    rear_spin_down_radps2: float
    pitch_dof: bool
    pitch_inertia_kgm2: float
    cg_to_front_m: float
    tip_over_rad: float


def packed(p: BikeParams) -> BikeK:
    """``p`` as the kernel takes it."""
    values: dict[str, Any] = {name: float(getattr(p, name)) for name in BikeK._fields}
    values["pitch_dof"] = bool(p.pitch_dof)
    return BikeK(**values)


class Loads(NamedTuple):
    """Normal loads and the resulting body deceleration at one instant."""

    front_n: float
    rear_n: float
    decel_mps2: float
    lifted: bool


def loads_k(p: BikeK, speed_mps: float, mu_front: float, mu_rear: float) -> Loads:
    """Solve eq. 4 with M*a = Fw + Fxf + Fxr for a (instantaneous load transfer).

    ``a`` is the deceleration (positive when braking). Nf depends on a and a on Nf, which
    is linear and solved in closed form. Nr is clamped at 0: the rear lifts off and the
    whole weight rests on the front.
    """
    m, g, big_l = p.mass_kg, GRAVITY_MPS2, p.wheelbase_m
    fw = p.wind_coeff_n_per_m2s2 * speed_mps * speed_mps
    n0 = (m * g * p.cg_to_rear_m - fw * p.wind_height_m) / big_l
    k = m * p.cg_height_m / big_l
    weight = m * g
    den = m - (mu_front - mu_rear) * k
    if den > 0.0:
        a = (fw + mu_rear * weight + (mu_front - mu_rear) * n0) / den
        nf = n0 + k * a
        if nf < weight:
            return Loads(nf, weight - nf, a, False)
    return Loads(weight, 0.0, (fw + mu_front * weight) / m, True)


loads_k = kernel(loads_k)


def pitched_k(
    p: BikeK, speed_mps: float, mu_front: float, pitch_rad: float, pitch_radps: float
) -> tuple[Loads, float]:
    """Loads, deceleration of the front contact and pitch acceleration with the rear in the air.

    The body rotates about the front contact patch P (``pitch_rad`` > 0 nose down, rear up). With
    the CG at x = La cos(th) - HG sin(th) behind and z = La sin(th) + HG cos(th) above P, and the
    wind load Fw acting (Hw - HG) above the CG:

    - vertical, P on the road:        Nf = M (g + x th'' - z th'^2)
    - pitch about the CG:             Ip th'' = mu Nf z - Nf x - Fw (Hw - HG) cos(th)
    - horizontal, CG:                 M a_cg = mu Nf + Fw, and P decelerates by
                                      a_P = a_cg + z th'' + x th'^2 (the body turns about P).

    Solved in closed form for th'' (linear in it). At th = th' = 0 and the rear's load just zero,
    th'' = 0: the motion continues smoothly from :func:`loads`. Where Ip <= (mu z - x) M x the
    grip's pull on the rising front outgrows the body's inertia: the rigid pitch diverges, and
    th'' is returned as +inf (the plant counts it a tip-over).
    """
    m, g = p.mass_kg, GRAVITY_MPS2
    c, s = math.cos(pitch_rad), math.sin(pitch_rad)
    la, hg = p.cg_to_front_m, p.cg_height_m
    x = la * c - hg * s
    z = la * s + hg * c
    fw = p.wind_coeff_n_per_m2s2 * speed_mps * speed_mps
    wind_moment = fw * (p.wind_height_m - hg) * c
    q = mu_front * z - x
    base = g - pitch_radps * pitch_radps * z
    den = p.pitch_inertia_kgm2 - q * m * x
    if den <= 0.0:
        return Loads(m * base, 0.0, (mu_front * m * base + fw) / m, True), math.inf
    acc = (q * m * base - wind_moment) / den
    nf = max(0.0, m * (base + x * acc))
    a_cg = (mu_front * nf + fw) / m
    return Loads(nf, 0.0, a_cg + z * acc + x * pitch_radps * pitch_radps, True), acc


pitched_k = kernel(pitched_k)


def loads(p: BikeParams | BikeK, speed_mps: float, mu_front: float, mu_rear: float) -> Loads:
    """:func:`loads_k` for a caller outside the kernel (``p`` as configured)."""
    return python_of(loads_k)(p, speed_mps, mu_front, mu_rear)  # type: ignore[arg-type]


def pitched(
    p: BikeParams | BikeK, speed_mps: float, mu_front: float, pitch_rad: float, pitch_radps: float
) -> tuple[Loads, float]:
    """:func:`pitched_k` for a caller outside the kernel (``p`` as configured)."""
    return python_of(pitched_k)(p, speed_mps, mu_front, pitch_rad, pitch_radps)  # type: ignore[arg-type]
