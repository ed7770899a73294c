"""ruff (rules and the 99-column ROS line length, ruff.toml) and mypy (strict for the pure core,
mypy.ini) are part of the suite: a change that breaks either fails here, in CI."""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parent.parent
#: The pure core: model, ECU logic, simulation, bags, configuration.
STRICT = [
    "motoabs_ros/model",
    "motoabs_ros/ecu",
    "motoabs_ros/sim",
    "motoabs_ros/bag",
    "motoabs_ros/identify",
    "motoabs_ros/config.py",
    "motoabs_ros/signals.py",
    "motoabs_ros/errors.py",
]


def tool(name: str) -> str:
    found = shutil.which(name, path=str(Path(sys.executable).parent)) or shutil.which(name)
    assert found, f"{name} is a test dependency (requirements.txt)"
    return found


def run(*cmd: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(cmd, capture_output=True, text=True, cwd=REPO, timeout=600)


def test_ruff_finds_nothing_and_the_code_is_formatted() -> None:
    res = run(tool("ruff"), "check", ".")
    assert res.returncode == 0, res.stdout + res.stderr
    res = run(tool("ruff"), "format", "--check", ".")
    assert res.returncode == 0, res.stdout + res.stderr


@pytest.mark.slow  # conftest: not in the quick tier
def test_mypy_strict_on_the_core_and_clean_on_the_rest() -> None:
    res = run(tool("mypy"), "--strict", *STRICT)
    assert res.returncode == 0, res.stdout + res.stderr
    res = run(tool("mypy"), "motoabs_ros")
    assert res.returncode == 0, res.stdout + res.stderr
