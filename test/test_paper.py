"""The paper comparison: Tables 3 and 4, each row with its own rider input, ABS rows as medians
over noise seeds, the rows beyond the tip-over limit marked from the paper's own numbers."""

from __future__ import annotations

import pytest
from conftest import load_script

from motoabs_ros.ecu.ecu import ecu_config_from_params
from motoabs_ros.model.bike import GRAVITY_MPS2, loads
from motoabs_ros.model.plant import load_plant_config
from motoabs_ros.sim.paper import (
    DEFAULT_SEEDS,
    DISTANCE_TOL,
    ROWS,
    TABLE4,
    TIME_TOL_S,
    compare,
    lift_limited_distance_m,
    row_stops,
    stop_figures,
    sustained_limit_mps2,
    without_pitch,
)


@pytest.fixture(scope="module")
def results(plant_cfg, ecu_cfg):
    return compare(plant_cfg, ecu_cfg)


def _key(r):
    return (r["table"], r["surface"], r["control"], r["lever"], r["v0_kmh"])


def _row(results, *key):
    return next(r for r in results if _key(r) == key)


def _params(select):
    for row in ROWS:
        key = (row.table, row.surface, row.control, row.lever, row.v0_kmh)
        if not select(row):
            continue
        yield pytest.param(key, id="-".join(str(k) for k in key))


def test_fourteen_rows_each_with_its_own_rider_input(results, plant_cfg):
    assert len(results) == len(ROWS) == 14
    programmes = {row.programme for row in ROWS}
    assert len(programmes) == 14 and programmes <= set(plant_cfg.levers)


def _reachable(row):
    return row.mean_decel_mps2() <= sustained_limit_mps2(
        load_plant_config().params.bike, row.v0_kmh
    )


@pytest.mark.parametrize("key", list(_params(_reachable)))
def test_row_within_one_percent_and_30_ms(results, key):
    # at rest, distance within 1 %, time (where the paper gives one) within 0.03 s, and not
    # beyond the tip-over limit
    r = _row(results, *key)
    assert not r["beyond_tip_over"]
    assert r["ours"]["tipped_over"] == 0, r
    assert abs(r["ours"]["distance_m"] / r["paper"]["distance_m"] - 1.0) <= DISTANCE_TOL, r
    if "time_s" in r["paper"]:
        assert abs(r["ours"]["time_s"] - r["paper"]["time_s"]) <= TIME_TOL_S, r


def test_every_reachable_row_is_checked_the_locked_wheel_rows_too(results):
    reachable = [r for r in results if not r["beyond_tip_over"]]
    assert len(reachable) == 10
    assert {(r["surface"], r["lever"]) for r in reachable} >= {
        ("asphalt", "locked"),
        ("slippery", "locked"),
    }


def test_on_asphalt_the_locked_wheel_stops_within_a_few_percent_of_the_lift_limited_bound(
    results, plant_cfg
):
    """Why SMC-PWM does not beat the locked wheel on asphalt (the xfail below): the locked
    wheel brakes near the lift limit (the paper's own row asks for mu = a / g at La / HG), so the
    SMC-PWM row's squeeze leaves an ABS under 1.5 % to gain over it even at the limit itself
    (the lift-limited bound), and the guard holds 2 % below that limit. The bound is a true
    lower bound: every ABS row of either surface stops longer than its squeeze's bound."""
    b = plant_cfg.params.bike
    locked = next(row for row in ROWS if row.table == 4 and row.surface == "asphalt")
    assert locked.lever == "locked"
    front_arm_m = b.wheelbase_m - b.cg_to_rear_m
    assert abs(locked.decel_mps2 / GRAVITY_MPS2 - front_arm_m / b.cg_height_m) < 0.05
    smc = next(r for r in TABLE4 if r.surface == "asphalt" and r.control == "smc_pwm")
    bound = lift_limited_distance_m(plant_cfg, smc)
    ours_locked = _row(results, 4, "asphalt", "off", "locked", 65.0)["ours"]["distance_m"]
    assert 0.0 < ours_locked / bound - 1.0 < 0.015
    for row in TABLE4:
        if row.control != "off":
            r = _row(results, 4, row.surface, row.control, row.lever, row.v0_kmh)
            ours = r["ours"]["distance_m"]
            assert ours > lift_limited_distance_m(plant_cfg, row), row.programme


def test_in_the_papers_own_model_the_asphalt_ordering_holds_and_with_pitch_the_bounds_reverse_it(
    plant_cfg, ecu_cfg
):
    """The asphalt ordering in the model the paper computed with (no pitch, so nothing for a
    lift guard to do): SMC-PWM < P1R4 < every Table 4 stop without ABS. With pitch the lift
    limit decides these stops, and the shortest stop any ABS could make from each row's own
    squeeze (the lift-limited bound) orders the rows the other way round: the locked-wheel
    row's quick grab, then P1R4's, then SMC-PWM's (README, "Pitch and the rear lift")."""
    flat = without_pitch(plant_cfg)
    unguarded = ecu_config_from_params({**ecu_cfg.flat, "lift.enabled": False})
    asphalt = {(r.control, r.lever): r for r in TABLE4 if r.surface == "asphalt"}
    ours = {
        key: stop_figures(row_stops(row, flat, unguarded, DEFAULT_SEEDS))["distance_m"]
        for key, row in asphalt.items()
    }
    no_abs = min(d for (control, _), d in ours.items() if control == "off")
    assert ours["smc_pwm", "moderate"] < ours["p1r4", "moderate"] < no_abs
    bound = {key: lift_limited_distance_m(plant_cfg, row) for key, row in asphalt.items()}
    assert bound["off", "locked"] < bound["p1r4", "moderate"] < bound["smc_pwm", "moderate"]


def test_a_rider_under_a_centimetre_higher_leaves_no_abs_a_stop_shorter_than_the_locked_wheel(
    results, plant_cfg
):
    """The README's robustness figure (scripts/pitch_report.py): the centre-of-mass rise at
    which the lift-limited bound from an asphalt ABS row's squeeze reaches the locked-wheel
    stop. An ABS that keeps the rear down for a rider that much higher than Table 1's cannot beat
    the locked wheel however well it rides its limit."""
    report = load_script("pitch_report")
    locked = _row(results, 4, "asphalt", "off", "locked", 65.0)["ours"]["distance_m"]
    for row in TABLE4:
        if row.surface != "asphalt" or row.control == "off":
            continue
        rise = report.rise_to_reach_m(plant_cfg, row, locked)
        assert 0.0 < rise < 0.011, row.programme
        # the bisection's answer: at the rise the bound reaches the stop, 0.2 mm lower it does not
        assert lift_limited_distance_m(report.higher_rider(plant_cfg, rise), row) >= locked
        below = report.higher_rider(plant_cfg, rise - 2e-4)
        assert lift_limited_distance_m(below, row) < locked
    # a higher rider lowers the lift limit and so lengthens the bound
    smc = next(r for r in TABLE4 if r.surface == "asphalt" and r.control == "smc_pwm")
    assert lift_limited_distance_m(report.higher_rider(plant_cfg, 0.01), smc) > (
        lift_limited_distance_m(plant_cfg, smc)
    )


def test_sustained_limit_is_where_the_rear_unloads(plant_cfg):
    # at standstill (no wind) the limit is g La / HG, and eq. 4 unloads the rear exactly there
    b = plant_cfg.params.bike
    limit = sustained_limit_mps2(b, 0.0)
    assert limit == pytest.approx(GRAVITY_MPS2 * b.cg_to_front_m / b.cg_height_m)
    mu = limit * b.mass_kg / (b.mass_kg * GRAVITY_MPS2)  # the front carries the whole weight
    assert loads(b, 0.0, mu * 1.001, 0.0).lifted and not loads(b, 0.0, mu * 0.999, 0.0).lifted
    # wind pitches the bike back, so a faster stop may brake a little harder
    assert sustained_limit_mps2(b, 65.0) > limit


def test_rows_beyond_the_tip_over_limit_are_reported_with_both_figures(results):
    beyond = [r for r in results if r["beyond_tip_over"]]
    assert beyond, "Table 1's geometry puts the asphalt ABS rows beyond the limit"
    for r in beyond:
        # the paper's mean deceleration exceeds what the bike sustains with the rear down...
        paper = r["paper"].get("decel_mps2") or (r["v0_kmh"] / 3.6) ** 2 / (
            2 * r["paper"]["distance_m"]
        )
        assert paper > r["sustained_limit_mps2"]
        # ...ours stays within it, and the same stop without pitch is given beside it
        assert r["ours"]["decel_mps2"] <= r["sustained_limit_mps2"] + 0.05, r
        assert r["without_pitch"]["distance_m"] > 0.0


@pytest.mark.parametrize("surface,v0", [("asphalt", 65.0), ("slippery", 45.0)])
def test_smc_beats_p1r4(results, surface, v0):
    smc = _row(results, 4, surface, "smc_pwm", "moderate", v0)["ours"]["distance_m"]
    p1r4 = _row(results, 4, surface, "p1r4", "moderate", v0)["ours"]["distance_m"]
    assert smc < p1r4


def test_no_paper_row_tips_the_bike_over(results):
    assert all(r["ours"]["tipped_over"] == 0 for r in results), [
        _key(r) for r in results if r["ours"]["tipped_over"]
    ]


@pytest.mark.parametrize(
    "surface,v0",
    [
        pytest.param(
            "asphalt",
            65.0,
            marks=pytest.mark.xfail(
                strict=True,
                reason="the locked wheel brakes at the lift limit itself (14.09 m): no ABS that "
                "keeps the rear down for a rider 7.6 mm higher can beat it; without pitch the "
                "ordering holds (README)",
            ),
        ),
        ("slippery", 45.0),
    ],
)
def test_smc_beats_p1r4_beats_no_abs(results, surface, v0):
    smc = _row(results, 4, surface, "smc_pwm", "moderate", v0)["ours"]["distance_m"]
    p1r4 = _row(results, 4, surface, "p1r4", "moderate", v0)["ours"]["distance_m"]
    # Table 4's comparison: the locked wheel and the low lever without ABS (Table 3's moderate
    # stops are not in it: the paper's own asphalt one, 13.45 m, is shorter than its P1R4 stop)
    no_abs = [
        r["ours"]["distance_m"]
        for r in results
        if r["table"] == 4 and r["surface"] == surface and r["control"] == "off"
    ]
    assert smc < p1r4 < min(no_abs)


def test_abs_rows_are_medians_over_the_seeds(results):
    for r in results:
        o = r["ours"]
        if r["control"] == "off":
            assert o["stops"] == 1
        else:
            assert o["stops"] == DEFAULT_SEEDS
            lo, hi = o["distance_spread_m"]
            assert lo <= o["distance_m"] <= hi


def test_json_rows_carry_the_documented_fields(results):
    for r in results:
        assert {
            "table",
            "surface",
            "control",
            "lever",
            "v0_kmh",
            "paper",
            "experiment",
            "ours",
            "without_pitch",
            "beyond_tip_over",
            "sustained_limit_mps2",
        } <= set(r)
        assert {"time_s", "distance_m", "decel_mps2", "stops", "tipped_over"} <= set(r["ours"])
        if r["table"] == 4:
            assert set(r["paper"]) == {"time_s", "distance_m", "decel_mps2"}
        if r["table"] == 3:
            assert set(r["experiment"]) == {"time_s", "distance_m", "decel_mps2"}


@pytest.mark.sweep  # untraced: conftest
def test_halving_the_step_moves_every_row_by_under_half_a_percent(plant_cfg, ecu_cfg):
    # closed-loop rows included, as medians over the same seeds (5)
    fine = plant_cfg.with_step(plant_cfg.params.integration.step_s / 2)
    coarse_rows = compare(plant_cfg, ecu_cfg, seeds=5)
    fine_rows = compare(fine, ecu_cfg, seeds=5)
    for a, b in zip(coarse_rows, fine_rows):
        key = (a["table"], a["surface"], a["control"], a["lever"], a["v0_kmh"])
        assert abs(b["ours"]["distance_m"] / a["ours"]["distance_m"] - 1.0) < 0.005, key
