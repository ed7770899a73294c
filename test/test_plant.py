"""The plant: locked and free-rolling wheels, full stops, step size, hydraulics, sensors."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from motoabs_ros.config import load_param_file
from motoabs_ros.model.bike import GRAVITY_MPS2
from motoabs_ros.model.hydraulics import LeverLevel
from motoabs_ros.model.plant import Plant, plant_config_from_params
from motoabs_ros.model.tyre import adhesion
from motoabs_ros.sim.closedloop import run_stop


def _with_lever(cfg, name, plateau_pa, ramp_s=0.0):
    levers = {**cfg.levers, name: LeverLevel(plateau_pa, ramp_s)}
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
    run = run_stop(plant_cfg, ecu_cfg.make(controller))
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
    p = cfg.params
    integ = dataclasses.replace(p.integration, step_s=p.integration.step_s / 2)
    return dataclasses.replace(cfg, params=dataclasses.replace(p, integration=integ))


def _scripted_stop(cfg):
    """Brake to rest under a fixed ABS-like command pattern (release 8 ticks, apply 8)."""
    plant = Plant(cfg)
    k = 0
    while not plant.stopped:
        plant.sample()
        plant.advance(-1.0 if (k // 8) % 2 else 1.0)
        k += 1
    return plant.distance_m


@pytest.mark.parametrize("surface", ["asphalt", "slippery"])
@pytest.mark.parametrize("lever", ["locked", "low", "moderate", "high", "cycling"])
def test_halving_the_step_moves_the_stop_by_less_than_0_2_percent(plant_cfg, surface, lever):
    cfg = plant_cfg.with_scenario(
        surface=surface, lever="moderate" if lever == "cycling" else lever, noise=False
    )
    if lever == "cycling":
        a, b = _scripted_stop(cfg), _scripted_stop(_halved(cfg))
    else:
        a = run_stop(cfg, _ecu_off(), record=False).distance_m
        b = run_stop(_halved(cfg), _ecu_off(), record=False).distance_m
    assert abs(b / a - 1.0) < 0.002


@pytest.mark.parametrize(
    "surface,lever", [("asphalt", "low"), ("slippery", "low"), ("asphalt", "moderate")]
)
def test_slip_has_no_numerical_oscillation_below_5_kmh(plant_cfg, ecu_cfg, surface, lever):
    cfg = plant_cfg.with_scenario(surface=surface, lever=lever, noise=False)
    plant = Plant(cfg)
    slips = []
    while not plant.stopped:
        plant.sample()
        plant.advance(0.0)
        tr = plant.truth()
        if 0.0 < tr.speed_mps < 5.0 / 3.6:
            slips.append(tr.slip)
    slips = np.array(slips)
    assert slips.size > 5
    d = np.diff(slips)
    # a ringing integrator flips the sign of the slip increment every tick; a smooth one hardly
    # ever
    flips = int(np.sum(np.sign(d[1:]) * np.sign(d[:-1]) < 0))
    assert flips <= 2
    assert np.all((slips >= -0.05) & (slips <= 1.0))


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
    clean = Plant(plant_cfg.with_scenario(noise=False))
    for _ in range(30):
        s = clean.sample()
        clean.advance(0.0)
    t = clean.truth()
    s = clean.sample()
    assert s.accel_x_mps2 == pytest.approx(-t.decel_mps2)
    assert s.caliper_pressure_pa == pytest.approx(t.caliper_pressure_pa)


def test_encoder_reads_the_wheel_speed_to_one_pulse(plant_cfg):
    cfg = plant_cfg.with_scenario(noise=False)
    plant = Plant(cfg)
    resolution = 2 * np.pi / cfg.params.sensors.encoder_ppr / cfg.params.integration.tick_s
    for _ in range(60):
        s = plant.sample()
        w_before = plant.front_radps
        plant.advance(0.0)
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
