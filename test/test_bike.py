"""Eq. 4: load transfer with wind, front-only braking, rear lift-off; pitch once it lifts."""

from __future__ import annotations

import dataclasses
import math

import pytest

from motoabs_ros.model.bike import GRAVITY_MPS2, loads, pitched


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


# --- pitch about the front contact patch ------------------------------------------------------


def test_pitch_starts_smoothly_where_the_rear_just_unloads(plant_cfg):
    # at th = th' = 0 and the mu that just unloads the rear, the pitched body has th'' = 0 and the
    # same front load and deceleration as eq. 4: the motion continues without a jump
    b = plant_cfg.params.bike
    mus = [1.0 + 1e-4 * i for i in range(5000)]
    mu = next(m for m in mus if loads(b, 10.0, m, 0.0).lifted)
    grounded = loads(b, 10.0, mu - 1e-4, 0.0)
    ld, acc = pitched(b, 10.0, mu, 0.0, 0.0)
    assert acc == pytest.approx(0.0, abs=0.02)
    assert ld.front_n == pytest.approx(grounded.front_n, rel=1e-3)
    assert ld.decel_mps2 == pytest.approx(grounded.decel_mps2, rel=1e-3)


@pytest.mark.parametrize("inertia_above_divergence_kgm2", [None, 0.5])
def test_pitched_body_obeys_newton_about_the_cg(plant_cfg, inertia_above_divergence_kgm2):
    # independent check of the closed form: the vertical, pitch and horizontal equations with its
    # answer; also with the pitch inertia just 0.5 kg m^2 above where the rigid pitch diverges
    b = plant_cfg.params.bike
    th, om, mu, v = 0.12, 0.8, 1.3, 12.0
    if inertia_above_divergence_kgm2 is not None:
        la0, hg0 = b.wheelbase_m - b.cg_to_rear_m, b.cg_height_m
        x0 = la0 * math.cos(th) - hg0 * math.sin(th)
        z0 = la0 * math.sin(th) + hg0 * math.cos(th)
        bound = (mu * z0 - x0) * b.mass_kg * x0
        b = dataclasses.replace(b, pitch_inertia_kgm2=bound + inertia_above_divergence_kgm2)
    ld, acc = pitched(b, v, mu, th, om)
    assert math.isfinite(acc)
    la, hg = b.wheelbase_m - b.cg_to_rear_m, b.cg_height_m
    x = la * math.cos(th) - hg * math.sin(th)
    z = la * math.sin(th) + hg * math.cos(th)
    z_acc = acc * x - om * om * z  # the CG's vertical acceleration with P on the road
    assert ld.front_n - b.mass_kg * GRAVITY_MPS2 == pytest.approx(b.mass_kg * z_acc)
    fw = b.wind_coeff_n_per_m2s2 * v * v
    moment = mu * ld.front_n * z - ld.front_n * x - fw * (b.wind_height_m - hg) * math.cos(th)
    assert b.pitch_inertia_kgm2 * acc == pytest.approx(moment)
    # the front contact decelerates as the CG does plus the body's turn about it
    a_cg = (mu * ld.front_n + fw) / b.mass_kg
    assert ld.decel_mps2 == pytest.approx(a_cg + z * acc + x * om * om)


def test_a_pitch_rate_that_would_lift_the_front_too_leaves_it_unloaded_not_pulled(plant_cfg):
    """Pitching at 10 rad/s the body's turn asks more than gravity gives (th'^2 z > g): the road
    cannot pull the front wheel down, so its load is 0, not negative."""
    b = plant_cfg.params.bike
    ld, acc = pitched(b, 10.0, 0.5, 0.3, 10.0)
    assert ld.front_n == 0.0 and ld.rear_n == 0.0 and ld.lifted


def test_a_released_brake_lets_the_pitched_bike_fall_back(plant_cfg):
    b = plant_cfg.params.bike
    for th in (0.05, 0.3, 0.8):
        _, acc = pitched(b, 10.0, 0.0, th, 0.0)
        assert acc < 0.0


def test_tip_over_angle_is_the_cg_over_the_front_contact(plant_cfg):
    b = plant_cfg.params.bike
    la = b.wheelbase_m - b.cg_to_rear_m
    assert math.degrees(b.tip_over_rad) == pytest.approx(
        math.degrees(math.atan(la / b.cg_height_m))
    )
    # just past it gravity pitches the bike further even with no grip at all
    _, acc = pitched(b, 5.0, 0.0, b.tip_over_rad + 0.01, 0.0)
    assert acc > 0.0


def test_a_divergent_pitch_keeps_the_body_on_the_front_contact(plant_cfg):
    """Where the grip's pull on the rising front outgrows the body's inertia (Ip <= (mu z - x) M x)
    the pitch acceleration is +inf, and the loads are those of the body turning about the
    contact: Nf = M (g - th'^2 z), the whole of it on the front, decelerating by (mu Nf + Fw)/M."""
    p = dataclasses.replace(plant_cfg.params.bike, pitch_inertia_kgm2=1.0)
    v, mu, th, rate = 10.0, 1.4, 0.3, 2.0
    ld, acc = pitched(p, v, mu, th, rate)
    assert acc == math.inf
    z = p.cg_to_front_m * math.sin(th) + p.cg_height_m * math.cos(th)
    nf = p.mass_kg * (GRAVITY_MPS2 - rate * rate * z)
    fw = p.wind_coeff_n_per_m2s2 * v * v
    assert ld.front_n == pytest.approx(nf) and ld.rear_n == 0.0 and ld.lifted
    assert ld.decel_mps2 == pytest.approx((mu * nf + fw) / p.mass_kg)


@pytest.mark.parametrize("mu_rear", [0.0, 0.01])
def test_at_a_grip_difference_of_wheelbase_over_cg_height_the_rear_is_up(plant_cfg, mu_rear):
    """Eq. 4 solved for the deceleration divides by M - (mu_f - mu_r) M HG / L: at
    mu_f - mu_r = L / HG exactly (2.07 here) it vanishes and no load transfer keeps the rear
    down; the loads are the lift-off ones (the whole weight on the front, a = (Fw + mu_f W) / M),
    not a division by zero."""
    b = plant_cfg.params.bike
    mu_front = b.wheelbase_m / b.cg_height_m + mu_rear
    k = b.mass_kg * b.cg_height_m / b.wheelbase_m
    assert b.mass_kg - (mu_front - mu_rear) * k == 0.0  # the ratio lands on the singular point
    ld = loads(b, 20.0, mu_front, mu_rear)
    weight = b.mass_kg * GRAVITY_MPS2
    assert ld.lifted and (ld.front_n, ld.rear_n) == (weight, 0.0)
    fw = b.wind_coeff_n_per_m2s2 * 400.0
    assert ld.decel_mps2 == pytest.approx((fw + mu_front * weight) / b.mass_kg, rel=1e-12)
