"""Pieces of the core that only the nodes call: the modulator's state name (the plant's
diagnostics), the monitor's outside report and its list of codes, the ECU's retune, the fault
schedule's text (a node parameter), and the passive law's command."""

from __future__ import annotations

import dataclasses
import math
import re
from pathlib import Path

import pytest
from conftest import advance_watching_substeps
from hypothesis import given, settings
from hypothesis import strategies as st

from motoabs_ros.config import config_dir
from motoabs_ros.ecu.controllers import ControlInputs, Off, OffGains, SmcGains, SmcPwm
from motoabs_ros.ecu.monitor import ACCEL, Monitor
from motoabs_ros.errors import ConfigError
from motoabs_ros.model import plant as plant_module
from motoabs_ros.model.bike import GRAVITY_MPS2
from motoabs_ros.model.faults import parse_schedule, schedule_text
from motoabs_ros.model.hydraulics import LeverProgramme, Modulator
from motoabs_ros.model.plant import Plant, load_plant_config
from motoabs_ros.signals import SensorSample

MASTER_PA = 8e6


def test_the_modulator_names_its_state_through_a_release_and_back(plant_cfg):
    m = Modulator(plant_cfg.params.modulator)
    assert m.state_name() == "idle"
    names = []
    for _ in range(40):  # release: the cam turns away from home
        m.step(-1.0, MASTER_PA, 0.001)
        names.append(m.state_name())
    assert names[-1] == "decompress" and m.lift_m() > m.p.valve_open_lift_m
    slow = 0
    for _ in range(200):  # the motor off: the cam comes to rest, away from home
        m.step(0.0, MASTER_PA, 0.001)
        if abs(m.cam_radps) <= 1e-6:
            break
        assert m.state_name() == "decompress", m.cam_radps  # turning, however slowly
        slow += m.cam_radps < 1.0
    assert slow >= 3  # it was seen turning below 1 rad/s
    assert m.state_name() == "hold"
    m.step(1.0, MASTER_PA, 1e-5)  # the first 10 us of the motor's run back
    assert -1.0 < m.cam_radps < 0.0 and m.state_name() == "compress", m.cam_radps
    for _ in range(5):
        m.step(1.0, MASTER_PA, 0.001)
    assert m.state_name() == "compress"
    for _ in range(5000):  # home again, the valve open: the caliper is on the master
        m.step(1.0, MASTER_PA, 0.001)
        if m.cam_rad == 0.0:
            break
    m.step(0.0, MASTER_PA, 0.001)
    assert m.cam_rad == 0.0 and m.state_name() == "idle"


def _cam_slope_m_per_rad(p, cam_rad: float) -> float:
    """dh/dtheta from the cam laws as docs/model.md states them: linear h = H theta / Theta;
    harmonic h = H/2 (1 - cos(pi theta / Theta))."""
    if p.cam_law == "linear":
        return p.cam_lift_m / p.cam_travel_rad
    k = math.pi / p.cam_travel_rad
    return 0.5 * p.cam_lift_m * k * math.sin(k * cam_rad)


def _modulator_at(p, cam_rad: float, caliper_pa: float, cam_radps: float = 0.0) -> Modulator:
    """A modulator of ``p`` with its cam at ``cam_rad`` (turning at ``cam_radps``) and the fluid
    that puts its caliper at ``caliper_pa``."""
    m = Modulator(p)
    m.cam_rad, m.cam_radps, m.caliper_pa = cam_rad, cam_radps, caliper_pa
    m.fluid_m3 = p.spool_area_m2 * m.lift_m() + caliper_pa * p.caliper_compliance_m3_per_pa
    return m


@pytest.mark.parametrize("law", ["linear", "harmonic"])
@pytest.mark.parametrize("cam_radps", [8.0, 0.0, -8.0])
def test_the_cam_torque_is_the_member_force_times_the_cam_slope(plant_cfg, law, cam_radps):
    """Eq. 1-3 without the inertia term: T = (mc g + cc h' w + Ps Ah) h' at the cam angle the
    step starts from; the member's damping adds to the load while the cam lifts and takes from
    it while the cam returns."""
    p = dataclasses.replace(plant_cfg.params.modulator, cam_law=law)
    assert p.member_damping_ns_per_m > 0.0
    cam_rad, caliper_pa = 1.1, 4e6
    m = _modulator_at(p, cam_rad, caliper_pa, cam_radps)
    m.step(0.0, MASTER_PA, 0.001)
    slope = _cam_slope_m_per_rad(p, cam_rad)
    held_n = p.member_mass_kg * GRAVITY_MPS2 + caliper_pa * p.spool_area_m2
    damping_n = p.member_damping_ns_per_m * slope * cam_radps
    assert m.cam_torque_nm == pytest.approx((held_n + damping_n) * slope, rel=1e-12)
    if cam_radps:
        assert abs(m.cam_torque_nm - held_n * slope) > 1e-4 * held_n * slope


@pytest.mark.parametrize("cam_rad", [0.5, 1.0, 2.0, "full"])
def test_a_still_unpowered_cam_holds_its_lift_and_only_the_check_valve_refills(plant_cfg, cam_rad):
    """The gearbox holds an idle cam wherever it stopped (at any angle, full travel too): the
    spool keeps the caliper shut off from the master, so only the check valve's orifice refills
    it, q = k sqrt(Pm - Ps)."""
    p = plant_cfg.params.modulator
    cam_rad = p.cam_travel_rad if cam_rad == "full" else cam_rad
    caliper_pa, dt_s = 3e6, 0.001
    m = Modulator(p)
    m.cam_rad, m.cam_radps, m.caliper_pa = cam_rad, 0.0, caliper_pa
    lift_m = p.cam_lift_m * cam_rad / p.cam_travel_rad  # the shipped cam is linear
    assert p.cam_law == "linear" and lift_m > p.valve_open_lift_m
    m.fluid_m3 = p.spool_area_m2 * lift_m + caliper_pa * p.caliper_compliance_m3_per_pa
    pa = m.step(0.0, MASTER_PA, dt_s)
    assert (m.cam_rad, m.cam_radps) == (cam_rad, 0.0)
    refill_pa = (
        p.orifice_coeff_m3_per_s_sqrt_pa
        * math.sqrt(MASTER_PA - caliper_pa)
        * dt_s
        / p.caliper_compliance_m3_per_pa
    )
    assert refill_pa > 1e3
    assert pa == pytest.approx(caliper_pa + refill_pa, rel=1e-9)


@pytest.mark.parametrize("cam_radps", [0.5, 1.0, 3.0])
def test_a_cam_still_turning_at_home_coasts_on_when_the_drive_is_cut(plant_cfg, cam_radps):
    """The motor's speed lags (time constant tau): a cam leaving home when the drive is cut
    slows by the factor exp(-dt/tau) over the step and turns by that speed times dt."""
    p = plant_cfg.params.modulator
    dt_s = 0.001
    m = Modulator(p)
    m.cam_radps = cam_radps
    assert m.cam_rad == 0.0
    m.step(0.0, MASTER_PA, dt_s)
    speed = cam_radps * math.exp(-dt_s / p.motor_time_const_s)
    assert m.cam_radps == pytest.approx(speed, rel=1e-12)
    assert m.cam_rad == pytest.approx(speed * dt_s, rel=1e-12)


@pytest.mark.parametrize(
    ("law", "drive", "caliper_pa", "clip"),
    [
        ("linear", 1.0, 4e6, None),
        ("linear", 1.0, 14e6, "fast"),
        ("harmonic", 1.0, 10e6, "fast"),
        ("harmonic", -1.0, 4e6, None),
        ("harmonic", -1.0, 20e6, "stall"),
        ("linear", -1.0, 30e6, "stall"),
    ],
)
def test_the_cam_torque_slows_lifting_and_speeds_returning_within_the_motor_limits(
    plant_cfg, law, drive, caliper_pa, clip
):
    """The DC motor's speed from a standstill at half travel: lifting (drive -1) the load
    T / T_stall takes from the no-load speed, returning (drive +1) it adds to it; the speed stays
    within 0 (a motor loaded past stall stands, the gearbox is not back-drivable) and 1.5 times
    the no-load speed. Over one step the speed relaxes toward that by 1 - exp(-dt/tau)."""
    p = dataclasses.replace(plant_cfg.params.modulator, cam_law=law)
    cam_rad, dt_s = 0.5 * p.cam_travel_rad, 0.001
    m = _modulator_at(p, cam_rad, caliper_pa)
    m.step(drive, caliper_pa, dt_s)
    slope = _cam_slope_m_per_rad(p, cam_rad)
    load = (
        (p.member_mass_kg * GRAVITY_MPS2 + caliper_pa * p.spool_area_m2)
        * slope
        / p.cam_stall_torque_nm
    )
    free = 1.0 + load if drive > 0.0 else 1.0 - load
    assert (clip == "fast") == (free > 1.5) and (clip == "stall") == (free < 0.0)
    factor = min(max(free, 0.0), 1.5)
    target_radps = -drive * p.cam_no_load_speed_radps * factor
    speed = target_radps * (1.0 - math.exp(-dt_s / p.motor_time_const_s))
    assert m.cam_radps == pytest.approx(speed, rel=1e-12, abs=1e-300)
    assert m.cam_rad == pytest.approx(cam_rad + speed * dt_s, rel=1e-12)


def test_a_cam_driven_past_full_travel_rests_there_and_starts_back_from_a_standstill(plant_cfg):
    """Full travel is a stop: a lifting motor holds the cam there with its speed 0 (the state
    reads hold, not decompress), and a return from there starts from rest, the speed relaxing
    toward the returning target by 1 - exp(-dt/tau) in the first step."""
    p = plant_cfg.params.modulator
    dt_s = 0.001
    m = Modulator(p)
    m.cam_rad = p.cam_travel_rad - 1e-3
    for _ in range(5):
        m.step(-1.0, MASTER_PA, dt_s)
        assert (m.cam_rad, m.cam_radps) == (p.cam_travel_rad, 0.0)
    assert m.state_name() == "hold"
    m.caliper_pa = 0.0  # released: no load on the way back
    m.step(1.0, MASTER_PA, dt_s)
    slope = _cam_slope_m_per_rad(p, p.cam_travel_rad)
    load = p.member_mass_kg * GRAVITY_MPS2 * slope / p.cam_stall_torque_nm
    target_radps = -p.cam_no_load_speed_radps * (1.0 + load)
    speed = target_radps * (1.0 - math.exp(-dt_s / p.motor_time_const_s))
    assert m.cam_radps == pytest.approx(speed, rel=1e-12)
    assert m.cam_rad == pytest.approx(p.cam_travel_rad + speed * dt_s, rel=1e-12)


@pytest.mark.parametrize("gap_pa", [0.25, 0.5, 1.0])
def test_the_check_valve_refills_a_caliper_its_last_pascal_below_the_master(plant_cfg, gap_pa):
    """With the spool shut the orifice's flow over a millisecond (k sqrt(gap) dt / C, about
    1.25 Pa at a 1 Pa gap) covers a gap of a pascal or less; the spool's relief bounds the caliper
    at the master pressure, so it reaches the master exactly."""
    p = plant_cfg.params.modulator
    m = _modulator_at(p, 1.0, MASTER_PA - gap_pa)
    refill_pa = (
        p.orifice_coeff_m3_per_s_sqrt_pa
        * math.sqrt(gap_pa)
        * 0.001
        / p.caliper_compliance_m3_per_pa
    )
    assert refill_pa > gap_pa and m.lift_m() > p.valve_open_lift_m
    assert m.step(0.0, MASTER_PA, 0.001) == pytest.approx(MASTER_PA, rel=1e-12)


@pytest.mark.parametrize("open_lift_m", [0.0, 3e-4])
def test_at_home_the_spool_connects_the_caliper_to_the_master_even_with_no_opening_lift(
    plant_cfg, open_lift_m
):
    """valve_open_lift_m may be 0 (the spool connects at home only): a caliper at 0 behind a
    master at 8 MPa then fills as with the shipped opening lift, toward the master by
    1 - exp(-dt/tau_valve) in a step, on top of what the check valve let through."""
    p = dataclasses.replace(plant_cfg.params.modulator, valve_open_lift_m=open_lift_m)
    c, dt_s = p.caliper_compliance_m3_per_pa, 0.001
    m = Modulator(p)
    pa = m.step(0.0, MASTER_PA, dt_s)
    through_valve_m3 = p.orifice_coeff_m3_per_s_sqrt_pa * math.sqrt(MASTER_PA) * dt_s
    decay = math.exp(-dt_s / p.valve_time_const_s)
    fluid_m3 = MASTER_PA * c + (through_valve_m3 - MASTER_PA * c) * decay
    assert pa == pytest.approx(fluid_m3 / c, rel=1e-12)
    assert 0.2 * MASTER_PA < pa < 0.5 * MASTER_PA


@pytest.mark.parametrize("master_pa", [0.0, 0.25, 0.5, 1.5])
def test_the_caliper_follows_the_master_to_a_fraction_of_a_pascal_and_never_below_zero(
    plant_cfg, master_pa
):
    """No dead band at the bottom: a caliper at home behind a master of about a pascal
    ends the step at the master's pressure (the check valve's flow alone would overshoot it; the
    spool's relief bounds it there), and with no lever at all it stays at exactly 0. A cam that
    lifts from there would draw the caliper below 0: it reads 0."""
    m = Modulator(plant_cfg.params.modulator)
    assert m.step(0.0, master_pa, 0.001) == pytest.approx(master_pa, rel=1e-9, abs=0.0)
    if master_pa == 0.0:
        for _ in range(3):
            assert m.step(-1.0, 0.0, 0.001) == 0.0 and m.cam_rad > 0.0


def test_an_outside_report_confirms_at_once_and_latches_the_fail_safe(ecu_cfg):
    mon = Monitor(ecu_cfg.monitor)
    assert mon.active_codes() == [] and mon.lamp_on_s is None
    mon.report("ECU_OVERRUN", "ecu", 0.42)
    rec = mon.memory["ECU_OVERRUN"]
    assert (rec.signal, rec.detected_s, rec.confirmed_s, rec.count) == ("ecu", 0.42, 0.42, 1)
    assert mon.lamp_on_s == 0.42 and mon.failsafe_s == 0.42
    assert mon.command(0.42) == 1.0  # the cam goes home first
    assert mon.command(0.42 + ecu_cfg.monitor.failsafe_return_s + 1e-9) == 0.0
    mon.report("ECU_OVERRUN", "ecu", 0.5)  # counted again, first times kept
    assert (rec.count, rec.detected_s, mon.failsafe_s) == (2, 0.42, 0.42)


def test_active_codes_are_the_confirmed_ones_in_the_order_they_were_confirmed(ecu_cfg):
    mon = Monitor(ecu_cfg.monitor)
    mon.report("B_LATER", "accel", 0.9)
    mon.report("A_FIRST", "front_wheel", 0.3)
    mon.report("AT_START", "rear_wheel", 0.0)  # confirmed at 0 s: still the first
    mon.memory["C_PENDING"] = dataclasses.replace(
        mon.memory["A_FIRST"], code="C_PENDING", confirmed_s=None
    )
    assert mon.active_codes() == ["AT_START", "A_FIRST", "B_LATER"]


def _sample(k: int, r: float, rear_extra_mps: float = 0.0) -> tuple[SensorSample, float]:
    """Tick ``k`` of a bike slowing at about 5 m/s^2 from 20 m/s, both wheels rolling (the rear
    ``rear_extra_mps`` faster); the accelerometer's reading wavers by 0.01 m/s^2 (a reading that
    never changes is a frozen sensor). Returns the sample and its acceleration."""
    accel = -5.0 + (0.01 if k % 2 else -0.01)
    speed = 20.0 - 0.05 * k
    return SensorSample(0.01 * k, speed / r, (speed + rear_extra_mps) / r, accel, 0.0, 0.0), accel


def test_a_retune_takes_effect_at_once_and_keeps_the_estimate(ecu_cfg):
    r = ecu_cfg.params.wheel_radius_m
    ecu = ecu_cfg.make("smc_pwm")
    for k in range(5):
        ecu.step(_sample(k, r)[0])
    assert not ecu.monitor.memory
    before = ecu.estimator.speed_mps
    assert before == pytest.approx(19.8, abs=0.01)
    gainless = dataclasses.replace(ecu_cfg.params, rear_gain=0.0)
    monitor = dataclasses.replace(ecu_cfg.monitor, failsafe_return_s=0.5)
    lift = dataclasses.replace(ecu_cfg.lift, hold_decel_mps2=ecu_cfg.lift.hold_decel_mps2 + 1.0)
    ecu.retune(gainless, monitor, lift)
    assert ecu.estimator.speed_mps == before  # carried on, not restarted
    assert ecu.p is gainless and ecu.estimator.p is gainless
    assert ecu.monitor.p is monitor and ecu.lift.p is lift
    # the rear wheel 0.3 m/s fast (inside the gate): no pull without a gain...
    sample, accel = _sample(5, r, rear_extra_mps=0.3)
    ecu.step(sample)
    assert ecu.estimator.correction_mps == 0.0
    assert ecu.estimator.speed_mps == pytest.approx(before + accel * 0.01, abs=1e-12)
    # ...and the configured pull once the file's settings are back (monitor and lift kept)
    ecu.retune(ecu_cfg.params)
    assert ecu.monitor.p is monitor and ecu.lift.p is lift
    previous = ecu.estimator.speed_mps
    sample, accel = _sample(6, r, rear_extra_mps=0.3)
    ecu.step(sample)
    gap = (19.7 + 0.3) - (previous + accel * 0.01)
    assert ecu.estimator.correction_mps == pytest.approx(ecu_cfg.params.rear_gain * gap, rel=1e-9)


@pytest.mark.parametrize("repeats", [1, 2, 3])
def test_an_accelerometer_that_repeats_is_frozen_on_its_third_equal_reading(ecu_cfg, repeats):
    """accel_frozen_samples (3): three identical readings in a row confirm ACCEL_FROZEN at once
    (a live accelerometer never repeats to the bit); two are a coincidence."""
    assert ecu_cfg.monitor.accel_frozen_samples == 3
    r = ecu_cfg.params.wheel_radius_m
    ecu = ecu_cfg.make("smc_pwm")
    for k in range(6):
        ecu.step(_sample(k, r)[0])
    held = _sample(6, r)[0]
    for k in range(6, 6 + repeats):
        sample = dataclasses.replace(_sample(k, r)[0], accel_x_mps2=held.accel_x_mps2)
        ecu.step(sample)
    rec = ecu.monitor.memory.get("ACCEL_FROZEN")
    if repeats < 3:
        assert rec is None and ecu.monitor.lamp_on_s is None
    else:
        assert (rec.signal, rec.detected_s, rec.confirmed_s) == ("accel", 0.08, 0.08)
        assert ecu.monitor.failsafe_s == 0.08


def test_a_schedule_holds_one_fault_a_sensor_inside_the_run():
    assert len(parse_schedule("accel:zero@1 front_wheel:zero@2", 30.0)) == 2
    with pytest.raises(ConfigError, match="already has a fault"):
        parse_schedule("accel:zero@1 accel:nan@2", 30.0)
    with pytest.raises(ConfigError, match="outside the run"):
        parse_schedule("accel:zero@30", 30.0)  # at the very end: never acts
    assert parse_schedule("accel:zero@29.99", 30.0)


def test_a_fault_schedule_written_as_text_reads_back_as_the_same_schedule():
    specs = parse_schedule("front_wheel:zero@0.3 accel:offset:2.5@0.75;modulator:motor_open@1")
    text = schedule_text(specs)
    assert text == "front_wheel:zero@0.3;accel:offset:2.5@0.75;modulator:motor_open@1.0"
    assert parse_schedule(text) == specs
    assert schedule_text(()) == "" and parse_schedule("") == ()


def test_the_passive_law_never_drives_the_motor():
    law = Off(OffGains())
    for slip in (0.0, 0.5, 1.0):
        x = ControlInputs(slip=slip, wheel_accel_mps2=-50.0, speed_mps=20.0, dt_s=0.01)
        assert law.command(x) == 0.0
    assert Off.passive


def _moving(k: int, ecu_cfg) -> SensorSample:
    return _sample(k, ecu_cfg.params.wheel_radius_m)[0]


def test_a_confirmed_signal_is_no_longer_read_and_the_others_are(ecu_cfg):
    mon = Monitor(ecu_cfg.monitor)
    first = mon.screen(_moving(0, ecu_cfg))
    assert first.accel_x_mps2 is not None
    mon.report("ACCEL_FROZEN", "accel", 0.0)
    later = mon.screen(_moving(1, ecu_cfg))
    assert later.accel_x_mps2 is None  # confirmed faulty: never read again
    assert later.front_wheel_radps == _moving(1, ecu_cfg).front_wheel_radps
    assert later.rear_wheel_radps == _moving(1, ecu_cfg).rear_wheel_radps


def test_a_rear_wheel_fault_alone_degrades_and_an_ambiguous_one_fails_safe(ecu_cfg):
    mon = Monitor(ecu_cfg.monitor)
    mon._confirm("rear_wheel", 0.2)  # noqa: SLF001 - the confirmation rule itself
    assert (mon.lamp_on_s, mon.degraded_s, mon.failsafe_s) == (0.2, 0.2, None)
    assert not mon.rear_trusted and mon.command(0.3) == 0.0  # ABS carries on: no fail-safe
    mon._confirm("rear_wheel", 0.5)  # noqa: SLF001
    assert (mon.lamp_on_s, mon.degraded_s) == (0.2, 0.2)  # the first times are kept
    mon._confirm("rear_wheel", 0.6, ambiguous=True)  # noqa: SLF001 - the accelerometer may lie
    assert mon.failsafe_s == 0.6 and mon.lamp_on_s == 0.2


def test_a_modulator_fault_switches_the_motor_off_at_once_instead_of_homing(ecu_cfg):
    sensor, modulator = Monitor(ecu_cfg.monitor), Monitor(ecu_cfg.monitor)
    sensor.report("FRONT_WHEEL_RATE", "front_wheel", 0.3)
    modulator.report("MODULATOR_NO_RESPONSE", "modulator", 0.3)
    assert not sensor.modulator_fault and modulator.modulator_fault
    assert sensor.command(0.31) == 1.0  # home first (compress)
    assert modulator.command(0.31) == 0.0  # a motor that misbehaves is not driven at all
    assert modulator.failsafe_s == 0.3 and modulator.lamp_on_s == 0.3


def _faulty(schedule: str, n: int = 400):
    from motoabs_ros.model.faults import FaultInjector

    inj = FaultInjector(parse_schedule(schedule), seed=4, pressure_range_pa=2e7)
    clean = [
        SensorSample(0.01 * k, 90.0 - 0.1 * k, 91.0 - 0.1 * k, -5.0 + 0.001 * k, 8e6 + k, 6e6 + k)
        for k in range(n)
    ]
    return clean, [inj.apply_sample(s) for s in clean]


def test_two_stuck_sensors_each_hold_their_own_reading():
    clean, got = _faulty("accel:stuck@0.1 caliper_pressure:stuck@0.2")
    assert {s.accel_x_mps2 for s in got[10:]} == {clean[10].accel_x_mps2}
    assert {s.caliper_pressure_pa for s in got[20:]} == {clean[20].caliper_pressure_pa}
    assert [s.accel_x_mps2 for s in got[:10]] == [s.accel_x_mps2 for s in clean[:10]]


def test_a_noise_fault_adds_zero_mean_noise_of_its_size():
    import numpy as np

    clean, got = _faulty("front_wheel:noise:2.0@0.0", n=4000)
    err = np.array([g.front_wheel_radps - c.front_wheel_radps for g, c in zip(got, clean)])
    assert abs(err.mean()) < 0.1 and err.std() == pytest.approx(2.0, rel=0.05)
    assert abs(err).max() < 10.0  # normal tails, nothing divided by a near-zero draw


def test_offset_and_gain_faults_shift_and_scale_by_their_argument():
    clean, got = _faulty("accel:offset:1.5@0.0 master_pressure:gain:0.5@0.0", n=5)
    for g, c in zip(got, clean):
        assert g.accel_x_mps2 == pytest.approx(c.accel_x_mps2 + 1.5, abs=1e-12)
        assert g.master_pressure_pa == pytest.approx(0.5 * c.master_pressure_pa, rel=1e-12)


def test_an_offset_or_noise_of_zero_leaves_the_reading_as_it_was():
    clean, got = _faulty("accel:offset:0@0.0 front_wheel:noise:0@0.0", n=5)
    assert [(g.accel_x_mps2, g.front_wheel_radps) for g in got] == [
        (c.accel_x_mps2, c.front_wheel_radps) for c in clean
    ]


def test_slip_at_rest_is_zero():
    from motoabs_ros.model.plant import true_slip

    assert true_slip(0.0, 0.0, 0.3, 1.0) == 0.0
    assert true_slip(0.0, 5.0, 0.3, 1.0) == 0.0  # at rest, whatever the wheel reads
    assert true_slip(10.0, 0.0, 0.3, 1.0) == 1.0 and true_slip(10.0, 10.0 / 0.3, 0.3, 1.0) == 0.0


def test_a_later_fault_does_not_hold_back_an_earlier_one_on_another_sensor():
    # the schedule lists the later fault first: the earlier one still acts at its own time
    clean, got = _faulty("accel:zero@0.5 front_wheel:zero@0.1", n=60)
    assert got[20].front_wheel_radps == 0.0 and got[20].accel_x_mps2 == clean[20].accel_x_mps2
    assert got[55].accel_x_mps2 == 0.0


def test_a_check_that_implicates_two_signals_fails_safe_instead_of_degrading(ecu_cfg):
    mon = Monitor(ecu_cfg.monitor)
    mon._fail("REAR_WHEEL_HIGH", "rear_wheel", 0.4, 1)  # noqa: SLF001 - the rear or the accel
    assert mon.failsafe_s == 0.4 and mon.degraded_s is None
    only = Monitor(ecu_cfg.monitor)
    only._fail("REAR_WHEEL_TIMEOUT", "rear_wheel", 0.4, 1)  # noqa: SLF001 - the rear alone
    assert only.degraded_s == 0.4 and only.failsafe_s is None


def _braking_then_front_held(ecu_cfg):  # type: ignore[no-untyped-def]
    """An ECU after six samples of a bike slowing at 5 m/s^2, and a function that steps it one
    tick further with the front reading held at tick 6's (``accel``: the accelerometer's reading
    instead of the usual)."""
    r = ecu_cfg.params.wheel_radius_m
    ecu = ecu_cfg.make("smc_pwm")
    for k in range(6):
        ecu.step(_sample(k, r)[0])
    held = _sample(6, r)[0].front_wheel_radps
    ticks = iter(range(6, 1000))

    def repeat(accel: float | None = None) -> None:
        s = dataclasses.replace(_sample(next(ticks), r)[0], front_wheel_radps=held)
        ecu.step(s if accel is None else dataclasses.replace(s, accel_x_mps2=accel))

    return ecu, repeat


@pytest.mark.parametrize("repeats", [9, 10])
def test_a_front_wheel_that_repeats_while_braking_is_frozen_on_its_tenth_reading(ecu_cfg, repeats):
    """frozen_samples (10): ten identical front readings in a row while the bike slows harder
    than 3 m/s^2 confirm FRONT_WHEEL_FROZEN (healthy stops repeat at most 7)."""
    assert ecu_cfg.monitor.frozen_samples == 10
    ecu, repeat = _braking_then_front_held(ecu_cfg)
    for _ in range(repeats):
        repeat()
    rec = ecu.monitor.memory.get("FRONT_WHEEL_FROZEN")
    if repeats < 10:
        assert rec is None
    else:  # found and confirmed on that one reading
        assert (rec.signal, rec.detected_s) == ("front_wheel", pytest.approx(0.15))
        assert rec.confirmed_s == rec.detected_s


def test_the_first_sample_without_a_rear_reading_starts_the_estimate_from_the_front(ecu_cfg):
    from motoabs_ros.ecu.ecu import SpeedEstimator

    est = SpeedEstimator(ecu_cfg.params)
    r = ecu_cfg.params.wheel_radius_m
    assert est.update(SensorSample(0.0, 40.0, None, -2.0, 0.0, 0.0), 0.0) == 40.0 * r
    again = SpeedEstimator(ecu_cfg.params)
    assert again.update(SensorSample(0.0, 40.0, 45.0, -2.0, 0.0, 0.0), 0.0) == 45.0 * r


def test_an_estimate_with_no_wheel_reading_yet_is_zero_and_waits_for_one(ecu_cfg):
    """No wheel reading in the first sample: the estimate reads 0 m/s and starts from the first
    sample that has one (the rear's here)."""
    from motoabs_ros.ecu.ecu import SpeedEstimator

    est = SpeedEstimator(ecu_cfg.params)
    r = ecu_cfg.params.wheel_radius_m
    assert est.update(SensorSample(0.0, None, None, -2.0, 0.0, 0.0), 0.0) == 0.0
    assert est.speed_mps is None
    assert est.update(SensorSample(0.01, 40.0, 45.0, -2.0, 0.0, 0.0), 0.01) == 45.0 * r


def test_without_the_accelerometer_the_estimate_is_the_rear_wheel_or_holds(ecu_cfg):
    """The accelerometer's reading missing: a trusted rear wheel is the estimate (its reading
    times the wheel radius); without it (or not trusted) the estimate holds."""
    from motoabs_ros.ecu.ecu import SpeedEstimator

    est = SpeedEstimator(ecu_cfg.params)
    r = ecu_cfg.params.wheel_radius_m
    est.update(SensorSample(0.0, 60.0, 60.0, -2.0, 0.0, 0.0), 0.0)
    assert est.update(SensorSample(0.01, 58.0, 59.0, None, 0.0, 0.0), 0.01) == 59.0 * r
    assert est.correction_mps is None
    assert est.update(SensorSample(0.02, 57.0, None, None, 0.0, 0.0), 0.01) == 59.0 * r
    assert est.update(SensorSample(0.03, 57.0, 58.0, None, 0.0, 0.0), 0.01, False) == 59.0 * r


def test_an_ecu_parameter_error_names_its_file(ecu_cfg):
    from motoabs_ros.ecu.ecu import ecu_config_from_params

    flat = {**ecu_cfg.flat, "ecu.rear_gain": 7.0}
    with pytest.raises(ConfigError, match=r"^mine\.yaml: .*rear_gain: 7\.0 is out of range"):
        ecu_config_from_params(flat, "mine.yaml")


def test_the_cross_field_checks_of_tyre_lever_and_modulator(plant_cfg):
    tyre = plant_cfg.surfaces["asphalt"]
    with pytest.raises(ConfigError, match="; the large-slip adhesion must not exceed the peak$"):
        dataclasses.replace(tyre, mu_s=tyre.mu_max + 0.01).validate("")
    dataclasses.replace(tyre, mu_s=tyre.mu_max).validate("")  # equal: a flat top, allowed
    lever = plant_cfg.levers["t3_asphalt_65_off_high"]
    held = dataclasses.replace(lever, ease_at_s=0.5, hold_pa=lever.plateau_pa)
    held.validate("")  # holding the peak is no ease-off, but no error either
    with pytest.raises(ConfigError, match="easing off lowers the pressure"):
        dataclasses.replace(held, hold_pa=lever.plateau_pa + 1.0).validate("")
    mod = plant_cfg.params.modulator
    with pytest.raises(ConfigError, match="must be below cam_lift_m"):
        dataclasses.replace(mod, valve_open_lift_m=mod.cam_lift_m).validate("")


@pytest.mark.parametrize("controller", ["smc_pwm", "p1r4", "none"])
def test_the_ecu_s_outputs_carry_the_types_its_messages_take(plant_cfg, ecu_cfg, controller):
    """The node packs these fields into typed messages: a flag is a bool, a figure a float
    (NaN, never None, where a law has no switching variable)."""
    from motoabs_ros.sim.closedloop import run_stop

    run = run_stop(plant_cfg, ecu_cfg.make(controller))
    for out in run.outputs:
        assert all(type(x) is bool for x in (out.abs_active, out.lamp, out.failsafe))
        assert type(out.lift_guard) is bool, out
        assert all(type(x) is float for x in (out.command, out.speed_est_mps, out.sliding))


@pytest.mark.parametrize(
    ("front_mps", "rear_mps", "code", "signal"),
    [
        (20.0, 12.0, "REAR_WHEEL_LOW", "rear_wheel"),  # the front agrees with the estimate
        (28.0, 20.0, "FRONT_WHEEL_HIGH", "front_wheel"),  # the rear agrees with it
    ],
)
def test_a_wheel_mismatch_blames_the_wheel_that_disagrees_with_the_estimate(
    ecu_cfg, front_mps, rear_mps, code, signal
):
    mon = Monitor(ecu_cfg.monitor)
    r = ecu_cfg.params.wheel_radius_m
    for k in range(ecu_cfg.monitor.mismatch_samples):
        s = SensorSample(0.01 * k, front_mps / r, rear_mps / r, -2.0 + 0.01 * k, 1e6, 1e6)
        mon.cross_check(s, 20.0, 0.0, r, 5.0 / 3.6, 0.0, 0.01)
    rec = mon.memory.get(code)
    other = {"REAR_WHEEL_LOW", "FRONT_WHEEL_HIGH"} - {code}
    assert rec is not None and rec.signal == signal and rec.confirmed_s is not None
    assert not other & set(mon.memory)


def _cross(mon, ecu_cfg, k, front_mps, rear_mps, accel, speed=20.0, slip=0.0, pc=1e6, corr=None):
    r = ecu_cfg.params.wheel_radius_m
    s = SensorSample(0.01 * k, front_mps / r, rear_mps / r, accel, 1e6, pc)
    mon.cross_check(s, speed, slip, r, 5.0 / 3.6, 0.0, 0.01, corr)


def _gently_braked(ecu_cfg, front_mps: float, rear_mps: float) -> Monitor:
    """A monitor after reference_samples cross-checks braking at 2 m/s^2 with these wheels."""
    mon = Monitor(ecu_cfg.monitor)
    for k in range(ecu_cfg.monitor.reference_samples):
        _cross(mon, ecu_cfg, k, front_mps, rear_mps, -2.0 + 0.001 * k)
    return mon


def test_a_grounded_rear_slower_than_the_estimate_blames_the_estimate(ecu_cfg):
    """Braking gently, the rear wheel 2 m/s below the estimate (margin 1 m/s) and the front no
    faster: the estimate runs high, from the accelerometer, after reference_samples (5)."""
    n = ecu_cfg.monitor.reference_samples
    rec = _gently_braked(ecu_cfg, 17.9, 18.0).memory.get("SPEED_ESTIMATE_HIGH")
    assert rec is not None and rec.signal == "accel" and rec.confirmed_s == 0.01 * (n - 1)
    ahead = Monitor(ecu_cfg.monitor)  # the front faster than the rear: not this check's case
    for k in range(n):
        _cross(ahead, ecu_cfg, k, 18.05, 18.0, -2.0 + 0.001 * k)
    assert "SPEED_ESTIMATE_HIGH" not in ahead.memory


def test_a_released_wheel_that_does_not_spin_up_is_a_front_wheel_fault(ecu_cfg):
    """Slip above 0.12 with the caliper released (< 0.2 MPa) and the wheel not rising: after
    recovery_samples (5) FRONT_WHEEL_NO_RECOVERY, on the front wheel."""
    mon = Monitor(ecu_cfg.monitor)
    n = ecu_cfg.monitor.recovery_samples
    for k in range(n + 1):  # the first sample has no previous reading to rise from
        _cross(mon, ecu_cfg, k, 12.0, 20.0, -5.0 + 0.001 * k, slip=0.4, pc=1e5)
    rec = mon.memory.get("FRONT_WHEEL_NO_RECOVERY")
    assert rec is not None and rec.signal == "front_wheel" and rec.confirmed_s == 0.01 * n


def test_a_steady_pull_of_the_rear_wheel_while_grounded_is_an_accelerometer_bias(ecu_cfg):
    """The rear wheel pulling the estimate by 3 m/s^2 of drift, grounded and moving: after the
    settle window and accel_bias_samples, ACCEL_BIAS; the same pull while braking hard enough
    to lift the rear (not grounded) is no measure of the sensor."""
    p = ecu_cfg.monitor
    enough = p.accel_bias_settle_samples + 40
    mon = Monitor(p)
    for k in range(enough):
        _cross(mon, ecu_cfg, k, 20.0, 20.0, -2.0 + 0.001 * k, corr=-0.03)
    assert mon.memory["ACCEL_BIAS"].signal == "accel"
    hard = Monitor(p)
    for k in range(enough):
        _cross(hard, ecu_cfg, k, 20.0, 20.0, -11.5 + 0.001 * k, corr=-0.03)
    assert "ACCEL_BIAS" not in hard.memory


def test_the_ecu_finds_an_accelerometer_that_reads_3_mps2_too_much(ecu_cfg):
    """Wheels slowing at 2 m/s^2, the accelerometer saying 5: the rear wheel keeps pulling the
    estimate up, and that steady pull is the sensor's bias (through the ECU's own wiring of the
    estimator's correction into the monitor)."""
    r = ecu_cfg.params.wheel_radius_m
    ecu = ecu_cfg.make("none")
    for k in range(80):
        v = 20.0 - 2.0 * 0.01 * k
        accel = -5.0 + (0.01 if k % 2 else -0.01)
        ecu.step(SensorSample(0.01 * k, v / r, v / r, accel, 0.0, 0.0))
    rec = ecu.monitor.memory.get("ACCEL_BIAS")
    assert rec is not None and rec.signal == "accel", ecu.monitor.memory


def _wheels(mon, ecu_cfg, k, front_radps, rear_radps, accel, **kw):
    """One cross-check at tick ``k`` with the wheel readings in rad/s (speed 20 m/s, moving)."""
    r = ecu_cfg.params.wheel_radius_m
    pm, pc = kw.pop("pm", 8e6), kw.pop("pc", 5e6)
    s = SensorSample(0.01 * k, front_radps, rear_radps, accel, pm, pc)
    mon.cross_check(
        s, kw.pop("speed", 20.0), kw.pop("slip", 0.0), r, 5.0 / 3.6, kw.pop("cmd", 0.0), 0.01
    )


def test_a_rear_wheel_within_the_band_of_the_estimate_is_not_blamed(ecu_cfg):
    """The front 4 % above the estimate (inside 5 % + margin), the rear 1 % below it (inside the
    2 % band less the margin): the front disagrees with the rear, and the rear with nothing, so
    the front is blamed (FRONT_WHEEL_HIGH), not the rear."""
    p = ecu_cfg.monitor
    est = 20.0 / ecu_cfg.params.wheel_radius_m
    front, rear = est * 1.04, est * 0.99
    assert front > rear * (1.0 + p.mismatch_ratio) + p.wheel_margin_radps  # a mismatch
    assert est * (1.0 - p.mismatch_ratio) - p.wheel_margin_radps < rear  # the rear agrees
    mon = Monitor(p)
    for k in range(p.mismatch_samples):
        _wheels(mon, ecu_cfg, k, front, rear, -2.0 + 0.001 * k)
    assert set(mon.memory) == {"FRONT_WHEEL_HIGH"}
    assert mon.memory["FRONT_WHEEL_HIGH"].confirmed_s is not None


def test_without_a_front_reading_a_crawling_rear_still_blames_the_estimate(ecu_cfg):
    """The front reading gone (a confirmed front fault reads None), the grounded rear at 0.5 rad/s
    (0.1 m/s) against a 20 m/s estimate: no front wheel says otherwise, so the estimate runs
    high."""
    p = ecu_cfg.monitor
    mon = Monitor(p)
    for k in range(p.reference_samples):
        _wheels(mon, ecu_cfg, k, None, 0.5, -2.0 + 0.001 * k)
    rec = mon.memory.get("SPEED_ESTIMATE_HIGH")
    assert rec is not None and rec.confirmed_s == 0.01 * (p.reference_samples - 1)


@pytest.mark.parametrize(
    ("rise_radps", "fault"), [(2.0, False), (1.0, True), (-1.0, True), (-2.0, False)]
)
def test_a_deceleration_that_falls_needs_the_front_wheel_to_spin_up_or_lock_over_two_ticks(
    ecu_cfg, rise_radps, fault
):
    """The deceleration falls by 6 m/s^2 in one sample (more than accel_drop_max 5): only a front
    tyre whose force falls does that, released (the wheel spins up) or braked past its peak (the
    wheel runs into lock). Up or down by 2 rad/s in each of two ticks (4 in all, beyond
    accel_spinup 3): plausible; by 1 and 1 either way (2 in all): ACCEL_IMPLAUSIBLE."""
    p = ecu_cfg.monitor
    assert p.accel_drop_max_mps2 < 6.0 and 2 * 1.0 < p.accel_spinup_radps < 2 * 2.0
    mon = Monitor(p)
    front = 80.0
    for k, accel in enumerate((-8.0, -8.001, -2.0)):
        _wheels(mon, ecu_cfg, k, front, front, accel)
        front += rise_radps
    assert ("ACCEL_IMPLAUSIBLE" in mon.memory) is fault


@pytest.mark.parametrize(("caliper_end_pa", "fault"), [(1.0e6, False), (5.0e6, True)])
def test_a_commanded_release_must_take_the_pressure_off(ecu_cfg, caliper_end_pa, fault):
    """Full release commanded for 0.2 s: the ECU's model of the cam (22.54 rad/s at no load)
    passes a whole travel (3 rad) after 14 ticks of it (the command of a tick moves the cam by the
    next sample). A caliper that fell from 5 to 1 MPa followed it; one still at 5 MPa is found
    there and confirmed three samples on (MODULATOR_NO_RESPONSE)."""
    p = ecu_cfg.monitor
    ticks = math.ceil(p.modulator_travel_rad / (p.cam_speed_radps * 0.01))
    assert ticks == 14
    mon = Monitor(p)
    _modulator_ticks(
        mon,
        ecu_cfg,
        _released(20),
        pc=lambda k: 5.0e6 + (caliper_end_pa - 5.0e6) * min(1.0, k / ticks),
    )
    rec = mon.memory.get("MODULATOR_NO_RESPONSE")
    assert (rec is not None) is fault
    if fault:
        assert rec.signal == "modulator" and rec.detected_s == pytest.approx(0.01 * ticks)
        assert rec.confirmed_s == pytest.approx(0.01 * (ticks + p.modulator_samples - 1))
        assert mon.modulator_fault and mon.command(1.0) == 0.0


def _modulator_ticks(mon, ecu_cfg, commands, pm=8e6, pc=5e6):
    """One cross-check per command (``commands[k]`` at tick ``k``), both wheels at 80 rad/s and
    the bike slowing at about 5 m/s^2; ``pm``/``pc``: the master and caliper readings in Pa, one
    for every tick or a function of the tick."""
    for k, cmd in enumerate(commands):
        master = pm(k) if callable(pm) else pm
        caliper = pc(k) if callable(pc) else pc
        _wheels(mon, ecu_cfg, k, 80.0, 80.0, -5.0 - 0.001 * k, pm=master, pc=caliper, cmd=cmd)


def _released(ticks, duty=1.0):
    """The commands of a release at ``duty`` from the second of ``ticks`` ticks on."""
    return [0.0] + [-duty] * (ticks - 1)


@pytest.mark.parametrize(
    ("case", "frozen"),
    [
        ("repeats", True),
        ("moves", False),  # a bit of change each sample: live
        ("at_master", False),  # within 1 MPa of the master: the spool may be open
        ("applied", False),  # the cam turned to compress: it may have stalled on the load
        ("held", False),  # the cam still: the caliper may hold to the bit (noise off)
        ("low", False),  # under 1 MPa: a released caliper may read 0 for long
    ],
)
def test_a_caliper_that_repeats_while_the_released_cam_moves_it_is_frozen(ecu_cfg, case, frozen):
    """The lift guard regulates on the caliper transmitter, so a reading stuck at its last value
    must be caught: released (any duty) with the caliper held 3 MPa under the master, the
    same reading to the bit on the next sample is a detection, and caliper_frozen_samples (3)
    in a row confirm it (30 ms). Each case changes one condition; none of them is a fault."""
    p = ecu_cfg.monitor
    assert p.caliper_frozen_samples == 3
    duty = {"applied": -0.3, "held": 0.0}.get(case, 0.3)
    pm = 5.5e6 if case == "at_master" else 8e6
    base = 0.8e6 if case == "low" else 5e6
    pc = (lambda k: base + k) if case == "moves" else base
    mon = Monitor(p)
    _modulator_ticks(mon, ecu_cfg, _released(5, duty), pm=pm, pc=pc)
    rec = mon.memory.get("CALIPER_PRESSURE_FROZEN")
    assert (rec is not None) is frozen, mon.memory
    if frozen:
        assert rec.signal == "caliper_pressure"
        assert (rec.detected_s, rec.confirmed_s) == (pytest.approx(0.01), pytest.approx(0.03))
        # the transmitter alone: the ECU degrades (the helper's own wheels later confirm an
        # unrelated code that fails safe, at 0.04 s)
        assert mon.degraded_s == pytest.approx(0.03) and mon.lamp_on_s == pytest.approx(0.03)


@pytest.mark.parametrize(
    ("case", "noisy"),
    [
        ("jumps", True),  # 0.7 MPa each sample against a bound of 0.65 MPa at 30 % duty
        ("within", False),  # 0.6 MPa: the cam can do that at this duty
        ("faster_cam", False),  # the same jumps with the bound at 200 MPa/s per unit duty
        ("at_master", False),  # within 1 MPa of the master: the spool may be open
        ("low", False),  # under 1 MPa: a released caliper
        ("held", False),  # the cam model at home (no command): not judged
    ],
)
def test_a_caliper_that_changes_faster_than_the_cam_can_move_it_is_noisy(ecu_cfg, case, noisy):
    """Released at 30 % duty the cam moves the caliper at most 150 MPa/s x 0.3 x 10 ms = 0.45
    MPa a sample, plus the 0.2 MPa margin: a reading that jumps by more is noise. The count
    confirms at caliper_noise_hits (3): the first judged change is the second of the release
    (the cam model must be out of home before and after), so 0.02, 0.03, 0.04 s. Each case
    changes one condition; none of them is a fault."""
    p = ecu_cfg.monitor
    assert (p.caliper_rate_per_duty_pa_per_s, p.caliper_noise_margin_pa) == (1.5e8, 2e5)
    assert p.caliper_noise_hits == 3.0
    if case == "faster_cam":
        p = dataclasses.replace(p, caliper_rate_per_duty_pa_per_s=2e8)
    step = 0.6e6 if case == "within" else 0.7e6
    base = 0.2e6 if case == "low" else 5e6
    pm = 5.5e6 if case == "at_master" else 9e6
    mon = Monitor(p)
    commands = [0.0] * 6 if case == "held" else _released(6, 0.3)
    _modulator_ticks(mon, ecu_cfg, commands, pm=pm, pc=lambda k: base + (k % 2) * step)
    rec = mon.memory.get("CALIPER_PRESSURE_NOISY")
    assert (rec is not None) is noisy, mon.memory
    if noisy:
        assert rec.signal == "caliper_pressure"
        assert (rec.detected_s, rec.confirmed_s) == (pytest.approx(0.02), pytest.approx(0.04))
        # the transmitter alone degrades (the helper's own wheels confirm an unrelated code
        # that fails safe at the same sample)
        assert mon.degraded_s == pytest.approx(0.04)


def test_a_caliper_jump_while_an_apply_brings_the_cam_model_home_is_not_judged(ecu_cfg):
    """Near home an apply reopens the spool and the caliper jumps to the master (3 MPa in a
    tick, measured): with the cam model within caliper_valve_rad (1 rad) of home and an apply
    among the last three commands, no change is judged; with that distance cut to 0.5 rad the
    same jumps (the model at 0.6 rad) are."""
    p = ecu_cfg.monitor
    out = [-1.0] * 3  # the model 0.68 rad out in three samples at full duty
    commands = [0.0] + out + [0.05] * 8  # then a slow apply: the model creeps back from 0.66
    jumps = lambda k: 5e6 + (k % 2) * 1.5e6  # noqa: E731
    near = Monitor(p)
    _modulator_ticks(near, ecu_cfg, commands, pm=9e6, pc=jumps)
    # (during the full-duty release the cam may move 1.7 MPa a sample: 1.5 is within it)
    assert "CALIPER_PRESSURE_NOISY" not in near.memory, near.memory
    judged = Monitor(dataclasses.replace(p, caliper_valve_rad=0.5))
    _modulator_ticks(judged, ecu_cfg, commands, pm=9e6, pc=jumps)
    rec = judged.memory["CALIPER_PRESSURE_NOISY"]
    # judged from the third sample of the slow apply (the full-duty commands out of the last
    # three): 0.06 s on, confirmed at the third
    assert (rec.detected_s, rec.confirmed_s) == (pytest.approx(0.06), pytest.approx(0.08))


def test_the_caliper_rate_bound_takes_the_largest_of_the_last_three_commands(ecu_cfg):
    """The motor lags its command: after a full-duty release the cam may still move the caliper
    1.5 MPa a sample (plus the margin) for as long as that command is among the last three. A
    caliper falling 1.2 MPa a sample is judged against the slow duty (0.35 MPa) only from the
    third sample of it: detected at 0.06 s, not 0.04."""
    mon = Monitor(ecu_cfg.monitor)
    commands = [0.0, -1.0, -1.0, -1.0] + [-0.1] * 4
    _modulator_ticks(mon, ecu_cfg, commands, pm=16e6, pc=lambda k: 14e6 - 1.2e6 * k)
    assert mon.memory["CALIPER_PRESSURE_NOISY"].detected_s == pytest.approx(0.06)


def test_the_caliper_rate_is_judged_between_fresh_readings_clear_of_the_master(ecu_cfg):
    """A held reading (missing or rejected this sample) is no evidence, and the change from it is
    none either: a caliper rising 0.7 MPa a sample under a release, its reading held once at
    tick 3, is judged at ticks 2, 5, 6 and 7 (confirmed at 0.06 s), not across the gap. And a
    change from a reading at the master (the spool still open) is not judged."""
    mon = Monitor(ecu_cfg.monitor)
    pcs = [3e6 + 0.7e6 * k for k in range(8)]
    pcs[3] = pcs[2]  # the reading held at tick 3
    for k, cmd in enumerate(_released(8, 0.3)):
        mon._fresh_pressures = k != 3  # noqa: SLF001 - as the screen leaves it
        _wheels(mon, ecu_cfg, k, 80.0, 80.0, -5.0 - 0.001 * k, pm=12e6, pc=pcs[k], cmd=cmd)
    rec = mon.memory["CALIPER_PRESSURE_NOISY"]
    assert (rec.detected_s, rec.confirmed_s, rec.count) == (
        pytest.approx(0.02),
        pytest.approx(0.06),
        4,
    )
    opening = Monitor(ecu_cfg.monitor)
    at_master = [8.0e6, 8.0e6, 7.7e6, 6.9e6, 6.8e6]  # within 1 MPa of the master, then 1.1 under
    _modulator_ticks(opening, ecu_cfg, _released(5, 0.3), pm=8.0e6, pc=lambda k: at_master[k])
    assert "CALIPER_PRESSURE_NOISY" not in opening.memory, opening.memory


def test_the_caliper_rate_is_not_judged_without_time_between_the_readings(ecu_cfg):
    """A repeated stamp (no time since the last sample) allows the cam no movement at all, so a
    change then says nothing of the transmitter: not judged. The same 0.3 MPa change over a
    tick at 30 % duty is within the rate (0.65 MPa)."""
    r = ecu_cfg.params.wheel_radius_m
    mon = Monitor(ecu_cfg.monitor)
    _modulator_ticks(mon, ecu_cfg, _released(4, 0.3), pm=9e6, pc=5e6)
    again = SensorSample(0.03, 80.0, 80.0, -5.0, 9e6, 5.3e6)  # the stamp of tick 3 again
    mon.cross_check(again, 20.0, 0.0, r, 5.0 / 3.6, -0.3, 0.0)
    assert "CALIPER_PRESSURE_NOISY" not in mon.memory, mon.memory
    later = SensorSample(0.04, 80.0, 80.0, -5.0, 9e6, 5.0e6)
    mon.cross_check(later, 20.0, 0.0, r, 5.0 / 3.6, -0.3, 0.01)
    assert "CALIPER_PRESSURE_NOISY" not in mon.memory, mon.memory


@pytest.mark.parametrize(
    ("last", "now"),
    [
        (1.0e6, 1.7e6),  # the reading before exactly 1 MPa (modulator_response_pa) above 0
        (8.0e6, 7.3e6),  # ... exactly 1 MPa under the master (9 MPa)
        (1.7e6, 1.0e6),  # the reading now exactly 1 MPa above 0
        (7.3e6, 8.0e6),  # ... exactly 1 MPa under the master
        (7.3e6, 8.5e6),  # ... within 1 MPa of the master (the spool may be open)
    ],
)
def test_the_caliper_rate_is_judged_strictly_clear_of_zero_and_the_master(ecu_cfg, last, now):
    """Both readings must lie strictly between 1 MPa and the master less 1 MPa: at either edge,
    or past it, a change beyond the rate (here 0.7 MPa or more at 30 % duty, bound 0.65) is not
    judged."""
    mon = Monitor(ecu_cfg.monitor)
    pcs = [last, last, last, now]
    _modulator_ticks(mon, ecu_cfg, _released(4, 0.3), pm=9e6, pc=lambda k: pcs[k])
    assert "CALIPER_PRESSURE_NOISY" not in mon.memory, mon.memory


def test_the_caliper_rate_is_judged_only_with_the_cam_model_strictly_inside_its_travel(ecu_cfg):
    """Released at full duty the cam model reaches full lift (its clamp) at tick 14, and an
    apply at tick 16 takes it off again: a 2 MPa change (beyond even full duty's 1.7) as it
    arrives there, or as it leaves, is not judged; nor one whose apply brings the model home
    exactly (with caliper_valve_rad 0, so that only the travel condition stands)."""
    p = ecu_cfg.monitor
    mon = Monitor(p)
    commands = [0.0] + [-1.0] * 15 + [0.1] * 2
    pcs = [5e6] * 14 + [7e6, 7e6] + [5e6] * 2
    _modulator_ticks(mon, ecu_cfg, commands, pm=12e6, pc=lambda k: pcs[k])
    assert "CALIPER_PRESSURE_NOISY" not in mon.memory, mon.memory
    home = Monitor(dataclasses.replace(p, caliper_valve_rad=0.0))
    _modulator_ticks(home, ecu_cfg, [0.0, -0.3, 1.0], pm=12e6, pc=lambda k: (5e6, 5e6, 7e6)[k])
    assert "CALIPER_PRESSURE_NOISY" not in home.memory, home.memory


def test_an_apply_in_any_of_the_last_three_commands_keeps_a_change_near_home_unjudged(ecu_cfg):
    """Released at 30 % duty with one apply at tick 5 (the cam model 0.2-0.4 rad out, within
    caliper_valve_rad of home): the 0.7 MPa jumps at ticks 5, 6 and 7 have that apply as the
    latest command, the one before, and the one before that, and are not judged; the jump at
    tick 8 is the first judged (one detection, at 0.08 s)."""
    mon = Monitor(ecu_cfg.monitor)
    commands = [0.0, -0.3, -0.3, -0.3, -0.3, 0.3, -0.3, -0.3, -0.3, -0.3]
    pcs = [5e6 - 1e3 * k + (7e5 if k in (5, 7) else 0.0) for k in range(10)]
    _modulator_ticks(mon, ecu_cfg, commands, pm=9e6, pc=lambda k: pcs[k])
    rec = mon.memory["CALIPER_PRESSURE_NOISY"]
    assert (rec.detected_s, rec.count) == (pytest.approx(0.08), 1)


@pytest.mark.parametrize(
    ("below", "commands"),
    [
        # out 1.13 rad after five samples at full duty, then:
        ("now", [0.0] + [-1.0] * 6 + [1.0, 1.0]),  # 1.13 -> 0.90 rad in this sample's apply
        ("before", [0.0] + [-1.0] * 5 + [-0.3, 1.0, -1.0]),  # 0.97 rad before this sample only
        ("one_back", [0.0] + [-1.0] * 5 + [1.0, -1.0, -1.0]),  # 0.90 rad one sample back only
        ("two_back", [0.0] + [-1.0] * 4 + [-0.3, -1.0, -1.0, 0.3]),  # 0.97 rad two back only
    ],
)
def test_an_apply_near_home_at_any_of_the_last_samples_keeps_a_change_unjudged(
    ecu_cfg, below, commands
):
    """With an apply among the last three commands, the cam model within caliper_valve_rad (1
    rad) of home at any of the samples they span excludes the change: here the model is under 1
    rad at one of them only (the others 1.1-1.4 rad), and a 2 MPa jump (beyond even full duty's
    1.7) in the last sample is not judged."""
    n = len(commands)
    mon = Monitor(ecu_cfg.monitor)
    _modulator_ticks(mon, ecu_cfg, commands, pm=12e6, pc=lambda k: 7e6 if k == n - 1 else 5e6)
    assert "CALIPER_PRESSURE_NOISY" not in mon.memory, (below, mon.memory)


@pytest.mark.parametrize("where", [-1, -2])
def test_a_full_duty_command_just_given_or_one_before_allows_the_cam_its_full_rate(ecu_cfg, where):
    """Released at 10 % duty (0.35 MPa a sample with the margin) with one full-duty command as
    the latest or the one before: a 1.2 MPa change in the last sample is within full duty's
    1.7 MPa and is not judged a fault; the same change after three slow commands is."""
    mon = Monitor(ecu_cfg.monitor)
    commands = [0.0] + [-0.1] * 6
    commands[where] = -1.0
    n = len(commands)
    pcs = lambda k: 5e6 - (1.2e6 if k == n - 1 else 0.0)  # noqa: E731
    _modulator_ticks(mon, ecu_cfg, commands, pm=9e6, pc=pcs)
    assert "CALIPER_PRESSURE_NOISY" not in mon.memory, mon.memory
    slow = Monitor(ecu_cfg.monitor)
    _modulator_ticks(slow, ecu_cfg, [0.0] + [-0.1] * 6, pm=9e6, pc=pcs)
    assert slow.memory["CALIPER_PRESSURE_NOISY"].count == 1


def test_the_cam_model_exactly_at_caliper_valve_rad_is_not_near_home(ecu_cfg):
    """The exclusion is strict: with caliper_valve_rad set to exactly the least of the model's
    positions the last three commands span (six full-duty releases, then a full-duty apply), a
    2 MPa jump then is judged."""
    p = ecu_cfg.monitor
    commands = [0.0] + [-1.0] * 6 + [1.0]
    cams = [0.0]
    for u in commands[1:]:  # the monitor's own arithmetic
        cam = cams[-1] - u * p.cam_speed_radps * 0.01
        cams.append(0.0 if cam < 0.0 else p.cam_travel_rad if cam > p.cam_travel_rad else cam)
    mon = Monitor(dataclasses.replace(p, caliper_valve_rad=min(cams[-4:])))
    n = len(commands)
    _modulator_ticks(mon, ecu_cfg, commands, pm=12e6, pc=lambda k: 7e6 if k == n - 1 else 5e6)
    assert mon.memory["CALIPER_PRESSURE_NOISY"].count == 1


def test_the_noise_count_leaks_so_rare_jumps_never_confirm(ecu_cfg):
    """A step of 0.7 MPa (up, then down again) every 11th sample with ten judged samples within
    the rate between: the leak (0.1 each) empties the count before the next, so the count never
    reaches 3 (detected, never confirmed); a step every 5th sample climbs by 0.6 a step and
    confirms."""
    p = ecu_cfg.monitor

    def run(every: int) -> Monitor:
        mon = Monitor(p)
        ticks = 60
        pcs = [5e6 - 1e3 * k + 7e5 * ((k // every) % 2) for k in range(ticks)]
        _modulator_ticks(mon, ecu_cfg, _released(ticks, 0.3), pm=9e6, pc=lambda k: pcs[k])
        return mon

    rare, often = run(11), run(5)
    assert rare.memory["CALIPER_PRESSURE_NOISY"].confirmed_s is None
    assert rare.degraded_s is None
    assert often.memory["CALIPER_PRESSURE_NOISY"].confirmed_s is not None


def test_a_caliper_transmitter_fault_alone_degrades_and_an_ambiguous_one_fails_safe(ecu_cfg):
    """The caliper transmitter alone (its own codes: timeout, invalid, range, frozen, noisy)
    degrades: the lamp, ABS on, the rear wheel still trusted, the caliper no longer read. A
    check that implicates it with another signal (caliper above master) fails safe."""
    mon = Monitor(ecu_cfg.monitor)
    mon._fail("CALIPER_PRESSURE_TIMEOUT", "caliper_pressure", 0.2, 1)  # noqa: SLF001
    assert (mon.lamp_on_s, mon.degraded_s, mon.failsafe_s) == (0.2, 0.2, None)
    assert mon.rear_trusted and mon.bad_signals == {"caliper_pressure"}
    later = mon.screen(_moving(30, ecu_cfg))
    assert later.caliper_pressure_pa is None and later.master_pressure_pa is not None
    both = Monitor(ecu_cfg.monitor)
    both._fail("CALIPER_ABOVE_MASTER", "caliper_pressure", 0.4, 1)  # noqa: SLF001
    assert both.failsafe_s == 0.4 and both.degraded_s is None


def test_after_a_caliper_degrade_the_rear_wheel_is_still_checked(ecu_cfg):
    """Degraded on the caliper transmitter the rear wheel stays trusted and checked: a rear
    reading 10 % under the estimate with the front agreeing confirms REAR_WHEEL_LOW (which a
    rear-wheel degrade would stop judging)."""
    p = ecu_cfg.monitor
    mon = Monitor(p)
    mon._fail("CALIPER_PRESSURE_TIMEOUT", "caliper_pressure", 0.0, 1)  # noqa: SLF001
    assert mon.degraded_s == 0.0
    est = 20.0 / ecu_cfg.params.wheel_radius_m
    for k in range(p.mismatch_samples):
        _wheels(mon, ecu_cfg, k + 1, est, est * 0.9, -2.0 + 0.001 * k, pc=None)
    assert mon.memory["REAR_WHEEL_LOW"].confirmed_s is not None, mon.memory
    assert not mon.rear_trusted


def test_a_caliper_repeating_with_the_cam_model_at_full_lift_is_not_frozen(ecu_cfg):
    """At full lift the cam cannot move the caliper further (a whole travel out at full duty
    takes 14 ticks of the model): a repeating reading there is no evidence; before, it is."""
    p = ecu_cfg.monitor
    ticks = math.ceil(p.cam_travel_rad / (p.cam_speed_radps * 0.01)) + 1
    mon = Monitor(dataclasses.replace(p, caliper_frozen_samples=1000))
    pcs = [5e6 + k for k in range(ticks)] + [5e6 + ticks] * 5
    _modulator_ticks(mon, ecu_cfg, _released(ticks + 5), pm=8e6, pc=lambda k: pcs[k])
    assert "CALIPER_PRESSURE_FROZEN" not in mon.memory, mon.memory
    early = Monitor(dataclasses.replace(p, caliper_frozen_samples=1000))
    _modulator_ticks(early, ecu_cfg, _released(4), pm=8e6, pc=5e6)
    assert early.memory["CALIPER_PRESSURE_FROZEN"].count == 3


def test_a_slow_bleed_is_no_test_of_the_motor(ecu_cfg):
    """The lift guard holds the caliper against the orifice's refill by bleeding at a few per
    cent: the ECU's cam model runs out a whole travel of it and more while the caliper does not
    fall. Under modulator_min_duty (0.1) each sample starts the judged travel afresh, so that is
    no MODULATOR_NO_RESPONSE; the same at 0.1 is (the check's control)."""
    p = ecu_cfg.monitor
    assert p.modulator_min_duty == 0.1
    slow = p.modulator_min_duty * 0.99
    ticks = math.ceil(p.modulator_travel_rad / (p.cam_speed_radps * 0.01 * slow)) + 10
    pc = lambda k: 5e6 + (k % 2)  # noqa: E731  (live: a bit of change each sample)
    mon = Monitor(p)
    _modulator_ticks(mon, ecu_cfg, _released(ticks, slow), pm=8e6, pc=pc)
    assert "MODULATOR_NO_RESPONSE" not in mon.memory, mon.memory
    control = Monitor(p)
    _modulator_ticks(control, ecu_cfg, _released(ticks, p.modulator_min_duty), pm=8e6, pc=pc)
    assert control.memory["MODULATOR_NO_RESPONSE"].confirmed_s is not None


def test_the_lift_guard_keeps_the_last_deceleration_over_an_implausible_one(ecu_cfg):
    """A deceleration that falls by more than accel_drop_max_mps2 in a tick with the wheel
    neither spinning up nor locking (ACCEL_IMPLAUSIBLE, a spike) is not what the guard's
    integral takes: it keeps the one before (without it, 20 m/s^2 for one sample moves the
    target by 2 MPa)."""
    ecu = ecu_cfg.make("smc_pwm")
    r = ecu_cfg.params.wheel_radius_m
    v = 15.0
    for k in range(4):
        ecu.step(SensorSample(0.01 * k, v / r, v / r, -10.0 - 0.01 * k, 8e6, 6.5e6 + k))
        v -= 0.1
    before = ecu.lift.target_pa
    out = ecu.step(SensorSample(0.04, v / r, v / r, -10.0 + 8.0, 8e6, 6.5e6 + 4))
    assert out.lift_guard  # the caliper above the target: the guard caps the law
    assert ecu.monitor.suspect("ACCEL_IMPLAUSIBLE")
    lp = ecu_cfg.lift
    hold = lp.hold_decel_mps2 + lp.hold_rise_per_m * ecu.estimator.speed_mps**2
    step = lp.integral_gain_pa_per_mps2s * (hold - 10.03) * 0.01
    assert ecu.lift.target_pa == pytest.approx(before + step)


def test_a_release_resumed_after_a_hold_is_judged_from_where_the_hold_left_the_caliper(ecu_cfg):
    """Released for six ticks (the cam model at 1.35 rad, the caliper down from 5 to 3 MPa), held
    three, then released again with the motor dead (the caliper stays at 3 MPa): the cam model
    reaches full lift 1.79 rad past the hold (more than half a travel), and the caliper is judged
    against the 3 MPa where the hold ended, so it is confirmed. Judged from where the first release
    began (5 MPa), the 3 MPa would pass as a response."""
    p = ecu_cfg.monitor
    mon = Monitor(p)
    commands = _released(7) + [0.0] * 3 + [-1.0] * 12
    _modulator_ticks(mon, ecu_cfg, commands, pm=5.0e6, pc=lambda k: 5.0e6 - 2.0e6 * min(k, 6) / 6)
    rec = mon.memory.get("MODULATOR_NO_RESPONSE")
    assert rec is not None and rec.detected_s == pytest.approx(0.17), mon.memory
    assert rec.confirmed_s == pytest.approx(0.19)


def test_a_release_at_half_duty_is_judged_once_a_whole_travel_is_opened_before_full_lift(ecu_cfg):
    """Released at half duty (0.113 rad a tick in the cam model), the caliper never moving: the
    model passes the whole travel (3 rad) at the 27th tick, still short of full lift (3.14 rad),
    and the check begins there, confirmed three samples on."""
    p = ecu_cfg.monitor
    step = 0.5 * p.cam_speed_radps * 0.01
    assert 26 * step < p.modulator_travel_rad < 27 * step < p.cam_travel_rad
    mon = Monitor(p)
    _modulator_ticks(mon, ecu_cfg, _released(35, duty=0.5), pm=5e6, pc=5e6)
    rec = mon.memory.get("MODULATOR_NO_RESPONSE")
    assert rec is not None and rec.detected_s == pytest.approx(0.27), mon.memory
    assert rec.confirmed_s == pytest.approx(0.29)


@pytest.mark.parametrize(("low_samples", "fault"), [(5, False), (6, True)])
def test_home_the_caliper_has_modulator_samples_and_three_more_to_reach_the_master(
    ecu_cfg, low_samples, fault
):
    """A short release and back: from the sample the cam model is home again, the at-home check
    waits modulator_samples (3) samples, then needs three in a row with the caliper more than
    1 MPa under the master. A caliper 2 MPa under it for five samples at home is healthy (two
    checks); for six it is confirmed."""
    p = ecu_cfg.monitor
    assert p.modulator_samples == 3
    mon = Monitor(p)
    commands = [0.0, -1.0, -1.0, -1.0, 1.0, 1.0, 1.0] + [0.0] * 10
    home = 6  # the cam model back at 0 at this sample (three ticks out, three back)
    low = lambda k: home <= k < home + low_samples  # noqa: E731
    _modulator_ticks(mon, ecu_cfg, commands, pm=5e6, pc=lambda k: 3e6 if low(k) else 5e6)
    rec = mon.memory.get("MODULATOR_NO_RESPONSE")
    assert rec is not None and rec.detected_s == pytest.approx(0.01 * (home + 3)), mon.memory
    assert (rec.confirmed_s is not None) is fault


def test_a_short_modulator_travel_is_judged_as_an_opening_not_as_home(ecu_cfg):
    """A modulator_travel_rad of 0.5 rad (the ECU's cam model opens 0.225 rad a tick at full
    release): the check from the third tick of the release on asks the caliper to have lost
    pressure; a caliper still at the master (the spool never opened) is confirmed three samples
    on. Judged as home instead, a caliper at the master would pass."""
    p = dataclasses.replace(ecu_cfg.monitor, modulator_travel_rad=0.5)
    assert 2 * p.cam_speed_radps * 0.01 < p.modulator_travel_rad < 3 * p.cam_speed_radps * 0.01
    mon = Monitor(p)
    _modulator_ticks(mon, ecu_cfg, _released(10), pm=5.0e6, pc=5.0e6)
    rec = mon.memory.get("MODULATOR_NO_RESPONSE")
    assert rec is not None and rec.detected_s == pytest.approx(0.03)
    assert rec.confirmed_s == pytest.approx(0.05)


@pytest.mark.parametrize("pinned", ["at_start", "now"])
def test_a_caliper_reading_at_full_scale_is_no_evidence_against_the_modulator(ecu_cfg, pinned):
    """The release check needs the caliper's drop measured: a caliper reading at the transmitters'
    full scale where the release began (the true pressure may have been higher), or now, shows no
    change, so a caliper that kept 95 % (or reads pinned) is not a dead motor. The same release
    from just below full scale is one (the check's control)."""
    p = ecu_cfg.monitor
    full = p.pressure_max_pa
    if pinned == "at_start":  # the master too at full scale then (no caliper above the master)
        pm = lambda k: full if k == 0 else 0.98 * full  # noqa: E731
        pc = lambda k: full if k == 0 else 0.95 * full  # noqa: E731
    else:
        pm = lambda k: 0.98 * full  # noqa: E731
        pc = lambda k: 0.95 * full if k < 14 else full  # noqa: E731
    mon = Monitor(p)
    _modulator_ticks(mon, ecu_cfg, _released(20), pm, pc)
    assert "MODULATOR_NO_RESPONSE" not in mon.memory, mon.memory
    control = Monitor(p)
    _modulator_ticks(control, ecu_cfg, _released(20), pm=0.98 * full, pc=0.95 * full)
    assert control.memory["MODULATOR_NO_RESPONSE"].confirmed_s is not None


def test_a_saturated_master_reading_home_is_no_evidence_against_the_modulator(ecu_cfg):
    """Home (the cam model at idle for more than modulator_samples), the caliper 3 MPa under the
    master: a fault when both read within range, none when the master reads at full scale (its
    true pressure unknown, the gap may be the transmitter's)."""
    p = ecu_cfg.monitor
    full = p.pressure_max_pa
    n = p.modulator_samples + 4
    for master, fault in ((0.9 * full, True), (full, False)):
        mon = Monitor(p)
        _modulator_ticks(mon, ecu_cfg, [0.0] * n, pm=master, pc=master - 3.0e6)
        assert ("MODULATOR_NO_RESPONSE" in mon.memory) is fault, (master, mon.memory)


def test_an_accelerometer_that_repeats_once_then_moves_starts_its_count_again(ecu_cfg):
    """Two equal readings, a new one, and two equal again: never three in a row, no fault (the
    count of repeats starts again when the reading moves)."""
    assert ecu_cfg.monitor.accel_frozen_samples == 3
    r = ecu_cfg.params.wheel_radius_m
    mon = Monitor(ecu_cfg.monitor)
    for k, accel in enumerate((-5.0, -5.0, -5.01, -5.01, -5.02, -5.02)):
        s = dataclasses.replace(_sample(k, r)[0], accel_x_mps2=accel)
        assert mon.screen(s).accel_x_mps2 == accel
    assert "ACCEL_FROZEN" not in mon.memory and mon.lamp_on_s is None


@pytest.mark.parametrize(
    ("rises_radps", "accel_mps2", "fault"),
    [
        (
            (0.92, 1.23, 1.23, 1.84, 1.23, 1.23),
            -2.5,
            False,
        ),  # little grip: the wind slows the bike
        ((0.31, 0.0, 0.31, 0.0, 0.31, 0.0), -2.5, True),  # the tyre's force would spin it up
        ((0.0, 0.31, 0.0, 0.0, 0.31, 0.0), -0.5, True),  # a reading held low, nothing slows
        ((1.23, 1.23, 1.23, 1.23, 1.23, 1.23), -9.0, True),  # grip to spare: 2 rad/s asked
    ],
)
def test_a_released_wheel_must_spin_up_as_fast_as_the_deceleration_says(
    ecu_cfg, rises_radps, accel_mps2, fault
):
    """Released (caliper < 0.2 MPa) at 97 % slip, the wheel must rise by 0.5 rad/s a sample plus
    0.2 per m/s^2 of deceleration, 2 at most: a healthy wheel at 120 km/h on a road of mu x0.6
    rises by 0.9-1.8 at 2.5 m/s^2 (most of it wind); a slipping tyre that slows the bike by
    9 m/s^2 spins it up much faster."""
    p = ecu_cfg.monitor
    assert (p.recovery_rise_min_radps, p.recovery_rise_per_decel_radps) == (0.5, 0.2)
    mon = Monitor(p)
    front = 1.5
    for k, rise in enumerate((0.0, *rises_radps)):
        front += rise
        _wheels(
            mon,
            ecu_cfg,
            k,
            front,
            152.0,
            accel_mps2 - 0.001 * k,
            speed=32.7,
            slip=0.97,
            pm=1e4,
            pc=1e4,
        )
    rec = mon.memory.get("FRONT_WHEEL_NO_RECOVERY")
    assert (rec is not None and rec.confirmed_s is not None) is fault, mon.memory


@pytest.mark.parametrize("slow_path", [False, True])
@pytest.mark.parametrize(("front_radps", "fault"), [(0.0, False), (20.0, True)])
def test_the_deceleration_may_end_at_once_when_the_front_wheel_stops(
    ecu_cfg, front_radps, fault, slow_path
):
    """The last ticks of a stop on a road of mu x1.1 from 120 km/h: the deceleration falls from
    27 to 0 m/s^2 in two ticks (26.2 m/s^2 in one, above the 25 the accelerometer may change
    by). With the front wheel at 0 the bike is at rest (or the wheel locked) and a reading
    between the last one and 0 is taken; with the wheel still turning the same jumps are a
    fault (ACCEL_RATE). The same whether the sample takes the screen's healthy path or, with
    the master reading missing, the one-signal-at-a-time checks."""
    assert 1.0 < 0.01 * ecu_cfg.monitor.accel_jerk_max_mps3 < 26.2
    mon = Monitor(ecu_cfg.monitor)
    for k, accel in enumerate((-23.6, -27.2, -1.0, -0.5, 0.01, -0.02)):
        front = (3.0 if k < 2 else front_radps) + 0.01 * k
        front = 0.0 if front_radps == 0.0 and k >= 2 else front
        master = None if slow_path else 8e6
        s = SensorSample(0.01 * k, front, 5.2 + 0.01 * k, accel, master, 7e6)
        got = mon.screen(s)
        if not fault:
            assert got.accel_x_mps2 == accel
    assert ("ACCEL_RATE" in mon.memory) is fault
    if fault:
        assert mon.memory["ACCEL_RATE"].confirmed_s is not None
    else:
        assert set(mon.memory) <= {"MASTER_PRESSURE_TIMEOUT"}


def test_toward_rest_a_reading_may_not_overshoot_zero_by_more_than_the_allowance(ecu_cfg):
    """With the front wheel at 0 after 27 m/s^2 of deceleration, +0.9 m/s^2 (inside 0 + 1) is
    taken, +1.5 is not (ACCEL_RATE), on either path of the screen."""
    for master in (8e6, None):
        got = []
        for end in (0.9, 1.5):
            mon = Monitor(ecu_cfg.monitor)
            mon.screen(SensorSample(0.0, 3.0, 5.2, -27.2, master, 7e6))
            got.append(mon.screen(SensorSample(0.01, 0.0, 5.2, end, master, 7e6)).accel_x_mps2)
            assert ("ACCEL_RATE" in mon.memory) is (end > 1.0)
        assert got == [0.9, -27.2]  # the rejected one is replaced by the last good reading


@pytest.mark.parametrize(
    ("reading", "suffix"),
    [(None, "TIMEOUT"), (math.nan, "INVALID"), (math.inf, "INVALID"), (1e9, "RANGE")],
)
@pytest.mark.parametrize("signal", range(5))
def test_a_reading_that_is_missing_invalid_or_out_of_range_has_its_own_code(
    ecu_cfg, signal, reading, suffix
):
    """<SIGNAL>_TIMEOUT for a missing reading, _INVALID for NaN or inf, _RANGE for one past the
    sensor's range, confirmed on confirm_samples (2) in a row, on the signal it names."""
    names = ("front_wheel", "rear_wheel", "accel", "master_pressure", "caliper_pressure")
    mon = Monitor(ecu_cfg.monitor)
    for k in range(ecu_cfg.monitor.confirm_samples):
        values: list[float | None] = [100.0, 100.0, -5.0 + 0.01 * k, 8e6, 6e6]
        values[signal] = reading
        mon.screen(SensorSample(0.01 * k, *values))
    code = f"{names[signal].upper()}_{suffix}"
    assert set(mon.memory) == {code}
    assert mon.memory[code].signal == names[signal] and mon.memory[code].confirmed_s == 0.01


@pytest.mark.parametrize("swing", [False, True])
def test_a_front_wheel_frozen_is_found_on_the_slow_path_too(ecu_cfg, swing):
    """The rear reading missing sends every sample through the one-signal-at-a-time checks:
    a front reading that repeats while braking hard (6 m/s^2), or while braking gently with the
    caliper swinging 0.5 MPa a tick, is FRONT_WHEEL_FROZEN on its tenth repeat."""
    p = ecu_cfg.monitor
    mon = Monitor(p)
    for k in range(p.frozen_samples + 1):
        accel = (-1.0 if swing else -6.0) + 0.001 * k
        caliper = 5e6 + (5e5 if swing and k % 2 else 0.0)
        mon.screen(SensorSample(0.01 * k, 80.0, None, accel, 8e6, caliper))
    rec = mon.memory.get("FRONT_WHEEL_FROZEN")
    assert rec is not None and rec.confirmed_s is not None, mon.memory


def test_a_front_wheel_repeating_while_its_caliper_swings_is_frozen_with_every_reading_there(
    ecu_cfg,
):
    """Every reading present (the screen's unrolled healthy path), braking gently (1 m/s^2, below
    frozen_min_decel) with the caliper swinging 0.5 MPa a tick: a wheel whose brake pressure
    swings that much must move, so a front reading that repeats is FRONT_WHEEL_FROZEN on its
    tenth repeat, as on the slow path; with the caliper steady it is none (the control)."""
    p = ecu_cfg.monitor
    assert p.frozen_pressure_step_pa < 5e5 and 1.0 < p.frozen_min_decel_mps2
    for swing in (True, False):
        mon = Monitor(p)
        for k in range(p.frozen_samples + 1):
            caliper = 5e6 + (5e5 if swing and k % 2 else 0.0)
            mon.screen(SensorSample(0.01 * k, 80.0, 80.0, -1.0 + 0.001 * k, 8e6, caliper))
        rec = mon.memory.get("FRONT_WHEEL_FROZEN")
        assert (rec is not None and rec.confirmed_s is not None) is swing, mon.memory


@pytest.mark.parametrize("rear", [None, 80.0])
def test_a_front_wheel_repeating_gently_with_a_steady_caliper_is_not_frozen(ecu_cfg, rear):
    """Braking at 1 m/s^2 a wheel changes by under half a pulse a tick and may repeat: with the
    caliper steady at 5 MPa (no swing that would have moved it) that is no fault, either path."""
    p = ecu_cfg.monitor
    mon = Monitor(p)
    for k in range(3 * p.frozen_samples):
        mon.screen(SensorSample(0.01 * k, 80.0, rear, -1.0 + 0.001 * k, 8e6, 5e6))
    assert "FRONT_WHEEL_FROZEN" not in mon.memory, mon.memory


def test_a_front_wheel_repeating_at_exactly_the_deceleration_bound_is_not_frozen(ecu_cfg):
    """The repeat count runs while the bike slows *harder* than frozen_min_decel_mps2 (3 m/s^2):
    at exactly 3 m/s^2 with a steady caliper the repeating front is no fault (the accelerometer,
    repeating too, is: ACCEL_FROZEN)."""
    p = ecu_cfg.monitor
    assert p.frozen_min_decel_mps2 == 3.0
    mon = Monitor(p)
    for k in range(3 * p.frozen_samples):
        mon.screen(SensorSample(0.01 * k, 80.0, 80.0, -3.0, 8e6, 5e6))
    assert "FRONT_WHEEL_FROZEN" not in mon.memory and "ACCEL_FROZEN" in mon.memory


def test_a_grounded_rear_faster_than_the_estimate_blames_the_rear_wheel(ecu_cfg):
    """Braking gently, the rear wheel 2 m/s above the 20 m/s estimate (margin 1 m/s) and the
    front with the estimate: REAR_WHEEL_HIGH on the rear wheel after reference_samples."""
    n = ecu_cfg.monitor.reference_samples
    rec = _gently_braked(ecu_cfg, 20.0, 22.0).memory.get("REAR_WHEEL_HIGH")
    assert rec is not None and rec.signal == "rear_wheel" and rec.confirmed_s == 0.01 * (n - 1)


def test_a_front_wheel_faster_than_the_estimate_blames_the_estimate(ecu_cfg):
    """The braked front wheel 1 m/s above a 20 m/s estimate (beyond 3 % + 0.5 m/s): the estimate
    runs low, from the accelerometer: SPEED_ESTIMATE_LOW after estimate_samples (3)."""
    p = ecu_cfg.monitor
    r = ecu_cfg.params.wheel_radius_m
    mon = Monitor(p)
    for k in range(p.estimate_samples):
        _wheels(mon, ecu_cfg, k, 21.2 / r, 21.2 / r, -2.0 + 0.001 * k)
    rec = mon.memory.get("SPEED_ESTIMATE_LOW")
    assert rec is not None and rec.signal == "accel"
    assert rec.confirmed_s == pytest.approx(0.01 * (p.estimate_samples - 1))


def test_below_the_abs_speed_the_rear_wheel_s_pull_is_no_measure_of_the_accelerometer(ecu_cfg):
    """The same steady pull that is an ACCEL_BIAS at speed is none at 1 m/s (below the ABS speed
    of 5 km/h: the bike is about to stop and the estimate is not used)."""
    p = ecu_cfg.monitor
    mon = Monitor(p)
    for k in range(p.accel_bias_settle_samples + 40):
        _cross(mon, ecu_cfg, k, 1.0, 1.0, -2.0 + 0.001 * k, speed=1.0, corr=-0.03)
    assert "ACCEL_BIAS" not in mon.memory


@pytest.mark.parametrize("v0_kmh", [0.3, 0.5, 0.7, 30.0])
def test_the_stop_falls_inside_its_last_sub_step_where_the_speed_reaches_zero(plant_cfg, v0_kmh):
    """The last sub-step (explicit in the speed) is cut where the speed, falling at that
    sub-step's deceleration, reaches 0: the stop time is its start plus v / a, inside the
    sub-step, and the distance it adds is v / 2 times that time. (Near rest the locked wheel's
    slip is taken against the 0.1 m/s floor, so the deceleration falls with the speed: a of the
    sub-step itself, not of the one before.)"""
    cfg = plant_cfg.with_scenario(
        surface="asphalt", v0_kmh=v0_kmh, lever="locked", noise=False, faults=""
    )
    plant = Plant(cfg)
    seen: list[tuple[float, float, float]] = []  # (start time, speed, distance) of each sub-step
    advance_watching_substeps(
        plant,
        lambda x, t_s, h: seen.append((t_s, plant.speed_mps, plant.distance_m)),
        lambda: plant.ended,
    )
    assert plant.outcome == "stopped" and len(seen) >= 3
    h = plant.step_s
    t_last, v_last, d_last = seen[-1]
    a_last = plant._loads.decel_mps2  # the last sub-step's deceleration
    assert v_last - a_last * h <= 0.0 < v_last  # this sub-step is the one that reaches rest
    cut_s = plant.stop_time_s - t_last
    assert 0.0 < cut_s <= h
    assert cut_s == pytest.approx(v_last / a_last, rel=1e-12)
    assert plant.distance_m - d_last == pytest.approx(0.5 * v_last * cut_s, rel=1e-12)


def test_the_loads_kept_each_sub_step_say_lifted_exactly_when_the_rear_carries_nothing(plant_cfg):
    """A locked stop on asphalt pitches the bike onto its front wheel and back: the plant keeps
    each sub-step's loads (eq. 4), and their lift-off flag is set on the sub-steps where the rear
    load is zero and on no other."""
    cfg = plant_cfg.with_scenario(surface="asphalt", lever="locked", noise=False, faults="")
    plant = Plant(cfg)
    kept: list[tuple[bool, float]] = []
    advance_watching_substeps(
        plant,
        lambda x, t_s, h: kept.append((plant._loads.lifted, plant._loads.rear_n)),
        lambda: plant.ended,
    )
    lifted = [rear_n for up, rear_n in kept if up]
    grounded = [rear_n for up, rear_n in kept if not up]
    assert len(lifted) > 10 and len(grounded) > 10, (len(lifted), len(grounded))
    assert all(n == 0.0 for n in lifted) and all(n > 0.0 for n in grounded)


@pytest.mark.parametrize(("rear_radps", "expected_radps"), [(0.5, 0.495), (0.001, 0.0)])
def test_a_lifted_rear_wheel_spins_down_to_rest_and_no_further(
    plant_cfg, rear_radps, expected_radps
):
    """One 1 ms sub-step with the body pitched (the rear in the air): the rear wheel loses
    rear_spin_down x h = 0.005 rad/s, and one turning slower than that stops at 0 (drag does
    not turn it backwards)."""
    from motoabs_ros.model import bike as bike_module
    from motoabs_ros.model import jit
    from motoabs_ros.model.tyre import TyreK

    plant = Plant(plant_cfg.with_scenario(noise=False, faults=""))
    b = bike_module.BikeK(*plant._bike_t)
    assert b.rear_spin_down_radps2 == 5.0 and b.pitch_dof
    x = jit.state(plant_module.N_EVENTS + 1)
    ev = jit.state(2 * plant_module.EVENT_ROOM)
    x[plant_module.SPEED] = 10.0
    x[plant_module.FRONT] = 0.9 * 10.0 / b.wheel_radius_m
    x[plant_module.PITCH], x[plant_module.LIFTED] = 0.05, 1.0
    x[plant_module.REAR] = rear_radps
    step = jit.python_of(plant_module.step_motion)
    floor = plant_cfg.params.integration.slip_speed_floor_mps
    step(x, b, TyreK(*plant._tyre_t), 1.0, 3e6, 0.001, 0.0, floor, 0.0, math.inf, ev)
    assert x[plant_module.OUTCOME] == 0.0 and x[plant_module.PITCH] > 0.0
    assert x[plant_module.REAR] == pytest.approx(expected_radps, abs=1e-12)


def test_a_coasting_stop_turns_the_front_wheel_by_half_its_speed_times_the_last_cut(plant_cfg):
    """No brake from 0.3 km/h: rolling resistance stops the bike in about 1.8 s with the front
    wheel still turning (a braked wheel locks just before rest, at 0 rad/s). In the last
    sub-step, cut where the speed reaches 0, the wheel's angle grows by w / 2 times the cut (the
    wheel brought to rest with the bike, as the distance grows by v / 2 times it)."""
    coast = LeverProgramme(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    cfg = dataclasses.replace(plant_cfg, levers={**plant_cfg.levers, "coast": coast})
    plant = Plant(cfg.with_scenario(v0_kmh=0.3, lever="coast", noise=False, faults=""))
    starts: list[tuple[float, float, float]] = []  # (time, wheel speed, its angle) of each
    advance_watching_substeps(
        plant,
        lambda x, t_s, h: starts.append((t_s, x[plant_module.FRONT], plant.front_angle_rad)),
        lambda: plant.ended or plant.time_s >= 5.0,
    )
    assert plant.outcome == "stopped" and 1.0 < plant.stop_time_s < 3.0
    t_last, w_last, angle_last = starts[-1]
    assert w_last > 0.0
    cut_s = plant.stop_time_s - t_last
    assert 0.0 < cut_s <= plant.step_s
    assert plant.front_angle_rad - angle_last == pytest.approx(0.5 * w_last * cut_s, rel=1e-12)


def test_below_the_slip_floor_the_tyre_pulls_the_wheel_by_the_rim_speed_difference(plant_cfg):
    """Near rest the front wheel's slip at the step's end is taken against the floor speed
    (0.1 m/s), not against the vanishing speed: with no brake, a wheel whose rim runs 2 mm/s
    behind the bike is spun up by the same amount at 0.06 and at 0.03 m/s (the tyre's force
    follows the rim-speed difference). Against the speed itself the slip, and so the spin-up,
    would double as the speed halves."""
    from motoabs_ros.model import bike as bike_module
    from motoabs_ros.model import jit
    from motoabs_ros.model.tyre import TyreK

    cfg = plant_cfg.with_scenario(
        surface="asphalt", v0_kmh=1.0, lever="low", noise=False, faults=""
    )
    plant = Plant(cfg)
    floor = plant_cfg.params.integration.slip_speed_floor_mps
    assert floor == pytest.approx(0.1)
    b = bike_module.BikeK(*plant._bike_t)
    tyre = TyreK(*plant._tyre_t)
    r = b.wheel_radius_m
    step = jit.python_of(plant_module.step_motion)
    # a sub-step short enough that the implicit step is nearly explicit (at 1 ms the wheel's
    # equation is stiff there and the step lands on the rolling wheel whatever the slip's scale)
    h = 1e-6
    spin_up = []
    for v in (0.06, 0.03):
        x = jit.state(plant_module.N_EVENTS + 1)
        ev = jit.state(2 * plant_module.EVENT_ROOM)
        x[plant_module.SPEED] = v
        x[plant_module.FRONT] = (v - 0.002) / r
        w = x[plant_module.FRONT]
        step(x, b, tyre, 1.0, 0.0, h, 0.0, floor, 0.0, math.inf, ev)
        assert x[plant_module.OUTCOME] == 0.0 and 0.0 < x[plant_module.SPEED] < floor
        spin_up.append(x[plant_module.FRONT] - w)
    assert spin_up[0] > 0.0
    assert spin_up[1] == pytest.approx(spin_up[0], rel=0.02)


class _SlowOnly(Monitor):
    """The monitor with every sample through the one-signal-at-a-time checks (the reference the
    unrolled healthy path of :meth:`Monitor.screen` must equal)."""

    def screen(self, s: SensorSample) -> SensorSample:
        gap = 0.0 if self._last_stamp is None else s.stamp_s - self._last_stamp
        self._last_stamp = s.stamp_s
        return self._screen_slow(s, s.stamp_s, gap)


_STEP = st.tuples(
    st.floats(-40.0, 40.0),  # front wheel change, rad/s
    st.floats(-5.0, 5.0),  # rear
    st.floats(-20.0, 20.0),  # accelerometer, m/s^2
    st.floats(-3e6, 3e6),  # master, Pa
    st.floats(-3e6, 3e6),  # caliper
    st.sampled_from(["", "", "", "", "repeat", "zero", "none", "nan", "over", "under"]),
    st.sampled_from([0.01, 0.01, 0.01, 0.005, 0.03]),  # sample period, s
)
#: Just past each reading's range (wheels, wheels, accelerometer, pressures).
_OVER = (500.0, 500.0, 40.0, 1.5e7 * 1.001, 1.5e7 * 1.001)


@settings(max_examples=400, deadline=None)
@given(st.lists(_STEP, min_size=2, max_size=40))
def test_the_healthy_path_of_the_screen_equals_the_checks_one_signal_at_a_time(ecu_cfg, steps):
    """Random walks of all five readings, with repeats, zeros, gaps, NaN, readings just past or
    inside their ranges and uneven sample periods: the screen's unrolled path gives the same
    readings, fault memory and held values as the slow path."""
    fast, slow = Monitor(ecu_cfg.monitor), _SlowOnly(ecu_cfg.monitor)
    vals = [100.0, 100.0, -5.0, 8e6, 6e6]
    prev = list(vals)
    t = 0.0
    for k, (df, dr, da, dpm, dpc, odd, dt) in enumerate(steps):
        t += dt
        vals = [
            max(0.0, vals[0] + df),
            max(0.0, vals[1] + dr),
            max(-39.0, min(39.0, vals[2] + da)),
            max(0.0, min(1.5e7, vals[3] + dpm)),
            max(0.0, min(1.5e7, vals[4] + dpc)),
        ]
        reading: list[float | None] = list(vals)
        i = k % 5
        if odd == "repeat":
            reading[i] = prev[i]
        elif odd == "zero":
            reading[i] = 0.0
        elif odd == "none":
            reading[i] = None
        elif odd == "nan":
            reading[i] = math.nan
        elif odd in ("over", "under"):  # a hair past the range, or at its edge
            edge = _OVER[i] * (1.0 + 1e-6 if odd == "over" else 1.0 - 1e-9)
            reading[i] = -edge if i == ACCEL and k % 2 else edge
        prev = [v if v is not None else p for v, p in zip(reading, prev, strict=True)]
        s = SensorSample(t, *reading)
        a, b = fast.screen(s), slow.screen(s)
        assert repr(a) == repr(b), k
    assert {c: (r.count, r.detected_s, r.confirmed_s) for c, r in fast.memory.items()} == {
        c: (r.count, r.detected_s, r.confirmed_s) for c, r in slow.memory.items()
    }
    assert repr(fast._held) == repr(slow._held)


def test_a_caliper_above_the_master_is_a_caliper_fault(ecu_cfg):
    """The caliper 0.5 MPa above the master (the spool relieves it to the master, so at most
    0.3 over): CALIPER_ABOVE_MASTER on the caliper's signal after caliper_over_samples (2)."""
    p = ecu_cfg.monitor
    mon = Monitor(p)
    _modulator_ticks(mon, ecu_cfg, [0.0] * p.caliper_over_samples, pm=5e6, pc=5.5e6)
    rec = mon.memory.get("CALIPER_ABOVE_MASTER")
    assert rec is not None and rec.signal == "caliper_pressure" and rec.confirmed_s == 0.01


def test_a_caliper_that_refills_while_the_cam_is_held_at_full_lift_is_no_fault(ecu_cfg):
    """Full release held for 1 s: the caliper follows the cam down to 1 MPa, then the check
    valve's orifice refills it at 3 MPa/s, past 70 % of where it started. Only the first three
    samples at full lift are judged (then the caliper was down): no MODULATOR_NO_RESPONSE."""
    p = ecu_cfg.monitor
    ticks = math.ceil(p.modulator_travel_rad / (p.cam_speed_radps * 0.01))
    mon = Monitor(p)

    def pc(k: int) -> float:
        return 5e6 - 4e6 * min(1.0, k / ticks) + (3e6 * 0.01 * (k - ticks) if k > ticks else 0.0)

    _modulator_ticks(mon, ecu_cfg, _released(100), pc=pc)
    assert pc(99) > 0.7 * 5e6  # refilled past what a dead motor would show
    assert "MODULATOR_NO_RESPONSE" not in mon.memory


def test_without_noise_the_sensors_do_not_depend_on_the_seed(plant_cfg):
    """Noise off: exact readings, still quantised, the encoders' pulse phase at 0; the seed then
    changes nothing (it only draws noise and that phase)."""
    runs = []
    for seed in (1, 2):
        plant = Plant(plant_cfg.with_scenario(noise=False, seed=seed, faults=""))
        samples = []
        for _ in range(60):
            samples.append(plant.sample())
            plant.advance(0.0)
        runs.append(samples)
    assert runs[0] == runs[1]
    noisy = Plant(plant_cfg.with_scenario(noise=True, seed=1, faults=""))
    assert noisy.sample() != runs[0][0]  # the check can fail: noise on, the readings move


class _Recording(Off):
    """A law that never drives the motor and keeps what the ECU handed it."""

    passive = False

    def __init__(self) -> None:
        super().__init__(OffGains())
        self.seen: list[ControlInputs] = []

    def command(self, x: ControlInputs) -> float:
        self.seen.append(x)
        return 0.0


def _ecu_with(ecu_cfg, law, params=None):
    """An ECU of the shipped configuration (or ``params``) around the law ``law``."""
    from motoabs_ros.ecu.ecu import Ecu

    return Ecu(params or ecu_cfg.params, law, ecu_cfg.monitor, ecu_cfg.lift)


@pytest.mark.parametrize(("speed_kmh", "found"), [(36.0, True), (4.5, False)])
def test_the_ecu_hands_its_monitor_the_abs_speed_in_metres_per_second(ecu_cfg, speed_kmh, found):
    """The checks that need the bike moving act from the ABS speed (5 km/h, given in km/h, 1.39
    m/s): a released front wheel at 30 % slip that does not spin up, rear wheel at 36 km/h, is
    FRONT_WHEEL_NO_RECOVERY after recovery_samples; the same at 4.5 km/h (1.25 m/s) is no
    fault (the bike is about to stop)."""
    assert ecu_cfg.params.abs_min_speed_kmh == 5.0
    ecu = ecu_cfg.make("smc_pwm")
    r = ecu_cfg.params.wheel_radius_m
    rear = speed_kmh / 3.6 / r
    for k in range(3 * ecu_cfg.monitor.recovery_samples):
        ecu.step(SensorSample(0.01 * k, 0.7 * rear, rear, -5.0 + 0.001 * k, 1e6, 1e5))
    assert ("FRONT_WHEEL_NO_RECOVERY" in ecu.monitor.memory) is found, ecu.monitor.memory


@pytest.mark.parametrize("rear_fault", [False, True])
def test_the_lift_guard_reads_the_rear_wheel_only_while_the_monitor_trusts_it(ecu_cfg, rear_fault):
    """Braking at 10 m/s^2 with the rear reading 2 m/s above the front: a trusted rear is a
    lifted rear (the guard holds lifted_drop_mps2 lower); once a rear-wheel fault is confirmed
    (the ECU carries on degraded, no fail-safe) the guard is handed no rear wheel and never
    counts the rear as up (it still regulates the caliper, at the grounded hold)."""
    ecu = ecu_cfg.make("smc_pwm")
    if rear_fault:
        ecu.monitor.report("REAR_WHEEL_RATE", "rear_wheel", 0.0)
    r = ecu_cfg.params.wheel_radius_m
    outs = [
        ecu.step(
            SensorSample(0.01 * k, (15.0 - 0.1 * k) / r, 17.0 / r, -10.0 - 0.01 * k, 6e6, 6e6)
        )
        for k in range(8)
    ]
    assert ecu.monitor.rear_trusted is not rear_fault and not ecu.monitor.failsafe
    assert all(o.lift_guard for o in outs[1:]), outs  # 6 MPa: above the held pressure
    assert ecu.lift.lifted is not rear_fault
    lp = ecu_cfg.lift
    hold = lp.hold_decel_mps2 + lp.hold_rise_per_m * ecu.estimator.speed_mps**2
    drop = 0.0 if rear_fault else lp.lifted_drop_mps2
    assert ecu.lift.hold_mps2 == pytest.approx(hold - drop)


def test_the_ecu_hands_the_lift_guard_the_caliper_transmitter_s_reading(ecu_cfg):
    """The guard regulates the caliper pressure its transmitter reads: braking at 9.5 m/s^2
    (above lift_decel, 9) the SMC-PWM law's apply is capped at the pressure gain times the
    target (the held deceleration's pressure and one sample of the integral) less the reading
    judged lead_s ahead along its rise (5 to 6 MPa in 10 ms)."""
    lp = ecu_cfg.lift
    ecu = ecu_cfg.make("smc_pwm")
    r = ecu_cfg.params.wheel_radius_m
    ecu.step(SensorSample(0.0, 15.0 / r, 15.0 / r, -5.0, 5e6, 5e6))
    out = ecu.step(SensorSample(0.01, 14.95 / r, 14.95 / r, -9.5, 6e6, 6e6))
    speed = ecu.estimator.speed_mps
    hold = lp.hold_decel_mps2 + lp.hold_rise_per_m * speed**2
    target = hold / lp.decel_per_pa + lp.integral_gain_pa_per_mps2s * (hold - 9.5) * 0.01
    ahead = 6e6 + lp.lead_s * 1e6 / 0.01
    assert ecu.lift.target_pa == pytest.approx(target)
    assert out.lift_guard and out.command == pytest.approx(
        max(-1.0, min(1.0, lp.pressure_gain_per_pa * (target - ahead)))
    )
    assert out.command < 1.0


def test_the_abs_acts_from_its_minimum_speed_itself(ecu_cfg):
    """The paper: ABS does not act *below* 5 km/h. Wheels that give the estimate exactly 5 / 3.6
    m/s (5.0 km/h to the last bit) are answered with the ABS active; the next float below is
    not."""
    r = ecu_cfg.params.wheel_radius_m
    at = (5.0 / 3.6) / r
    for w, active in ((at, True), (math.nextafter(at, 0.0), False)):
        out = ecu_cfg.make("smc_pwm").step(SensorSample(0.0, w, w, -2.0, 1e6, 1e6))
        assert (out.speed_est_mps * 3.6 == 5.0) is active, out.speed_est_mps
        assert out.abs_active is active


def test_the_law_is_handed_the_slip_and_the_speed_the_ecu_reports(ecu_cfg):
    """A law of one's own reads the ECU's estimates: each tick's inputs carry the slip and the
    speed estimate the ECU's output reports for that tick (braking at 5 m/s^2 from 20 m/s, the
    front wheel 10 % slow)."""
    law = _Recording()
    ecu = _ecu_with(ecu_cfg, law)
    r = ecu_cfg.params.wheel_radius_m
    outs = []
    for k in range(6):
        v = 20.0 - 0.05 * k
        outs.append(
            ecu.step(SensorSample(0.01 * k, 0.9 * v / r, v / r, -5.0 + 0.001 * k, 3e6, 3e6))
        )
    assert len(law.seen) == 5  # from the second tick (the first has no time step)
    for x, out in zip(law.seen, outs[1:]):
        assert x.speed_mps == out.speed_est_mps and 19.0 < x.speed_mps < 20.0
        assert x.slip == out.slip_est and 0.05 < x.slip < 0.15
        assert x.dt_s == pytest.approx(0.01)


def test_the_sliding_variable_is_reported_while_the_abs_acts_and_nan_otherwise(ecu_cfg):
    """SMC-PWM's sliding variable s travels in the output while the ABS acts (a number, the
    law's own), and is NaN once it stops acting (below 5 km/h), not the law's last value."""
    ecu = ecu_cfg.make("smc_pwm")
    r = ecu_cfg.params.wheel_radius_m
    outs = []
    for k in range(146):  # 15 m/s at 10 m/s^2 down to 0.4 m/s
        v = 15.0 - 0.1 * k
        outs.append(
            ecu.step(SensorSample(0.01 * k, 0.8 * v / r, v / r, -10.0 + 0.001 * k, 3e6, 3e6))
        )
    acting = [o for o in outs if o.abs_active]
    # (the first tick has no time step: the law is not asked yet and has no s)
    assert len(acting) > 100 and all(math.isfinite(o.sliding) for o in acting[1:])
    assert acting[-1].sliding == ecu.controller.sliding  # the law's own, as it left it
    assert not outs[-1].abs_active and outs[-1].speed_est_mps < 5.0 / 3.6
    assert math.isnan(outs[-1].sliding) and not ecu.monitor.failsafe


def test_the_wheel_deceleration_the_law_reads_starts_at_zero(ecu_cfg):
    """A front wheel turning steadily: the filtered wheel acceleration handed to the law is 0 from
    the first sample on (the filter starts at rest, not at some value it then forgets)."""
    law = _Recording()
    ecu = _ecu_with(ecu_cfg, law)
    r = ecu_cfg.params.wheel_radius_m
    for k in range(5):
        accel = -0.5 + (0.01 if k % 2 else -0.01)
        ecu.step(SensorSample(0.01 * k, 20.0 / r, 20.0 / r, accel, 1e5, 1e5))
    assert law.seen and all(x.wheel_accel_mps2 == 0.0 for x in law.seen), law.seen


def test_without_the_pitch_model_lift_off_events_carry_their_sub_step_s_time(plant_cfg):
    """The bike that cannot pitch (front load clamped at the weight): the rear lifts and lands
    with events stamped in seconds, inside the tick where the truth turns lifted / grounded."""
    bike = dataclasses.replace(plant_cfg.params.bike, pitch_dof=False)
    cfg = dataclasses.replace(
        plant_cfg.with_scenario(lever="t3_asphalt_65_off_high", noise=False, faults=""),
        params=dataclasses.replace(plant_cfg.params, bike=bike),
    )
    plant = Plant(cfg)
    lifted = [False]
    while not plant.ended:
        plant.advance(0.0)
        lifted.append(plant.lifted)
    tick = plant.tick_s
    ups = [e.stamp_s for e in plant.events if e.name == "rear_lift_off"]
    assert ups and all(isinstance(t, float) for t in ups)
    first = lifted.index(True)  # the first tick that ended lifted
    assert (first - 1) * tick <= ups[0] < first * tick


@pytest.mark.parametrize("confirmed_s", [0.37, None])
def test_a_fault_record_reads_back_from_the_ecu_s_status_exactly(confirmed_s):
    """The ECU's fault memory travels as ``fault.CODE`` key-values (nodes/topics.py): each
    record, confirmed or not, reads back as it was."""
    from motoabs_ros.ecu.monitor import FaultRecord
    from motoabs_ros.nodes import topics as T

    rec = FaultRecord("ACCEL_BIAS", "accel", 0.1 + 0.2, confirmed_s, 7)
    key, value = T.fault_entry(rec)
    assert key == "fault.ACCEL_BIAS"
    assert T.fault_from_entry(key, value) == rec


def test_with_the_master_transmitter_at_full_scale_any_slowing_of_the_front_wheel_is_possible(
    ecu_cfg,
):
    """A saturated master reading (full scale 15 MPa): the true pressure may be higher, so the
    front wheel may slow by more than the brake gain allows at 15 MPa (here 50 rad/s in a tick,
    the bound at 15 MPa being 41): taken, on the slow path too (the rear reading missing)."""
    full = ecu_cfg.monitor.pressure_max_pa
    mon = Monitor(ecu_cfg.monitor)
    mon.screen(SensorSample(0.0, 100.0, None, -5.0, 1.4e7, 1e7))  # climbing to full scale
    got = mon.screen(SensorSample(0.01, 50.0, None, -5.01, full, 1e7))
    assert got.front_wheel_radps == 50.0 and "FRONT_WHEEL_RATE" not in mon.memory
    short = Monitor(ecu_cfg.monitor)  # the check can fail: below full scale the same is too fast
    short.screen(SensorSample(0.0, 100.0, None, -5.0, 1.4e7, 1e7))
    assert (
        short.screen(SensorSample(0.01, 50.0, None, -5.01, 1.4e7, 1e7)).front_wheel_radps == 100.0
    )
    assert "FRONT_WHEEL_RATE" in short.memory


def test_with_every_reading_present_the_front_wheel_may_slow_only_by_the_brake_bound(ecu_cfg):
    """All five readings present and in range (the screen's unrolled healthy path), the
    pressures at 10 MPa: the front wheel may slow in a sample by 2.667e-4 x 1e7 x 0.01 + 1.5 =
    28.2 rad/s, so a drop of 15 is taken and one of 35 is a rate fault of the front wheel, its
    last reading held (as on the one-signal-at-a-time path)."""
    p = ecu_cfg.monitor
    bound = p.wheel_decel_per_pa_radps2 * 1e7 * 0.01 + p.wheel_margin_radps
    assert 15.0 < bound < 35.0 and 1e7 < p.pressure_max_pa
    for drop, taken in ((15.0, True), (35.0, False)):
        mon = Monitor(p)
        mon.screen(SensorSample(0.0, 100.0, 100.0, -5.0, 1e7, 1e7))
        got = mon.screen(SensorSample(0.01, 100.0 - drop, 100.0, -5.01, 1e7, 1e7))
        assert got.front_wheel_radps == (100.0 - drop if taken else 100.0)
        assert (got.rear_wheel_radps, got.accel_x_mps2) == (100.0, -5.01)
        assert ("FRONT_WHEEL_RATE" in mon.memory) is not taken


def _slow(mon: Monitor, t: float, front: float, accel: float, pm: float, pc: float):
    """One sample through the monitor's screen with the rear reading missing (the slow path)."""
    return mon.screen(SensorSample(t, front, None, accel, pm, pc))


@pytest.mark.parametrize("highest", ["master", "caliper", "last master", "last caliper"])
def test_the_slow_screen_bounds_the_front_wheel_by_the_highest_of_four_pressures(ecu_cfg, highest):
    """The front wheel may slow in a sample by what the brake gain allows at the highest of
    the master and caliper pressures of this sample and the last (a reading may lag the
    pressure that acted): 10 MPa at any of the four places and 1 MPa at the others gives the
    bound 2.667e-4 x 1e7 x 0.01 + 1.5 = 28.2 rad/s, so a drop of 15 rad/s is taken whichever
    place it is (at 1 MPa the bound would be 4.2), and one of 35 is a rate fault of the front
    wheel (the rear reading missing: the one-signal-at-a-time path)."""
    p = ecu_cfg.monitor
    bound = p.wheel_decel_per_pa_radps2 * 1e7 * 0.01 + p.wheel_margin_radps
    assert p.wheel_decel_per_pa_radps2 * 1e6 * 0.01 + p.wheel_margin_radps < 15.0 < bound < 35.0
    where = ["last master", "last caliper", "master", "caliper"].index(highest)
    pressures = [1e6] * 4
    pressures[where] = 1e7
    for drop, taken in ((15.0, True), (35.0, False)):
        mon = Monitor(p)
        _slow(mon, 0.0, 100.0, -5.0, pressures[0], pressures[1])
        got = _slow(mon, 0.01, 100.0 - drop, -5.01, pressures[2], pressures[3])
        assert (got.front_wheel_radps == 100.0 - drop) is taken
        rec = mon.memory.get("FRONT_WHEEL_RATE")
        assert (rec is None) is taken
        assert taken or rec.signal == "front_wheel"


@pytest.mark.parametrize("full", ["master", "caliper", "last master", "last caliper"])
def test_on_the_slow_path_a_pressure_at_full_scale_in_either_sample_lets_any_slowing_through(
    ecu_cfg, full
):
    """A transmitter at full scale (15 MPa) may read less than the pressure that acted, so any
    slowing of the front wheel is possible, whichever of the four readings clipped: a drop of
    50 rad/s (the bound at 15 MPa is 41.5) is taken, and the reading at full scale itself is in
    range (no fault at all)."""
    p = ecu_cfg.monitor
    where = ["last master", "last caliper", "master", "caliper"].index(full)
    pressures = [1e6] * 4
    pressures[where] = p.pressure_max_pa
    assert p.wheel_decel_per_pa_radps2 * p.pressure_max_pa * 0.01 + p.wheel_margin_radps < 50.0
    mon = Monitor(p)
    first = _slow(mon, 0.0, 100.0, -5.0, pressures[0], pressures[1])
    got = _slow(mon, 0.01, 50.0, -5.01, pressures[2], pressures[3])
    assert got.front_wheel_radps == 50.0
    assert (first.master_pressure_pa, first.caliper_pressure_pa) == tuple(pressures[:2])
    assert (got.master_pressure_pa, got.caliper_pressure_pa) == tuple(pressures[2:])
    assert [c for c in mon.memory if not c.startswith("REAR_")] == []


def test_on_the_slow_path_the_front_wheel_may_spin_up_by_the_tyre_bound_and_its_margin(ecu_cfg):
    """Up by at most wheel_spinup_max x the period + the margin (2000 x 0.01 + 1.5 = 21.5
    rad/s): a rise of 21 is taken, one of 22 is a rate fault."""
    p = ecu_cfg.monitor
    bound = p.wheel_spinup_max_radps2 * 0.01 + p.wheel_margin_radps
    assert 21.0 < bound < 22.0
    for rise, taken in ((21.0, True), (22.0, False)):
        mon = Monitor(p)
        _slow(mon, 0.0, 50.0, -5.0, 1e6, 1e6)
        got = _slow(mon, 0.01, 50.0 + rise, -5.01, 1e6, 1e6)
        assert (got.front_wheel_radps == 50.0 + rise) is taken
        assert ("FRONT_WHEEL_RATE" in mon.memory) is not taken


def test_on_the_slow_path_the_rear_wheel_may_fall_by_its_touch_down_bound_and_its_margin(ecu_cfg):
    """A lifted rear wheel lands on the road: its reading may fall by at most rear_drop_max x
    the period + the margin (10000 x 0.01 + 1.5 = 101.5 rad/s), and rise by at most
    rear_rise_max x the period + the margin (200 x 0.01 + 1.5 = 3.5): a fall of 101 and a rise
    of 3 are taken, a fall of 102 and a rise of 4 are rate faults of the rear wheel (the master
    reading missing: the one-signal-at-a-time path)."""
    p = ecu_cfg.monitor
    fall = p.rear_drop_max_radps2 * 0.01 + p.wheel_margin_radps
    rise = p.rear_rise_max_radps2 * 0.01 + p.wheel_margin_radps
    assert 101.0 < fall < 102.0 and 3.0 < rise < 4.0
    for step, taken in ((-101.0, True), (-102.0, False), (3.0, True), (4.0, False)):
        mon = Monitor(p)
        mon.screen(SensorSample(0.0, 150.0, 150.0, -5.0, None, 1e6))
        got = mon.screen(SensorSample(0.01, 150.0, 150.0 + step, -5.01, None, 1e6))
        assert (got.rear_wheel_radps == 150.0 + step) is taken, step
        assert ("REAR_WHEEL_RATE" in mon.memory) is not taken, step


@pytest.mark.parametrize(("last", "reading"), [(-5.0, -5.9), (0.8, -0.5)])
def test_at_rest_the_slow_screen_takes_an_accelerometer_step_within_the_rest_band(
    ecu_cfg, last, reading
):
    """With the front wheel at 0 the deceleration may end at once: a reading between the last
    one and 0, widened by accel_rest (1 m/s^2) at both ends, is taken even when it steps
    further than the jerk bound allows in the period (here 0.2 ms apart: 0.5 m/s^2). Below a
    braking reading (-5 -> -5.9) and below 0 after a positive one (0.8 -> -0.5) are inside
    the band; 1.2 m/s^2 beyond it is a rate fault."""
    p = ecu_cfg.monitor
    gap = 0.0002
    assert abs(reading - last) > p.accel_jerk_max_mps3 * gap
    low = min(last, 0.0) - p.accel_rest_mps2
    for a, taken in ((reading, True), (low - 0.2, False)):
        mon = Monitor(p)
        _slow(mon, 0.0, 0.0, last, 1e6, 1e6)
        got = _slow(mon, gap, 0.0, a, 1e6, 1e6)
        assert (got.accel_x_mps2 == a) is taken
        assert ("ACCEL_RATE" in mon.memory) is not taken


@pytest.mark.parametrize("master", [1e6, None], ids=["every_reading", "slow_path"])
def test_the_accelerometer_s_rest_band_is_for_a_front_wheel_at_rest_only(ecu_cfg, master):
    """The deceleration may end at once only with the front wheel at 0: -5 to -4.5 m/s^2 in
    0.1 ms (more than the 0.25 the jerk bound allows then, inside the rest band) is taken with
    the front reading 0, and is a rate fault with it reading 1 rad/s (a wheel still turning),
    on either path of the screen (every reading present, or the master's missing)."""
    p = ecu_cfg.monitor
    gap = 0.0001
    assert p.accel_jerk_max_mps3 * gap < 0.5 < p.accel_rest_mps2
    for front, taken in ((0.0, True), (1.0, False)):
        mon = Monitor(p)
        mon.screen(SensorSample(0.0, front, 5.2, -5.0, master, 1e6))
        got = mon.screen(SensorSample(gap, front, 5.2, -4.5, master, 1e6))
        assert got.accel_x_mps2 == (-4.5 if taken else -5.0)
        assert ("ACCEL_RATE" in mon.memory) is not taken


def test_on_the_slow_path_a_confirmed_missing_reading_is_passed_on_as_missing(ecu_cfg):
    """The rear reading missing once is bridged with the last one taken; missing twice in a row
    (confirm_samples) it is a confirmed fault and the screened sample says it is missing."""
    p = ecu_cfg.monitor
    assert p.confirm_samples == 2
    mon = Monitor(p)
    mon.screen(SensorSample(0.0, 100.0, 100.0, -5.0, 1e6, 1e6))
    assert _slow(mon, 0.01, 99.5, -5.01, 1e6, 1e6).rear_wheel_radps == 100.0
    assert mon.memory["REAR_WHEEL_TIMEOUT"].confirmed_s is None
    assert _slow(mon, 0.02, 99.0, -5.02, 1e6, 1e6).rear_wheel_radps is None
    assert mon.memory["REAR_WHEEL_TIMEOUT"].confirmed_s == 0.02


def _repeat_change_repeat(ecu_cfg, rear: float | None) -> None:
    """Braking at 5 m/s^2 (above frozen_min_decel) the front reading repeats twice, changes,
    then repeats: FRONT_WHEEL_FROZEN comes on the ninth repeat after the change
    (frozen_samples 10 identical readings), not one sooner (``rear`` None: the slow path)."""
    p = ecu_cfg.monitor
    assert p.frozen_samples == 10
    mon = Monitor(p)
    fronts = [100.0, 100.0, 100.0, 99.0] + [99.0] * 9
    for k, f in enumerate(fronts):
        mon.screen(SensorSample(0.01 * k, f, rear, -5.0 - 0.001 * k, 1e6, 1e6))
        if k < len(fronts) - 1:
            assert "FRONT_WHEEL_FROZEN" not in mon.memory, k
    assert mon.memory["FRONT_WHEEL_FROZEN"].detected_s == pytest.approx(0.01 * (len(fronts) - 1))


def test_on_the_slow_path_a_front_reading_that_changes_restarts_its_repeat_count(ecu_cfg):
    """The rear reading missing: the count of repeats starts again from 0 at the change."""
    _repeat_change_repeat(ecu_cfg, None)


def test_with_every_reading_present_a_front_reading_that_changes_restarts_its_repeat_count(
    ecu_cfg,
):
    """The same on the screen's unrolled healthy path (the rear reading present and steady)."""
    _repeat_change_repeat(ecu_cfg, 100.0)


def test_the_state_left_at_a_tip_over_is_finite(plant_cfg):
    """Without ABS the campaign's squeeze from 65 km/h on asphalt of grip x1.15 pitches the bike
    over; the pitch diverges there (no finite rate of its own), so the state the stop ends with
    has the pitch clamped at the tip-over angle and its rate 0, every figure finite."""
    cfg = plant_cfg.with_scenario(
        lever="t4_asphalt_65_smc_pwm_moderate", mu_scale=1.15, noise=False, faults=""
    )
    plant = Plant(cfg)
    while not plant.ended:
        plant.advance(0.0)
    assert plant.outcome == "tipped over" and plant.tip_over_s is not None
    assert plant.pitch_radps == 0.0 and plant.pitch_rad == plant.bike.tip_over_rad


def test_the_law_is_first_asked_at_the_second_sample_with_one_period(ecu_cfg):
    """The first sample has no period before it: the estimate starts there and the law is first
    asked at the second sample, with dt one tick (10 ms), never with a made-up period."""
    law = _Recording()
    ecu = _ecu_with(ecu_cfg, law)
    r = ecu_cfg.params.wheel_radius_m
    for k in range(4):
        ecu.step(SensorSample(0.01 * k, 20.0 / r, 20.0 / r, -0.5 + 0.01 * (k % 2), 1e5, 1e5))
    assert [x.dt_s for x in law.seen] == pytest.approx([0.01, 0.01, 0.01])


def test_an_accelerometer_reading_a_hard_push_forward_is_still_checked_against_the_rear(ecu_cfg):
    """A reading of +12 m/s^2 (no braking bike accelerates so: a faulty sensor) lets the estimate
    run high; the grounded rear wheel 2 m/s below it says so (SPEED_ESTIMATE_HIGH): the gentle-
    braking gate asks for a deceleration under 11 m/s^2, not for an acceleration under it."""
    p = ecu_cfg.monitor
    mon = Monitor(p)
    for k in range(p.reference_samples):
        _cross(mon, ecu_cfg, k, 17.9, 18.0, 12.0 + 0.001 * k)
    rec = mon.memory.get("SPEED_ESTIMATE_HIGH")
    assert rec is not None and rec.confirmed_s is not None


def test_a_surface_and_a_road_asked_for_together_keep_the_road(plant_cfg):
    """``with_scenario(surface=...)`` alone makes the surface the whole road; with a road given
    too, the road stands (the surface then only names the start's tyre)."""
    alone = plant_cfg.with_scenario(road="asphalt:5,slippery").with_scenario(surface="slippery")
    assert alone.scenario.road == "" and alone.road.text() == "slippery"
    both = plant_cfg.with_scenario(surface="slippery", road="asphalt:5,slippery")
    assert both.scenario.road == "asphalt:5,slippery"
    assert both.road.text() == "asphalt:5,slippery"


def test_a_bike_at_rest_when_the_rider_brakes_has_already_stopped(plant_cfg):
    plant = Plant(plant_cfg.with_scenario(v0_kmh=0.0))
    assert plant.ended and plant.stopped and plant.outcome == "stopped"
    assert plant.stop_time_s == 0.0
    rolling = Plant(plant_cfg.with_scenario(v0_kmh=0.5))
    assert not rolling.ended and rolling.outcome is None


def test_a_step_lever_is_untouched_at_the_instant_the_rider_starts(plant_cfg):
    """A ramp of 0 s (a step): 0 Pa at t = 0, the whole squeeze just after (the first sample
    reads the lever before it is touched, like every other programme)."""
    step = LeverProgramme(8e6, 0.0, 0.0, 8e6, 0.0, 0.0, 0.0)
    assert step.pressure_pa(0.0) == 0.0 and step.pressure_pa(-1.0) == 0.0
    assert step.pressure_pa(1e-9) == 8e6


def test_a_lever_s_instants_belong_to_what_follows_the_release_and_to_the_peak_the_ease(
    plant_cfg,
):
    """The programme's boundaries, at exactly representable times: a pulsed squeeze (period
    0.5 s, the last 0.125 s let go) reads 0 from the instant the release begins; a rider who eases
    off at once (ease_s 0) at 0.25 s still holds the peak at that instant and the hold level just
    after; at the end of a 0.0625 s ramp the peak itself."""
    pulsed = LeverProgramme(8e6, 0.0625, 0.0, 8e6, 0.0, 0.5, 0.125)
    assert pulsed.pressure_pa(0.375 - 1e-9) == 8e6
    assert pulsed.pressure_pa(0.375) == 0.0 and pulsed.pressure_pa(0.875) == 0.0
    assert pulsed.pressure_pa(0.0625) == 8e6
    eased = LeverProgramme(8e6, 0.0625, 0.25, 3e6, 0.0, 0.0, 0.0)
    assert eased.pressure_pa(0.25) == 8e6
    assert eased.pressure_pa(0.25 + 1e-9) == 3e6


def test_the_accelerometer_bias_is_estimated_only_after_the_settle_window(ecu_cfg):
    """A steady pull of 3 m/s^2 from sample 0: the low-pass of the bias (window 0.2 s, so 0.05
    of the way each 10 ms sample) starts after accel_bias_settle_samples, and the first sample
    it exceeds accel_bias_max_mps2 (1 m/s^2) is the fault's detection, computed here from the
    filter's closed form."""
    p = ecu_cfg.monitor
    mon = Monitor(p)
    pull = 3.0  # m/s^2: a correction of 0.03 m/s each 10 ms sample
    k = 0.01 / p.accel_bias_window_s
    n = next(i for i in range(1, 1000) if pull * (1.0 - (1.0 - k) ** i) > p.accel_bias_max_mps2)
    first = p.accel_bias_settle_samples  # samples 0..settle-1 only settle
    for s in range(first + n + 10):
        _cross(mon, ecu_cfg, s, 20.0, 20.0, -2.0 + 0.001 * s, corr=-0.01 * pull)
    rec = mon.memory["ACCEL_BIAS"]
    assert rec.detected_s == pytest.approx(0.01 * (first + n - 1))


def test_the_bias_settle_window_restarts_in_full_after_the_rear_is_not_taken(ecu_cfg):
    """The same pull, but the estimator leaves the rear wheel out for some samples in the middle
    of the settle window (a landing wheel, a rejected reading): the window starts again from
    zero when it is taken again, so the detection comes as many samples after the first one
    taken again as it came after sample 0 above."""
    p = ecu_cfg.monitor
    mon = Monitor(p)
    pull = 3.0
    k = 0.01 / p.accel_bias_window_s
    n = next(i for i in range(1, 1000) if pull * (1.0 - (1.0 - k) ** i) > p.accel_bias_max_mps2)
    first = p.accel_bias_settle_samples
    gap = range(5, 8)  # not taken: no correction
    for s in range(gap.stop + first + n + 10):
        corr = None if s in gap else -0.01 * pull
        _cross(mon, ecu_cfg, s, 20.0, 20.0, -2.0 + 0.001 * s, corr=corr)
    rec = mon.memory["ACCEL_BIAS"]
    assert rec.detected_s == pytest.approx(0.01 * (gap.stop + first + n - 1))


def test_with_no_settle_window_the_bias_is_estimated_from_the_first_sample_taken(ecu_cfg):
    """accel_bias_settle_samples 0 (its range allows it): the same pull of 3 m/s^2 is filtered
    from sample 0, starting from no error, so the detection comes at the filter's n-th sample,
    computed here from its closed form, and the estimate it reports is that closed form."""
    p = dataclasses.replace(ecu_cfg.monitor, accel_bias_settle_samples=0)
    mon = Monitor(p)
    pull = 3.0
    k = 0.01 / p.accel_bias_window_s
    n = next(i for i in range(1, 1000) if pull * (1.0 - (1.0 - k) ** i) > p.accel_bias_max_mps2)
    for s in range(n + 10):
        _cross(mon, ecu_cfg, s, 20.0, 20.0, -2.0 + 0.001 * s, corr=-0.01 * pull)
    assert mon.memory["ACCEL_BIAS"].detected_s == pytest.approx(0.01 * (n - 1))
    assert mon._bias == pytest.approx(pull * (1.0 - (1.0 - k) ** (n + 10)))


def test_a_monitor_that_starts_during_a_release_judges_it_from_its_first_sample(ecu_cfg):
    """The first sample the monitor sees already follows a full release command (a monitor
    started while the ECU releases): its cam model is at one tick's travel there, which is where
    the reference is taken; the model reaches full lift more than half a travel further on, and a
    caliper still at 5 MPa is found then (MODULATOR_NO_RESPONSE)."""
    p = ecu_cfg.monitor
    step = p.cam_speed_radps * 0.01  # the cam model's travel per tick at full duty
    full = math.ceil(p.cam_travel_rad / step) - 1  # the tick at which the model is at full lift
    # from that reference the model never opens a whole travel: it is judged at full lift
    assert 0.5 * p.modulator_travel_rad < p.cam_travel_rad - step < p.modulator_travel_rad
    mon = Monitor(p)
    _modulator_ticks(mon, ecu_cfg, [-1.0] * 20)
    rec = mon.memory.get("MODULATOR_NO_RESPONSE")
    assert rec is not None, mon.memory
    assert rec.detected_s == pytest.approx(0.01 * full)


def test_a_bad_gain_names_the_file_it_came_from(ecu_cfg):
    from motoabs_ros.ecu.controllers import make_controller

    flat = dict(ecu_cfg.flat)
    flat["smc_pwm.lambda_s"] = -1.0
    with pytest.raises(ConfigError) as err:
        make_controller("smc_pwm", flat, "my_ecu.yaml: ")
    assert str(err.value).startswith("my_ecu.yaml: smc_pwm.lambda_s: -1.0")


def test_a_bad_gain_given_with_no_file_names_only_the_parameter(ecu_cfg):
    """Gains that come from no file (a node's parameters, a dict in a script): the message starts
    with the parameter itself, whether the controller is built alone or with its configuration."""
    from motoabs_ros.ecu.controllers import make_controller
    from motoabs_ros.ecu.ecu import ecu_config_from_params

    flat = dict(ecu_cfg.flat)
    flat["smc_pwm.lambda_s"] = -1.0
    for build in (lambda: make_controller("smc_pwm", flat), lambda: ecu_config_from_params(flat)):
        with pytest.raises(ConfigError) as err:
            build()
        assert str(err.value).startswith("smc_pwm.lambda_s: -1.0"), err.value


def test_a_pulsing_lever_without_room_to_squeeze_says_the_rule_it_breaks():
    lever = LeverProgramme(8e6, 0.1, 0.0, 8e6, 0.0, 0.4, 0.35)  # 0.35 release + 0.1 ramp > 0.4
    with pytest.raises(ConfigError) as err:
        lever.validate("lever.x.")
    msg = str(err.value)
    assert msg.startswith("lever.x.pulse_release_s: 0.35 leaves no squeeze")
    assert msg.endswith("give 0 < pulse_release_s < pulse_period_s - ramp_s")


def test_the_sliding_mode_law_takes_no_error_rate_on_its_first_tick():
    """Eq. 10's backward difference needs a previous error: on the first tick dE/dt is 0, so a
    slip at the target asks for nothing, and the law's sliding variable is the error alone."""
    gains = SmcGains(target_slip=0.2, lambda_s=0.05, boundary=0.5)
    law = SmcPwm(gains)
    assert math.isnan(law.sliding)  # before any tick: no sliding variable yet
    x = ControlInputs(slip=0.2, wheel_accel_mps2=-10.0, speed_mps=20.0, dt_s=0.01)
    assert law.command(x) == 0.0 and law.sliding == 0.0
    # the second tick differences against the first: slip 0.01 higher in 10 ms
    y = ControlInputs(slip=0.21, wheel_accel_mps2=-10.0, speed_mps=20.0, dt_s=0.01)
    assert law.command(y) == pytest.approx((-0.01 + 0.05 * (-0.01 / 0.01)) / 0.5)


def _faster_overlay(tmp_path) -> Path:
    """A plant file laid over the shipped one that changes only the start speed (50 km/h)."""
    over = tmp_path / "faster.yaml"
    over.write_text("plant_node:\n  ros__parameters:\n    scenario:\n      v0_kmh: 50.0\n")
    return over


def test_a_plant_config_from_several_files_names_them_all_and_takes_the_last_value(tmp_path):
    over = _faster_overlay(tmp_path)
    base = config_dir() / "plant.yaml"
    cfg = load_plant_config([base, over])
    assert cfg.source == f"{base} + {over}"
    assert cfg.scenario.v0_kmh == 50.0


def test_a_scenario_changed_on_top_keeps_where_the_configuration_came_from(tmp_path):
    """A command line's options change the scenario of a loaded configuration: the copy still
    names the files the rest of it came from."""
    over = _faster_overlay(tmp_path)
    cfg = load_plant_config([config_dir() / "plant.yaml", over])
    moved = cfg.with_scenario(v0_kmh=40.0)
    assert moved.source == cfg.source == f"{config_dir() / 'plant.yaml'} + {over}"
    assert moved.scenario.v0_kmh == 40.0


def test_a_fault_after_the_longest_stop_is_refused_wherever_it_is_written(tmp_path, ecu_cfg):
    """The command line refused ``front_wheel:zero@99``; a plant file, a scenario file and the
    node's parameters (the flat set its parameter service checks) took it, and the stop ran
    healthy under the fault's name. Each now refuses it in one line."""
    from motoabs_ros.config import load_param_file
    from motoabs_ros.model.plant import MAX_STOP_S, PLANT_NODE, plant_config_from_params
    from motoabs_ros.sim.scenario import configure, load_scenario

    words = "time 99.0 s is outside the run (0 to 30.0 s); pick an earlier time"
    plant = tmp_path / "plant.yaml"
    plant.write_text(
        (config_dir() / "plant.yaml").read_text().replace('faults: ""', 'faults: "accel:zero@99"')
    )
    with pytest.raises(ConfigError, match=re.escape(words)):
        load_plant_config(plant)
    flat = load_param_file(config_dir() / "plant.yaml", PLANT_NODE)
    flat["scenario.faults"] = "front_wheel:zero@99"
    with pytest.raises(ConfigError, match=re.escape(words)):
        plant_config_from_params(flat)
    scenario = tmp_path / "s.yaml"
    scenario.write_text('scenario:\n  faults: "front_wheel:zero@99"\n')
    with pytest.raises(ConfigError, match=re.escape(words)):
        configure(load_plant_config(), ecu_cfg, load_scenario(scenario, ecu_cfg))
    early = f"front_wheel:zero@{MAX_STOP_S - 0.5}"
    assert load_plant_config().with_scenario(faults=early).scenario.fault_specs()


def test_an_ecu_config_from_several_files_names_them_all_and_takes_the_last_value(tmp_path):
    """As the plant's: the first file whole, each further one laid over it."""
    from motoabs_ros.ecu.ecu import load_ecu_config

    over = tmp_path / "gains.yaml"
    over.write_text("ecu_node:\n  ros__parameters:\n    smc_pwm:\n      target_slip: 0.15\n")
    base = config_dir() / "ecu.yaml"
    cfg = load_ecu_config([base, over])
    assert cfg.source == f"{base} + {over}"
    assert cfg.flat["smc_pwm.target_slip"] == 0.15
    assert load_ecu_config().flat["smc_pwm.target_slip"] == 0.2
    assert {k for k, v in cfg.flat.items() if v != load_ecu_config().flat[k]} == {
        "smc_pwm.target_slip"
    }
    with pytest.raises(ConfigError, match="missing"):  # an overlay alone is no whole file
        load_ecu_config([over])


def test_the_summary_carries_the_ecu_s_detections_in_the_order_they_came(plant_cfg, ecu_cfg):
    from motoabs_ros.sim.closedloop import run_stop
    from motoabs_ros.sim.metrics import summarise

    cfg = plant_cfg.with_scenario(faults="front_wheel:zero@0.3;modulator:motor_open@0.2")
    run = run_stop(cfg, ecu_cfg.make("smc_pwm"))
    got = summarise(run).detections
    assert len(got) >= 1
    assert got == [d.as_dict() for d in sorted(run.detections, key=lambda d: d.detected_s)]
    assert [d["detected_s"] for d in got] == sorted(d["detected_s"] for d in got)


def test_a_gentle_tick_starts_the_front_wheel_s_repeat_count_again(ecu_cfg):
    """Repeats of the front reading count only while the bike slows hard; a tick below 3 m/s^2
    (where a wheel may repeat) starts the count again: six repeats, a gentle one, then eight more
    are not ten in a row, and the ninth after the gentle tick confirms (frozen_samples 10)."""
    assert ecu_cfg.monitor.frozen_samples == 10
    ecu, repeat = _braking_then_front_held(ecu_cfg)
    for _ in range(6):
        repeat()
    repeat(accel=-2.5)  # gentle: not counted, and the count starts again
    for _ in range(8):
        repeat()
    assert "FRONT_WHEEL_FROZEN" not in ecu.monitor.memory, ecu.monitor.memory
    repeat()
    assert "FRONT_WHEEL_FROZEN" in ecu.monitor.memory


def _changed_file(tmp_path, shipped: str, change) -> str:
    """The shipped parameter file ``shipped`` (``ecu.yaml``, ``plant.yaml``) with
    ``change(params)`` applied, written to ``my_<shipped>``; its path."""
    import yaml

    doc = yaml.safe_load((config_dir() / shipped).read_text())
    change(next(iter(doc.values()))["ros__parameters"])
    path = tmp_path / f"my_{shipped}"
    path.write_text(yaml.safe_dump(doc))
    return str(path)


def _ecu_file(tmp_path, change) -> str:
    return _changed_file(tmp_path, "ecu.yaml", change)


@pytest.mark.parametrize(
    ("part", "name", "value", "says"),
    [
        ("smc_pwm", "lambda_s", -1.0, "smc_pwm.lambda_s: -1.0 is out of range"),
        ("monitor", "confirm_samples", 0, "monitor.confirm_samples: 0 is out of range"),
        ("lift", "lead_s", -1.0, "lift.lead_s: -1.0 is out of range"),
        ("ecu", "rear_gain", -1.0, "ecu.rear_gain: -1.0 is out of range"),
        ("node", "tick_s", -1.0, "node.tick_s: -1.0 is out of range"),
    ],
)
def test_a_bad_value_in_any_part_of_an_ecu_file_names_the_file_first(
    tmp_path, part, name, value, says
):
    """The error of a file is one line that starts with the file's path, then the parameter:
    the controller gains (checked for every law as the file is read), the monitor, the lift
    guard, the estimator and the node's own part alike."""
    from motoabs_ros.ecu.ecu import load_ecu_config

    path = _ecu_file(tmp_path, lambda p: p[part].__setitem__(name, value))
    with pytest.raises(ConfigError) as err:
        load_ecu_config(path)
    assert str(err.value).startswith(f"{path}: {says}")


def test_the_controller_of_an_ecu_file_missing_or_unknown_is_named_with_the_file(tmp_path):
    from motoabs_ros.ecu.ecu import load_ecu_config

    path = _ecu_file(tmp_path, lambda p: p.pop("controller"))
    with pytest.raises(ConfigError) as err:
        load_ecu_config(path)
    assert str(err.value) == (
        f"{path}: controller: missing; add it (accepted: smc_pwm, p1r4, none)"
    )
    path = _ecu_file(tmp_path, lambda p: p.__setitem__("controller", "pid"))
    with pytest.raises(ConfigError) as err:
        load_ecu_config(path)
    assert str(err.value).startswith(f"{path}: controller: unknown value 'pid'; accepted: ")


def test_ecu_parameters_without_a_source_are_refused_without_a_prefix(ecu_cfg):
    """From a node's parameters (no file): the message starts with the parameter itself."""
    from motoabs_ros.ecu.ecu import ecu_config_from_params

    flat = dict(ecu_cfg.flat)
    flat["monitor.confirm_samples"] = 0
    with pytest.raises(ConfigError) as err:
        ecu_config_from_params(flat)
    assert str(err.value).startswith("monitor.confirm_samples: 0 is out of range")
    flat = dict(ecu_cfg.flat)
    del flat["controller"]
    with pytest.raises(ConfigError) as err:
        ecu_config_from_params(flat)
    assert str(err.value).startswith("controller: missing; add it")


def test_the_sub_step_must_divide_the_tick_and_may_equal_it():
    """tick_s / step_s a whole number >= 1: 10 ms in 1 ms or in one step is accepted, 3 ms or
    4 ms (3.33 and 2.5 steps) is refused in one line naming both."""
    from motoabs_ros.model.plant import IntegrationParams

    for step in (0.001, 0.01):
        IntegrationParams(tick_s=0.01, step_s=step, slip_speed_floor_mps=0.5).validate("plant.")
    for step in (0.003, 0.004):
        with pytest.raises(ConfigError) as err:
            IntegrationParams(tick_s=0.01, step_s=step, slip_speed_floor_mps=0.5).validate("p.")
        assert str(err.value) == f"p.step_s: {step} does not divide tick_s 0.01; pick a divisor"


def test_a_moment_of_the_plant_reads_back_as_set_and_none_as_not_yet(plant_cfg):
    """stop_time_s and tip_over_s live in the kernel's state array (NaN: not yet); set from
    Python they read back as given, None included."""
    plant = Plant(plant_cfg)
    assert plant.stop_time_s is None and plant.tip_over_s is None
    plant.stop_time_s = 1.25
    assert plant.stop_time_s == 1.25
    plant.stop_time_s = None
    assert plant.stop_time_s is None


def test_a_lever_that_eases_up_or_eases_while_pulsing_is_refused_with_the_fix():
    """Easing off to a hold above the peak, or easing off while pulsing: one line each, the
    rule and what to do."""
    up = LeverProgramme(8e6, 0.1, 0.5, 9e6, 0.1, 0.0, 0.0)
    with pytest.raises(ConfigError) as err:
        up.validate("lever.x.")
    assert str(err.value) == (
        "lever.x.hold_pa: 9000000.0 exceeds plateau_pa 8000000.0; easing off lowers the pressure"
    )
    both = LeverProgramme(8e6, 0.1, 0.5, 4e6, 0.1, 0.4, 0.1)
    with pytest.raises(ConfigError) as err:
        both.validate("lever.x.")
    assert str(err.value) == (
        "lever.x.ease_at_s: 0.5 with pulse_period_s 0.4; a pulsing rider lets go instead of "
        "easing off (set one of them to 0)"
    )


def test_the_kernel_wrapper_compiles_with_a_cache_when_on_and_leaves_the_function_when_off(
    monkeypatch,
):
    """jit.kernel: with the kernel off the function itself; on, numba's dispatcher of that very
    function, nopython and cached on disk (no compilation is triggered here)."""
    import numba

    from motoabs_ros.model import jit

    def twice(x: float) -> float:
        return 2.0 * x

    monkeypatch.setattr(jit, "ENABLED", False)
    assert jit.kernel(twice) is twice
    monkeypatch.setattr(jit, "ENABLED", True)
    compiled = jit.kernel(twice)
    assert isinstance(compiled, numba.core.registry.CPUDispatcher)
    assert compiled.py_func is twice and jit.python_of(compiled) is twice
    assert compiled.targetoptions.get("nopython") is True
    # cached on disk under a key over the whole package's source (not numba's own file stamp)
    assert isinstance(compiled._cache, numba.core.caching.FunctionCache)
    assert compiled._cache._impl.locator.get_source_stamp() == jit.source_stamp()


def test_a_slot_reads_and_writes_one_entry_of_its_owners_vector():
    from motoabs_ros.model import jit

    class Owner:
        speed = jit.Slot("x", 1)

        def __init__(self) -> None:
            self.x = [0.0, 3.5, 0.0]

    o = Owner()
    assert o.speed == 3.5
    o.speed = 7.0
    assert o.x == [0.0, 7.0, 0.0]


def test_loading_the_kernel_runs_one_tick_of_a_throwaway_plant(plant_cfg, monkeypatch):
    """load_kernel(config): one call of the sub-steps, with the plant of that config (numba then
    has the kernel compiled or loaded before any clock starts)."""
    calls = []
    real = plant_module.substeps

    def counted(*args):
        calls.append(args)
        return real(*args)

    monkeypatch.setattr(plant_module, "substeps", counted)
    plant_module.load_kernel(plant_cfg)
    assert len(calls) == 1


def _plant_file(tmp_path, change) -> str:
    return _changed_file(tmp_path, "plant.yaml", change)


@pytest.mark.parametrize(
    ("part", "name", "value", "says"),
    [
        ("bike", "mass_kg", -1.0, "bike.mass_kg: -1.0 is out of range"),
        ("tyre", "asphalt", {"mu_max": -1.0}, "tyre.asphalt.mu_max: -1.0 is out of range"),
        ("lever", "low", {"ramp_s": -1.0}, "lever.low.ramp_s: -1.0 is out of range"),
        ("scenario", "v0_kmh", -1.0, "scenario.v0_kmh: -1.0 is out of range"),
        ("run", "command_timeout_s", -1.0, "run.command_timeout_s: -1.0 is out of range"),
    ],
)
def test_a_bad_value_in_any_part_of_a_plant_file_names_the_file_first(
    tmp_path, part, name, value, says
):
    """As for the ECU's file: the path, then the parameter, whichever part it is in."""

    def change(p: dict) -> None:
        if isinstance(value, dict):
            p[part][name].update(value)
        else:
            p[part][name] = value

    path = _plant_file(tmp_path, change)
    with pytest.raises(ConfigError) as err:
        load_plant_config(path)
    assert str(err.value).startswith(f"{path}: {says}")


def test_plant_parameters_without_a_source_are_refused_without_a_prefix():
    """From a node's parameters (no file): the message starts with the parameter itself."""
    from motoabs_ros.config import load_param_file
    from motoabs_ros.model.plant import PLANT_FILE_LAYOUT, PLANT_NODE, plant_config_from_params

    flat = load_param_file(config_dir() / "plant.yaml", PLANT_NODE, PLANT_FILE_LAYOUT)
    flat["bike.mass_kg"] = -1.0
    with pytest.raises(ConfigError) as err:
        plant_config_from_params(flat)
    assert str(err.value).startswith("bike.mass_kg: -1.0 is out of range")


def test_an_empty_list_of_plant_files_reads_the_shipped_one():
    assert (
        load_plant_config([])
        == load_plant_config()
        == load_plant_config(config_dir() / "plant.yaml")
    )


def test_the_cg_may_lie_over_the_front_axle_but_not_beyond_it(tmp_path):
    """cg_to_rear_m up to the wheelbase (over the front axle: every newton on the front wheel)
    is a bike; beyond it the CG would lie ahead of the front wheel, refused in one line."""
    at = _plant_file(tmp_path, lambda p: p["bike"].__setitem__("cg_to_rear_m", 1.2))
    assert load_plant_config(at).params.bike.cg_to_rear_m == 1.2
    beyond = _plant_file(tmp_path, lambda p: p["bike"].__setitem__("cg_to_rear_m", 1.3))
    with pytest.raises(ConfigError) as err:
        load_plant_config(beyond)
    assert str(err.value) == (
        f"{beyond}: bike.cg_to_rear_m: 1.3 exceeds wheelbase_m 1.2; the CG must lie between "
        "the axles"
    )


def test_a_fresh_p1r4_starts_applying_and_releases_only_past_k1():
    """Before any reset (as the ECU makes it): the first tick applies unless the wheel already
    slows faster than k1; a released wheel whose deceleration then falls applies again (R4)."""
    from motoabs_ros.ecu.controllers import P1R4, P1R4Gains

    g = P1R4Gains(k1_mps2=20.0, release_duty=0.8, apply_duty=0.3)

    def tick(law: P1R4, accel: float) -> float:
        return law.command(ControlInputs(0.01, 0.1, 15.0, accel))

    law = P1R4(g)
    assert math.isnan(law.sliding)  # a threshold law has no sliding variable
    assert tick(law, -5.0) == 0.3  # apply
    assert tick(law, -25.0) == -0.8  # P1: past k1, release
    assert tick(law, -24.0) == -0.8  # rising: holds the release
    assert tick(law, -26.0) == -0.8  # past k1 again
    assert tick(law, -15.0) == -0.8  # below k1, rising: still released
    assert tick(law, -16.0) == 0.3  # R4: falling, apply
    assert tick(P1R4(g), -25.0) == -0.8  # fresh, already past k1


def test_the_passive_law_has_no_sliding_variable_and_never_drives_the_motor():
    law = Off(OffGains())
    assert math.isnan(law.sliding)
    assert law.command(ControlInputs(0.01, 0.5, 15.0, -30.0)) == 0.0


def test_a_config_with_another_step_changes_the_step_only(plant_cfg):
    half = plant_cfg.with_step(0.0005)
    assert half.params.integration.step_s == 0.0005
    assert half.params.integration.tick_s == plant_cfg.params.integration.tick_s
    assert (
        dataclasses.replace(half.params, integration=plant_cfg.params.integration)
        == plant_cfg.params
    )
    assert (half.surfaces, half.levers, half.scenario) == (
        plant_cfg.surfaces,
        plant_cfg.levers,
        plant_cfg.scenario,
    )


def test_without_the_pitch_model_a_lift_off_ends_only_once_the_rear_carries_two_percent(
    plant_cfg,
):
    """The no-pitch body's hysteresis, sub-step by sub-step: eq. 4 unloading the rear is one
    lift-off event; a rear load of 10 N (under 2 % of the weight, 31.4 N) does not end it, nor a
    repeated unloading; 40 N does (one touch-down), and the lifted time counts the sub-steps the
    rear carried nothing."""
    from motoabs_ros.model import bike as bike_module
    from motoabs_ros.model import jit

    p = dataclasses.replace(plant_cfg.params.bike, pitch_dof=False)
    b = bike_module.packed(p)
    weight = p.mass_kg * 9.81
    assert 10.0 < plant_module.TOUCH_DOWN_SHARE * weight < 40.0
    x = jit.state(plant_module.N_EVENTS + 1)
    ev = jit.state(2 * plant_module.EVENT_ROOM)
    body = jit.python_of(plant_module.body)
    h = 0.001
    steps = [
        bike_module.Loads(weight, 0.0, 12.0, True),  # unloads: lift-off
        bike_module.Loads(weight, 0.0, 12.0, True),  # still up
        bike_module.Loads(weight - 10.0, 10.0, 11.9, False),  # 10 N: still up
        bike_module.Loads(weight, 0.0, 12.0, True),  # up again: no second lift-off
        bike_module.Loads(weight - 40.0, 40.0, 11.5, False),  # 40 N: down
    ]
    for k, ld in enumerate(steps):
        body(x, b, 15.0, 1.2, h, k * h, ld, 0.0, ev)
    n = int(x[plant_module.N_EVENTS])
    events = [(ev[2 * i], ev[2 * i + 1]) for i in range(n)]
    assert events == [(plant_module.EV_LIFT_OFF, 0.0), (plant_module.EV_TOUCH_DOWN, 4 * h)]
    assert x[plant_module.LIFTED] == 0.0
    assert x[plant_module.LIFTED_S] == pytest.approx(3 * h)


def test_the_pitched_body_stamps_lift_off_and_tip_over_at_the_end_of_their_sub_step(plant_cfg):
    """The pitched body, one sub-step at a time (from t = 1 s, h = 1 ms): a pitch rising through
    the lift-off height is reported lifted with the event at the sub-step's end, 1.001 s; a pitch
    rising through the tip-over angle with a finite pitch acceleration (the slow tip-over, no
    divergence) ends the stop there, clamped at the angle, with its event at the same end."""
    from motoabs_ros.model import bike as bike_module
    from motoabs_ros.model import jit

    p = plant_cfg.params.bike
    b = bike_module.packed(p)
    body = jit.python_of(plant_module.body)
    ld = bike_module.Loads(p.mass_kg * 9.81, 0.0, 12.0, True)
    lift_rad, h, t0 = 0.01, 0.001, 1.0

    def events(ev, x):
        n = int(x[plant_module.N_EVENTS])
        return [(ev[2 * i], ev[2 * i + 1]) for i in range(n)]

    x = jit.state(plant_module.N_EVENTS + 1)
    ev = jit.state(2 * plant_module.EVENT_ROOM)
    x[plant_module.PITCH], x[plant_module.PITCH_RATE] = lift_rad - 0.0005, 1.0
    body(x, b, 15.0, 1.2, h, t0, ld, lift_rad, ev)
    assert x[plant_module.PITCH] > lift_rad and x[plant_module.LIFTED] == 1.0
    assert events(ev, x) == [(plant_module.EV_LIFT_OFF, pytest.approx(t0 + h))]
    assert x[plant_module.OUTCOME] == 0.0

    tip = p.tip_over_rad
    x = jit.state(plant_module.N_EVENTS + 1)
    ev = jit.state(2 * plant_module.EVENT_ROOM)
    x[plant_module.PITCH], x[plant_module.PITCH_RATE] = tip - 0.0005, 1.0
    x[plant_module.LIFTED] = 1.0
    _, acc = bike_module.pitched(p, 15.0, 1.2, tip - 0.0005, 1.0)
    assert math.isfinite(acc)  # no divergence: the pitch alone passes the angle
    body(x, b, 15.0, 1.2, h, t0, ld, lift_rad, ev)
    assert x[plant_module.OUTCOME] == plant_module._TIPPED
    assert x[plant_module.TIP_T] == pytest.approx(t0 + h)
    assert x[plant_module.PITCH] == tip and x[plant_module.PITCH_MAX] == tip
    assert events(ev, x) == [(plant_module.EV_TIP_OVER, pytest.approx(t0 + h))]


def test_a_sample_repeating_the_last_stamp_leaves_the_wheel_acceleration_as_it_was(ecu_cfg):
    """A sample with no time since the one before (a repeated stamp) is answered without asking
    the law and without a wheel-acceleration update (no division by a zero period): the law's
    next input is the one it gets when the repeat never came."""
    r = ecu_cfg.params.wheel_radius_m
    samples = [
        SensorSample(
            0.01 * k, (10.7 - 0.3 * k) / r, (10.7 - 0.05 * k) / r, -5.0 - 0.01 * k, 5e6, 4e6
        )
        for k in range(4)
    ]
    plain, repeated = _Recording(), _Recording()
    a, b = _ecu_with(ecu_cfg, plain), _ecu_with(ecu_cfg, repeated)
    for s in samples:
        a.step(s)
    for s in [*samples[:2], samples[1], *samples[2:]]:
        out = b.step(s)
        assert math.isfinite(out.command) and math.isfinite(out.slip_est)
    assert len(repeated.seen) == len(plain.seen) == 3  # the repeat asked nothing of the law
    assert [x.wheel_accel_mps2 for x in repeated.seen] == [x.wheel_accel_mps2 for x in plain.seen]


def test_the_slip_the_ecu_reports_is_the_estimate_s_down_to_a_crawl_and_zero_at_rest(ecu_cfg):
    """Slip = (speed - wheel) / speed wherever the estimate exceeds 0.1 m/s: a locked front at
    0.5 m/s (below the ABS speed) is slip 1; a bike at rest has slip 0, not 1."""
    r = ecu_cfg.params.wheel_radius_m
    crawl = ecu_cfg.make("off")
    outs = [crawl.step(SensorSample(0.01 * k, 0.0, 0.5 / r, -0.5, 1e5, 1e5)) for k in range(3)]
    assert all(o.speed_est_mps < 5.0 / 3.6 for o in outs)
    assert [o.slip_est for o in outs] == [1.0, 1.0, 1.0]
    rest = ecu_cfg.make("off")
    outs = [rest.step(SensorSample(0.01 * k, 0.0, 0.0, 0.0, 1e5, 1e5)) for k in range(3)]
    assert [o.speed_est_mps for o in outs] == [0.0, 0.0, 0.0]
    assert [o.slip_est for o in outs] == [0.0, 0.0, 0.0]


def test_a_wheel_acceleration_filter_of_zero_hands_the_law_the_raw_difference(ecu_cfg):
    """accel_filter_s = 0 means no filter: the law reads R * d(omega) / dt of each period."""
    params = dataclasses.replace(ecu_cfg.params, accel_filter_s=0.0)
    law = _Recording()
    ecu = _ecu_with(ecu_cfg, law, params)
    r = params.wheel_radius_m
    fronts_mps = [10.7, 10.6, 10.4, 10.1]
    for k, v in enumerate(fronts_mps):
        ecu.step(SensorSample(0.01 * k, v / r, 10.7 / r, -5.0 - 0.01 * k, 5e6, 4e6))
    assert [x.wheel_accel_mps2 for x in law.seen] == pytest.approx([-10.0, -20.0, -30.0])


def _release_with_gaps(ecu_cfg, gone: set[int], missing: str = "both") -> Monitor:
    """The release of test_a_commanded_release_must_take_the_pressure_off with a caliper still at
    5 MPa (a live transmitter: its last bits change), screened first as the ECU does, the
    ``missing`` pressure reading(s) (master, caliper, both) missing at the ticks ``gone``."""
    p = ecu_cfg.monitor
    r = ecu_cfg.params.wheel_radius_m
    mon = Monitor(p)
    held = 5e6
    for k in range(40):
        pm = None if k in gone and missing in ("master", "both") else 8e6
        pc = None if k in gone and missing in ("caliper", "both") else 5e6 + k % 2
        held = held if pc is None else pc
        s = mon.screen(SensorSample(0.01 * k, 80.0, 80.0, -5.0 - 0.001 * k, pm, pc))
        assert (s.master_pressure_pa, s.caliper_pressure_pa) == (8e6, held)  # held when missing
        mon.cross_check(s, 20.0, 0.0, r, 5.0 / 3.6, -1.0 if k else 0.0, 0.01)
    return mon


@pytest.mark.parametrize("missing", ["both", "master", "caliper"])
def test_pressures_held_for_readings_that_did_not_come_are_no_evidence_either_way(
    ecu_cfg, missing
):
    """The cam model opens a whole travel at tick 14 and the caliper stays at 5 MPa: read every
    tick, MODULATOR_NO_RESPONSE is detected at 14 and confirmed at 16 (three in a row). With a
    pressure reading (either, or both) missing at 14, 17 and 19 (realtime ticks answered without
    their messages) the held pressures are judged neither way: the verdicts fall at 15, 16 and 18,
    the streak holding over 17, and confirm at 18; a missing single tick never confirms a
    timeout (two in a row do)."""
    p = ecu_cfg.monitor
    ticks = math.ceil(p.modulator_travel_rad / (p.cam_speed_radps * 0.01))
    assert ticks == 14 and p.modulator_samples == 3 and p.confirm_samples == 2
    read = _release_with_gaps(ecu_cfg, set()).memory["MODULATOR_NO_RESPONSE"]
    assert (read.detected_s, read.confirmed_s) == (pytest.approx(0.14), pytest.approx(0.16))
    gaps = _release_with_gaps(ecu_cfg, {14, 17, 19}, missing)  # either reading held is enough
    rec = gaps.memory["MODULATOR_NO_RESPONSE"]
    # judged at 15, 16, 18 only (the open window counts judged samples), the streak held over 17
    assert (rec.detected_s, rec.confirmed_s, rec.count) == (
        pytest.approx(0.15),
        pytest.approx(0.18),
        3,
    )
    for name in ("master", "caliper"):
        timeout = gaps.memory.get(f"{name.upper()}_PRESSURE_TIMEOUT")
        assert (timeout is not None) is (missing in (name, "both"))
        assert timeout is None or timeout.confirmed_s is None


@pytest.mark.parametrize(("over", "code"), [(1.05, "REAR_WHEEL_LOW"), (1.5, "FRONT_WHEEL_HIGH")])
def test_a_rear_below_the_estimate_is_blamed_while_the_front_agrees_within_5_percent_and_a_margin(
    ecu_cfg, over, code
):
    """The rear 10 % below the estimate and the front faster than it: the rear is blamed
    (REAR_WHEEL_LOW) while the front is within 5 % of the estimate plus the wheel margin (here
    half the margin above 5 %); a front 50 % above the estimate is the wrong one itself."""
    p = ecu_cfg.monitor
    est = 20.0 / ecu_cfg.params.wheel_radius_m
    front = est * over + (0.5 * p.wheel_margin_radps if over == 1.05 else 0.0)
    rear = est * 0.9
    assert front > rear * (1.0 + p.mismatch_ratio) + p.wheel_margin_radps  # a mismatch
    mon = Monitor(p)
    for k in range(p.mismatch_samples):
        _wheels(mon, ecu_cfg, k, front, rear, -2.0 + 0.001 * k)
    other = {"REAR_WHEEL_LOW", "FRONT_WHEEL_HIGH"} - {code}
    assert mon.memory[code].confirmed_s is not None and not other & mon.memory.keys()


def test_a_grounded_rear_as_slow_as_the_front_and_both_below_the_estimate_say_it_runs_high(
    ecu_cfg,
):
    """Braking gently, both wheels read exactly the same, 10 % (2 m/s, past the 1 m/s margin)
    below the estimate: the estimate runs high (SPEED_ESTIMATE_HIGH, on the accelerometer),
    also when the front is not slower than the rear but equal to it."""
    p = ecu_cfg.monitor
    wheel = 0.9 * 20.0 / ecu_cfg.params.wheel_radius_m
    mon = Monitor(p)
    for k in range(p.reference_samples):
        _wheels(mon, ecu_cfg, k, wheel, wheel, -2.0 + 0.001 * k)
    rec = mon.memory["SPEED_ESTIMATE_HIGH"]
    assert rec.signal == "accel" and rec.confirmed_s == pytest.approx(
        0.01 * (p.reference_samples - 1)
    )


def test_the_rear_is_judged_grounded_only_more_than_lift_hold_after_the_last_hard_braking(ecu_cfg):
    """A hard deceleration at 0.4 s, then gentle samples with the rear wheel 2 m/s faster than
    the estimate (a grounded rear would be REAR_WHEEL_HIGH): at exactly 0.4 + lift_hold_s (1.0 s)
    the rear may still be up and is not judged; the sample after it is."""
    p = ecu_cfg.monitor
    assert p.lift_hold_s == 0.6 and 0.01 * 100 - 0.01 * 40 == p.lift_hold_s  # exact in floats
    est = 20.0 / ecu_cfg.params.wheel_radius_m
    rear = est + 2.0 / ecu_cfg.params.wheel_radius_m
    mon = Monitor(p)
    _wheels(mon, ecu_cfg, 40, rear, rear, -(p.lift_decel_mps2 + 1.0))
    _wheels(mon, ecu_cfg, 100, rear, rear, -2.0)
    assert "REAR_WHEEL_HIGH" not in mon.memory
    _wheels(mon, ecu_cfg, 101, rear, rear, -2.001)
    assert mon.memory["REAR_WHEEL_HIGH"].detected_s == pytest.approx(1.01)


def test_an_estimate_of_zero_is_no_estimate_the_front_wheel_could_be_above(ecu_cfg):
    """The estimator gives 0 before its first wheel reading: a front wheel at 10 m/s then is no
    SPEED_ESTIMATE_LOW; against an estimate of 1 m/s it is."""
    p = ecu_cfg.monitor
    front = 10.0 / ecu_cfg.params.wheel_radius_m
    for speed, found in ((0.0, False), (1.0, True)):
        mon = Monitor(p)
        _wheels(mon, ecu_cfg, 0, front, None, -2.0, speed=speed)
        assert ("SPEED_ESTIMATE_LOW" in mon.memory) is found


@pytest.mark.parametrize(("rise_radps", "found"), [(0.45, True), (0.55, False)])
def test_a_released_wheel_with_the_accelerometer_reading_a_gain_must_still_rise_by_the_minimum(
    ecu_cfg, rise_radps, found
):
    """A released front wheel (caliper 0.1 MPa, slip 0.2) while the accelerometer reads +0.5
    m/s^2 (a gain, not a deceleration): it must spin up by the minimum rise alone (0.5 rad/s a
    sample); no deceleration lowers that bound. 0.45 is too little, 0.55 enough."""
    p = ecu_cfg.monitor
    assert p.recovery_rise_min_radps == 0.5 and p.recovery_pressure_pa > 1e5
    est = 20.0 / ecu_cfg.params.wheel_radius_m
    front = 0.8 * est
    mon = Monitor(p)
    for k in range(2):
        _wheels(mon, ecu_cfg, k, front + k * rise_radps, est, 0.5, pc=1e5, slip=0.2)
    assert ("FRONT_WHEEL_NO_RECOVERY" in mon.memory) is found


def test_a_deceleration_that_falls_after_a_wheel_that_did_not_move_needs_the_whole_spin_up_at_once(
    ecu_cfg,
):
    """The deceleration falls by 6 m/s^2 in one sample after a tick in which the front wheel did
    not change at all (its rise 0): the spin-up over the two ticks is this tick's alone, 2.5
    rad/s, short of accel_spinup (3): ACCEL_IMPLAUSIBLE."""
    p = ecu_cfg.monitor
    assert 2.5 < p.accel_spinup_radps < 3.5
    mon = Monitor(p)
    for k, (front, accel) in enumerate(((80.0, -8.0), (80.0, -8.001), (82.5, -2.0), (85.0, -2.0))):
        _wheels(mon, ecu_cfg, k, front, front, accel)
    rec = mon.memory["ACCEL_IMPLAUSIBLE"]
    assert rec.signal == "accel" and rec.detected_s == pytest.approx(0.02)
    # (the next sample falls no more: the check does not fail again, nothing confirmed)
    assert rec.confirmed_s is None


@pytest.mark.parametrize(("rise_radps", "found"), [(1.9, True), (2.2, False)])
def test_the_rise_a_released_wheel_owes_is_capped_at_the_recovery_rise(ecu_cfg, rise_radps, found):
    """Released (caliper 0.1 MPa, slip 0.2) at 10 m/s^2 of deceleration: 0.5 + 0.2 x 10 = 2.5
    rad/s, capped at recovery_rise (2.0): a rise of 2.2 is enough, 1.9 is not."""
    p = ecu_cfg.monitor
    assert p.recovery_rise_radps == 2.0
    assert p.recovery_rise_min_radps + 10.0 * p.recovery_rise_per_decel_radps > 2.2
    est = 20.0 / ecu_cfg.params.wheel_radius_m
    front = 0.8 * est
    mon = Monitor(p)
    for k in range(2):
        _wheels(mon, ecu_cfg, k, front + k * rise_radps, est, -10.0 - 0.001 * k, pc=1e5, slip=0.2)
    assert ("FRONT_WHEEL_NO_RECOVERY" in mon.memory) is found


def test_an_implausible_deceleration_confirmed_is_the_accelerometer_s_fault(ecu_cfg):
    """Two samples in a row whose deceleration falls by 6 m/s^2 with a front wheel that barely
    moves: ACCEL_IMPLAUSIBLE confirmed on the accelerometer, which is then no longer used."""
    p = ecu_cfg.monitor
    assert p.confirm_samples == 2
    mon = Monitor(p)
    readings = ((80.0, -14.0), (80.0, -14.001), (80.5, -8.0), (81.0, -2.0))
    for k, (front, accel) in enumerate(readings):
        _wheels(mon, ecu_cfg, k, front, front, accel)
    rec = mon.memory["ACCEL_IMPLAUSIBLE"]
    assert rec.signal == "accel" and rec.confirmed_s == pytest.approx(0.03)
    assert "accel" in mon.bad_signals and mon.failsafe


def test_a_sample_with_no_time_since_the_last_takes_no_part_in_the_accelerometer_s_bias(ecu_cfg):
    """The rear wheel's pull on the estimate is a rate only over time: a sample whose period is
    zero (a repeated stamp) restarts the settle count instead of dividing by it."""
    p = ecu_cfg.monitor
    r = ecu_cfg.params.wheel_radius_m
    wheel = 20.0 / r
    mon = Monitor(p)
    for k in range(p.accel_bias_settle_samples + 3):
        s = SensorSample(0.01 * k, wheel, wheel, -2.0 + 0.001 * k, 5e6, 5e6)
        mon.cross_check(s, 20.0, 0.0, r, 5.0 / 3.6, 0.0, 0.01, 0.0)
    assert mon._taken > p.accel_bias_settle_samples
    again = SensorSample(0.01 * (k + 1), wheel, wheel, -2.0 + 0.001 * (k + 1), 5e6, 5e6)
    mon.cross_check(again, 20.0, 0.0, r, 5.0 / 3.6, 0.0, 0.0, 0.01)
    assert mon._taken == 0 and not mon.memory


@pytest.mark.parametrize("periods", [1.5, 2.5])
def test_a_long_period_moves_the_accelerometer_s_bias_at_most_to_what_it_measured(
    ecu_cfg, periods
):
    """The bias is a low-pass of the rear wheel's pull (correction / period) with weight
    period / window, at most 1: after a period longer than the window it is what that period
    measured, 0.8 of the limit here, not past it (no ACCEL_BIAS)."""
    p = ecu_cfg.monitor
    r = ecu_cfg.params.wheel_radius_m
    wheel = 20.0 / r
    mon = Monitor(p)
    t = 0.0
    for _ in range(p.accel_bias_settle_samples + 1):
        t += 0.01
        mon.cross_check(
            SensorSample(t, wheel, wheel, -2.0 + t, 5e6, 5e6), 20.0, 0.0, r, 1.4, 0.0, 0.01, 0.0
        )
    dt = periods * p.accel_bias_window_s
    t += dt
    pull = -0.8 * p.accel_bias_max_mps2 * dt  # the estimate pulled down: the accelerometer high
    mon.cross_check(
        SensorSample(t, wheel, wheel, -2.0 + t, 5e6, 5e6), 20.0, 0.0, r, 1.4, 0.0, dt, pull
    )
    assert mon._bias == pytest.approx(0.8 * p.accel_bias_max_mps2)
    assert "ACCEL_BIAS" not in mon.memory


def test_a_compiled_state_vector_reads_back_as_python_floats():
    """The kernel's state is a numpy array when compiled: its entries read back as Python floats
    (what the nodes put in messages and the summaries in JSON), not numpy scalars; an
    interpreted state (a list) as they are."""
    import numpy as np

    from motoabs_ros.model.jit import values

    got = values(np.array([1.5, -2.0, 0.0]))
    assert got == [1.5, -2.0, 0.0] and [type(v) for v in got] == [float] * 3
    assert values([0.25, 3.0]) == [0.25, 3.0]
