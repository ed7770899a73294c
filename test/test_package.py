"""The package as a ROS 2 user builds it: colcon into an install prefix, found by the ament
index."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

pytestmark = pytest.mark.graph  # every test here runs ROS 2 nodes or tools (conftest)

REPO = Path(__file__).resolve().parent.parent
EXECUTABLES = ("plant_node", "ecu_node", "logger_node", "player_node", "motoabs")


@pytest.fixture(scope="module")
def install(tmp_path_factory: pytest.TempPathFactory) -> Path:
    colcon = shutil.which("colcon", path=str(Path(sys.executable).parent)) or shutil.which(
        "colcon"
    )
    assert colcon, "colcon is a test dependency (pip install -e .[test])"
    work = tmp_path_factory.mktemp("colcon")
    src = work / "src" / "motoabs_ros"  # a copy: colcon must not write into the checkout
    shutil.copytree(
        REPO,
        src,
        ignore=shutil.ignore_patterns(
            ".venv",
            ".git",
            "bags",
            "*.egg-info",
            "__pycache__",
            "build",
            "install",
            "log",
            "mutants",
        ),
    )
    res = subprocess.run(
        [
            colcon,
            "build",
            "--base-paths",
            str(work / "src"),
            "--build-base",
            str(work / "build"),
            "--install-base",
            str(work / "install"),
            "--merge-install",
        ],
        cwd=work,
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert res.returncode == 0, res.stdout + res.stderr
    return work / "install"


def test_ament_index_finds_the_package_and_its_executables(install: Path):
    env = dict(os.environ, AMENT_PREFIX_PATH=str(install))
    code = (
        "from ament_index_python.packages import get_package_prefix, get_package_share_directory;"
        "print(get_package_prefix('motoabs_ros')); "
        "print(get_package_share_directory('motoabs_ros'))"
    )
    res = subprocess.run(
        [sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=60
    )
    assert res.returncode == 0, res.stderr
    prefix, share = (Path(x) for x in res.stdout.split())
    assert prefix == install
    for exe in EXECUTABLES:  # where `ros2 run motoabs_ros <exe>` looks
        path = prefix / "lib" / "motoabs_ros" / exe
        assert path.is_file() and os.access(path, os.X_OK), path
    for name in ("plant.yaml", "ecu.yaml", "logger.yaml", "fastdds_discovery.xml"):
        assert (share / "config" / name).is_file()
    assert (share / "package.xml").is_file()


def test_an_installed_node_reads_its_installed_config_and_refuses_a_bad_value(install: Path):
    site = next(install.glob("lib/python3*/site-packages"))
    env = dict(
        os.environ, AMENT_PREFIX_PATH=str(install), PYTHONPATH=str(site), ROS_DOMAIN_ID="99"
    )
    share = install / "share" / "motoabs_ros" / "config"
    res = subprocess.run(
        [
            str(install / "lib" / "motoabs_ros" / "plant_node"),
            "--ros-args",
            "--params-file",
            str(share / "plant.yaml"),
            "-p",
            "scenario.surface:=mud",
        ],
        env=env,
        capture_output=True,
        text=True,
        timeout=60,
        cwd="/",
    )
    assert res.returncode == 2, res.stdout + res.stderr
    where = subprocess.run(
        [
            sys.executable,
            "-c",
            "import motoabs_ros, motoabs_ros.config as c;"
            "print(motoabs_ros.__file__); print(c.config_dir())",
        ],
        env=env,
        capture_output=True,
        text=True,
        timeout=60,
        cwd="/",
    )
    module, config = where.stdout.split()
    assert (
        Path(module).is_relative_to(install) and Path(config) == share
    )  # the installed copy, not the checkout
    assert "scenario.surface: unknown value 'mud'; accepted: asphalt, slippery" in res.stderr
    assert "Traceback" not in res.stderr
