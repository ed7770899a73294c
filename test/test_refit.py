"""The refit in progress (scripts/refits/, README "Reproducing the paper"): laid over the shipped
files it brings every paper row the bike can reach within the bounds, both locked-wheel rows too,
and keeps what the shipped calibration keeps (slip band, first cycle, step, ordering)."""

from __future__ import annotations

from pathlib import Path

import pytest
from conftest import (
    check_paper_row_within_bounds,
    check_smc_pwm_table4_stops,
    check_step_halving_moves_every_row_under_half_a_percent,
    script,
)

from motoabs_ros.config import config_dir
from motoabs_ros.ecu.ecu import EcuConfig, load_ecu_config
from motoabs_ros.model.plant import PlantConfig, load_plant_config
from motoabs_ros.sim.metrics import summarise
from motoabs_ros.sim.paper import ROWS, compare

REFITS = Path(__file__).resolve().parent.parent / "scripts" / "refits"


@pytest.fixture(scope="module")
def refit() -> tuple[PlantConfig, EcuConfig]:
    plant = load_plant_config([config_dir() / "plant.yaml", REFITS / "plant.yaml"])
    return plant, load_ecu_config(REFITS / "ecu.yaml")


@pytest.fixture(scope="module")
def rows(refit):
    return compare(*refit)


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
    reachable = [r for r in rows if not r["beyond_tip_over"]]
    assert len(reachable) == 10
    assert {r["lever"] for r in reachable} >= {"locked"}
    for r in reachable:
        check_paper_row_within_bounds(r)


def test_the_refit_s_locked_wheel_grip_is_flatter_over_the_stop(refit, plant_cfg):
    # what meets the locked rows: the grip at full slip no longer falls (asphalt) or rises
    # (slippery) toward the stop's end as the shipped tyres' do (scripts/row_shape.py prints it)
    plant, _ = refit
    for row in (r for r in ROWS if r.lever == "locked"):
        _, lo, hi, _ = script("row_shape").locked_grip(row, plant)
        _, lo0, hi0, _ = script("row_shape").locked_grip(row, plant_cfg)
        assert hi - lo < 0.6 * (hi0 - lo0), row.surface
    asphalt = next(r for r in ROWS if r.lever == "locked" and r.surface == "asphalt")
    # on asphalt the shipped grip falls toward rest, the refit's does not
    at_v0, _, _, rest = script("row_shape").locked_grip(asphalt, plant)
    at_v0_0, _, _, rest_0 = script("row_shape").locked_grip(asphalt, plant_cfg)
    assert rest >= at_v0 and rest_0 < at_v0_0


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


@pytest.mark.parametrize("surface", ["asphalt", "slippery"])
def test_the_refit_s_smc_pwm_never_locks_the_wheel_and_keeps_the_caliper_up(refit, surface):
    for run in check_smc_pwm_table4_stops(*refit, surface, min_caliper_pa=3e5):
        assert summarise(run).slip_in_band_share > 0.8, surface


@pytest.mark.sweep  # untraced: conftest
def test_halving_the_step_moves_every_refit_row_by_under_half_a_percent(refit):
    check_step_halving_moves_every_row_under_half_a_percent(*refit)
