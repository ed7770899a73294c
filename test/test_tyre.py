"""Magic formula with speed-dependent parameters (eq. 7)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from motoabs_ros.model.tyre import adhesion, adhesion_and_slope, coefficients


@pytest.mark.parametrize("surface", ["asphalt", "slippery"])
def test_peak_sits_at_sm_with_height_d_at_low_speed(plant_cfg, surface):
    p = plant_cfg.surfaces[surface]
    slip = np.linspace(0.0, 1.0, 20001)
    mu = adhesion(p, slip, 0.0)
    assert slip[np.argmax(mu)] == pytest.approx(p.slip_peak, abs=0.01)
    assert mu.max() == pytest.approx(p.mu_max, rel=1e-3)
    # large slip tends to mu_s at standstill (the curve's asymptote, E < 1)
    assert adhesion(p, 1e6, 0.0) == pytest.approx(p.mu_s, rel=1e-3)
    assert p.mu_s < adhesion(p, 1.0, 0.0) < p.mu_max


@pytest.mark.parametrize("surface", ["asphalt", "slippery"])
@pytest.mark.parametrize("speed", [0.0, 5.0, 18.0, 40.0])
def test_free_rolling_adhesion_is_the_rolling_resistance(plant_cfg, surface, speed):
    # SH = f / (B*C*D) with B at this speed (MODEL.md's reading): with SH = f / cs instead, mu at
    # zero slip was 0.065 at 18 m/s and 0.21 at 40 m/s against f = 0.021 and 0.037
    p = plant_cfg.surfaces[surface]
    f = p.c1 + p.c2 * speed
    assert adhesion(p, 0.0, speed) == pytest.approx(f, rel=0.02)


@pytest.mark.parametrize("surface", ["asphalt", "slippery"])
def test_no_nan_and_no_negative_adhesion_on_the_whole_grid(plant_cfg, surface):
    p = plant_cfg.surfaces[surface]
    s, v = np.meshgrid(np.linspace(0.0, 1.0, 201), np.linspace(0.0, 40.0, 161))
    mu = adhesion(p, s, v)
    assert np.isfinite(mu).all()
    assert (mu >= 0.0).all()


def test_asin_argument_is_clipped_when_mu_s_nears_a_falling_d(plant_cfg):
    # mu_s equal to mu_max: D falls with speed (c3 < 0), so mu_s / D passes 1
    p = dataclasses.replace(
        plant_cfg.surfaces["slippery"], mu_s=plant_cfg.surfaces["slippery"].mu_max
    )
    s, v = np.meshgrid(np.linspace(0.0, 1.0, 101), np.linspace(0.0, 40.0, 81))
    assert np.isfinite(adhesion(p, s, v)).all()


@pytest.mark.parametrize("speed", [0.0, 3.0, 18.0, 35.0])
def test_scalar_path_matches_vector_path_and_its_slope(plant_cfg, speed):
    p = plant_cfg.surfaces["asphalt"]
    coeffs = coefficients(p, speed)
    for slip in (0.0, 0.05, 0.2, 0.6, 1.0):
        mu, slope = adhesion_and_slope(slip, coeffs)
        assert mu == pytest.approx(float(adhesion(p, slip, speed)), rel=1e-12, abs=1e-12)
        h = 1e-6
        numeric = (
            adhesion_and_slope(slip + h, coeffs)[0] - adhesion_and_slope(slip - h, coeffs)[0]
        ) / (2 * h)
        assert slope == pytest.approx(numeric, rel=1e-4, abs=1e-6)


def test_peak_adhesion_falls_with_speed(plant_cfg):
    p = plant_cfg.surfaces["asphalt"]
    slip = np.linspace(0.0, 1.0, 2001)
    peaks = [adhesion(p, slip, v).max() for v in (1.0, 10.0, 20.0, 30.0)]
    assert all(a > b for a, b in zip(peaks, peaks[1:]))


#: How far numpy's array branch may sit from ``math``'s scalar branch, in units in the last place
#: of D, C, B and SH, and of 1.0 for E (a quotient of two differences, which the ulps of its own
#: small value overstate). numpy validates its SIMD transcendentals (SVML on AVX-512) to 2 ulp and
#: glibc's are within 1-2, so asin, log1p, tan and atan may differ by about 4 ulp between the
#: two; nudging each of them by up to 4 ulp at random in the scalar branch moves D by 0, C, B and
#: SH by at most 6 and E by at most 54 over these speeds. D takes no transcendental: exact.
COEFFICIENT_ULPS = (0, 16, 16, 128, 16)


@pytest.mark.parametrize("surface", ["asphalt", "slippery"])
def test_a_float_speed_gets_the_array_branch_s_coefficients_within_a_few_ulps(plant_cfg, surface):
    """The kernel's float branch (math's functions, which numba compiles) and the array branch
    (numpy's, for figures and identification) are one formula: at 12002 speeds from 0 to 60 m/s,
    all five coefficients agree to :data:`COEFFICIENT_ULPS` (bit for bit on a CPU whose numpy
    dispatches no SIMD transcendentals; no library promises that in general). A float in gives
    floats out (not numpy scalars, whose repr would leak into messages and reports)."""
    p = plant_cfg.surfaces[surface]
    speeds = np.linspace(0.0, 60.0, 12002)
    vector = coefficients(p, speeds)
    scalars = [coefficients(p, float(v)) for v in speeds]
    assert all(type(c) is float for scalar in scalars for c in scalar)
    for k, ulps in enumerate(COEFFICIENT_ULPS):
        scalar = np.array([s[k] for s in scalars])
        unit = np.spacing(1.0) if k == 3 else np.spacing(np.abs(scalar))
        worst = float(np.max(np.abs(vector[k] - scalar) / unit))
        assert worst <= ulps, ("DCBE"[k] if k < 4 else "SH", worst)


def test_the_ulp_bounds_cover_transcendentals_a_few_ulps_apart(plant_cfg, monkeypatch):
    """The evidence for :data:`COEFFICIENT_ULPS`: the scalar branch with each of asin, log1p,
    tan and atan nudged at random by up to 4 ulp (two libraries each within 2 ulp of the true
    value) stays within the bounds of the unnudged one, at 2001 speeds on both surfaces."""
    import math
    import random
    import types

    from motoabs_ros.model import tyre as tyre_module

    rng = random.Random(7)

    def nudged(fn):
        def call(x):
            y, n = fn(x), rng.randint(-4, 4)
            for _ in range(abs(n)):
                y = math.nextafter(y, math.copysign(math.inf, n))
            return y

        return call

    fake = types.SimpleNamespace(**{k: getattr(math, k) for k in ("pi", "inf")})
    for name in ("asin", "log1p", "tan", "atan"):
        setattr(fake, name, nudged(getattr(math, name)))
    speeds = [float(v) for v in np.linspace(0.0, 60.0, 2001)]
    for surface in ("asphalt", "slippery"):
        p = plant_cfg.surfaces[surface]
        exact = np.array([coefficients(p, v) for v in speeds])
        monkeypatch.setattr(tyre_module, "math", fake)
        moved = np.array([coefficients(p, v) for v in speeds for _ in range(3)])
        monkeypatch.setattr(tyre_module, "math", math)
        exact = np.repeat(exact, 3, axis=0)
        assert np.any(moved != exact)  # the nudges reached the result
        for k, ulps in enumerate(COEFFICIENT_ULPS):
            unit = np.spacing(1.0) if k == 3 else np.spacing(np.abs(exact[:, k]))
            assert float(np.max(np.abs(moved[:, k] - exact[:, k]) / unit)) <= ulps
