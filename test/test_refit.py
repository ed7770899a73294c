"""The refit in progress (scripts/refits/, README "Reproducing the paper"): laid over the shipped
files it brings every paper row the bike can reach within the bounds, both locked-wheel rows too,
and keeps what the shipped calibration keeps (slip band, first cycle, step, ordering)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from motoabs_ros.config import config_dir
from motoabs_ros.ecu.ecu import EcuConfig, load_ecu_config
from motoabs_ros.model.plant import PlantConfig, load_plant_config
from motoabs_ros.sim.metrics import summarise
from motoabs_ros.sim.paper import DISTANCE_TOL, ROWS, TIME_TOL_S, compare, row_stops

REFITS = Path(__file__).resolve().parent.parent / "scripts" / "refits"


@pytest.fixture(scope="module")
def refit() -> tuple[PlantConfig, EcuConfig]:
    plant = load_plant_config([config_dir() / "plant.yaml", REFITS / "plant.yaml"])
    return plant, load_ecu_config(REFITS / "ecu.yaml")


@pytest.fixture(scope="module")
def rows(refit):
    return compare(*refit)


def _reachable(r: dict) -> bool:
    return not r["beyond_tip_over"]


def test_the_refit_changes_only_fitted_values(refit, plant_cfg, ecu_cfg):
    plant, ecu = refit
    # the bike, the modulator, the sensors and the Table 2 speed terms stay the shipped ones
    assert plant.params == plant_cfg.params
    for name in ("asphalt", "slippery"):
        a, b = plant.surfaces[name], plant_cfg.surfaces[name]
        assert [getattr(a, f"c{i}") for i in range(1, 8)] == [
            getattr(b, f"c{i}") for i in range(1, 8)
        ]
        assert a.mu_s != b.mu_s  # each surface's tyre is refitted
    changed = {k for k, v in ecu.flat.items() if ecu_cfg.flat[k] != v}
    assert changed == {
        "smc_pwm.boundary",
        "p1r4.k1_mps2",
        "p1r4.apply_duty",
        "lift.hold_decel_mps2",
    }


def test_every_reachable_row_is_within_the_bounds_the_locked_wheel_rows_too(rows):
    reachable = [r for r in rows if _reachable(r)]
    assert len(reachable) == 10
    assert {r["lever"] for r in reachable} >= {"locked"}
    for r in reachable:
        o = r["ours"]
        assert o["tipped_over"] == 0, r
        assert abs(o["distance_m"] / r["paper"]["distance_m"] - 1.0) <= DISTANCE_TOL, r
        if "time_s" in r["paper"]:
            assert abs(o["time_s"] - r["paper"]["time_s"]) <= TIME_TOL_S, r


def test_the_refit_keeps_the_slip_band_and_the_ordering(rows):
    def ours(surface, control, lever):
        return next(
            r["ours"]
            for r in rows
            if r["table"] == 4
            and (r["surface"], r["control"], r["lever"]) == (surface, control, lever)
        )

    for surface in ("asphalt", "slippery"):
        smc, p1r4 = ours(surface, "smc_pwm", "moderate"), ours(surface, "p1r4", "moderate")
        assert smc["slip_in_band_share"] >= 0.85, surface
        assert smc["distance_m"] < p1r4["distance_m"], surface
    locked = ours("slippery", "off", "locked")["distance_m"]
    assert ours("slippery", "p1r4", "moderate")["distance_m"] < locked
    # on asphalt the locked wheel brakes at the lift limit, as with the shipped calibration
    assert (
        ours("asphalt", "off", "locked")["distance_m"]
        < ours("asphalt", "smc_pwm", "moderate")["distance_m"]
    )


def test_the_refit_s_smc_pwm_never_locks_the_wheel_and_keeps_the_caliper_up(refit):
    plant, ecu = refit
    for row in (r for r in ROWS if r.control == "smc_pwm"):
        for run in row_stops(row, plant, ecu, 5):
            active = run.array("outputs", "abs_active").astype(bool)
            slip = run.array("truths", "slip")[: active.size]
            assert slip[active].max() < 0.9, row.surface
            pc = run.array("truths", "caliper_pressure_pa")
            t = run.array("truths", "stamp_s")
            up = t[np.nonzero(pc > 1e6)[0][0]]
            first = (t >= up) & (t <= up + 0.5)
            assert pc[first].min() > 3e5, row.surface
            assert summarise(run).slip_in_band_share > 0.8, row.surface


@pytest.mark.sweep  # untraced: conftest
def test_halving_the_step_moves_every_refit_row_by_under_half_a_percent(refit):
    plant, ecu = refit
    coarse = compare(plant, ecu, seeds=5)
    fine = compare(plant.with_step(plant.params.integration.step_s / 2), ecu, seeds=5)
    for a, b in zip(coarse, fine):
        assert abs(b["ours"]["distance_m"] / a["ours"]["distance_m"] - 1.0) < 0.005, a["lever"]
