"""The motoabs command: output, JSON, and one-line errors with exit status 2."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from motoabs_ros.errors import ConfigError

REPO = Path(__file__).resolve().parent.parent


def motoabs(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "motoabs_ros.cli", *args],
        capture_output=True,
        text=True,
        cwd=REPO,
        timeout=300,
    )


def motoabs_here(*args: str) -> subprocess.CompletedProcess:
    """``motoabs ARGS`` run by its own ``main`` in this process (its lines count towards the
    core's coverage); the result as :func:`motoabs` gives it. For commands that start no graph."""
    import contextlib
    import io

    from motoabs_ros import cli

    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            status = cli.main(list(args))
        except SystemExit as exc:  # argparse
            status = int(exc.code or 0)
    return subprocess.CompletedProcess(list(args), status, out.getvalue(), err.getvalue())


@pytest.mark.slow  # conftest: not in the quick tier
def test_simulate_prints_the_summary_and_json():
    res = motoabs(
        "simulate",
        "--surface",
        "asphalt",
        "--v0-kmh",
        "65",
        "--lever",
        "moderate",
        "--controller",
        "smc_pwm",
    )
    assert res.returncode == 0, res.stderr
    for words in (
        "braking time",
        "stopping distance",
        "mean deceleration",
        "slip in 0.08-0.30",
        "lift-offs",
    ):
        assert words in res.stdout
    res = motoabs(
        "simulate", "--surface", "slippery", "--v0-kmh", "45", "--controller", "p1r4", "--json"
    )
    assert res.returncode == 0, res.stderr
    out = json.loads(res.stdout)
    assert out["surface"] == "slippery" and out["controller"] == "p1r4"
    assert out["stopped"] and 1.5 < out["time_s"] < 2.5
    assert out["decel_mps2"] == pytest.approx(45 / 3.6 / out["time_s"], rel=1e-4)


@pytest.mark.parametrize(
    "args,words",
    [
        (
            ["simulate", "--surface", "ice"],
            "surface: unknown value 'ice'; accepted: asphalt, slippery",
        ),
        (
            ["simulate", "--controller", "pid"],
            "controller: unknown value 'pid'; accepted: smc_pwm, p1r4, none, off",
        ),
        (["simulate", "--lever", "max"], "lever: unknown value 'max'; accepted:"),
        (["simulate", "--v0-kmh", "-5"], "v0_kmh: -5.0 is out of range"),
        (["--plant-config", "nope.yaml", "simulate"], "no such parameter file"),
    ],
)
def test_bad_input_is_one_line_exit_2_no_traceback(args, words):
    res = motoabs(*args)
    assert res.returncode == 2
    assert words in res.stderr
    assert len(res.stderr.strip().splitlines()) == 1
    assert "Traceback" not in res.stderr


def test_a_repeated_ecu_config_lays_the_later_file_over_the_first(tmp_path):
    """``--ecu-config`` layers as ``--plant-config`` does: other gains over the shipped file
    change the stop; a bad value in the overlay names the overlay."""
    over = tmp_path / "gains.yaml"
    over.write_text("ecu_node:\n  ros__parameters:\n    smc_pwm:\n      target_slip: 0.1\n")
    shipped = str(REPO / "config" / "ecu.yaml")
    base = motoabs_here("simulate", "--json")
    laid = motoabs_here("--ecu-config", shipped, "--ecu-config", str(over), "simulate", "--json")
    assert base.returncode == laid.returncode == 0, base.stderr + laid.stderr
    assert json.loads(laid.stdout)["distance_m"] != json.loads(base.stdout)["distance_m"]
    over.write_text("ecu_node:\n  ros__parameters:\n    smc_pwm:\n      target_slip: 7.0\n")
    bad = motoabs_here("--ecu-config", shipped, "--ecu-config", str(over), "simulate")
    assert bad.returncode == 2
    assert "smc_pwm.target_slip: 7.0 is out of range" in bad.stderr and str(over) in bad.stderr
    assert len(bad.stderr.strip().splitlines()) == 1


def test_every_ecu_file_laid_over_another_is_checked_for_the_bike_s_namespace(tmp_path):
    """The graph gets each ``--ecu-config`` file as a ``--params-file`` of the ECU node: one
    that would not apply in the bike's namespace is refused before anything starts, by name."""
    from motoabs_ros.launcher import check_param_files

    over = tmp_path / "gains.yaml"
    over.write_text("ecu_node:\n  ros__parameters:\n    smc_pwm:\n      target_slip: 0.1\n")
    files = [REPO / "config" / "ecu.yaml", over]
    check_param_files(None, files, None, "")
    with pytest.raises(ConfigError, match=f"{over}: its sections .ecu_node. do not apply"):
        check_param_files(None, files, None, "/bike2")


def test_a_stop_without_abs_has_no_slip_band_and_says_so_in_standard_json():
    """ABS never acted: the slip statistics are undefined, printed as such and written as
    JSON null (Python's bare NaN is no JSON: jq and most readers refuse it)."""

    def strict(text: str) -> dict:
        def refuse(word: str) -> None:
            raise ValueError(f"not JSON: {word}")

        return json.loads(text, parse_constant=refuse)

    slippery = ("--surface", "slippery", "--v0-kmh", "45")  # a stop on its wheels, lamp off
    res = motoabs_here("simulate", *slippery, "--controller", "none", "--json")
    assert res.returncode == 0, res.stderr
    out = strict(res.stdout)
    assert out["slip_in_band_share"] is None and out["slip_mean_abs"] is None
    assert out["abs_active_share"] == 0.0
    text = motoabs_here("simulate", *slippery, "--controller", "none").stdout
    assert "  slip in 0.08-0.30         - (ABS never acted)" in text.splitlines()
    abs_on = strict(motoabs_here("simulate", "--json").stdout)
    assert 0.5 < abs_on["slip_in_band_share"] <= 1.0


@pytest.mark.parametrize(
    "old,new,words",
    [
        ("mass_kg: 160.0", "mass_kg: -160.0", "bike.mass_kg: -160.0 is out of range"),
        ("mass_kg: 160.0", "mass_kg: 160", "bike.mass_kg: expected a double (write 160.0)"),
        ("      wheelbase_m: 1.2        # Table 1: L\n", "", "bike.wheelbase_m: missing"),
    ],
)
def test_bad_config_file_names_the_field(tmp_path, old, new, words):
    text = (REPO / "config" / "plant.yaml").read_text()
    assert old in text
    bad = tmp_path / "plant.yaml"
    bad.write_text(text.replace(old, new))
    res = motoabs("--plant-config", str(bad), "simulate")
    assert res.returncode == 2
    assert words in res.stderr and str(bad) in res.stderr
    assert len(res.stderr.strip().splitlines()) == 1


def test_paper_json_lists_every_row():
    res = motoabs_here("paper", "--json", "--check", "--seeds", "3")
    rows = json.loads(res.stdout)
    assert len(rows) == 14
    assert {r["table"] for r in rows} == {3, 4}
    assert {r["ours"]["stops"] for r in rows if r["control"] != "off"} == {3}
    # exit 1 exactly when a row misses its bound while its paper figures are within the limit
    missed = [r for r in rows if not r["within_bounds"] and not r["beyond_tip_over"]]
    assert res.returncode == (1 if missed else 0), res.stderr


def test_paper_table_prints_the_road_test_and_the_no_pitch_figure():
    res = motoabs_here("paper", "--seeds", "1")
    assert res.returncode == 0, res.stderr
    head = res.stdout.splitlines()[0]
    assert "exp d" in head and "nopitch" in head and "exp t" in head
    assert "13.27" in res.stdout  # Table 4's SMC-PWM road test on asphalt


@pytest.mark.slow  # conftest: not in the quick tier
@pytest.mark.parametrize("seeds", ["0", "1001", "-3"])
def test_paper_refuses_a_seed_count_out_of_range(seeds):
    res = motoabs("paper", "--seeds", seeds)
    assert res.returncode == 2
    assert "--seeds" in res.stderr and "1 to 1000" in res.stderr
    assert len(res.stderr.strip().splitlines()) == 1


def test_plot_writes_the_figures(tmp_path):
    res = motoabs_here("plot", "--out", str(tmp_path))
    assert res.returncode == 0, res.stderr
    for name in ("adhesion.png", "stop_asphalt_smc_pwm.png"):
        path = tmp_path / name
        assert path.stat().st_size > 10_000
        assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
