"""Closed-loop convergence: the ABS stops with the controller in the loop do not depend on the
sub-step, and move smoothly with the start speed and the rider's squeeze.

The laws switch on thresholds (P1R4 on the wheel deceleration, SMC-PWM on the sign of the
sliding variable), so one stop can move by a cycle when anything changes; the figures are
medians over noise seeds, as a road test would be repeated.
"""

from __future__ import annotations

import statistics

import numpy as np
import pytest

from motoabs_ros.sim.closedloop import run_stop
from motoabs_ros.sim.paper import ROWS, row_scenario
from motoabs_ros.sim.scenario import configure

ABS_ROWS = [r for r in ROWS if r.control != "off"]
#: Medians over this many noise seeds (the spread across seeds is 3-6 % for P1R4).
SEEDS = range(1, 12)
#: Largest move of the median stop when the sub-step is halved or quartered, by law
#: (measured: P1R4 +0.3 % / +1.2 % asphalt, +0.2 % / +0.7 % slippery; SMC-PWM +0.5 % / +0.4 %
#: asphalt, +0.04 % / +0.06 % slippery; scripts/closed_loop_figures.py).
STEP_BOUND = {"p1r4": 0.02, "smc_pwm": 0.0075}


def _median_stop(cfgs, controller: str, ecu_cfg) -> float:
    return statistics.median(
        run_stop(cfg, ecu_cfg.make(controller), record=False).distance_m for cfg in cfgs
    )


@pytest.mark.sweep  # untraced: conftest
@pytest.mark.parametrize("row", ABS_ROWS, ids=lambda r: r.programme)
def test_halving_and_quartering_the_step_with_the_abs_in_the_loop(plant_cfg, ecu_cfg, row):
    medians = []
    for divisor in (1, 2, 4):
        cfgs = []
        for seed in SEEDS:
            cfg = plant_cfg.with_scenario(**row_scenario(row, seed))
            cfgs.append(cfg.with_step(cfg.params.integration.step_s / divisor))
        medians.append(_median_stop(cfgs, row.control, ecu_cfg))
    nominal = medians[0]
    for finer in medians[1:]:
        assert abs(finer / nominal - 1.0) < STEP_BOUND[row.control], medians


def _neighbours(plant_cfg, ecu_cfg, row, **vary):
    """Median stops (m) along one scenario value, the others as the row has them."""
    ((key, values),) = vary.items()
    out = []
    for value in values:
        cfgs = []
        for seed in SEEDS[:7]:
            scenario = {
                "road": row.surface,
                "v0_kmh": row.v0_kmh,
                "rider": row.programme,
                "controller": row.control,
                "seed": seed,
                "noise": True,
                key: value,
            }
            cfgs.append(configure(plant_cfg, ecu_cfg, scenario)[0])
        out.append(_median_stop(cfgs, row.control, ecu_cfg))
    return np.array(out)


@pytest.mark.sweep  # untraced: conftest
@pytest.mark.parametrize("row", ABS_ROWS, ids=lambda r: r.programme)
def test_the_stop_grows_smoothly_with_the_start_speed(plant_cfg, ecu_cfg, row):
    # v0 - 5 .. v0 + 5 km/h by 1 km/h. Braking at a steady deceleration a, d = v^2 / (2 a):
    # one km/h more adds about 2 d / v0 per km/h (0.46 m at 65 km/h, 0.51 m at 45 km/h).
    # Bound: every step between neighbours under twice the mean step and no step backwards
    # by more than 0.1 m (measured: largest 1.7x the mean, P1R4 asphalt; one -0.04 m).
    speeds = row.v0_kmh + np.arange(-5.0, 6.0)
    d = _neighbours(plant_cfg, ecu_cfg, row, v0_kmh=list(speeds))
    steps = np.diff(d)
    expected = 2.0 * d[5] / row.v0_kmh
    assert 0.7 * expected < steps.mean() < 1.3 * expected, (steps.mean(), expected)
    assert steps.max() < 2.0 * steps.mean(), d
    assert steps.min() > -0.1, d


@pytest.mark.sweep  # untraced: conftest
@pytest.mark.parametrize("row", ABS_ROWS, ids=lambda r: r.programme)
def test_the_abs_stop_barely_moves_with_the_rider_s_squeeze(plant_cfg, ecu_cfg, row):
    # rider pressures x 0.90 .. 1.10 by 0.02: with the ABS on, the tyre, not the hand, sets the
    # stop. Bound: no step between neighbours above 5 % of the nominal stop and the whole range
    # within 7 % for SMC-PWM; P1R4, whose apply phase lets the lever's pressure through until
    # the wheel decelerates, within 10 % (measured on the slippery floor 9.2 %: 11.57 m at x0.90
    # to 12.67 m at x1.08; scripts/closed_loop_figures.py).
    scales = list(1.0 + np.arange(-10, 11, 2) / 100.0)
    d = _neighbours(plant_cfg, ecu_cfg, row, rider_scale=scales)
    nominal = d[5]
    assert np.abs(np.diff(d)).max() < 0.05 * nominal, d
    assert d.max() - d.min() < (0.10 if row.control == "p1r4" else 0.07) * nominal, d
