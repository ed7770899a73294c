"""scripts/calibrate.py's writer: fitted values land on their lines of config/*.yaml."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest
from conftest import load_script

from motoabs_ros.model.plant import load_plant_config

REPO = Path(__file__).resolve().parent.parent
calibrate = load_script("calibrate")


@pytest.fixture
def config_copy(tmp_path, monkeypatch):
    """calibrate's two files pointed at copies of the shipped ones."""
    for name in ("plant.yaml", "ecu.yaml"):
        shutil.copy(REPO / "config" / name, tmp_path / name)
    monkeypatch.setattr(calibrate, "PLANT_FILE", tmp_path / "plant.yaml")
    monkeypatch.setattr(calibrate, "ECU_FILE", tmp_path / "ecu.yaml")
    return tmp_path


def test_written_values_are_read_back_by_the_plant_and_the_ecu_files_keep_their_comments(
    config_copy,
):
    calibrate.write(
        {
            "lever.t4_slippery_45_smc_pwm_moderate.plateau_pa": 4.5e6,
            "lever.t4_slippery_45_smc_pwm_moderate.ramp_s": 0.2,
            "smc_pwm.boundary": 0.5,
        }
    )
    plant = load_plant_config([str(config_copy / "plant.yaml")])
    lever = plant.levers["t4_slippery_45_smc_pwm_moderate"]
    assert (lever.plateau_pa, lever.ramp_s) == (4.5e6, 0.2)
    assert "smc_pwm:" in (config_copy / "ecu.yaml").read_text()
    assert "boundary: 0.5" in (config_copy / "ecu.yaml").read_text()
    # every other line as shipped: the node's own key and the comments are kept
    before = (REPO / "config" / "plant.yaml").read_text().splitlines()
    after = (config_copy / "plant.yaml").read_text().splitlines()
    assert len(before) == len(after)
    assert sum(a != b for a, b in zip(before, after)) == 2


def test_a_value_without_a_line_in_the_files_is_an_error_not_a_silent_skip(config_copy):
    with pytest.raises(SystemExit, match=r"1 values have no line in config/: \['lever.nobody"):
        calibrate.write({"lever.nobody.plateau_pa": 1.0e6})
