"""The bike pitching over its front wheel: lift-off, touch-down, tip-over, and the ECU's guard."""

from __future__ import annotations

import dataclasses
import math

import pytest

from motoabs_ros.ecu.ecu import ecu_config_from_params
from motoabs_ros.ecu.lift import LiftGuard, LiftParams
from motoabs_ros.model.hydraulics import LeverProgramme
from motoabs_ros.sim.closedloop import run_stop
from motoabs_ros.sim.metrics import summarise, summary_lines


def _plant(cfg, mu_max=None, plateau_pa=6.0e6, ramp_s=0.05, pitch=True, surface="asphalt"):
    """A stop from 65 km/h with one squeeze, optionally a grippier tyre or no pitch model."""
    tyre = cfg.surfaces[surface]
    if mu_max is not None:
        tyre = dataclasses.replace(tyre, mu_max=mu_max)
    bike = dataclasses.replace(cfg.params.bike, pitch_dof=pitch)
    cfg = dataclasses.replace(
        cfg,
        params=dataclasses.replace(cfg.params, bike=bike),
        surfaces={**cfg.surfaces, surface: tyre},
        levers={
            **cfg.levers,
            "squeeze": LeverProgramme(plateau_pa, ramp_s, 0.0, plateau_pa, 0.0, 0.0, 0.0),
        },
    )
    return cfg.with_scenario(surface=surface, v0_kmh=65.0, lever="squeeze", faults="")


def _guard(ecu_cfg, enabled):
    flat = dict(ecu_cfg.flat)
    flat["lift.enabled"] = enabled
    return ecu_config_from_params(flat)


def test_a_grippy_front_tyre_without_abs_tips_the_bike_over(plant_cfg, ecu_cfg):
    # peak adhesion 1.45 > La / HG = 1.21: holding the tyre near its peak pitches the bike over
    run = run_stop(_plant(plant_cfg, mu_max=1.45), ecu_cfg.make("off"))
    assert run.outcome == "tipped over"
    names = [e.name for e in run.events]
    assert names.index("rear_lift_off") < names.index("tip_over")
    assert "stopped" not in names
    s = summarise(run)
    # a tip-over is an outcome, never a stopping distance
    assert s.distance_m is None and s.time_s is None and s.outcome == "tipped over"
    assert s.tip_over_s == pytest.approx(run.events[-1].stamp_s)
    assert s.pitch_max_deg == pytest.approx(
        math.degrees(plant_cfg.params.bike.tip_over_rad), rel=1e-6
    )
    assert any("TIPPED OVER" in line for line in summary_lines(s.as_dict()))
    # the last state is finite and goes on the ground-truth topic (a divergent pitch once sent
    # an infinite angle to the encoder and ended the plant node)
    last = run.truths[-1]
    assert math.isfinite(last.pitch_rad) and last.pitch_rad <= plant_cfg.params.bike.tip_over_rad
    from builtin_interfaces.msg import Time

    from motoabs_ros.nodes.convert import TruthEncoder, truth_from_odometry

    msg = TruthEncoder().encode(last, Time())
    assert truth_from_odometry(msg, 0.0, 0.0, 0.0).pitch_rad == pytest.approx(last.pitch_rad)


def test_without_the_pitch_model_the_same_stop_ends_at_rest(plant_cfg, ecu_cfg):
    run = run_stop(_plant(plant_cfg, mu_max=1.45, pitch=False), ecu_cfg.make("off"))
    assert run.outcome == "stopped"
    assert run.pitch_max_rad == 0.0
    assert run.rear_lifted_s > 0.1  # the clamp model lets the rear float without rotating


def test_a_short_lift_lands_again_and_is_reported(plant_cfg, ecu_cfg):
    # a quick squeeze beyond the lift limit, eased off: the rear rises and comes down
    cfg = _plant(plant_cfg, mu_max=1.45, plateau_pa=6.0e6, ramp_s=0.03)
    lever = LeverProgramme(6.0e6, 0.03, 0.15, 3.0e6, 0.02, 0.0, 0.0)
    cfg = dataclasses.replace(cfg, levers={**cfg.levers, "squeeze": lever})
    run = run_stop(cfg.with_scenario(lever="squeeze"), ecu_cfg.make("off"))
    assert run.outcome == "stopped"
    names = [e.name for e in run.events]
    assert "rear_lift_off" in names and "rear_touch_down" in names
    assert names.index("rear_lift_off") < names.index("rear_touch_down")
    assert 0.0 < run.pitch_max_rad < plant_cfg.params.bike.tip_over_rad
    lifted = [t for t in run.truths if t.pitch_rad > 0.0]
    assert lifted and all(t.rear_load_n == 0.0 for t in lifted)
    assert run.truths[-1].pitch_rad == 0.0


def test_lift_off_is_reported_past_a_height_and_touch_down_at_the_road(plant_cfg, ecu_cfg):
    """No ABS, a hard squeeze on asphalt (the rear rises twice). Hysteresis: the rear is
    reported up only once it has risen LIFT_OFF_HEIGHT_M (a pitch of asin(h / L)), and down again
    only when it is back on the road; in between the flag does not flicker."""
    from motoabs_ros.model.plant import LIFT_OFF_HEIGHT_M

    cfg = plant_cfg.with_scenario(lever="t3_asphalt_65_off_high", noise=False)
    run = run_stop(cfg, ecu_cfg.make("none"))
    lift_rad = math.asin(LIFT_OFF_HEIGHT_M / plant_cfg.params.bike.wheelbase_m)
    pitch, lifted = run.array("truths", "pitch_rad"), run.array("truths", "lifted") > 0.5
    ups = [e.stamp_s for e in run.events if e.name == "rear_lift_off"]
    downs = [e.stamp_s for e in run.events if e.name == "rear_touch_down"]
    assert len(ups) == len(downs) == 2 and run.outcome == "stopped"
    assert all(a < b for a, b in zip(ups, downs, strict=True)) and downs[0] < ups[1]
    assert (pitch[lifted] > 0.0).all()  # up only with the body pitched
    band = (pitch > 0.0) & (pitch < lift_rad)
    assert (band & ~lifted).sum() >= 5  # pitched, not yet (or no longer) reported: the band
    assert (band & lifted).sum() >= 1  # coming down through the band, still up
    flips = int(abs(lifted[1:].astype(int) - lifted[:-1].astype(int)).sum())
    assert flips == 4  # two lifts, two landings: no chatter
    t = run.array("truths", "stamp_s")
    for at in ups:  # the tick after the event is pitched past the height, the one before not
        assert pitch[t > at][0] >= lift_rad
        assert pitch[t <= at][-1] < lift_rad
    for at in downs:
        assert pitch[t > at][0] == 0.0
    # the time with the rear up is the pitched ticks' time, within a tick for each of the lifts
    tick_s = float(t[1] - t[0])
    assert abs(run.rear_lifted_s - (pitch > 0.0).sum() * tick_s) <= len(ups) * tick_s


def test_the_estimate_ignores_the_rear_wheel_spinning_on_in_the_air(plant_cfg, ecu_cfg):
    """While the rear is up its wheel only slows by bearing drag, so it reads faster than the
    bike; the estimator's gate must leave it out (a gate of 50 m/s takes it in and misses by
    1.8 m/s)."""
    cfg = plant_cfg.with_scenario(lever="t3_asphalt_65_off_high", noise=False)
    run = run_stop(cfg, ecu_cfg.make("none"))
    n = len(run.samples)
    lifted = run.array("truths", "lifted")[:n] > 0.5
    speed = run.array("truths", "speed_mps")[:n]
    rear_mps = run.array("samples", "rear_wheel_radps") * plant_cfg.params.bike.wheel_radius_m
    assert lifted.sum() >= 20
    assert (rear_mps[lifted] - speed[lifted]).max() > 0.5  # the rear wheel runs fast
    err = abs(run.array("outputs", "speed_est_mps") - speed)
    assert err[lifted].max() < 0.3 and err.max() < 0.3


@pytest.mark.parametrize("controller", ["smc_pwm", "p1r4"])
def test_the_lift_guard_keeps_the_rear_down_where_the_bare_law_tips_over(
    plant_cfg, ecu_cfg, controller
):
    cfg = _plant(plant_cfg, mu_max=1.45, plateau_pa=7.0e6, ramp_s=0.05)
    on = run_stop(cfg, _guard(ecu_cfg, True).make(controller))
    off = run_stop(cfg, _guard(ecu_cfg, False).make(controller))
    assert off.outcome == "tipped over"
    assert on.outcome == "stopped" and on.lamp_on_s is None
    assert math.degrees(on.pitch_max_rad) < 5.0
    assert any(o.lift_guard for o in on.outputs)
    assert not any(o.lift_guard for o in off.outputs)


def test_the_lift_guard_leaves_a_slippery_stop_alone(plant_cfg, ecu_cfg):
    cfg = _plant(plant_cfg, plateau_pa=6.0e6, surface="slippery")
    cfg = cfg.with_scenario(v0_kmh=45.0)
    on = run_stop(cfg, _guard(ecu_cfg, True).make("smc_pwm"))
    off = run_stop(cfg, _guard(ecu_cfg, False).make("smc_pwm"))
    assert not any(o.lift_guard for o in on.outputs)
    assert on.distance_m == off.distance_m


def _params(**changes):
    base = dict(
        enabled=True,
        hold_decel_mps2=11.0,
        hold_rise_per_m=0.0,
        lift_decel_mps2=9.0,
        rear_margin_mps=0.3,
        decel_per_pa=2.0e-6,
        decel_gain_per_mps2=0.25,
        decel_lead_s=0.02,
        integral_gain_pa_per_mps2s=1.0e7,
        pressure_gain_per_pa=1.0e-6,
        lead_s=0.0,
        windup_pa=5.0e5,
        lifted_drop_mps2=2.0,
        clear_samples=2,
    )
    base.update(changes)
    return LiftParams(**base)


def test_guard_leaves_the_law_alone_until_the_deceleration_passes_its_engage_level():
    g = LiftGuard(_params())
    g.update(8.9, 15.0, 15.0, 0.01, 6.0e6)
    assert g.limit(1.0, 8.9) == 1.0 and not g.acted and g.target_pa is None


def test_guard_engages_at_the_pressure_of_the_held_deceleration_and_regulates_to_it():
    """Engaged at 10 m/s^2: the first target is hold / decel_per_pa = 5.5 MPa, and one sample of
    the integral (1 m/s^2 below the hold for 10 ms: +0.1 MPa); the caliper at 5.0 MPa is 0.6
    MPa below: the law's full apply is capped at 0.6."""
    g = LiftGuard(_params())
    g.update(10.0, 15.0, 15.0, 0.01, 5.0e6)
    assert g.limit(1.0, 10.0) == pytest.approx(0.6) and g.acted
    assert g.target_pa == pytest.approx(5.6e6)
    g.update(12.0, 15.0, 15.0, 0.01, 6.6e6)  # 1 m/s^2 above the hold: the target falls 0.1 MPa
    assert g.limit(1.0, 12.0) == pytest.approx(-1.0)  # 1.1 MPa above it: full release
    assert g.target_pa == pytest.approx(5.5e6)
    g.update(12.0, 15.0, 15.0, 0.01, 5.7e6)
    assert g.limit(0.5, 12.0) == pytest.approx(-0.3)
    assert g.limit(-0.8, 12.0) == -0.8  # a deeper release of the law stands


def test_the_target_does_not_wind_up_while_the_law_asks_for_less():
    """Braking below the hold the target rises (0.1 MPa a sample at 1 m/s^2 below); while the
    law's own command is below the guard's cap the target is kept within windup_pa (0.5 MPa)
    of the caliper, so the guard has no stored pressure to let through when it takes over."""
    g = LiftGuard(_params())
    for _ in range(30):
        g.update(10.0, 15.0, 15.0, 0.01, 4.0e6)
        assert g.limit(-0.2, 10.0) == -0.2 and not g.acted
    assert g.target_pa == pytest.approx(4.5e6)
    free = LiftGuard(_params(windup_pa=2e7))
    for _ in range(30):
        free.update(10.0, 15.0, 15.0, 0.01, 4.0e6)
        free.limit(-0.2, 10.0)
    assert free.target_pa == pytest.approx(5.5e6 + 30 * 1e5)


def test_guard_leads_a_rising_caliper():
    g = LiftGuard(_params(lead_s=0.005))
    g.update(10.0, 15.0, 15.0, 0.01, 4.0e6)
    g.limit(1.0, 10.0)  # engaged: 5.6 MPa
    g.update(10.0, 15.0, 15.0, 0.01, 5.0e6)  # rising 100 MPa/s: 5.5 MPa judged 5 ms ahead
    assert g.limit(1.0, 10.0) == pytest.approx(1e-6 * (5.7e6 - 5.5e6))
    g.update(10.0, 15.0, 15.0, 0.01, 5.3e6)  # rising less: 5.45 MPa judged ahead
    assert g.limit(1.0, 10.0) == pytest.approx(1e-6 * (5.8e6 - 5.45e6))
    g.update(10.0, 15.0, 15.0, 0.01, 5.2e6)  # falling: as measured
    assert g.limit(1.0, 10.0) == pytest.approx(1e-6 * (5.9e6 - 5.2e6))


def test_the_held_deceleration_rises_with_speed_squared_and_drops_with_the_rear_up():
    g = LiftGuard(_params(hold_rise_per_m=0.001))
    g.update(10.0, 20.0, 20.0, 0.01, 5.0e6)
    g.limit(1.0, 10.0)
    assert g.hold_mps2 == pytest.approx(11.0 + 0.001 * 400.0)
    assert g.target_pa == pytest.approx(11.4 / 2e-6 + 1e7 * 1.4 * 0.01)
    g.update(11.5, 20.5, 20.0, 0.01, 5.0e6)  # the rear faster than the estimate: lifted
    assert g.lifted
    g.limit(1.0, 11.5)
    assert g.hold_mps2 == pytest.approx(11.4 - 2.0)


def test_guard_sees_a_lifted_rear_from_the_rear_wheel_and_clears_on_landing():
    g = LiftGuard(_params())
    g.update(11.5, 15.5, 15.0, 0.01)  # rear faster than the estimate while braking hard
    assert g.lifted
    g.update(8.0, 15.0, 15.0, 0.01)  # the rear reads the estimate again: one sample
    assert g.lifted
    g.update(8.0, 15.0, 15.0, 0.01)  # two: down
    assert not g.lifted


def test_without_a_caliper_reading_the_master_stands_in_for_it_until_the_first_release():
    """The caliper transmitter failed (the ECU degraded): with the valve still open the caliper
    follows the lever, so the guard regulates the master reading to the first target (11 m/s^2
    held: 5.5 MPa), engaged when the master judged a tick ahead passes it even below the
    engage deceleration; there is no integral (no later pressure to correct it on)."""
    g = LiftGuard(_params(lead_s=0.01))
    g.update(5.0, 15.0, 15.0, 0.01, None, 4.0e6)
    assert g.limit(1.0, 5.0) == 1.0 and g.target_pa is None  # 4 MPa, no rise known yet
    g.update(6.0, 15.0, 15.0, 0.01, None, 5.0e6)  # rising 100 MPa/s: 6 MPa judged ahead
    assert g.limit(1.0, 6.0) == pytest.approx(1e-6 * (5.5e6 - 6.0e6)) and g.acted
    assert g.target_pa == pytest.approx(5.5e6)
    g.update(6.0, 15.0, 15.0, 0.01, None, 5.0e6)
    # the first release came, the valve closed: the deceleration is regulated now, 5 m/s^2
    # under the hold (0.25 x 5, at most full duty), the master no longer read
    assert g.limit(1.0, 6.0) == 1.0 and not g.acted
    assert g.target_pa == pytest.approx(5.5e6)  # nothing was integrated


def test_after_the_first_release_without_a_caliper_the_guard_regulates_the_deceleration():
    """Valve closed, no caliper reading: the cap is decel_gain (0.25 per m/s^2) times the held
    deceleration less the measured one judged decel_lead_s (20 ms) ahead along its change; the
    law's own lower command stands; the rear up holds 2 m/s^2 lower."""
    g = LiftGuard(_params())
    g.update(8.0, 15.0, 15.0, 0.01, None, 3.0e6)
    assert g.limit(-0.5, 8.0) == -0.5  # not engaged; the law releases: the valve closes
    g.update(10.0, 15.0, 15.0, 0.01, None, 8.0e6)  # engaged; rising 200 m/s^3: 14 judged ahead
    assert g.limit(1.0, 10.0) == pytest.approx(0.25 * (11.0 - 14.0))
    g.update(10.0, 15.0, 15.0, 0.01, None, 8.0e6)  # steady, 1 m/s^2 under the hold
    assert g.limit(1.0, 10.0) == pytest.approx(0.25) and g.limit(-0.6, 10.0) == -0.6
    g.update(12.0, 15.0, 15.0, 0.01, None, 8.0e6)  # 16 judged ahead: -1.25, at most full duty
    assert g.limit(1.0, 12.0) == -1.0
    g.update(12.0, 15.0, 15.0, 0.01, None, 8.0e6)  # steady, 1 m/s^2 above
    assert g.limit(1.0, 12.0) == pytest.approx(-0.25)
    g.update(9.5, 15.0, 15.0, 0.01, None, 8.0e6)  # falling 250 m/s^3: 4.5 judged ahead
    assert g.limit(1.0, 9.5) == 1.0
    g.update(10.0, 15.5, 15.0, 0.01, None, 8.0e6)  # the rear up: held at 9; 11 judged ahead
    assert g.lifted and g.limit(1.0, 10.0) == pytest.approx(0.25 * (9.0 - 11.0))


def test_without_either_pressure_the_guard_waits_for_the_engage_deceleration():
    g = LiftGuard(_params())
    g.update(8.0, 15.0, 15.0, 0.01)
    assert g.limit(1.0, 8.0) == 1.0 and not g.acted and g.target_pa is None
    g.update(10.0, 15.0, 15.0, 0.01)  # engaged: 1 m/s^2 under the hold, rising 200 m/s^3
    assert g.limit(1.0, 10.0) == pytest.approx(0.25 * (11.0 - 14.0))
    g.reset()  # ABS active again: the valve is open again, the master stands in once more
    g.update(5.0, 15.0, 15.0, 0.01, None, 6.0e6)
    assert g.limit(1.0, 5.0) == pytest.approx(1e-6 * (5.5e6 - 6.0e6))


@pytest.mark.parametrize("mode", ["caliper", "master", "deceleration"])
def test_each_mode_engages_strictly_above_its_levels(mode):
    """At exactly the engage deceleration (9 m/s^2), and with the master at exactly the first
    target, no mode engages; just above, each does."""
    first = 11.0 / 2.0e-6
    for decel, engaged in ((9.0, False), (9.0 + 1e-9, True)):
        g = LiftGuard(_params())
        if mode == "caliper":
            g.update(decel, 15.0, 15.0, 0.01, 4.0e6)
        elif mode == "master":
            g.update(decel, 15.0, 15.0, 0.01, None, 4.0e6)
        else:
            g.update(5.0, 15.0, 15.0, 0.01, None, 3.0e6)
            g.limit(-0.5, 5.0)  # released: the valve closed
            g.update(decel, 15.0, 15.0, 0.01, None, 3.0e6)
        g.limit(1.0, decel)
        assert (g.target_pa is not None) is engaged, (mode, decel)
    for pm, engaged in ((first, False), (first * (1.0 + 1e-9), True)):
        g = LiftGuard(_params())
        g.update(5.0, 15.0, 15.0, 0.01, None, pm)  # the first reading: no rise to judge ahead
        g.limit(1.0, 5.0)
        assert (g.target_pa is not None) is engaged, pm


def test_the_target_never_goes_below_zero_and_the_deceleration_mode_names_the_first():
    """A deceleration far above the hold drives the integral's target down to 0 Pa exactly, not
    below; the deceleration mode, engaged, marks it with the first target (the pressure the held
    deceleration needs at steady slip)."""
    g = LiftGuard(_params())
    g.update(10.0, 15.0, 15.0, 0.01, 5.0e6)
    g.limit(1.0, 10.0)
    for _ in range(5):
        g.update(60.0, 15.0, 15.0, 0.01, 5.0e6)  # 49 m/s^2 over: -4.9 MPa a sample
        g.limit(1.0, 60.0)
    assert g.target_pa == 0.0
    d = LiftGuard(_params())
    d.update(10.0, 15.0, 15.0, 0.01)
    d.limit(1.0, 10.0)
    assert d.target_pa == pytest.approx(11.0 / 2.0e-6)


def test_rates_are_zero_without_two_readings_or_time_and_a_pressure_counts_only_its_rise():
    """The first reading after a reset, or a sample with no time since the last (a repeated
    stamp), gives no rate (and no division by zero); a falling caliper or master no rise, while
    the deceleration's rate keeps its sign."""
    g = LiftGuard(_params())
    g.update(10.0, 15.0, 15.0, 0.01, 5.0e6, 6.0e6)
    assert (g._rise_pa_per_s, g._master_rise_pa_per_s, g._decel_rate_mps3) == (0.0, 0.0, 0.0)  # noqa: SLF001
    g.update(11.0, 15.0, 15.0, 0.0, 5.5e6, 6.5e6)  # no time: no rate
    assert (g._rise_pa_per_s, g._master_rise_pa_per_s, g._decel_rate_mps3) == (0.0, 0.0, 0.0)  # noqa: SLF001
    g.update(10.0, 15.0, 15.0, 0.01, 5.0e6, 6.0e6)  # all three falling
    assert (g._rise_pa_per_s, g._master_rise_pa_per_s) == (0.0, 0.0)  # noqa: SLF001
    assert g._decel_rate_mps3 == pytest.approx(-100.0)  # noqa: SLF001


def test_a_rear_that_reads_high_again_starts_the_landing_count_again():
    """Lifted, one sample at the estimate, then high again (a bounce): the count of samples at the
    estimate starts from nothing, so the guard clears only after clear_samples (2) more."""
    g = LiftGuard(_params())
    g.update(11.5, 15.5, 15.0, 0.01)
    g.update(8.0, 15.0, 15.0, 0.01)  # one sample down
    g.update(11.5, 15.5, 15.0, 0.01)  # up again
    g.update(8.0, 15.0, 15.0, 0.01)  # one sample down after the bounce: still lifted
    assert g.lifted
    g.update(8.0, 15.0, 15.0, 0.01)
    assert not g.lifted


def test_a_reset_guard_forgets_a_lift_its_target_and_the_caliper_before():
    """Reset (ABS has just become active): a lift seen before is forgotten, so a grounded rear
    leaves the law's command alone at once (no clearing samples); the target is gone, and the
    next caliper reading is no rise over the one before the reset."""
    g = LiftGuard(_params(clear_samples=3, lead_s=0.02))
    g.update(11.5, 15.5, 15.0, 0.01, 2.0e6)
    g.limit(1.0, 11.5)
    assert g.lifted and g.target_pa is not None
    g.reset()
    assert not g.lifted and not g.acted and g.target_pa is None
    g.update(8.0, 15.0, 15.0, 0.01, 6.0e6)  # grounded, below the engage level
    assert not g.lifted and g.limit(0.7, 8.0) == 0.7 and not g.acted
    g.update(10.0, 15.0, 15.0, 0.01, 6.0e6)  # engaged now: no rise from 2 MPa remembered
    assert g.limit(1.0, 10.0) == pytest.approx(1e-6 * (5.6e6 - 6.0e6))


def test_a_disabled_guard_never_acts():
    g = LiftGuard(_params(enabled=False))
    g.update(20.0, 30.0, 15.0, 0.01)
    assert not g.lifted and g.limit(1.0, 20.0) == 1.0
