"""Tyre identification (identify/): points against hand-computed samples, the fits on points of a
known curve, the CSV path, and the bad inputs (one line, exit 2, nothing written)."""

from __future__ import annotations

import dataclasses
import math
import re
from pathlib import Path

import numpy as np
import pytest

from motoabs_ros import cli
from motoabs_ros.errors import IdentifyError
from motoabs_ros.identify.compare import Region, covered, curve_difference
from motoabs_ros.identify.config import GENES, load_identify_config
from motoabs_ros.identify.fit import fit_ga, fit_lsq, measure_shape, tyre_of
from motoabs_ros.identify.points import (
    FIRST_SAMPLE,
    MISSING,
    REAR_UP,
    SLOW,
    Points,
    points_from_samples,
    read_points_csv,
    vehicle_speed,
    write_points_csv,
)
from motoabs_ros.model.tyre import adhesion
from motoabs_ros.signals import SensorSample

TICK = 0.01
R = 0.215  # Table 1 wheel radius


@pytest.fixture(scope="module")
def icfg():
    return load_identify_config()


@pytest.fixture(scope="module")
def small_ga(icfg):
    """A GA small enough for the suite (the full one runs in benchmarks/bench_identify.py)."""
    ga = dataclasses.replace(
        icfg.ga, population=120, parents=36, generations=200, passes=1, islands=1
    )
    return dataclasses.replace(icfg, ga=ga)


def braking(
    n: int, decel: float, slip: float, v0: float = 10.0, bias: float = 0.0, rear_extra=None
) -> list[SensorSample]:
    """Samples of a stop at constant deceleration with the front wheel at a constant slip: every
    reading a window mean, as the plant's sensors give them (exact, no quantisation)."""
    out = []
    for k in range(n):
        v_mid = v0 - decel * (k * TICK - TICK / 2.0) if k else v0
        rear = v_mid + (rear_extra(k) if rear_extra else 0.0)
        out.append(
            SensorSample(
                k * TICK,
                v_mid * (1.0 - slip) / R if k else v0 / R,
                rear / R,
                -(decel if k else 0.0) + bias,
                5e6,
                4e6,
            )
        )
    return out


def test_a_point_is_the_hand_computed_mu_slip_and_speed(plant_cfg, icfg):
    bike = plant_cfg.params.bike
    pts = points_from_samples(braking(40, 6.0, 0.1), bike, 10**6, icfg.points, TICK)
    # sample 10: the window from 0.09 to 0.10 s, its middle at 0.095 s
    v = 10.0 - 6.0 * 0.095  # 9.43 m/s
    wind = 0.15 * v * v  # Table 1: Fw = 0.15 V^2
    nf = (160.0 * 9.81 * 0.5 + 160.0 * 6.0 * 0.58 - wind * 0.8) / 1.2  # eq. 4 with Hw = 0.8 m
    nr = 160.0 * 9.81 - nf
    mu = (160.0 * 6.0 - wind - 0.012 * nr) / nf  # longitudinal balance, rear rolling 0.012
    i = 9  # the first sample makes no point
    assert pts.speed_mps[i] == pytest.approx(v, abs=1e-9)
    assert pts.slip[i] == pytest.approx(0.1, abs=1e-9)
    assert pts.mu[i] == pytest.approx(mu, rel=1e-9)
    assert mu == pytest.approx(0.8486, abs=1e-4)  # the same by hand on paper
    assert pts.left_out[FIRST_SAMPLE] == 1 and len(pts) == 39


def test_the_accelerometer_bias_and_start_speed_are_taken_from_the_rolling_rear_wheel(
    plant_cfg, icfg
):
    samples = braking(100, 5.0, 0.05, v0=12.0, bias=0.3)
    decel = np.array([-s.accel_x_mps2 for s in samples])
    rear = np.array([s.rear_wheel_radps * R for s in samples])
    v = vehicle_speed(decel, rear, TICK, 0.1, 1.0)
    truth = np.array([12.0] + [12.0 - 5.0 * (k * TICK - TICK / 2.0) for k in range(1, 100)])
    # the raw integral drifts by 0.3 m/s^2 x 1 s; anchored, it is the truth
    assert np.max(np.abs(v - truth)) < 1e-9
    raw = rear[0] - np.cumsum(decel) * TICK
    assert np.max(np.abs(raw - truth)) > 0.2


def test_samples_without_a_meaningful_point_are_left_out_and_counted(plant_cfg, icfg):
    bike = plant_cfg.params.bike
    samples = braking(190, 6.0, 0.1, rear_extra=lambda k: 1.0 if 50 <= k < 60 else 0.0)
    samples[20] = dataclasses.replace(samples[20], accel_x_mps2=None)
    pts = points_from_samples(samples, bike, 10**6, icfg.points, TICK)
    assert pts.left_out[REAR_UP] == 10
    assert pts.left_out[MISSING] == 1
    # 10 m/s at 6 m/s^2: below 5 km/h from t = (10 - 1.389) / 6 = 1.435 s on, sample 144
    assert pts.left_out[SLOW] == 190 - 144
    assert pts.left_out[FIRST_SAMPLE] == 1
    assert len(pts) + sum(pts.left_out.values()) == 190


def test_the_rear_wheel_lifted_by_eq4_itself_makes_no_point(plant_cfg, icfg):
    # 12.5 m/s^2 leaves the rear no load by eq. 4 (g La / HG = 11.8): the bike pitches
    pts = points_from_samples(
        braking(40, 12.5, 1.0), plant_cfg.params.bike, 10**6, icfg.points, TICK
    )
    assert len(pts) == 0 and pts.left_out[REAR_UP] == 39


def known_points(tyre, n: int = 1500, noise: float = 0.005, seed: int = 3) -> Points:
    """Points on ``tyre``'s curve over slip 0-1 and 2-18 m/s, with noise on mu."""
    rng = np.random.default_rng(seed)
    s = np.concatenate([rng.uniform(0.0, 1.0, n - n // 4), np.ones(n // 4)])
    v = rng.uniform(2.0, 18.0, n)
    mu = np.asarray(adhesion(tyre, s, v)) + rng.normal(0.0, noise, n)
    return Points(s, v, mu, np.zeros(n))


def test_the_four_shape_values_are_measured_from_the_points(plant_cfg):
    tyre = plant_cfg.surfaces["slippery"]
    shape = measure_shape(known_points(tyre, n=4000, noise=0.002))
    # the peak at rest (eq. 7's D at Vv = 0) and where it lies, measured, not fitted; the locked
    # wheel's grip at rest is the curve's own at full slip (0.89 for this tyre, whose mu_s, the
    # shape's large-slip asymptote, is 0.76: the fit starts mu_s from the measured grip)
    assert shape.mu_max == pytest.approx(tyre.mu_max, abs=0.03)
    assert shape.slip_peak == pytest.approx(tyre.slip_peak, abs=0.05)
    assert shape.mu_s == pytest.approx(float(adhesion(tyre, 1.0, 0.0)), abs=0.05)
    assert shape.c3 == pytest.approx(tyre.c3, abs=0.003)


@pytest.mark.slow  # conftest: not in the quick tier
@pytest.mark.parametrize("surface", ["asphalt", "slippery"])
def test_both_fits_find_a_known_curve_again(plant_cfg, small_ga, surface):
    tyre = plant_cfg.surfaces[surface]
    pts = known_points(tyre)
    region = covered(pts, small_ga.cover, 2.0)
    assert len(region.cells) > 200
    ga = fit_ga(pts, small_ga)
    lsq = fit_lsq(pts, small_ga)
    for fit in (ga, lsq):
        d = curve_difference(fit.tyre, tyre, region)
        assert d["max_abs"] < 0.05 and d["rms"] < 0.01, (fit.method, d)
        assert 0.004 < fit.rms < 0.008, fit.rms  # near the 0.005 of noise put on the points


@pytest.mark.slow  # conftest: not in the quick tier
def test_the_same_seed_gives_the_same_tyre_and_another_a_different_search(plant_cfg, small_ga):
    pts = known_points(plant_cfg.surfaces["slippery"], n=600)
    short = dataclasses.replace(small_ga, ga=dataclasses.replace(small_ga.ga, generations=50))
    a, b, c = fit_ga(pts, short, 5), fit_ga(pts, short, 5), fit_ga(pts, short, 6)
    assert a.values() == b.values()
    assert a.values() != c.values()


def test_the_polish_brings_the_seeds_together_and_never_raises_the_cost(plant_cfg, small_ga):
    """ga.polish: the GA's best taken down its valley by least squares. Two short GA runs end
    apart; polished, their curves agree far more closely, each at no higher cost."""
    tyre = plant_cfg.surfaces["asphalt"]
    pts = known_points(tyre, n=800)
    short = dataclasses.replace(small_ga, ga=dataclasses.replace(small_ga.ga, generations=40))
    runs = [fit_ga(pts, short, seed) for seed in (5, 6)]
    region = covered(pts, short.cover, 2.0)
    s, v = region.grid()

    def apart(genes_a, genes_b) -> float:
        return float(
            np.abs(adhesion(tyre_of(genes_a), s, v) - adhesion(tyre_of(genes_b), s, v)).max()
        )

    raw = [r.unpolished for r in runs]
    assert raw[0] is not None and raw[1] is not None
    before, after = apart(raw[0], raw[1]), apart(runs[0].genes, runs[1].genes)
    assert after < 0.2 * before, (before, after)
    for r in runs:  # the GA's last best, then the polished cost, on the same objective
        assert r.history[-1] <= r.history[-2] and r.cost == pytest.approx(r.history[-1])
    off = dataclasses.replace(short, ga=dataclasses.replace(short.ga, polish=False))
    plain = fit_ga(pts, off, 5)
    assert plain.unpolished is None
    np.testing.assert_array_equal(plain.genes, runs[0].unpolished)


def test_outliers_pull_the_robust_fit_little(plant_cfg, small_ga):
    tyre = plant_cfg.surfaces["slippery"]
    pts = known_points(tyre)
    rng = np.random.default_rng(9)
    bad = rng.choice(len(pts), len(pts) // 20, replace=False)  # 5 % of the points
    pts.mu[bad] = rng.uniform(0.0, 1.5, bad.size)
    region = covered(pts, small_ga.cover, 2.0)
    d = curve_difference(fit_lsq(pts, small_ga).tyre, tyre, region)
    assert d["max_abs"] < 0.05 and d["rms"] < 0.015, d


def test_a_points_csv_reads_back_what_was_written(tmp_path):
    pts = Points(np.array([0.0, 0.5]), np.array([3.0, 4.0]), np.array([0.1, 0.9]), np.zeros(2))
    back = read_points_csv(write_points_csv(pts, tmp_path / "p.csv"))
    assert back.slip.tolist() == [0.0, 0.5] and back.mu.tolist() == [0.1, 0.9]


@pytest.mark.parametrize(
    "text,words",
    [
        ("slip,mu\n0.1,0.5\n", "column 'speed_mps' is missing"),
        ("slip,speed_mps,mu\n0.1,3.0,nan\n", "line 2, mu: 'nan' is not finite"),
        ("slip,speed_mps,mu\n0.1,,0.5\n", "line 2, speed_mps: '' is not a number"),
        ("", "no rows"),
    ],
)
def test_a_bad_csv_is_one_line_exit_2_and_no_tyre_file(tmp_path, capsys, text, words):
    f = tmp_path / "p.csv"
    f.write_text(text)
    out = tmp_path / "tyre.yaml"
    status = cli.main(
        ["identify", "--points", str(f), "--surface-name", "mine", "--out", str(out)]
    )
    err = capsys.readouterr().err.strip().splitlines()
    assert status == 2 and len(err) == 1 and words in err[0], err
    assert not out.exists()


def test_too_few_points_are_refused_with_the_minimum(tmp_path, capsys, plant_cfg, icfg):
    pts = known_points(plant_cfg.surfaces["slippery"], n=icfg.points.min_points - 1)
    f = write_points_csv(pts, tmp_path / "p.csv")
    out = tmp_path / "tyre.yaml"
    status = cli.main(["identify", "--points", str(f), "--surface-name", "x", "--out", str(out)])
    err = capsys.readouterr().err
    assert status == 2 and f"at least {icfg.points.min_points}" in err and not out.exists()


@pytest.mark.slow  # conftest: not in the quick tier
def test_points_from_a_csv_give_a_tyre_file_the_plant_can_brake_on(tmp_path, capsys, plant_cfg):
    pts = known_points(plant_cfg.surfaces["slippery"])
    f = write_points_csv(pts, tmp_path / "p.csv")
    cfg = tmp_path / "identify.yaml"
    shipped = (Path(cli.__file__).parent.parent / "config" / "identify.yaml").read_text()
    cfg.write_text(re.sub(r"generations: \d+", "generations: 60", shipped))
    out = tmp_path / "tyre.yaml"
    argv = ["identify", "--points", str(f), "--surface-name", "mine", "--out", str(out)]
    assert cli.main([*argv, "--identify-config", str(cfg), "--json"]) == 0
    import json

    result = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    assert set(result["values"]) == set(GENES) and result["points"]["used"] == len(pts)
    assert "against_truth" not in result  # points from elsewhere: no plant to score against
    status = cli.main(
        [
            "--plant-config",
            str(Path(cli.__file__).parent.parent / "config" / "plant.yaml"),
            "--plant-config",
            str(out),
            "simulate",
            "--surface",
            "mine",
            "--v0-kmh",
            "40.0",
            "--json",
        ]
    )
    stop = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    assert status in (0, 3) and 5.0 < stop["distance_m"] < 30.0


def test_a_covered_region_counts_only_cells_with_points():
    pts = Points(
        np.array([0.01, 0.02, 0.03, 0.5]),
        np.array([3.0, 3.1, 3.2, 3.0]),
        np.zeros(4),
        np.zeros(4),
    )
    from motoabs_ros.identify.config import CoverParams

    region = covered(pts, CoverParams(0.05, 5.0, 3), 1.0)
    dv = 5.0 / 3.6  # the three points at 3.0-3.2 m/s share the cell 2.78-4.17 m/s
    assert len(region.cells) == 1
    assert region.cells[0] == pytest.approx((0.0, 0.05, 2 * dv, 3 * dv))
    empty = Region((), 0)
    assert math.isnan(curve_difference(None, None, empty)["max_abs"])  # type: ignore[arg-type]


def test_a_tyre_the_plant_would_refuse_is_never_written(plant_cfg, small_ga):
    from motoabs_ros.errors import ConfigError
    from motoabs_ros.identify.chain import tyre_document

    pts = known_points(plant_cfg.surfaces["slippery"], n=300)
    fit = fit_lsq(pts, small_ga)
    assert fit.tyre.mu_s <= fit.tyre.mu_max  # least squares carries the constraint too
    bad = dataclasses.replace(fit, tyre=dataclasses.replace(fit.tyre, mu_s=fit.tyre.mu_max + 0.1))
    with pytest.raises(ConfigError, match="exceeds mu_max"):
        tyre_document("mine", bad, pts, "test")


def test_a_stop_of_one_sample_or_no_rear_wheel_makes_no_point(plant_cfg, icfg):
    bike = plant_cfg.params.bike
    one = points_from_samples(braking(1, 6.0, 0.1), bike, 10**6, icfg.points, TICK)
    assert len(one) == 0 and one.left_out == {FIRST_SAMPLE: 1}
    assert one.region() == {"slip": [], "speed_mps": []}
    # the vehicle speed is anchored on the rolling rear wheel: without it, no speed at all
    with pytest.raises(IdentifyError, match="no rear-wheel readings"):
        vehicle_speed(np.full(20, 6.0), np.full(20, np.nan), TICK, 0.1, 1.0)


def test_points_from_elsewhere_may_leave_the_slip_spread_out(tmp_path):
    path = tmp_path / "p.csv"
    path.write_text("slip,speed_mps,mu,slip_sigma\n0.1,10.0,0.8,\n0.2,9.0,0.9,0.01\n")
    pts = read_points_csv(path)
    assert list(pts.slip) == [0.1, 0.2] and list(pts.mu) == [0.8, 0.9]
    assert list(pts.slip_sigma) == [0.0, 0.01]  # an empty cell: an exact slip
    with pytest.raises(IdentifyError, match="no such file; give a CSV of points"):
        read_points_csv(tmp_path / "none.csv")


def test_the_summary_says_a_stop_went_over_the_front_wheel_instead_of_a_distance():
    from motoabs_ros.cli_identify import summary_lines

    r = {
        "surface_name": "asphalt",
        "source": "12 bag(s)",
        "method": "ga",
        "seed": 1,
        "points": {"used": 1162, "left_out": {"at rest": 3}},
        "region": {
            "slip": [0.0, 1.0],
            "speed_mps": [1.4, 19.4],
            "covered_cells": 48,
            "cells_in_span": 260,
        },
        "error": {"eq8_sum": 4.9, "rms": 0.065},
        "seconds": 1.0,
        "evaluations": 10,
        "values": {"mu_max": 1.24},
        "against_truth": {
            "max_abs": 0.023,
            "rms": 0.008,
            "table4_stops": [
                {"row": "locked", "identified_tyre_m": 8.78, "true_tyre_m": 14.27,
                 "relative": -0.38, "tipped_over": [0, 1]},
                {"row": "smc_pwm", "identified_tyre_m": 14.83, "true_tyre_m": 14.82,
                 "relative": 0.0004, "tipped_over": [0, 0]},
            ],
        },
    }  # fmt: skip
    locked, smc = summary_lines(r, Path("t.yaml"))[-2:]
    assert "over the front wheel at 8.78 m on the identified tyre" in locked
    assert "stopped in 14.27 m on the true one" in locked and "%" not in locked
    assert smc.endswith("stopped in 14.82 m on the true one (+0.04 %)")
