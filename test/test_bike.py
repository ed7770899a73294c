"""Eq. 4: load transfer with wind, front-only braking, rear lift-off."""

from __future__ import annotations

import pytest

from motoabs_ros.model.bike import GRAVITY_MPS2, loads


@pytest.mark.parametrize("speed,mu_f", [(0.0, 0.0), (10.0, 0.5), (18.0, 1.0), (25.0, 1.15)])
def test_loads_balance_weight_and_pitch_moment(plant_cfg, speed, mu_f):
    b = plant_cfg.params.bike
    ld = loads(b, speed, mu_f, 0.01)
    assert not ld.lifted
    weight = b.mass_kg * GRAVITY_MPS2
    assert ld.front_n + ld.rear_n == pytest.approx(weight)
    fw = b.wind_coeff_n_per_m2s2 * speed**2
    # moments about the rear contact: Nf*L = M g Lb + M a HG - Fw Hw
    moment = ld.front_n * b.wheelbase_m - (
        weight * b.cg_to_rear_m + b.mass_kg * ld.decel_mps2 * b.cg_height_m - fw * b.wind_height_m
    )
    assert moment == pytest.approx(0.0, abs=1e-9)
    # longitudinal balance M a = Fw + Fxf + Fxr
    assert b.mass_kg * ld.decel_mps2 == pytest.approx(fw + mu_f * ld.front_n + 0.01 * ld.rear_n)


def test_rear_lifts_off_and_never_carries_negative_load(plant_cfg):
    b = plant_cfg.params.bike
    for mu in [0.1 * i for i in range(31)]:
        ld = loads(b, 15.0, mu, 0.01)
        assert ld.rear_n >= 0.0
    ld = loads(b, 15.0, 1.4, 0.01)
    assert ld.lifted and ld.rear_n == 0.0
    weight = b.mass_kg * GRAVITY_MPS2
    assert ld.decel_mps2 == pytest.approx(
        (b.wind_coeff_n_per_m2s2 * 225.0 + 1.4 * weight) / b.mass_kg
    )


def test_lift_off_threshold_is_near_g_la_over_hg(plant_cfg):
    b = plant_cfg.params.bike
    la = b.wheelbase_m - b.cg_to_rear_m
    mus = [1.0 + 0.001 * i for i in range(500)]
    first = next(mu for mu in mus if loads(b, 0.0, mu, 0.0).lifted)
    just_below = loads(b, 0.0, first - 0.001, 0.0)
    assert just_below.decel_mps2 == pytest.approx(GRAVITY_MPS2 * la / b.cg_height_m, rel=0.01)
