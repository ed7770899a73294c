"""ECU: estimation from sensors only, the three control laws, ABS cut-off below 5 km/h."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import load_script

from motoabs_ros.ecu.controllers import CONTROLLERS
from motoabs_ros.errors import ConfigError
from motoabs_ros.model.plant import Plant
from motoabs_ros.sim.closedloop import run_stop
from motoabs_ros.sim.metrics import summarise

calibrate = load_script("calibrate")


def table4_abs_scenario(plant_cfg, surface: str, controller: str, seed: int = 1):
    """The paper's Table 4 stop of ``controller`` on ``surface``, with its rider input."""
    v0 = 65.0 if surface == "asphalt" else 45.0
    lever = f"t4_{surface}_{v0:.0f}_{controller}_moderate"
    return plant_cfg.with_scenario(surface=surface, v0_kmh=v0, lever=lever, seed=seed)


@pytest.mark.parametrize("surface", ["asphalt", "slippery"])
def test_smc_pwm_holds_the_slip_band_and_never_locks_the_first_cycle(plant_cfg, ecu_cfg, surface):
    """Table 4's SMC-PWM stop on ``surface`` over seeds 1-5 holds the slip band (median at least
    85 %), never locks the wheel while ABS acts, leaves the caliper above 0.2 MPa in its first
    cycle (calibrate.py's window), and really controls (the same rider without ABS locks the
    wheel or goes over the front wheel)."""
    bands = []
    for seed in range(1, 6):
        run = run_stop(
            table4_abs_scenario(plant_cfg, surface, "smc_pwm", seed), ecu_cfg.make("smc_pwm")
        )
        s = summarise(run)
        assert s.abs_active_share > 0.8
        bands.append(s.slip_in_band_share)
        # the first cycle: no lock (slip above 0.9), and the caliper is not dumped to zero
        peak, low = calibrate.first_cycle(run)
        assert peak < 0.9 and low > 2e5, (seed, peak, low)
        active = run.array("outputs", "abs_active").astype(bool)
        assert not (run.array("truths", "slip")[: active.size][active] > 0.9).any()
    assert np.median(bands) >= 0.85, bands
    off = run_stop(table4_abs_scenario(plant_cfg, surface, "smc_pwm"), ecu_cfg.make("off"))
    assert off.outcome == "tipped over" or np.mean(off.array("truths", "slip") > 0.9) > 0.5


@pytest.mark.parametrize("surface", ["asphalt", "slippery"])
def test_p1r4_cycles_between_release_and_apply(plant_cfg, ecu_cfg, surface):
    run = run_stop(table4_abs_scenario(plant_cfg, surface, "p1r4"), ecu_cfg.make("p1r4"))
    u = run.array("outputs", "command")[run.array("outputs", "abs_active").astype(bool)]
    releases = int(np.sum((u[1:] < 0) & (u[:-1] > 0)))
    assert releases >= 3
    assert run.stop_time_s is not None


def test_off_never_drives_the_motor_and_the_caliper_follows_the_lever(plant_cfg, ecu_cfg):
    run = run_stop(plant_cfg.with_scenario(lever="low"), ecu_cfg.make("off"))
    assert np.all(run.array("outputs", "command") == 0.0)
    assert not run.array("outputs", "abs_active").any()
    pm, pc = run.array("truths", "master_pressure_pa"), run.array("truths", "caliper_pressure_pa")
    assert np.max(np.abs(pm - pc)) < 0.1 * pm.max()


@pytest.mark.parametrize("name", ["smc_pwm", "p1r4"])
def test_abs_stays_off_below_5_kmh(plant_cfg, ecu_cfg, name):
    run = run_stop(plant_cfg.with_scenario(surface="slippery", v0_kmh=45.0), ecu_cfg.make(name))
    est = run.array("outputs", "speed_est_mps")
    active = run.array("outputs", "abs_active").astype(bool)
    slow = est * 3.6 < ecu_cfg.params.abs_min_speed_kmh
    assert slow.any() and active.any()
    assert not active[slow].any()
    assert np.all(
        run.array("outputs", "command")[slow] == 1.0
    )  # cam home: the lever acts directly
    # a stop that starts below 5 km/h never sees ABS at all
    slow_run = run_stop(plant_cfg.with_scenario(v0_kmh=4.0), ecu_cfg.make(name))
    assert not slow_run.array("outputs", "abs_active").any()


def test_speed_estimate_uses_sensors_only_and_its_error_is_reported(plant_cfg, ecu_cfg):
    run = run_stop(plant_cfg, ecu_cfg.make("smc_pwm"))
    s = summarise(run)
    assert 0.0 < s.speed_est_err_max_mps < 1.0
    assert s.speed_est_err_rms_mps < 0.5
    # the ECU's inputs are SensorSamples: no field of ground truth reaches it
    assert set(vars(run.samples[0])) == {
        "stamp_s",
        "front_wheel_radps",
        "rear_wheel_radps",
        "accel_x_mps2",
        "master_pressure_pa",
        "caliper_pressure_pa",
    }


def test_controller_swap_between_samples_takes_effect_at_once(plant_cfg, ecu_cfg):
    ecu = ecu_cfg.make("off")
    plant = Plant(plant_cfg)
    for _ in range(30):
        plant.advance(ecu.step(plant.sample()).command)
    ecu.select(ecu_cfg.make_controller("smc_pwm"))
    out = ecu.step(plant.sample())
    assert out.controller == "smc_pwm" and out.abs_active


def test_registry_names_the_accepted_controllers(ecu_cfg):
    assert set(CONTROLLERS) >= {"smc_pwm", "p1r4", "none"}
    with pytest.raises(ConfigError, match="accepted: smc_pwm, p1r4, none, off"):
        ecu_cfg.make_controller("pid")
    # the earlier name of no ABS is the same law
    assert ecu_cfg.make_controller("off").name == ecu_cfg.make_controller("none").name == "none"


@pytest.mark.parametrize("surface,v0", [("asphalt", 65.0), ("slippery", 45.0)])
def test_smc_pwm_keeps_the_wheel_off_lock_and_slip_near_target(plant_cfg, ecu_cfg, surface, v0):
    # the rider of Table 4's locked-wheel row (on asphalt a squeeze that does not lock at once
    # pitches the bike over without ABS: "Pitch and the rear lift")
    lever = f"t4_{surface}_{v0:.0f}_off_locked"
    cfg = plant_cfg.with_scenario(surface=surface, v0_kmh=v0, lever=lever)
    run = run_stop(cfg, ecu_cfg.make("smc_pwm"))
    off = run_stop(cfg, ecu_cfg.make("off"))
    # the same lever without ABS keeps the wheel locked for most of the stop; SMC-PWM for under
    # half as long
    assert off.outcome == run.outcome == "stopped"
    locked_off = np.mean(off.array("truths", "slip") > 0.9)
    assert locked_off > 0.5
    assert np.mean(run.array("truths", "slip") > 0.9) < 0.5 * locked_off
    assert 0.1 < summarise(run).slip_mean_abs < 0.45


def _p1r4(k1=15.0):
    from motoabs_ros.ecu.controllers import P1R4, P1R4Gains

    law = P1R4(P1R4Gains(k1_mps2=k1, release_duty=0.4, apply_duty=0.9))
    law.reset()
    return law


def _inputs(accel):
    from motoabs_ros.ecu.controllers import ControlInputs

    return ControlInputs(0.01, 0.0, 10.0, accel)


def test_p1r4_is_the_two_rules_and_nothing_else():
    law = _p1r4()
    # R4 (d2omega/dt2 < 0) applies, whatever the slip: the law reads no slip at all
    assert law.command(_inputs(-2.0)) == 0.9
    assert law.command(_inputs(-5.0)) == 0.9
    # P1: wheel deceleration beyond k1 releases, and wins over R4 (still falling here)
    assert law.command(_inputs(-16.0)) == -0.4
    assert law.command(_inputs(-20.0)) == -0.4
    # below k1 and spinning up ever faster (d2omega/dt2 > 0): neither rule, the release holds
    assert law.command(_inputs(-10.0)) == -0.4
    assert law.command(_inputs(5.0)) == -0.4
    # the spin-up past its peak (d2omega/dt2 < 0): R4 applies again
    assert law.command(_inputs(3.0)) == 0.9


def test_p1r4_threshold_sits_above_the_vehicle_deceleration(ecu_cfg, plant_cfg):
    # a wheel that merely follows the bike (at most ~12 m/s^2 here) never trips P1
    from motoabs_ros.sim.paper import sustained_limit_mps2

    k1 = ecu_cfg.make("p1r4").controller.gains.k1_mps2
    assert k1 > sustained_limit_mps2(plant_cfg.params.bike, 65.0)
