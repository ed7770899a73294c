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


@pytest.mark.parametrize("surface", ["asphalt", "slippery"])
def test_a_float_speed_gets_the_array_branch_s_coefficients_bit_for_bit(plant_cfg, surface):
    """The kernel's float branch (math's functions, which numba compiles) and the array branch
    (numpy's, for figures and identification) are one formula: at 12002 speeds from 0 to 60 m/s,
    all five coefficients agree exactly. A float in gives floats out (not numpy scalars, whose
    repr would leak into messages and reports)."""
    p = plant_cfg.surfaces[surface]
    speeds = np.linspace(0.0, 60.0, 12002)
    vector = coefficients(p, speeds)
    for i in range(speeds.size):
        scalar = coefficients(p, float(speeds[i]))
        assert all(type(c) is float for c in scalar)
        assert [float(c[i]) for c in vector] == list(scalar), speeds[i]
