"""The paper comparison: Tables 3 and 4 within the bounds, or flagged with the argument."""

from __future__ import annotations

import pytest

from motoabs_ros.sim.paper import DISTANCE_TOL, ROWS, TIME_TOL_S, compare


@pytest.fixture(scope="module")
def results(plant_cfg, ecu_cfg):
    return compare(plant_cfg, ecu_cfg)


def _row(results, table, surface, control, lever, v0):
    return next(
        r
        for r in results
        if (r["table"], r["surface"], r["control"], r["lever"], r["v0_kmh"])
        == (table, surface, control, lever, v0)
    )


#: Rows the current calibration misses; open work, reported by pytest as xfail (not hidden).
KNOWN_MISSES: dict[tuple, str] = {}


def _params():
    for row in ROWS:
        key = (row.table, row.surface, row.control, row.lever, row.v0_kmh)
        marks = (
            [pytest.mark.xfail(reason=KNOWN_MISSES[key], strict=False)]
            if key in KNOWN_MISSES
            else []
        )
        yield pytest.param(key, marks=marks, id="-".join(str(k) for k in key))


def test_there_are_fourteen_rows(results):
    assert len(results) == len(ROWS) == 14


@pytest.mark.parametrize("key", list(_params()))
def test_row_is_within_bounds_or_flagged_inconsistent_with_a_reason(results, key):
    r = _row(results, *key)
    if r.get("inconsistent"):
        assert r["control"] == "off" and len(r["why"]) > 40
        return
    assert abs(r["ours"]["distance_m"] / r["paper"]["distance_m"] - 1.0) <= DISTANCE_TOL, r
    if "time_s" in r["paper"]:
        assert abs(r["ours"]["time_s"] - r["paper"]["time_s"]) <= TIME_TOL_S, r


def test_abs_and_locked_rows_of_table_4_are_never_excused(results):
    for r in results:
        if r["table"] == 4 and r["lever"] in ("moderate", "locked"):
            assert not r.get("inconsistent"), r


def test_most_rows_are_reproduced(results):
    flagged = [r for r in results if r.get("inconsistent")]
    assert len(flagged) <= 3


@pytest.mark.parametrize("surface,v0", [("asphalt", 65.0), ("slippery", 45.0)])
def test_smc_beats_p1r4_beats_no_abs(results, surface, v0):
    smc = _row(results, 4, surface, "smc_pwm", "moderate", v0)["ours"]["distance_m"]
    p1r4 = _row(results, 4, surface, "p1r4", "moderate", v0)["ours"]["distance_m"]
    locked = _row(results, 4, surface, "off", "locked", v0)["ours"]["distance_m"]
    moderate_off = next(
        r
        for r in results
        if r["surface"] == surface
        and r["control"] == "off"
        and r["lever"] == "moderate"
        and r["v0_kmh"] == v0
    )["ours"]["distance_m"]
    assert smc < p1r4 < min(locked, moderate_off)


def test_json_rows_carry_the_documented_fields(results):
    for r in results:
        assert {"table", "surface", "control", "lever", "v0_kmh", "paper", "ours"} <= set(r)
        assert set(r["ours"]) == {"time_s", "distance_m", "decel_mps2"}
        assert "distance_m" in r["paper"]
        if r["table"] == 4:
            assert set(r["paper"]) == {"time_s", "distance_m", "decel_mps2"}
