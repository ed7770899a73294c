"""Pacejka magic-formula adhesion with speed-dependent parameters (eq. 7, Table 2; docs/model.md
s. 5).

One formula serves two callers: the plant's compiled kernel steps it on floats (``math``
functions) and plots/identification evaluate it on numpy arrays; :func:`coefficients_k` takes
either, choosing the function set by the type of the speed, so there is a single copy of the
equations.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, NamedTuple

import numpy as np

from ..config import param
from ..errors import ConfigError
from .jit import kernel, python_of

#: mu_s / D is clipped here: asin(1) would put C at 1, where tan(pi / 2C) has no finite value.
MAX_RATIO = 0.995
#: The shape factor E is kept at or below 1; above it the curve turns negative at large slip.
MAX_E = 1.0


@dataclass(frozen=True)
class TyreParams:
    """Magic-formula parameters of one surface; Vv in m/s throughout."""

    mu_max: float = param("peak adhesion at standstill (D at Vv = 0)", 0.05, 3.0)
    mu_s: float = param("adhesion at large slip at standstill", 0.01, 3.0)
    slip_peak: float = param("slip Sm at the adhesion peak", 0.01, 0.9)
    slip_stiffness: float = param("normalised slip stiffness cs = B*C*D at Vv = 0", 0.5, 200.0)
    c1: float = param("rolling resistance f = c1 + c2*Vv: constant part", -1.0, 1.0)
    c2: float = param("rolling resistance: per m/s", -1.0, 1.0)
    c3: float = param("D = mu_max + c3*Vv: per m/s", -1.0, 1.0)
    c4: float = param("C: gain of the ln(1 + Vv/c5) term", -5.0, 5.0)
    c5: float = param("C: speed scale of the log term, m/s", 1e-3, 1000.0)
    c6: float = param("B: per m/s", -10.0, 10.0)
    c7: float = param("E: per m/s", -1.0, 1.0)

    def validate(self, where: str) -> None:
        """Cross-field checks that ranges alone cannot express."""
        if self.mu_s > self.mu_max:
            raise ConfigError(
                f"{where}mu_s: {self.mu_s} exceeds mu_max {self.mu_max}; "
                "the large-slip adhesion must not exceed the peak"
            )


class TyreK(NamedTuple):
    """A surface's parameters as the compiled kernel takes them (the fields of TyreParams)."""

    mu_max: float
    mu_s: float
    slip_peak: float
    slip_stiffness: float
    c1: float
    c2: float
    c3: float
    c4: float
    c5: float
    c6: float
    c7: float


def packed(p: TyreParams) -> TyreK:
    """``p`` as the kernel takes it."""
    return TyreK(*(float(getattr(p, name)) for name in TyreK._fields))


def coefficients_k(p: Any, speed_mps: Any) -> tuple[Any, Any, Any, Any, Any]:
    """(D, C, B, E, SH) of eq. 7 at vehicle speed ``speed_mps``: a float (``math``: the
    kernel, fast per call) or a numpy array (``numpy``: figures and identification). ``p``: a
    :class:`TyreK` in the kernel, or anything with TyreParams' fields."""
    v = speed_mps
    scalar = isinstance(v, float)  # a compile-time constant in the kernel
    f = p.c1 + p.c2 * v
    d = p.mu_max + p.c3 * v
    ratio = min(p.mu_s / d, MAX_RATIO) if scalar else np.minimum(p.mu_s / d, MAX_RATIO)
    asin = math.asin(ratio) if scalar else np.arcsin(ratio)
    log = math.log1p(v / p.c5) if scalar else np.log1p(v / p.c5)
    c = 2.0 - (2.0 / math.pi) * asin + p.c4 * log
    b = p.slip_stiffness / (c * d) + p.c6 * v
    # SH = f / (B*C*D) with the speed-dependent B: the curve's slope at zero slip is B*C*D, so mu
    # at zero slip is the rolling resistance f (docs/model.md s. 5).
    sh = f / (b * c * d)
    bsm = b * (p.slip_peak + sh)
    tan = math.tan(math.pi / (2.0 * c)) if scalar else np.tan(math.pi / (2.0 * c))
    atan = math.atan(bsm) if scalar else np.arctan(bsm)
    e = (bsm - tan) / (bsm - atan) + p.c7 * v
    e = min(e, MAX_E) if scalar else np.minimum(e, MAX_E)
    return d, c, b, e, sh


coefficients_k = kernel(coefficients_k)


def coefficients(p: TyreParams | TyreK, speed_mps: Any) -> tuple[Any, Any, Any, Any, Any]:
    """:func:`coefficients_k` for a caller outside the kernel (``p`` as configured; float or
    array speed)."""
    return python_of(coefficients_k)(p, speed_mps)


def adhesion_and_slope(
    slip: float, coeffs: tuple[float, float, float, float, float]
) -> tuple[float, float]:
    """mu_x and d(mu_x)/dS at one slip ratio, for the plant's implicit wheel step."""
    d, c, b, e, sh = coeffs
    s = slip + sh
    bs = b * s
    phi = bs - e * (bs - math.atan(bs))
    ang = c * math.atan(phi)
    dphi = b - e * (b - b / (1.0 + bs * bs))
    return d * math.sin(ang), d * math.cos(ang) * c / (1.0 + phi * phi) * dphi


adhesion_and_slope = kernel(adhesion_and_slope)


def adhesion(p: TyreParams, slip: Any, speed_mps: Any) -> Any:
    """mu_x(S, Vv) of eq. 7, broadcast over numpy arrays of slip and speed.

    Positive mu_x acts backward (braking). Odd in s = S + SH, so a driven wheel gets the
    opposite sign.
    """
    slip = np.asarray(slip, dtype=float)
    speed = np.asarray(speed_mps, dtype=float)
    d, c, b, e, sh = coefficients(p, speed)
    s = slip + sh
    bs = b * s
    return d * np.sin(c * np.arctan(bs - e * (bs - np.arctan(bs))))
