"""Faults: injection in the plant, the driver's watchdog, the ECU's monitor, lamp and fail-safe
(in-process)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from motoabs_ros.ecu.monitor import IMPLICATED
from motoabs_ros.errors import ConfigError
from motoabs_ros.model.faults import (
    FULL_SCALE,
    MODULATOR_KINDS,
    SENSOR_KINDS,
    SENSORS,
    FaultInjector,
    FaultSpec,
    parse_fault,
    parse_schedule,
)
from motoabs_ros.model.plant import Plant
from motoabs_ros.signals import SensorSample
from motoabs_ros.sim.closedloop import Run, run_stop
from motoabs_ros.sim.faultcampaign import (
    FAST_KINDS,
    FAST_LATENCY_S,
    STOPS,
    abs_lever,
    ecu_dies,
    false_alarms,
    format_campaign,
    healthy_stops,
    no_worse_than_no_abs,
    run_campaign,
)
from motoabs_ros.sim.metrics import summarise


def test_a_fault_is_parsed_from_its_written_form():
    assert parse_fault("front_wheel:zero@0.3") == FaultSpec("front_wheel", "zero", 0.3)
    assert parse_fault("accel:offset:-2.5@1") == FaultSpec("accel", "offset", 1.0, -2.5)
    assert parse_fault("modulator:motor_open@0") == FaultSpec("modulator", "motor_open", 0.0)
    spec = parse_fault("caliper_pressure:noise:5e5@0.25")
    assert parse_fault(spec.label()) == spec  # the label reads back as the same fault
    assert parse_schedule("") == ()
    assert [s.target for s in parse_schedule("rear_wheel:nan@1;accel:stuck@2")] == [
        "rear_wheel",
        "accel",
    ]


@pytest.mark.parametrize(
    "text,words",
    [
        (
            "wheel:zero@0.3",
            "unknown target 'wheel'; accepted: front_wheel, rear_wheel, accel, master_pressure, "
            "caliper_pressure, modulator",
        ),
        (
            "accel:wobble@0.3",
            "unknown kind 'wobble' for accel; accepted: dropout, stuck, zero, offset",
        ),
        ("modulator:zero@0.3", "accepted: motor_open, motor_stuck"),
        ("accel:zero", "malformed; write TARGET:KIND[:ARG]@T_S"),
        ("accel:zero@soon", "time 'soon' is not a number"),
        ("accel:zero@-1", "must be a finite number of seconds >= 0"),
        ("accel:offset@0.3", "offset needs a number"),
        ("accel:offset:big@0.3", "argument 'big' is not a number"),
        ("accel:noise:-1@0.3", "must be a finite number >= 0"),
        ("accel:zero:3@0.3", "zero takes no argument"),
    ],
)
def test_a_bad_fault_is_one_line_naming_what_is_accepted(text, words):
    with pytest.raises(ConfigError) as exc:
        parse_fault(text)
    assert words in str(exc.value) and "\n" not in str(exc.value)


def test_a_gain_or_offset_that_is_not_finite_is_refused_without_the_noise_bound():
    """Only noise must also be >= 0: an infinite gain or offset is told it must be finite."""
    for text in ("accel:gain:inf@0.3", "accel:offset:nan@0.3"):
        with pytest.raises(ConfigError) as exc:
            parse_fault(text)
        arg = text.split(":")[2].split("@")[0]
        kind = text.split(":")[1]
        assert str(exc.value) == (
            f"fault {text!r}: {kind} argument {arg!r} must be a finite number"
        )


def test_a_stuck_motor_holds_the_last_command_before_the_fault():
    """motor_stuck at 0.1 s: the drive it had on the tick before (0.7) stays, whatever is asked
    from the fault on; before the fault each command passes as it is."""
    inj = FaultInjector(parse_schedule("modulator:motor_stuck@0.1"), 1, 1.5e7)
    assert [inj.apply_command(t, c) for t, c in ((0.08, 0.2), (0.09, 0.7))] == [0.2, 0.7]
    assert [inj.apply_command(t, c) for t, c in ((0.1, -0.3), (0.11, -1.0))] == [0.7, 0.7]


def test_a_motor_stuck_from_the_first_tick_holds_the_first_command_it_is_given():
    """motor_stuck at 0 s: no command came before the fault, so the first one asked is the
    drive that stays (a number, never nothing)."""
    inj = FaultInjector(parse_schedule("modulator:motor_stuck@0"), 1, 1.5e7)
    assert [inj.apply_command(t, c) for t, c in ((0.0, 0.4), (0.01, -1.0), (0.02, 1.0))] == [
        0.4,
        0.4,
        0.4,
    ]


def test_a_fault_outside_the_run_or_twice_on_one_sensor_is_refused():
    with pytest.raises(ConfigError, match="outside the run"):
        parse_schedule("accel:zero@31", max_duration_s=30.0)
    with pytest.raises(ConfigError, match="already has a fault"):
        parse_schedule("accel:zero@1;accel:nan@2", max_duration_s=30.0)


def _sample(t: float, value: float = 50.0) -> SensorSample:
    return SensorSample(t, value, value + 1.0, -value / 10.0, 6.0e6, 5.0e6)


@pytest.mark.parametrize("kind", SENSOR_KINDS)
@pytest.mark.parametrize("sensor", SENSORS)
def test_each_sensor_kind_does_what_it_says_from_its_time_on(sensor, kind):
    from motoabs_ros.model.faults import SENSOR_FIELDS

    arg = {"offset": 3.0, "gain": 0.5, "noise": 2.0}.get(kind)
    inj = FaultInjector([FaultSpec(sensor, kind, 0.2, arg)], seed=4, pressure_range_pa=1.0e7)
    field = SENSOR_FIELDS[sensor]
    out = [inj.apply_sample(_sample(0.1 * k, 50.0 + k)) for k in range(12)]
    truth = [getattr(_sample(0.1 * k, 50.0 + k), field) for k in range(12)]
    got = [getattr(s, field) for s in out]
    assert got[:2] == truth[:2]  # untouched before 0.2 s
    for other in set(SENSOR_FIELDS.values()) - {field}:  # and the other sensors never
        assert [getattr(s, other) for s in out] == [
            getattr(_sample(0.1 * k, 50.0 + k), other) for k in range(12)
        ]
    after, true_after = got[2:], truth[2:]
    full = {"master_pressure": 1.0e7, "caliper_pressure": 1.0e7}.get(
        sensor, FULL_SCALE.get(sensor)
    )
    if kind == "dropout":
        assert all(v is None for v in after)
    elif kind == "stuck":
        assert after == [true_after[0]] * len(after)
    elif kind == "zero":
        assert after == [0.0] * len(after)
    elif kind == "offset":
        assert after == pytest.approx([v + 3.0 for v in true_after])
    elif kind == "gain":
        assert after == pytest.approx([v * 0.5 for v in true_after])
    elif kind == "noise":
        err = np.array(after) - np.array(true_after)
        assert np.all(err != 0.0) and np.std(err) == pytest.approx(2.0, rel=0.8)
    elif kind == "spike":
        assert (
            after[0] == pytest.approx(true_after[0] + 0.5 * full) and after[1:] == true_after[1:]
        )
    elif kind == "nan":
        assert all(math.isnan(v) for v in after)
    else:
        assert after == [1.5 * full] * len(after)
    assert inj.injected_s == {FaultSpec(sensor, kind, 0.2, arg).label(): pytest.approx(0.2)}


@pytest.mark.parametrize("kind", MODULATOR_KINDS)
def test_the_motor_faults(kind):
    inj = FaultInjector([FaultSpec("modulator", kind, 0.2)], seed=1, pressure_range_pa=1.0e7)
    commands = [0.3, -0.7, 1.0, -1.0, 0.5]
    got = [inj.apply_command(0.1 * k, u) for k, u in enumerate(commands)]
    assert got[:2] == [0.3, -0.7]
    assert got[2:] == (
        [0.0] * 3 if kind == "motor_open" else [-0.7] * 3
    )  # stuck keeps the duty it had


@pytest.mark.parametrize("sensor", SENSORS)
def test_a_noise_fault_repeats_with_its_seed_and_differs_with_another(sensor):
    """The fault's noise comes from its own stream seeded by the run's seed: the same seed gives
    the same corrupted readings to the bit (a run repeats), another seed other ones."""
    from motoabs_ros.model.faults import SENSOR_FIELDS

    def readings(seed: int) -> list[float]:
        inj = FaultInjector([FaultSpec(sensor, "noise", 0.0, 2.0)], seed, pressure_range_pa=1e7)
        return [
            getattr(inj.apply_sample(_sample(0.1 * k)), SENSOR_FIELDS[sensor]) for k in range(8)
        ]

    first = readings(7)
    assert readings(7) == first
    assert all(a != b for a, b in zip(readings(8), first))


def test_the_drivers_watchdog_holds_two_ticks_then_turns_the_cam_home_and_switches_the_motor_off(
    plant_cfg,
):
    plant = Plant(plant_cfg)
    d = plant_cfg.params.driver
    home_ticks = round(d.watchdog_home_s / plant.tick_s)
    applied = [plant.drive(-0.9)]
    applied += [plant.drive(None) for _ in range(d.watchdog_ticks + home_ticks + 5)]
    # the stale decompress command is held for watchdog_ticks, never longer
    assert applied[: 1 + d.watchdog_ticks] == [-0.9] * (1 + d.watchdog_ticks)
    assert applied[1 + d.watchdog_ticks : 1 + d.watchdog_ticks + home_ticks] == [1.0] * home_ticks
    assert applied[1 + d.watchdog_ticks + home_ticks :] == [0.0] * 5
    assert plant.watchdog_trips == 1 and [e.name for e in plant.events] == ["watchdog_trip"]
    assert plant.drive(0.4) == 0.4 and plant.stale_ticks == 0  # a fresh command is obeyed at once
    for _ in range(d.watchdog_ticks + 1):
        plant.drive(None)
    assert plant.watchdog_trips == 2  # a second outage is a second trip


def test_the_watchdog_trip_is_stamped_at_the_tick_it_trips(plant_cfg):
    """Commands for five ticks, then none: the command is held for watchdog_ticks (2) ticks and
    the watchdog trips on the third tick without one, at 0.07 s (its start), the one event."""
    plant = Plant(plant_cfg.with_scenario(noise=False, faults=""))
    d = plant_cfg.params.driver
    assert d.watchdog_ticks == 2
    for _ in range(5):
        plant.advance(-0.5)
    for _ in range(d.watchdog_ticks + 2):
        plant.advance(None)
    trips = [e for e in plant.events if e.name == "watchdog_trip"]
    assert [e.stamp_s for e in trips] == [pytest.approx(plant.tick_s * (5 + d.watchdog_ticks))]


def test_with_no_command_from_the_start_the_motor_is_off_until_the_watchdog_trips(plant_cfg):
    """An ECU that never speaks: the plant starts with the motor off and no stale ticks, so the
    first watchdog_ticks (2) ticks hold that (drive 0), and the third trips the watchdog (at
    0.02 s, its start) and turns the cam home."""
    plant = Plant(plant_cfg.with_scenario(noise=False, faults=""))
    d = plant_cfg.params.driver
    assert d.watchdog_ticks == 2 and plant.stale_ticks == 0
    held = []
    for _ in range(d.watchdog_ticks + 2):
        plant.advance(None)
        held.append(plant.last_command)
    assert held == [0.0] * d.watchdog_ticks + [1.0, 1.0]
    assert plant.watchdog_trips == 1
    assert [(e.name, e.stamp_s) for e in plant.events] == [
        ("watchdog_trip", pytest.approx(d.watchdog_ticks * plant.tick_s))
    ]


def test_the_watchdog_restores_conventional_braking_after_the_ecu_falls_silent(plant_cfg, ecu_cfg):
    """The ECU answers until 0.3 s, then never again: the driver's watchdog must not leave the
    caliper released; the stop is then no worse than the no-ABS stop from the same start (within
    3 % of its distance, or the same tip-over where the lever alone pitches the bike over)."""
    run = Run()
    plant, ecu = Plant(plant_cfg), ecu_cfg.make()
    while not plant.ended:
        out = ecu.step(plant.sample())
        run.truths.append(plant.truth())
        plant.advance(out.command if plant.time_s < 0.3 else None)
    run.distance_m, run.stop_time_s = plant.distance_m, plant.stop_time_s
    run.outcome, run.tip_over_s = plant.outcome, plant.tip_over_s
    no_abs = summarise(run_stop(plant_cfg, ecu_cfg.make("off")))
    assert plant.watchdog_trips == 1
    assert no_worse_than_no_abs(summarise(run), no_abs)
    assert plant.modulator.cam_rad == 0.0  # home: the spool connects lever and caliper


@pytest.mark.parametrize("surface", ["asphalt", "slippery"])
def test_an_ecu_that_dies_mid_release_leaves_the_no_abs_stop(plant_cfg, ecu_cfg, surface):
    """The driver's watchdog turns the cam home: the caliper is back on the lever and the stop is
    no worse than the no-ABS one: on the slippery floor within 3 % of it (measured 12.85 vs 13.08
    m); on asphalt the ABS row's squeeze without ABS pitches the bike over the front wheel, and
    so does the stop the dead ECU leaves to the lever."""
    d = ecu_dies(plant_cfg, ecu_cfg, surface, motor_dies_too=False)
    plant, no_abs = d.plant, d.no_abs
    assert d.cam_at_death_rad > 0.3  # it died with the cam well away from home
    assert plant.watchdog_trips == 1 and plant.modulator.cam_rad == 0.0
    if surface == "slippery":
        assert plant.outcome == no_abs.outcome == "stopped"
        assert plant.distance_m <= no_abs.distance_m * 1.03
    else:
        assert plant.outcome == no_abs.outcome == "tipped over"


@pytest.mark.parametrize("surface", ["asphalt", "slippery"])
def test_with_the_motor_dead_too_the_check_valve_alone_brings_the_caliper_back(
    plant_cfg, ecu_cfg, surface
):
    """The cam cannot go home: the check valve's orifice refills the caliper from the lever
    (measured 2.9 MPa/s asphalt, 1.2 MPa/s slippery, from 50 ms after to 0.45 s). On the
    slippery floor the stop still ends within the no-ABS distance (measured 12.17 vs 13.08 m).
    On asphalt the refilled caliper holds the tyre near its peak with no ECU to guard the rear
    wheel: the bike goes over the front wheel (README 'Watchdogs on both sides'), as the no-ABS
    rider with the same squeeze does."""
    d = ecu_dies(plant_cfg, ecu_cfg, surface, motor_dies_too=True)
    plant, no_abs = d.plant, d.no_abs
    assert plant.modulator.cam_rad == pytest.approx(d.cam_at_death_rad, abs=0.1)
    assert d.cam_at_death_rad > 0.3
    rise_pa_per_s = d.refill_pa_per_s(d.died_s + 0.05, 0.45)
    assert 0.8e6 < rise_pa_per_s < 6e6, rise_pa_per_s
    if surface == "slippery":
        assert plant.outcome == no_abs.outcome == "stopped"
        assert plant.distance_m <= no_abs.distance_m * 1.03
    else:
        assert plant.outcome == no_abs.outcome == "tipped over"
        assert d.died_s < plant.tip_over_s < 1.1


def test_dropout_of_every_sensor_is_still_answered_and_fails_safe(plant_cfg, ecu_cfg):
    faults = ";".join(f"{s}:dropout@0.5" for s in SENSORS)
    run = run_stop(plant_cfg.with_scenario(faults=faults), ecu_cfg.make())
    # answered to the end, and the run ends: on asphalt the lever alone, after the fail-safe,
    # pitches the bike over (the no-ABS stop from this squeeze does too)
    assert len(run.outputs) == len(run.samples) and run.outcome == "tipped over"
    assert all(
        v is None for v in vars(run.samples[-1]).values() if v is not run.samples[-1].stamp_s
    )
    assert run.lamp_on_s == pytest.approx(0.51) and run.failsafe_s == pytest.approx(0.51)


def test_after_fail_safe_the_motor_turns_home_then_off_and_the_lamp_stays_lit(plant_cfg, ecu_cfg):
    run = run_stop(plant_cfg.with_scenario(faults="accel:nan@0.4"), ecu_cfg.make())
    t = run.array("outputs", "stamp_s")
    u = run.array("outputs", "command")
    lamp = run.array("outputs", "lamp").astype(bool)
    active = run.array("outputs", "abs_active").astype(bool)
    fs = run.failsafe_s
    assert fs == pytest.approx(0.41)  # nan at 0.40 s, confirmed on the second sample
    after = t >= fs - 1e-9
    assert not lamp[~after].any() and lamp[after].all()  # lit from the confirmation to the end
    assert not active[after].any()
    home = after & (t < fs + ecu_cfg.monitor.failsafe_return_s - 1e-9)
    assert np.all(u[home] == 1.0) and np.all(u[after & ~home] == 0.0)
    assert run.truths[-1].cam_rad == 0.0


def test_a_rear_wheel_fault_degrades_and_abs_carries_on(plant_cfg, ecu_cfg):
    healthy = summarise(run_stop(plant_cfg, ecu_cfg.make()))
    run = run_stop(plant_cfg.with_scenario(faults="rear_wheel:dropout@0.3"), ecu_cfg.make())
    s = summarise(run)
    assert s.lamp_on_s == pytest.approx(0.31) and s.failsafe_s is None
    t = run.array("outputs", "stamp_s")
    assert run.array("outputs", "abs_active").astype(bool)[t > 0.4].mean() > 0.5  # still acting
    assert abs(s.distance_m / healthy.distance_m - 1.0) < 0.01


@pytest.fixture(scope="module")
def campaign(plant_cfg, ecu_cfg) -> list[dict]:
    return run_campaign(plant_cfg, ecu_cfg)


def test_the_campaign_has_every_sensor_kind_and_motor_fault_on_both_surfaces(campaign):
    got = {(r["surface"], r["sensor"], r["kind"]) for r in campaign}
    want = {(s, sensor, k) for s in STOPS for sensor in SENSORS for k in SENSOR_KINDS}
    want |= {(s, "modulator", k) for s in STOPS for k in MODULATOR_KINDS}
    assert got == want
    assert all(r["injected_s"] == pytest.approx(0.3) for r in campaign)


@pytest.mark.parametrize("sensor", ["front_wheel", "rear_wheel", "accel"])
def test_faults_that_the_control_reads_are_caught_within_two_samples(campaign, sensor):
    """nan, out_of_range, spike, dropout and zero of a signal the estimator or law reads."""
    for r in campaign:
        if r["sensor"] == sensor and r["kind"] in FAST_KINDS:
            assert r["detected"] and r["latency_s"] <= FAST_LATENCY_S + 1e-9, r
            if r["kind"] != "spike":  # a single bad sample is rejected, not confirmed
                assert r["confirmed_latency_s"] <= FAST_LATENCY_S + 1e-9, r
            code = r["code"]
            assert code.startswith(sensor.upper()) or sensor in IMPLICATED.get(code, ()), r


def test_after_a_quick_confirmation_the_stop_is_no_worse_than_the_no_abs_stop(campaign):
    quick = [
        r
        for r in campaign
        if r["confirmed_latency_s"] is not None
        and r["confirmed_latency_s"] <= FAST_LATENCY_S + 1e-9
    ]
    assert len(quick) >= 40
    for r in quick:
        assert r["within_no_abs_bound"], r


def test_every_motor_fault_lights_the_lamp_and_switches_the_motor_off(campaign):
    """A dead or stuck motor is confirmed (MODULATOR_NO_RESPONSE) within the first whole travel
    the ECU commands, or the first return home, after it: a caliper that did not follow; the ECU
    then switches the motor off at once. Measured 0.11-0.52 s after the fault (the slippery
    motor_open last: the law commands no whole travel and no return home until then)."""
    motor = [r for r in campaign if r["sensor"] == "modulator"]
    assert len(motor) == 2 * len(MODULATOR_KINDS)
    for r in motor:
        assert r["code"] == "MODULATOR_NO_RESPONSE", r
        assert r["confirmed_latency_s"] is not None and r["confirmed_latency_s"] <= 0.55, r
        assert r["lamp_on_s"] is not None, r


#: The corners of config/campaigns/robustness.yaml (v0 20-130 km/h x mu-scale 0.5-1.2) and the
#: cells that once raised a false alarm: a released wheel on little grip at high speed, the
#: deceleration's end at rest on a grippy road, P1R4's slow release at 90 km/h x0.95.
CORNERS = [(v, k) for v in (20.0, 60.0, 90.0, 120.0, 130.0) for k in (0.5, 0.6, 0.95, 1.1, 1.15)]


@pytest.mark.sweep  # untraced: conftest
@pytest.mark.parametrize("controller", ["smc_pwm", "p1r4"])
def test_no_false_alarm_at_the_corners_of_the_robustness_grid(plant_cfg, ecu_cfg, controller):
    """Every stop of the grid's corners with ABS that ends at rest, on both surfaces, with the
    campaign's rider: no code confirmed (a stop over the front wheel is not a healthy one)."""
    lever = "t4_asphalt_65_smc_pwm_moderate"
    at_rest = 0
    for surface in ("asphalt", "slippery"):
        for v0, k in CORNERS:
            cfg = plant_cfg.with_scenario(surface=surface, v0_kmh=v0, mu_scale=k, lever=lever)
            ecu = ecu_cfg.make(controller)
            run = run_stop(cfg, ecu)
            if run.outcome != "stopped":
                continue
            at_rest += 1
            confirmed = {c: r for c, r in ecu.monitor.memory.items() if r.confirmed_s is not None}
            assert not confirmed, (surface, v0, k, confirmed)
    assert at_rest >= 45


@pytest.fixture(scope="module")
def healthy_spread(plant_cfg, ecu_cfg) -> dict[str, tuple[float, float]]:
    """The campaign's healthy ABS stop over 10 noise seeds a surface: (shortest, longest), m. On
    asphalt the lift guard holds the bike at the edge of lifting, and one tick's difference
    moves the stop by a few per cent, as the seeds do."""
    out = {}
    for surface, v0 in STOPS.items():
        d = [
            run_stop(
                plant_cfg.with_scenario(
                    surface=surface, v0_kmh=v0, lever=abs_lever(surface), seed=k, faults=""
                ),
                ecu_cfg.make(),
                record=False,
            ).distance_m
            for k in range(1, 11)
        ]
        out[surface] = (min(d), max(d))
    return out


def test_a_spike_is_rejected_without_switching_abs_off(campaign, healthy_spread):
    for r in campaign:
        if r["kind"] == "spike" and r["sensor"] in ("front_wheel", "rear_wheel", "accel"):
            assert r["detected"] and r["failsafe_s"] is None, r
            lo, hi = healthy_spread[r["surface"]]
            # within the healthy stop's own spread over seeds, 1 % either side
            assert lo * 0.99 <= r["distance_m"] <= hi * 1.01, (r, lo, hi)


def test_what_goes_undetected_leaves_the_stop_as_it_was(campaign):
    """Every undetected sensor fault is harmless: the stop within 2 % of the healthy ABS stop
    (the caliper transmitter's noise on asphalt, which the rear-lift guard regulates on and
    which cost 14.6 % undetected, is caught now: the test below)."""
    undetected = [r for r in campaign if not r["detected"] and r["sensor"] != "modulator"]
    assert undetected
    for r in undetected:
        change = r["distance_m"] / r["healthy_m"] - 1.0  # NaN (over the bars) fails
        assert abs(change) < 0.02, r


def test_a_caliper_transmitter_fault_degrades_and_the_stop_stays_on_its_wheels(campaign):
    """A fault only the caliper transmitter explains (its timeout, invalid, range, frozen and
    noisy codes) degrades instead of failing safe: ABS stays on and the rear-lift guard goes on
    the master and the deceleration. On asphalt, where the no-ABS stop from the same squeeze
    goes over the bars, each such stop ends at rest within 1 % of the healthy one, the noisy
    transmitter within 6 % (measured +4.8 %: the 0.47 s until its confirmation the guard
    regulates on the noise); on the slippery floor within 1 %."""
    own = [r for r in campaign if (r["code"] or "").startswith("CALIPER_PRESSURE_")]
    kinds = {(r["surface"], r["kind"]) for r in own}
    for surface in STOPS:
        assert {(surface, k) for k in ("dropout", "nan", "out_of_range")} <= kinds
    assert {("asphalt", "stuck"), ("asphalt", "noise")} <= kinds
    for r in own:
        assert r["failsafe_s"] is None and r["lamp_on_s"] is not None, r
        change = r["distance_m"] / r["healthy_m"] - 1.0  # NaN (over the bars) fails
        assert abs(change) < (0.06 if r["kind"] == "noise" else 0.01), r
        assert r["code"] != "CALIPER_PRESSURE_NOISY" or r["kind"] == "noise", r
    noisy = next(r for r in own if r["kind"] == "noise")
    assert noisy["code"] == "CALIPER_PRESSURE_NOISY" and noisy["distance_m"] > noisy["healthy_m"]


def test_the_healthy_sweep_is_built_as_stated_and_a_slice_of_it_raises_no_alarm(
    plant_cfg, ecu_cfg
):
    """The sweep's makeup (the sweeps below run untraced; this one is counted): every paper row
    with every law, the seeds of each surface and law, each speed with every lever and law; a
    slice through all of it passes with no lamp and no repeated detection."""
    from motoabs_ros.sim.paper import ROWS

    stops = healthy_stops(2, speeds_kmh=(40.0,))
    laws = ("smc_pwm", "p1r4", "off")
    assert len(stops) == 3 * len(ROWS) + 2 * 3 * 2 + 2 * 4 * 3
    seeded = [s for s in stops if s["seed"] == 0]
    assert {(s["surface"], s["controller"]) for s in seeded} == {
        (surface, law) for surface in STOPS for law in laws
    }
    swept = [s for s in stops if s["v0_kmh"] == 40.0]
    assert {(s["surface"], s["lever"], s["controller"]) for s in swept} == {
        (surface, lever, law)
        for surface in STOPS
        for lever in ("low", "moderate", "high", "locked")
        for law in laws
    }
    alarms = false_alarms(plant_cfg, ecu_cfg, stops[::5])
    assert [a for a in alarms if a["lamp_on_s"] is not None or a["failsafe_s"] is not None] == []
    assert all(d["count"] == 1 for a in alarms for d in a["detections"]), alarms


def test_the_campaign_table_has_a_line_a_row_and_marks_a_tip_over(campaign):
    text = format_campaign(campaign)
    lines = text.splitlines()
    assert lines[0].split()[:3] == ["surface", "sensor", "kind"] and set(lines[1]) == {"-"}
    assert len(lines) == 2 + len(campaign)
    for r, line in zip(campaign, lines[2:], strict=True):
        assert line.split()[:2] == [r["surface"], r["sensor"]]
        gone = (r["distance_m"], r["healthy_m"], r["no_abs_m"])
        assert ("TIP" in line) == (None in gone)  # over the front wheel


@pytest.mark.sweep  # untraced: conftest
@pytest.mark.parametrize("surface", list(STOPS))
def test_no_false_alarm_in_any_healthy_stop(plant_cfg, ecu_cfg, surface):
    """The paper's rows with every law, 100 noise seeds a law, 10-130 km/h with every lever and
    law."""
    stops = [s for s in healthy_stops(100) if s["surface"] == surface]
    assert len(stops) >= 370
    alarms = false_alarms(plant_cfg, ecu_cfg, stops)
    assert [a for a in alarms if a["lamp_on_s"] is not None or a["failsafe_s"] is not None] == []
    # a single unconfirmed detection is allowed (and shown by `motoabs faults`), a run of them is
    # not
    assert all(d["count"] == 1 for a in alarms for d in a["detections"]), alarms


def test_a_healthy_stop_over_the_front_wheel_is_left_out_and_listed(plant_cfg, ecu_cfg):
    """Over the front wheel the body flips and its accelerometer leaves its range for real: no
    false alarm, but listed with its tip-over time (the 20 MPa step at 40 km/h on asphalt goes
    over with ABS too; the same step at 30 km/h stops)."""
    stops = [
        {"surface": "asphalt", "v0_kmh": v, "lever": "locked", "controller": "smc_pwm", "seed": 1}
        for v in (30.0, 40.0)
    ]
    tipped: list[dict] = []
    assert false_alarms(plant_cfg, ecu_cfg, stops, tipped) == []
    assert [t["v0_kmh"] for t in tipped] == [40.0]
    direct = run_stop(
        plant_cfg.with_scenario(surface="asphalt", v0_kmh=40.0, lever="locked", faults=""),
        ecu_cfg.make("smc_pwm"),
    )
    assert direct.outcome == "tipped over"
    assert tipped[0]["tip_over_s"] == direct.tip_over_s


def test_a_release_is_judged_against_the_highest_caliper_pressure_since_it_began(
    plant_cfg, ecu_cfg
):
    """P1R4's first release on the Table 3 asphalt high-lever row: the 12 MPa squeeze still
    raises the caliper for a tick after the cam begins to open (10.4 to 11.8 MPa), which then
    falls to 4.8 MPa by the time the ECU's model of the cam has opened a whole travel: 59 % of
    the highest pressure, a healthy modulator. Judged against the pressure at the release's
    first tick (6.6 MPa read) it had lost only 27 %, which MODULATOR_NO_RESPONSE flagged."""
    cfg = plant_cfg.with_scenario(surface="asphalt", lever="t3_asphalt_65_off_high", faults="")
    run = run_stop(cfg, ecu_cfg.make("p1r4"))
    pc = run.array("truths", "caliper_pressure_pa")
    t = run.array("truths", "stamp_s")
    first = (t > 0.015) & (t < 0.05)
    assert pc[first].max() > 1.5 * pc[first][0]  # the caliper still rose as the cam opened
    assert run.outcome == "stopped"
    assert [d.code for d in run.detections] == []
    # the figures above, from what the ECU read: the release's first command, then the ECU's
    # model of the cam (no-load speed, from its commands) until it has opened a whole travel
    m = ecu_cfg.monitor
    u = run.array("outputs", "command")
    read = run.array("samples", "caliper_pressure_pa")
    k0 = int(np.argmax(u < 0.0))
    cam, k = 0.0, k0
    while cam <= m.modulator_travel_rad:
        cam = min(m.cam_travel_rad, max(0.0, cam - u[k] * m.cam_speed_radps * 0.01))
        k += 1
    highest = read[k0 : k + 1].max()
    lost_from_highest, lost_from_start = 1.0 - read[k] / highest, 1.0 - read[k] / read[k0]
    assert lost_from_highest > m.modulator_response_share > lost_from_start, (
        lost_from_highest,
        lost_from_start,
    )


@pytest.mark.parametrize(("surface", "at_s"), [("asphalt", 0.16), ("slippery", 0.17)])
def test_a_motor_that_opens_with_the_cam_lifted_is_found_once_the_cam_should_be_home(
    plant_cfg, ecu_cfg, surface, at_s
):
    """The motor's circuit opens while the cam is lifted (mid-release): the gearbox holds the cam
    there, the ECU commands compress, its model of the cam goes home, and the caliper stays below
    the master: the at-home check (the spool should connect them) confirms it within a quarter of
    a second. (Without that check the open-travel one finds it only a second later, at the next
    whole release.)"""
    cfg = plant_cfg.with_scenario(
        surface=surface, lever="moderate", faults=f"modulator:motor_open@{at_s}"
    )
    run = run_stop(cfg, ecu_cfg.make("smc_pwm"))
    cams = [t.cam_rad for t in run.truths if abs(t.stamp_s - at_s) < 1e-9]
    assert cams and cams[0] > 0.6  # the cam was well off home when the motor opened
    found = [d.detected_s for d in run.detections if d.code == "MODULATOR_NO_RESPONSE"]
    assert found and found[0] - at_s < 0.25


def test_each_fault_is_one_event_at_the_time_it_first_acts(plant_cfg, ecu_cfg):
    """A sensor fault (noted where the sensors are read) and a motor fault (where the drive is
    given): one event each, at its time, however many ticks it acts on after."""
    cfg = plant_cfg.with_scenario(faults="front_wheel:zero@0.05;modulator:motor_open@0.1")
    run = run_stop(cfg, ecu_cfg.make("none"), max_duration_s=0.5)
    faults = [(e.stamp_s, e.name) for e in run.events if e.name.startswith("fault ")]
    assert faults == [
        (pytest.approx(0.05), "fault front_wheel:zero@0.05"),
        (pytest.approx(0.1), "fault modulator:motor_open@0.1"),
    ]
