"""The identification chain on a short test set recorded through the ROS graph: identify-test,
identify (points from the bags' sensors only), the tyre file, and bad bags."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest
from conftest import next_domain_id
from test_cli import motoabs, motoabs_here

from motoabs_ros.bag.reader import read_messages
from motoabs_ros.bag.writer import BagWriter
from motoabs_ros.nodes import topics as T

pytestmark = pytest.mark.graph  # every test here runs ROS 2 nodes or tools (conftest)

REPO = Path(__file__).resolve().parent.parent


@pytest.fixture(scope="module")
def test_set(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """Two short slippery-floor tests (30 and 20 km/h) through the graph."""
    out = tmp_path_factory.mktemp("identify") / "slippery"
    res = motoabs(
        "identify-test",
        "--surface",
        "slippery",
        "--out",
        str(out),
        "--speeds",
        "2",
        "--v0-kmh",
        "30.0",
        "--step-kmh",
        "10.0",
        "--domain-id",
        str(next_domain_id()),
        "--json",
    )
    assert res.returncode == 0, res.stderr + res.stdout
    bags = json.loads(res.stdout.strip().splitlines()[-1])["bags"]
    assert [Path(b).name for b in bags] == [
        "slippery_030.0kmh_identify_slippery",
        "slippery_020.0kmh_identify_slippery",
    ]
    return out


@pytest.fixture(scope="module")
def small_config(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """config/identify.yaml with a GA small enough for the suite."""
    text = (REPO / "config" / "identify.yaml").read_text()
    f = tmp_path_factory.mktemp("cfg") / "identify.yaml"
    f.write_text(
        re.sub(r"generations: \d+", "generations: 150", text.replace("islands: 2", "islands: 1"))
    )
    return f


def test_a_recorded_test_set_gives_a_tyre_close_to_the_plant_s_own(
    test_set, small_config, tmp_path
):
    out = tmp_path / "tyre.yaml"
    res = motoabs_here(
        "identify",
        str(test_set),
        "--surface-name",
        "slippery",
        "--out",
        str(out),
        "--identify-config",
        str(small_config),
        "--truth-seeds",
        "1",
        "--json",
        "--figures",
        str(tmp_path / "fig"),
        "--save-points",
        str(tmp_path / "points.csv"),
    )
    assert res.returncode == 0, res.stderr
    r = json.loads(res.stdout.strip().splitlines()[-1])
    # the figures (points, identified against the plant's own) and the points it fitted
    assert sorted(Path(f).name for f in r["figures"]) == [
        "identify_slippery_points.png",
        "identify_slippery_vs_true.png",
    ]
    assert all(Path(f).read_bytes()[:4] == b"\x89PNG" for f in r["figures"])
    saved = (tmp_path / "points.csv").read_text().splitlines()
    assert saved[0].split(",")[:3] == ["slip", "speed_mps", "mu"]
    assert len(saved) - 1 == r["points"]["used"]
    assert r["recorded_on"] == "slippery"
    # two stops from 30 and 20 km/h: points from 5 km/h up, the wheel swept from rolling to lock
    assert r["points"]["used"] > 200  # about 1.3 s + 0.8 s of braking above 5 km/h at 100 Hz
    assert r["region"]["slip"][1] == pytest.approx(1.0, abs=0.01)
    assert 5.0 / 3.6 <= r["region"]["speed_mps"][0] < 2.0
    truth = r["against_truth"]
    assert truth["max_abs"] < 0.06 and truth["rms"] < 0.015, truth
    stops = {row["row"]: row for row in truth["table4_stops"]}
    assert set(stops) == {"smc_pwm", "locked"}
    assert abs(stops["locked"]["relative"]) < 0.03, stops
    # the tyre file brakes the plant: laid over the shipped config, under its own name
    res = motoabs(
        "--plant-config",
        str(REPO / "config" / "plant.yaml"),
        "--plant-config",
        str(out),
        "simulate",
        "--surface",
        "slippery",
        "--v0-kmh",
        "30.0",
        "--json",
    )
    assert res.returncode in (0, 3), res.stderr
    assert json.loads(res.stdout.strip().splitlines()[-1])["distance_m"] > 3.0


def _without(bag: Path, topic: str, out: Path) -> Path:
    """A copy of ``bag`` with every topic but ``topic``."""
    meta = {}
    for m in read_messages(bag):
        meta.setdefault(m.topic, m.msgtype)
    qos = [{"history": 1, "depth": 1000, "reliability": 1, "durability": 2}]
    with BagWriter(out) as w:
        for name, msgtype in meta.items():
            if name != topic:
                w.add_topic(name, msgtype, qos)
        for m in read_messages(bag):
            if m.topic != topic:
                w.write(m.topic, m.data, m.log_time_ns)
    return out


def test_a_bag_without_the_accelerometer_is_refused_in_one_line(test_set, tmp_path):
    first = sorted(p for p in test_set.iterdir() if p.is_dir())[0]
    bag = _without(first, T.IMU.name, tmp_path / "no_imu")
    out = tmp_path / "tyre.yaml"
    res = motoabs_here("identify", str(bag), "--surface-name", "slippery", "--out", str(out))
    err = res.stderr.strip().splitlines()
    assert res.returncode == 2 and len(err) == 1, res.stderr
    assert "no /bike/imu messages" in err[0] and not out.exists()


def test_bags_of_one_surface_are_not_written_as_another_shipped_one(test_set, tmp_path):
    out = tmp_path / "tyre.yaml"
    res = motoabs_here("identify", str(test_set), "--surface-name", "asphalt", "--out", str(out))
    err = res.stderr.strip().splitlines()
    assert res.returncode == 2 and len(err) == 1, res.stderr
    assert "recorded on 'slippery'" in err[0] and not out.exists()


@pytest.mark.parametrize(
    "argv,words",
    [
        (["identify-test", "--surface", "ice", "--out", "x"], "no identification test for 'ice'"),
        (
            ["identify-test", "--surface", "slippery", "--out", "x", "--speeds", "9"],
            "keep them above 5.0 km/h",
        ),
        (["identify", "--surface-name", "a", "--out", "t.yaml"], "give either bag folders"),
        (["identify", "/nowhere", "--surface-name", "a", "--out", "t.yaml"], "no such bag"),
        (
            ["identify", ".", "--surface-name", "a", "--out", "t.yaml"],
            "neither a bag nor a folder",
        ),
        (["identify", ".", "--surface-name", "Bad Name", "--out", "t.yaml"], "not a plain name"),
        (["identify", "--points", "p.csv", "--surface-name", "a", "--out", "t.txt"], ".yaml"),
        (
            ["identify", "x", "--surface-name", "a", "--out", "t.yaml", "--seed", "-1"],
            "--seed: -1",
        ),
    ],
)
def test_bad_identification_input_is_one_line_exit_2(tmp_path, monkeypatch, argv, words):
    monkeypatch.chdir(tmp_path)  # the relative paths of the cases
    res = motoabs_here(*argv)
    err = res.stderr.strip().splitlines()
    assert res.returncode == 2 and len(err) == 1 and words in err[0], res.stderr
    assert not list(tmp_path.glob("*.yaml"))
