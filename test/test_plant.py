"""The plant: locked and free-rolling wheels, full stops, step size, hydraulics, sensors."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from motoabs_ros.config import load_param_file
from motoabs_ros.model import plant as plant_module
from motoabs_ros.model.bike import GRAVITY_MPS2
from motoabs_ros.model.hydraulics import LeverProgramme
from motoabs_ros.model.jit import interpreted
from motoabs_ros.model.plant import Plant, plant_config_from_params
from motoabs_ros.model.tyre import adhesion
from motoabs_ros.sim.closedloop import run_stop
from motoabs_ros.sim.paper import ROWS


def _with_lever(cfg, name, plateau_pa, ramp_s=0.0):
    levers = {
        **cfg.levers,
        name: LeverProgramme(plateau_pa, ramp_s, 0.0, plateau_pa, 0.0, 0.0, 0.0),
    }
    return dataclasses.replace(cfg, levers=levers).with_scenario(lever=name)


def _drive(plant, commands):
    for u in commands:
        plant.sample()
        plant.advance(u)


def test_locked_wheel_locks_and_decelerates_as_mu_at_full_slip(plant_cfg):
    cfg = plant_cfg.with_scenario(lever="locked", surface="asphalt", v0_kmh=65.0)
    plant = Plant(cfg)
    _drive(plant, [0.0] * 20)
    assert plant.front_radps == 0.0
    tr = plant.truth()
    assert tr.slip == pytest.approx(1.0)
    mu = float(adhesion(cfg.surfaces["asphalt"], 1.0, tr.speed_mps))
    b = cfg.params.bike
    n0 = b.mass_kg * GRAVITY_MPS2 * b.cg_to_rear_m / b.wheelbase_m
    # quasi-static eq. 4 estimate, wind and rear rolling left out: within 3 %
    expected = mu * n0 / (b.mass_kg - mu * b.mass_kg * b.cg_height_m / b.wheelbase_m)
    assert tr.decel_mps2 == pytest.approx(expected, rel=0.03)


def test_free_rolling_wheel_keeps_near_zero_slip_and_slows_by_drag_only(plant_cfg):
    cfg = _with_lever(plant_cfg, "none", 0.0)
    plant = Plant(cfg)
    _drive(plant, [0.0] * 100)
    tr = plant.truth()
    assert abs(tr.slip) < 0.01
    b, tyre = cfg.params.bike, cfg.surfaces[cfg.scenario.surface]
    v = tr.speed_mps
    # wind and rear rolling resistance, less the push of the front wheel shedding its spin with the
    # bike
    spin = b.front_inertia_kgm2 * tr.decel_mps2 / b.wheel_radius_m**2
    drag = (
        b.wind_coeff_n_per_m2s2 * v * v + (tyre.c1 + tyre.c2 * v) * tr.rear_load_n - spin
    ) / b.mass_kg
    assert tr.decel_mps2 == pytest.approx(drag, rel=0.03)


@pytest.mark.parametrize("controller", ["off", "smc_pwm", "p1r4"])
def test_full_stop_ends_at_rest_with_the_distance_its_speed_integrates_to(
    plant_cfg, ecu_cfg, controller
):
    # the slippery floor: without ABS the asphalt rider input pitches the bike over the front
    run = run_stop(
        plant_cfg.with_scenario(
            surface="slippery", v0_kmh=45.0, lever="t4_slippery_45_smc_pwm_moderate"
        ),
        ecu_cfg.make(controller),
    )
    assert run.stop_time_s is not None
    assert run.truths[-1].speed_mps == 0.0 and run.truths[-1].front_wheel_radps == 0.0
    t = run.array("truths", "stamp_s")
    decel = run.array("truths", "decel_mps2")
    # speed from the recorded per-tick deceleration, then distance from that speed
    speed = run.v0_mps - np.concatenate([[0.0], np.cumsum(decel[1:] * np.diff(t))])
    distance = np.trapezoid(np.clip(speed, 0.0, None), t)
    assert run.distance_m == pytest.approx(distance, rel=0.01)


def _ecu_off():
    """An ECU with no ABS, so the comparison sees the plant alone."""
    from motoabs_ros.ecu.ecu import load_ecu_config

    return load_ecu_config().make("off")


def _halved(cfg):
    return cfg.with_step(cfg.params.integration.step_s / 2)


def _scripted_stop(cfg):
    """Brake to rest under a fixed ABS-like command pattern (release 8 ticks, apply 8)."""
    plant = Plant(cfg)
    k = 0
    while not plant.ended:
        plant.sample()
        plant.advance(-1.0 if (k // 8) % 2 else 1.0)
        k += 1
    return plant.outcome, plant.distance_m


_NO_ABS = [r.programme for r in ROWS if r.control == "off"]


@pytest.mark.parametrize("lever", [*_NO_ABS, "cycling-asphalt", "cycling-slippery"])
def test_halving_the_step_moves_a_stop_without_abs_under_0_2_and_a_cycling_one_under_0_5_percent(
    plant_cfg, lever
):
    """Every stop of the paper without ABS (stoppies included) by under 0.2 %; a scripted
    ABS-like cycle by under 0.5 %, the bound of the ABS rows (README): its wheel locks and spins
    up again every cycle, and measured on the slippery SMC-PWM row's rider it moves by up to
    0.23 % between neighbouring steps from 1 to 0.125 ms, at a different halving for a rider
    ramp of 0.124 s (0.125 ms) and of 0.143 s (1 ms), then settles again. On asphalt a cycle
    that locks the wheel pitches the bike over as the wheel spins up through the tyre's peak
    (1.35, above the tip-over limit; tried: 7-12 MPa, ramps of 30 and 100 ms): there the
    generic moderate lever is cycled, the rear lifting and landing through the stop."""
    bound = 0.002
    if lever.startswith("cycling"):
        bound = 0.005
        surface = lever.split("-")[1]
        row = next(r for r in ROWS if r.surface == surface and r.control == "smc_pwm")
        cfg = plant_cfg.with_scenario(
            surface=surface,
            v0_kmh=row.v0_kmh,
            lever="moderate" if surface == "asphalt" else row.programme,
            noise=False,
        )
        (oa, a), (ob, b) = _scripted_stop(cfg), _scripted_stop(_halved(cfg))
    else:
        row = next(r for r in ROWS if r.programme == lever)
        cfg = plant_cfg.with_scenario(
            surface=row.surface, v0_kmh=row.v0_kmh, lever=lever, noise=False
        )
        ra, rb = run_stop(cfg, _ecu_off(), record=False), run_stop(_halved(cfg), _ecu_off())
        (oa, a), (ob, b) = (ra.outcome, ra.distance_m), (rb.outcome, rb.distance_m)
    assert oa == ob == "stopped"
    assert abs(b / a - 1.0) < bound


@pytest.mark.parametrize(
    "surface,lever",
    [
        ("asphalt", "t4_asphalt_65_off_low"),
        ("slippery", "t4_slippery_45_off_low"),
        ("asphalt", "t3_asphalt_65_off_moderate"),
    ],
)
def test_slip_has_no_numerical_oscillation_below_5_kmh(plant_cfg, ecu_cfg, surface, lever):
    cfg = plant_cfg.with_scenario(surface=surface, lever=lever, noise=False)
    plant = Plant(cfg)
    slips = []
    while not plant.ended:
        plant.sample()
        plant.advance(0.0)
        tr = plant.truth()
        if 0.0 < tr.speed_mps < 5.0 / 3.6:
            slips.append(tr.slip)
    slips = np.array(slips)
    assert plant.outcome == "stopped" and slips.size > 5
    d = np.diff(slips)
    # a ringing integrator flips the sign of the slip increment every tick; a smooth one hardly
    # ever (increments below 1e-4 are a plateau's creep, not a swing; measured: at most 3 turns
    # in 14-28 ticks, a creep that turns as the wheel comes to rest)
    d = d[np.abs(d) > 1e-4]
    flips = int(np.sum(np.sign(d[1:]) * np.sign(d[:-1]) < 0))
    assert flips <= 3
    assert np.all((slips >= -0.05) & (slips <= 1.0))


def test_before_its_first_tick_the_plant_reports_a_bike_rolling_against_the_wind(plant_cfg):
    """At 0 s no tick has run: the truth's deceleration (the tick's speed change) is 0 and the
    accelerometer reads 0 (noise off); the loads are those of a bike rolling unbraked, the wind
    alone slowing it: M a = Fw, and Nf L = M g Lb + M a HG - Fw Hw."""
    plant = Plant(plant_cfg.with_scenario(noise=False, faults="", v0_kmh=72.0))
    b = plant_cfg.params.bike
    truth, sample = plant.truth(), plant.sample()
    assert truth.stamp_s == 0.0 and truth.decel_mps2 == 0.0 and sample.accel_x_mps2 == 0.0
    fw_n = b.wind_coeff_n_per_m2s2 * 20.0**2
    weight_n = b.mass_kg * GRAVITY_MPS2
    front_n = (weight_n * b.cg_to_rear_m + fw_n * b.cg_height_m - fw_n * b.wind_height_m) / (
        b.wheelbase_m
    )
    assert truth.front_load_n == pytest.approx(front_n, rel=1e-12)
    assert truth.rear_load_n == pytest.approx(weight_n - front_n, rel=1e-12)


def test_off_passes_the_lever_through(plant_cfg):
    cfg = plant_cfg.with_scenario(lever="moderate", surface="asphalt")
    plant = Plant(cfg)
    _drive(plant, [0.0] * 40)
    tr = plant.truth()
    assert tr.caliper_pressure_pa == pytest.approx(tr.master_pressure_pa, rel=0.02)


def test_modulator_decompresses_compresses_and_stays_between_zero_and_master(plant_cfg):
    cfg = _with_lever(plant_cfg, "test", 6.0e6)
    plant = Plant(cfg)
    _drive(plant, [0.0] * 10)
    full = plant.truth().caliper_pressure_pa
    trace = []
    for u in [-1.0] * 40 + [0.0] * 5 + [1.0] * 60:
        plant.sample()
        plant.advance(u)
        tr = plant.truth()
        trace.append(tr.caliper_pressure_pa)
        assert 0.0 <= tr.caliper_pressure_pa <= tr.master_pressure_pa + 1e-6
    assert min(trace[:40]) < 0.5 * full  # decompression drops it
    assert trace[-1] == pytest.approx(full, rel=0.02)  # compression brings it back to master


def test_check_valve_orifice_refills_the_caliper_with_the_modulator_stuck_open(plant_cfg):
    cfg = _with_lever(plant_cfg, "test", 6.0e6)
    plant = Plant(cfg)
    _drive(plant, [0.0] * 10 + [-1.0] * 40)
    low = plant.truth().caliper_pressure_pa
    _drive(plant, [0.0] * 400)  # motor dead, cam stuck at lift
    assert plant.truth().caliper_pressure_pa > low + 1.0e6


def test_sensor_noise_is_seeded_and_can_be_switched_off(plant_cfg):
    def samples(cfg):
        p = Plant(cfg)
        out = []
        for _ in range(50):
            out.append(p.sample())
            p.advance(0.0)
        return out

    a = samples(plant_cfg.with_scenario(seed=7))
    assert a == samples(plant_cfg.with_scenario(seed=7))
    assert a != samples(plant_cfg.with_scenario(seed=8))
    # a light squeeze (the slippery ABS row's)
    clean = Plant(
        plant_cfg.with_scenario(
            noise=False, surface="slippery", v0_kmh=45.0, lever="t4_slippery_45_smc_pwm_moderate"
        )
    )
    for _ in range(30):
        s = clean.sample()
        clean.advance(0.0)
    t = clean.truth()
    s = clean.sample()
    assert s.accel_x_mps2 == pytest.approx(-t.decel_mps2)
    assert s.caliper_pressure_pa == pytest.approx(t.caliper_pressure_pa)


def test_encoder_reads_the_wheel_speed_to_one_pulse(plant_cfg):
    # a light squeeze: the default one held without ABS pitches the bike over within 0.6 s
    cfg = plant_cfg.with_scenario(noise=False, lever="t4_asphalt_65_off_low")
    plant = Plant(cfg)
    resolution = 2 * np.pi / cfg.params.sensors.encoder_ppr / cfg.params.integration.tick_s
    for _ in range(60):
        s = plant.sample()
        w_before = plant.front_radps
        plant.advance(0.0)
    assert not plant.ended
    s = plant.sample()
    assert abs(s.front_wheel_radps - 0.5 * (w_before + plant.front_radps)) <= resolution + 1e-9


def test_bad_plant_file_values_are_refused_with_the_field_named(tmp_path):
    from motoabs_ros.errors import ConfigError

    flat = load_param_file("config/plant.yaml", "plant_node")
    for key, value, words in [
        ("bike.mass_kg", -160.0, "bike.mass_kg"),
        ("bike.mass_kg", 160, "double"),
        ("scenario.surface", "ice", "accepted: asphalt"),
        ("tyre.asphalt.mu_s", 2.0, "mu_s"),
    ]:
        bad = {**flat, key: value}
        with pytest.raises(ConfigError, match=words):
            plant_config_from_params(bad)
    missing = {k: v for k, v in flat.items() if k != "bike.wheel_radius_m"}
    with pytest.raises(ConfigError, match="bike.wheel_radius_m: missing"):
        plant_config_from_params(missing)


def test_lever_programme_ramps_holds_and_eases_off():
    lever = LeverProgramme(8.0e6, 0.1, 0.6, 3.0e6, 0.2, 0.0, 0.0)
    assert lever.pressure_pa(0.0) == 0.0
    assert lever.pressure_pa(0.05) == pytest.approx(4.0e6)
    assert lever.pressure_pa(0.1) == lever.pressure_pa(0.6) == 8.0e6
    assert lever.pressure_pa(0.7) == pytest.approx(5.5e6)
    assert lever.pressure_pa(0.8) == lever.pressure_pa(5.0) == 3.0e6
    held = LeverProgramme(8.0e6, 0.1, 0.0, 1.0e6, 0.2, 0.0, 0.0)
    assert held.pressure_pa(5.0) == 8.0e6  # ease_at_s 0: the rider holds the peak


def test_a_pulsing_lever_squeezes_holds_and_lets_go_every_cycle():
    lever = LeverProgramme(8.0e6, 0.2, 0.0, 8.0e6, 0.0, 0.5, 0.1)
    lever.validate("")
    for cycle in range(4):
        t0 = 0.5 * cycle
        assert lever.pressure_pa(t0 + 0.1) == pytest.approx(4.0e6)  # half way up the ramp
        assert lever.pressure_pa(t0 + 0.3) == 8.0e6  # held
        assert lever.pressure_pa(t0 + 0.41) == 0.0  # let go for the last 0.1 s
        assert lever.pressure_pa(t0 + 0.49) == 0.0


@pytest.mark.parametrize(
    "fields,message",
    [
        ((8.0e6, 0.3, 0.2, 3.0e6, 0.1, 0.0, 0.0), "ease_at_s: 0.2 comes before the peak"),
        ((8.0e6, 0.1, 0.5, 9.0e6, 0.1, 0.0, 0.0), "hold_pa: 9000000.0 exceeds plateau_pa"),
        ((8.0e6, 0.1, 0.5, 3.0e6, 0.1, 0.5, 0.1), "a pulsing rider lets go instead of easing"),
        ((8.0e6, 0.3, 0.0, 8.0e6, 0.0, 0.5, 0.2), "leaves no squeeze in a cycle of 0.5 s"),
        ((8.0e6, 0.3, 0.0, 8.0e6, 0.0, 0.5, 0.0), "leaves no squeeze in a cycle"),
    ],
)
def test_lever_programme_refuses_an_ease_off_that_is_no_ease_off(fields, message):
    from motoabs_ros.errors import ConfigError

    with pytest.raises(ConfigError, match=message):
        LeverProgramme(*fields).validate("")


@pytest.mark.parametrize("law", ["harmonic", "linear"])
def test_cam_law_lift_and_its_slope_agree(plant_cfg, law):
    from motoabs_ros.model.hydraulics import Modulator

    p = dataclasses.replace(plant_cfg.params.modulator, cam_law=law)
    m = Modulator(p)
    for angle in (0.0, 0.3, 1.0, 2.5):
        m.cam_rad = angle + 1e-6
        hi = m.lift_m()
        m.cam_rad = angle - 1e-6 if angle > 0.0 else 0.0
        lo = m.lift_m()
        m.cam_rad = angle
        step = 2e-6 if angle > 0.0 else 1e-6
        assert (hi - lo) / step == pytest.approx(m.lift_slope_m_per_rad(), rel=1e-4, abs=1e-8)
    m.cam_rad = p.cam_travel_rad
    assert m.lift_m() == pytest.approx(p.cam_lift_m)
    m.cam_rad = 0.0
    # the linear cam has its full slope at idle; the harmonic one none (the slow first release)
    assert (m.lift_slope_m_per_rad() > 0.0) == (law == "linear")


def test_a_full_event_buffer_hands_back_and_the_stop_goes_on_unchanged(
    plant_cfg, ecu_cfg, monkeypatch
):
    """With room for one waiting event only, the kernel hands back to the plant after each event
    (interpreted, where its buffer size is read at run time); events and every tick are those of
    the stop with the usual buffer. The stops lift the rear (with and without pitch) and tip
    over."""
    no_pitch = dataclasses.replace(
        plant_cfg,
        params=dataclasses.replace(
            plant_cfg.params, bike=dataclasses.replace(plant_cfg.params.bike, pitch_dof=False)
        ),
    )
    cases = [
        no_pitch.with_scenario(lever="locked", v0_kmh=90.0),
        plant_cfg.with_scenario(lever="locked", v0_kmh=130.0, mu_scale=1.6),
    ]

    def stop(cfg):  # type: ignore[no-untyped-def]
        run = run_stop(cfg, ecu_cfg.make("none"), max_duration_s=8.0)
        return [(e.stamp_s, e.name) for e in run.events], [
            dataclasses.astuple(t) for t in run.truths
        ]

    with interpreted():
        usual = [stop(c) for c in cases]
        monkeypatch.setattr(plant_module, "EVENT_ROOM", 4)  # hand back once one event waits
        small = [stop(c) for c in cases]
    assert all(len(events) >= 2 for events, _ in usual)
    assert small == usual


@pytest.mark.parametrize(("waiting", "calls"), [(60, [(0, 10)]), (61, [(0, 1), (1, 10)])])
def test_the_kernel_hands_the_tick_back_once_more_than_room_less_four_events_wait(
    plant_cfg, monkeypatch, waiting, calls
):
    """A sub-step pushes at most three events (lift-off or touch-down, tip-over, the stop), so
    the kernel goes on while EVENT_ROOM - 4 (60) events wait and, with one more waiting, hands
    the tick back after the sub-step it is in; the plant takes the events and calls again from
    there. A quiet tick at the start of a stop with that many events waiting: 60 run all ten
    sub-steps in one call; 61 return after the first, and the second call runs the other nine."""
    assert plant_module.EVENT_ROOM - 4 == 60
    plant = Plant(plant_cfg.with_scenario(noise=False, faults=""))
    assert plant.n_steps == 10
    plant._ev[: 2 * waiting] = [1.0, 0.0] * waiting  # rear lift-offs at 0 s, as if they waited
    plant._x[plant_module.N_EVENTS] = float(waiting)
    kernel, seen = plant_module.substeps, []

    def watched(*args):
        first = args[9]  # the sub-step the call starts from
        done, reached = kernel(*args)
        seen.append((first, done, reached))
        return done, reached

    monkeypatch.setattr(plant_module, "substeps", watched)
    plant.advance(0.0)
    assert [(first, done) for first, done, _ in seen] == calls
    assert not any(reached for *_, reached in seen)
    assert len(plant.events) == waiting  # taken after the call that handed back (or the last)
    assert plant._x[plant_module.N_EVENTS] == 0.0 and plant.tick == 1


def test_every_event_reaches_the_plant_in_the_tick_it_happened(plant_cfg):
    """A stop that lifts the rear and lands it twice, then stops (without the pitch model, each
    event alone in its tick): after every tick no event waits in the kernel's buffer, and the last
    the plant holds is the stop at its time."""
    bike = dataclasses.replace(plant_cfg.params.bike, pitch_dof=False)
    cfg = dataclasses.replace(
        plant_cfg, params=dataclasses.replace(plant_cfg.params, bike=bike)
    ).with_scenario(lever="locked", v0_kmh=90.0, noise=False, faults="")
    plant = Plant(cfg)
    while not plant.ended:
        plant.advance(0.0)
        assert plant._x[plant_module.N_EVENTS] == 0.0, plant.time_s
    names = [e.name for e in plant.events]
    assert "rear_lift_off" in names and names[-1] == "stopped"
    assert plant.events[-1].stamp_s == plant.stop_time_s


def test_the_lifted_rear_wheel_slows_only_by_its_spin_down(plant_cfg):
    """With the rear in the air (pitched over a whole tick) its wheel is driven by nothing and
    slows only by bearing and air drag: rear_spin_down_radps2 (5 rad/s^2), 0.05 rad/s a tick,
    while the bike slows at about 1 rad/s a tick at the rear wheel's radius; on the road over a
    whole tick it turns with the bike again (a touch-down in a tick's last sub-step shows at
    that tick's end with the wheel still spinning; by the next tick's end it turns at road
    speed)."""
    plant = Plant(plant_cfg.with_scenario(lever="t3_asphalt_65_off_high", noise=False, faults=""))
    spin_down = plant_cfg.params.bike.rear_spin_down_radps2
    assert spin_down == 5.0
    ticks: list[tuple[float, float, float]] = []  # (pitch, rear wheel, speed) at each tick
    while not plant.ended:
        x = plant._x
        ticks.append((x[plant_module.PITCH], x[plant_module.REAR], x[plant_module.SPEED]))
        plant.advance(0.0)
    up = [(a[1], b[1]) for a, b in zip(ticks, ticks[1:]) if a[0] > 0.0 and b[0] > 0.0]
    assert len(up) >= 20
    for before, after in up:
        assert after - before == pytest.approx(-spin_down * plant.tick_s, abs=1e-9)
    r = plant_cfg.params.bike.wheel_radius_m
    grounded = [b for a, b in zip(ticks, ticks[1:]) if a[0] == b[0] == 0.0 and b[2] > 0.0]
    assert grounded and all(t[1] == pytest.approx(t[2] / r, rel=1e-12) for t in grounded)


@pytest.mark.parametrize("command", [1.5, -1.5, math.nan, 1.0 + 1e-12])
def test_the_plant_refuses_a_motor_command_outside_its_range_and_keeps_the_last(
    plant_cfg, command
):
    """A command beyond [-1, 1] (or NaN) is a ValueError naming the command and the range, and
    the plant holds the last command it took; the range's ends are taken."""
    plant = Plant(plant_cfg.with_scenario(noise=False, faults=""))
    plant.advance(-1.0)
    with pytest.raises(ValueError, match=r"^motor command .* is outside \[-1, 1\]$") as err:
        plant.drive(command)
    assert repr(command) in str(err.value)
    assert plant.last_command == -1.0 and plant.stale_ticks == 0
    assert plant.drive(1.0) == 1.0


def test_events_the_kernel_left_in_one_hand_back_reach_the_plant_in_order(plant_cfg):
    """Two events waiting in the kernel's buffer at once (a lift-off and a touch-down within
    one tick's sub-steps): both become plant events, in the order they came, and the buffer is
    emptied."""
    plant = Plant(plant_cfg)
    plant_module._push(plant._x, plant._ev, 1.0, 0.123)
    plant_module._push(plant._x, plant._ev, 2.0, 0.125)
    plant._take_events()
    assert [(e.stamp_s, e.name) for e in plant.events] == [
        (0.123, "rear_lift_off"),
        (0.125, "rear_touch_down"),
    ]
    assert plant._x[plant_module.N_EVENTS] == 0.0


def test_noisy_transmitters_at_no_pressure_read_zero_or_above_clipped_at_the_floor(plant_cfg):
    """At zero pressure the transmitters' noise (5 kPa) would read below zero half the time: the
    reading is clipped at the range's floor, 0 Pa exactly; at full scale at the ceiling."""
    from motoabs_ros.model.sensors import SensorSuite

    p = plant_cfg.params.sensors
    suite = SensorSuite(p, seed=3, noise=True)
    low = np.array([suite.read(0.0, 0.0, 0.01, 0.0, 0.0, 0.0)[3:] for _ in range(400)])
    assert low.min() == 0.0 and low.max() > 0.0
    assert 0.4 < np.mean(low == 0.0) < 0.6  # both transmitters, about half the draws each
    top = p.pressure_range_pa
    high = np.array([suite.read(0.0, 0.0, 0.01, 0.0, top, top)[3:] for _ in range(400)])
    assert high.max() == top and 0.4 < np.mean(high == top) < 0.6
