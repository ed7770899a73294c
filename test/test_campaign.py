"""Scenario and campaign files, the executors (serial, pool, Dask) and `motoabs campaign`."""

from __future__ import annotations

import csv
import math
import textwrap
from pathlib import Path

import numpy as np
import pytest
from test_cli import motoabs, motoabs_here

from motoabs_ros.errors import ConfigError
from motoabs_ros.sim.campaign import MAX_STOPS, execute, load_campaign
from motoabs_ros.sim.campaign_report import summary
from motoabs_ros.sim.closedloop import run_stop
from motoabs_ros.sim.scenario import apply, load_scenario

RIDER = "t4_asphalt_65_smc_pwm_moderate"


def write(tmp_path: Path, text: str, name: str = "camp.yaml") -> Path:
    path = tmp_path / name
    path.write_text(textwrap.dedent(text))
    return path


GRID = f"""\
campaign:
  name: small_grid
  base: {{rider: {RIDER}, seed: 3}}
  grid:
    road: [asphalt, "slippery:4,asphalt"]
    v0_kmh: [30.0, 50.0]
    controller: [smc_pwm, "off"]
"""

RANDOM = """\
campaign:
  name: small_random
  base: {road: slippery, controller: p1r4, v0_kmh: 45.0, rider: t4_slippery_45_p1r4_moderate}
  repeat: 6
  seed: 11
  random:
    v0_kmh: {dist: normal, mean: 0.0, sd: 2.0, min: -3.0, max: 3.0, op: add}
    rider_scale: {dist: uniform, min: 0.8, max: 1.2}
    rider_programme.ramp_s: {dist: normal, mean: 1.0, sd: 0.3, min: 0.7, max: 1.3, op: scale}
"""


def test_a_grid_run_has_one_row_per_grid_point_with_its_values(tmp_path, plant_cfg, ecu_cfg):
    camp = load_campaign(write(tmp_path, GRID), plant_cfg, ecu_cfg)
    assert camp.size == 8
    rows = execute(plant_cfg, ecu_cfg, camp.stops(plant_cfg, ecu_cfg))
    points = {(r["road"], r["v0_kmh"], r["controller"]) for r in rows}
    assert len(rows) == len(points) == 8
    assert points == {
        (road, v0, c)
        for road in ("asphalt", "slippery:4,asphalt")
        for v0 in (30.0, 50.0)
        for c in ("smc_pwm", "off")
    }
    # each row is the stop its values describe: run one of them directly
    r = next(r for r in rows if r["road"] == "slippery:4,asphalt" and r["v0_kmh"] == 50.0)
    direct = run_stop(
        plant_cfg.with_scenario(road="slippery:4,asphalt", v0_kmh=50.0, lever=RIDER, seed=3),
        ecu_cfg.make(r["controller"]),
    )
    assert r["distance_m"] == direct.distance_m
    assert all(r["error"] == "" for r in rows)
    # without ABS this squeeze pitches the bike over on asphalt from 50 km/h (from 30 it stops
    # first): a row with that outcome and no distance; every other stop ends at rest
    over = {(r["road"], r["v0_kmh"], r["controller"]) for r in rows if r["outcome"] != "stopped"}
    assert over == {("asphalt", 50.0, "off")}
    assert all(
        r["outcome"] == "tipped over" and r["distance_m"] is None
        for r in rows
        if (r["road"], r["v0_kmh"], r["controller"]) in over
    )


def test_random_draws_stay_in_their_bounds_and_repeat_with_the_campaign_seed(
    tmp_path, plant_cfg, ecu_cfg
):
    camp = load_campaign(write(tmp_path, RANDOM), plant_cfg, ecu_cfg)
    stops = camp.stops(plant_cfg, ecu_cfg)
    assert stops == camp.stops(plant_cfg, ecu_cfg)
    ramp = plant_cfg.levers["t4_slippery_45_p1r4_moderate"].ramp_s
    v0 = np.array([s["v0_kmh"] for s in stops])
    assert np.all((v0 >= 42.0) & (v0 <= 48.0)) and len(set(v0)) == 6
    scale = np.array([s["rider_scale"] for s in stops])
    assert np.all((scale >= 0.8) & (scale <= 1.2))
    ramps = np.array([s["rider_programme.ramp_s"] for s in stops]) / ramp
    assert np.all((ramps >= 0.7 - 1e-12) & (ramps <= 1.3 + 1e-12))
    assert [s["seed"] for s in stops] == [1, 2, 3, 4, 5, 6]  # the config's seed + repeat
    other = load_campaign(
        write(tmp_path, RANDOM.replace("seed: 11", "seed: 12"), "b.yaml"), plant_cfg, ecu_cfg
    )
    assert [s["v0_kmh"] for s in other.stops(plant_cfg, ecu_cfg)] != list(v0)


def test_a_scenario_file_sets_rider_gains_and_road(tmp_path, plant_cfg, ecu_cfg):
    path = write(
        tmp_path,
        f"""\
        scenario:
          road: "asphalt:5,slippery"
          v0_kmh: 50.0
          rider: {RIDER}
          rider_scale: 0.5
          rider_programme: {{ramp_s: 0.2}}
          controller: p1r4
          gains: {{p1r4: {{k1_mps2: 30.0}}}}
          seed: 4
        """,
        "sc.yaml",
    )
    values = load_scenario(path, ecu_cfg)
    cfg, ecu, name = apply(plant_cfg, ecu_cfg, values)
    prog = cfg.levers[cfg.scenario.lever]
    base = plant_cfg.levers[RIDER]
    assert prog.plateau_pa == 0.5 * base.plateau_pa and prog.ramp_s == 0.2
    assert cfg.road.text() == "asphalt:5,slippery" and cfg.scenario.seed == 4
    assert name == "p1r4" and ecu.controller.gains.k1_mps2 == 30.0
    assert ecu_cfg.make("p1r4").controller.gains.k1_mps2 != 30.0  # the shipped ECU is untouched


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("scenario: {v0_kph: 50.0}", "v0_kph: unknown scenario key; did you mean 'v0_kmh'?"),
        ("scenario: {gains: {p1r4: {k1: 3.0}}}", "the ECU config has no parameter 'p1r4.k1'"),
        ("scenario: {rider_programme: {ramp: 0.1}}", "did you mean 'rider_programme.ramp_s'?"),
        ("scenario: {v0_kmh: 50}", "v0_kmh: expected a double (write 50.0)"),
        ("scenario: {controller: off}", "expected a string (YAML reads on/off"),
        ("scenario: {rider_scale: 9.0}", "rider_scale: 9.0 is out of range"),
        ("campaign: {}", "expected 'scenario:'"),
        ("scenario: {v0_kmh: 50.0}\nnotes: x", "unknown top-level key 'notes'"),
    ],
)
def test_a_bad_scenario_file_is_one_line(tmp_path, ecu_cfg, text, message):
    with pytest.raises(ConfigError) as err:
        load_scenario(write(tmp_path, text, "sc.yaml"), ecu_cfg)
    assert message in str(err.value) and "\n" not in str(err.value)


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("scenario: {rider: grab}", "rider: unknown lever programme 'grab'; accepted:"),
        ("scenario: {gains: {smc_pwm: {boundary: 0.0}}}", "smc_pwm.boundary: 0.0 is out of range"),
    ],
)
def test_a_scenario_the_configs_refuse_is_one_line(tmp_path, plant_cfg, ecu_cfg, text, message):
    values = load_scenario(write(tmp_path, text, "sc.yaml"), ecu_cfg)
    with pytest.raises(ConfigError) as err:
        apply(plant_cfg, ecu_cfg, values)
    assert message in str(err.value) and "\n" not in str(err.value)


@pytest.mark.slow  # conftest: not in the quick tier
def test_pool_dask_and_serial_give_the_same_table(tmp_path, plant_cfg, ecu_cfg):
    from distributed import Client, LocalCluster

    camp = load_campaign(write(tmp_path, RANDOM), plant_cfg, ecu_cfg)
    stops = camp.stops(plant_cfg, ecu_cfg)
    serial = execute(plant_cfg, ecu_cfg, stops, 1)
    pool = execute(plant_cfg, ecu_cfg, stops, 2)
    with (
        LocalCluster(
            n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
        ) as cluster,
        Client(cluster) as client,
    ):
        dask = execute(plant_cfg, ecu_cfg, stops, client=client)
        dask_again = execute(plant_cfg, ecu_cfg, stops, client=client)  # scatter twice
    assert [r["stop"] for r in serial] == list(range(len(stops)))
    assert repr(serial) == repr(pool) == repr(dask) == repr(dask_again)
    assert len({r["distance_m"] for r in serial}) == len(stops)  # the draws did vary the stops


@pytest.mark.slow  # conftest: not in the quick tier
def test_the_command_writes_the_same_table_whatever_the_workers(tmp_path):
    path = write(tmp_path, RANDOM)
    one = motoabs("campaign", str(path), "--workers", "1", "--out", str(tmp_path / "one"))
    two = motoabs("campaign", str(path), "--workers", "2", "--out", str(tmp_path / "two"))
    assert one.returncode == two.returncode == 0, one.stderr + two.stderr
    assert (tmp_path / "one/stops.csv").read_bytes() == (tmp_path / "two/stops.csv").read_bytes()
    assert "6 stops" in one.stdout and "(serial)" in one.stdout and "(pool)" in two.stdout
    assert one.stderr == ""  # piped: no progress bar
    for name in ("summary.json", "campaign.yaml", "histogram_distance.png"):
        assert (tmp_path / "one" / name).stat().st_size > 0
    assert not (tmp_path / "one/heatmap_distance_m.png").exists()  # one random key, no grid


def test_the_summary_is_the_table_s_statistics_per_group(tmp_path, plant_cfg, ecu_cfg):
    camp = load_campaign(write(tmp_path, GRID), plant_cfg, ecu_cfg)
    rows = execute(plant_cfg, ecu_cfg, camp.stops(plant_cfg, ecu_cfg), 2)
    s = summary(camp, rows)
    assert s["stops"] == 8 and s["failed"] == 0 and s["group_by"] == ["road", "controller"]
    assert len(s["groups"]) == 4
    for g in s["groups"]:
        d = [
            r["distance_m"]
            for r in rows
            if r["road"] == g["group"]["road"] and r["controller"] == g["group"]["controller"]
        ]
        fig = g["figures"]["distance_m"]
        d = [x for x in d if x is not None]  # a stop over the front wheel has no distance
        # (asphalt without ABS: the stop from 50 km/h goes over the front wheel)
        assert len(d) == (1 if g["group"] == {"road": "asphalt", "controller": "off"} else 2)
        assert fig["count"] == len(d)
        assert fig["mean"] == pytest.approx(sum(d) / len(d), rel=1e-12)
        assert fig["p50"] == pytest.approx(fig["mean"], rel=1e-12)
        if len(d) == 2:
            assert fig["sd"] == pytest.approx(abs(d[0] - d[1]) / math.sqrt(2), rel=1e-9)


def test_a_histogram_counts_each_stop_once_in_bins_on_multiples_of_the_width():
    from motoabs_ros.sim.campaign_report import histogram

    h = histogram([13.49, 13.5, 13.99, 14.0, 15.2, math.nan, None], 0.5)  # type: ignore[list-item]
    assert h["edges_m"] == [13.0, 13.5, 14.0, 14.5, 15.0, 15.5]
    assert h["counts"] == [1, 2, 1, 0, 1]  # on an edge: the bin above; NaN and None left out
    assert histogram([], 0.5)["counts"] == []


def test_the_repeatability_summary_prints_each_surface_s_histogram_in_half_metres(tmp_path):
    """The shipped repeatability campaign (the paper's 50 repeated stops a surface, start speed
    and squeeze varied): its summary counts every stop of a surface once, in 0.5 m bins, and
    prints the bins beside the spread."""
    import json

    from motoabs_ros.config import config_dir

    out = tmp_path / "o"
    res = motoabs_here(
        "campaign", str(config_dir() / "campaigns" / "repeatability.yaml"), "--out", str(out)
    )
    assert res.returncode == 0, res.stderr
    groups = json.loads((out / "summary.json").read_text())["groups"]
    rows = list(csv.DictReader((out / "stops.csv").open()))
    assert [g["group"]["road"] for g in groups] == ["asphalt", "slippery"]
    for g in groups:
        h = g["distance_histogram"]
        assert h["bin_width_m"] == 0.5 and sum(h["counts"]) == g["stops"] == 50
        got = sorted(float(r["distance_m"]) for r in rows if r["road"] == g["group"]["road"])
        assert h["edges_m"][0] <= got[0] < h["edges_m"][0] + 0.5
        assert h["edges_m"][-1] - 0.5 <= got[-1] < h["edges_m"][-1]
        road = g["group"]["road"]
        assert f"{road}: stopping distance in 0.5 m bins (sd " in res.stdout
        for lo, n in zip(h["edges_m"], h["counts"], strict=False):
            assert f"{lo:7.2f}-{lo + 0.5:<7.2f} {n:4d} {'#' * n}" in res.stdout


def test_a_two_variable_grid_draws_heatmaps_and_a_histogram(tmp_path):
    text = GRID.replace("road: [asphalt, ", "mu_scale: [0.6, 1.0]\n    road: [")
    res = motoabs_here(
        "campaign",
        str(write(tmp_path, text)),
        "--out",
        str(tmp_path / "o"),
        "--bins",
        "10.0,20.0,30.0,40.0",
    )
    assert res.returncode == 0, res.stderr
    rows = list(csv.DictReader((tmp_path / "o/stops.csv").open()))
    assert len(rows) == 8 and {r["mu_scale"] for r in rows} == {"0.6", "1.0"}
    for name in (
        "heatmap_distance_m.png",
        "heatmap_slip_in_band_share.png",
        "histogram_distance.png",
    ):
        assert (tmp_path / "o" / name).read_bytes()[:4] == b"\x89PNG"


def test_a_stop_that_fails_is_a_row_with_its_error_and_the_campaign_goes_on(tmp_path, plant_cfg):
    """A rider who eases off before the peak is refused by the programme's own check: drawn at
    random, some stops have one; each is a row with that error, the others run."""
    text = f"""\
    campaign:
      base: {{road: slippery, v0_kmh: 30.0, rider: {RIDER}, controller: smc_pwm}}
      repeat: 8
      seed: 3
      random:
        rider_programme.ease_at_s: {{dist: uniform, min: 0.01, max: 0.2}}
    """
    res = motoabs_here("campaign", str(write(tmp_path, text)), "--out", str(tmp_path / "o"))
    rows = list(csv.DictReader((tmp_path / "o/stops.csv").open()))
    failed = [r for r in rows if r["error"]]
    ramp = plant_cfg.levers[RIDER].ramp_s
    expect = [r for r in rows if float(r["rider_programme.ease_at_s"]) < ramp]
    assert 0 < len(failed) == len(expect) < 8
    assert all("comes before the peak" in r["error"] and r["outcome"] == "failed" for r in failed)
    assert all(r["distance_m"] for r in rows if not r["error"])
    assert res.returncode == 1
    assert f"{len(failed)} of 8 stops failed" in res.stderr


@pytest.mark.slow  # conftest: not in the quick tier
@pytest.mark.parametrize(
    ("text", "extra", "message"),
    [
        ("grid: {road: [ice]}", (), "unknown surface 'ice'; accepted: asphalt, slippery"),
        ("grid: {road: ['asphalt:0,slippery']}", (), "has length 0 m; give a positive length"),
        ("random: {v0_kmh: {dist: normal, mean: 50.0, sd: 3.0}}", (), "needs both bounds"),
        ("random: {v0_kmh: {dist: poisson, min: 1.0, max: 2.0}}", (), "dist 'poisson' unknown"),
        (
            "random: {v0_kmh: {dist: normal, mean: 0.0, sd: 1.0, min: 8.0, max: 9.0}}",
            (),
            "hold under 1 %",
        ),
        ("random: {seed: {dist: uniform, min: 1.0, max: 2.0}}", (), "only numbers are drawn"),
        ("grid: {v0_kmh: [30.0, 30.0]}", (), "a value is listed twice"),
        (
            "grid: {v0_kmh: [30.0]}\n  random: {v0_kmh: {dist: uniform, min: 1.0, max: 2.0}}",
            (),
            "also varied in grid",
        ),
        ("repeats: 3", (), "repeats: unknown campaign key"),
        ("base: {surface: asphalt}", (), "surface: unknown scenario key"),
        ("summary: {group_by: [colour]}", (), "'colour' is not a column"),
        (
            f"repeat: {MAX_STOPS}\n  grid: {{v0_kmh: [30.0, 40.0]}}",
            (),
            f"{2 * MAX_STOPS} stops is more than {MAX_STOPS}; pass --yes",
        ),
        ("repeat: 2", ("--scheduler", "tcp://127.0.0.1:9"), "--scheduler: cannot reach"),
        ("repeat: 2", ("--workers", "0"), "--workers: 0 is out of range"),
        ("repeat: 2", ("--workers", "2", "--scheduler", "tcp://x:1"), "give one of them"),
        ("repeat: 2", ("--bins", "3.0,1.0"), "do not increase"),
        ("random: {v0_kmh: 3.0}", (), "random.v0_kmh: expected a mapping {dist: normal"),
        (
            "random: {v0_kmh: {dist: uniform, min: 1.0, max: 2.0, spread: 1.0}}",
            (),
            "unknown field 'spread'; accepted: dist, mean, sd, min, max, op",
        ),
        (
            "random: {v0_kmh: {dist: uniform, min: 1.0, max: 2.0, op: times}}",
            (),
            "op 'times' unknown; accepted: set, add, scale",
        ),
        (
            "random: {v0_kmh: {dist: uniform, min: 2.0, max: 1.0}}",
            (),
            "min 2.0 is not below max 1.0; give min < max",
        ),
        (
            "random: {v0_kmh: {dist: uniform, mean: 1.5, min: 1.0, max: 2.0}}",
            (),
            "a uniform draw has no mean or sd",
        ),
        ("random: {v0_kmh: {dist: normal, mean: 1.5, min: 1.0, max: 2.0}}", (), "needs sd"),
        ("summary: {bins: 0}", (), "bins: 0 is out of range; give 1 to 200 bins"),
        ("summary: {bin_width_m: 0.0}", (), "summary.bin_width_m: 0.0 is out of range"),
        (
            'grid: {faults: ["front_wheel:zero@99", ""]}',
            (),
            "time 99.0 s is outside the run (0 to 30.0 s)",
        ),
        ("summary: {bin_width_m: 1}", (), "summary.bin_width_m: expected a double"),
        ("summary: {bins: many}", (), "bins: 'many' is neither a count nor edges"),
        ("summary: {bins: {a: 1}}", (), "is neither a count nor edges"),
        ("name: bad name", (), "name: 'bad name'; give letters, digits"),
        ("description: [1]", (), "description: expected text"),
        ("base: [1]", (), "base: expected a scenario mapping"),
        ("cases: []", (), "cases: expected a non-empty list of scenario mappings"),
        ("grid: [1]", (), "grid: expected a mapping of key: [values]"),
        ("grid: {v0_kmh: []}", (), "grid.v0_kmh: expected a non-empty list of values"),
        ("random: [1]", (), "random: expected a mapping of key"),
        ("summary: {colour: 1}", (), "summary: expected {group_by: [keys], bins"),
        ("summary: {group_by: road}", (), "summary.group_by: expected a list of scenario keys"),
    ],
)
def test_bad_campaign_input_is_one_line_and_exit_2(tmp_path, text, extra, message):
    path = write(tmp_path, f"campaign:\n  {text}\n")
    res = motoabs_here("campaign", str(path), "--out", str(tmp_path / "o"), *extra)
    assert res.returncode == 2, res.stdout + res.stderr
    assert message in res.stderr
    assert len(res.stderr.strip().splitlines()) == 1
    assert not (tmp_path / "o").exists()  # a refusal leaves nothing behind, not even --out


def test_the_shipped_campaigns_load_and_say_what_they_run(plant_cfg, ecu_cfg):
    from motoabs_ros.config import config_dir

    sizes = {
        p.stem: load_campaign(p, plant_cfg, ecu_cfg).size
        for p in sorted((config_dir() / "campaigns").glob("*.yaml"))
    }
    assert sizes == {"mu_jump": 54, "repeatability": 100, "robustness": 1080}


SCENARIO = f"""\
scenario:
  road: "asphalt:6,slippery"
  v0_kmh: 55.0
  rider: {RIDER}
  rider_scale: 0.8
  controller: p1r4
  gains: {{p1r4: {{k1_mps2: 25.0}}}}
  seed: 3
"""


@pytest.mark.graph  # conftest: not in the quick tier
def test_a_scenario_file_runs_the_same_stop_in_process_and_through_the_graph(tmp_path):
    """The rider input and the gains of a scenario reach the nodes as parameter overrides; the
    road's segment change is in the bag."""
    from conftest import next_domain_id

    from motoabs_ros.bag.run import read_run
    from motoabs_ros.model.plant import load_plant_config

    path = write(tmp_path, SCENARIO, "sc.yaml")
    sim = motoabs("simulate", "--scenario", str(path), "--json")
    assert sim.returncode == 0, sim.stderr
    bag = tmp_path / "bag"
    run = motoabs(
        "run",
        "--scenario",
        str(path),
        "--bag",
        str(bag),
        "--no-plot",
        "--json",
        "--domain-id",
        str(next_domain_id()),
    )
    assert run.returncode == 0, run.stderr
    import json

    a = json.loads(sim.stdout)
    b = json.loads(run.stdout.strip().splitlines()[-1])
    assert a["controller"] == b["controller"] == "p1r4" and a["road"] == b["road"]
    assert a["distance_m"] == pytest.approx(b["distance_m"], abs=1e-9)
    # the same stop with the shipped gains is another stop: the gains did reach the ECU node
    plain = motoabs(
        "simulate",
        "--scenario",
        str(write(tmp_path, SCENARIO.replace("k1_mps2: 25.0", "k1_mps2: 23.0"), "b.yaml")),
        "--json",
    )
    assert json.loads(plain.stdout)["distance_m"] != a["distance_m"]
    events = [e.name for e in read_run(bag, load_plant_config()).run.events]
    assert "road slippery x1 at 6 m" in events
