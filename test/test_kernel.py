"""The compiled kernel gives the numbers the same source gives interpreted, to the last bit.

The stops are those of ``scripts/results_digest.py`` (both surfaces, every law, grip jumps, faults
and the watchdog, both cam laws, the pulsing and the easing rider, the rear lifting with and
without the pitch model, a tip-over): together they pass every branch of the sub-step. Run
interpreted here, they also give the kernel's source its line coverage.
"""

from __future__ import annotations

import dataclasses
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path
from typing import Any

import numba
import pytest
from conftest import load_script

from motoabs_ros.ecu.ecu import load_ecu_config
from motoabs_ros.model import bike, hydraulics, jit, tyre
from motoabs_ros.model import plant as plant_module
from motoabs_ros.model.plant import load_plant_config
from motoabs_ros.sim.closedloop import run_stop

REPO = Path(__file__).resolve().parent.parent
digest = load_script("results_digest")


def _stop(name: str) -> dict[str, Any]:
    """Every field of every tick of the digest's stop ``name``."""
    _, changes, law, var = next(h for h in digest.HISTORIES if h[0] == name)
    cfg = digest.variant(load_plant_config(), var).with_scenario(**changes)
    ecu = load_ecu_config().make(law)
    run = digest._watchdog_stop(cfg, ecu) if var == "watchdog" else run_stop(cfg, ecu, 8.0)
    return {
        "samples": [dataclasses.astuple(s) for s in run.samples],
        "outputs": [dataclasses.astuple(o) for o in run.outputs],
        "truths": [dataclasses.astuple(t) for t in run.truths],
        "events": [(e.stamp_s, e.name) for e in run.events],
        "end": (run.stop_time_s, run.outcome, run.tip_over_s, run.pitch_max_rad, run.distance_m),
    }


def test_the_kernel_is_compiled_in_this_environment() -> None:
    """Otherwise the comparison below would compare the interpreter with itself."""
    assert jit.ENABLED
    for fn in (plant_module.substeps, plant_module.step_motion, hydraulics.modulator_step):
        assert isinstance(fn, numba.core.registry.CPUDispatcher)


@pytest.mark.parametrize("name", [h[0] for h in digest.HISTORIES])
def test_a_stop_compiled_equals_the_stop_interpreted_to_the_last_bit(name: str) -> None:
    compiled = _stop(name)
    with jit.interpreted():
        assert not isinstance(plant_module.substeps, numba.core.registry.CPUDispatcher)
        interpreted = _stop(name)
    assert isinstance(plant_module.substeps, numba.core.registry.CPUDispatcher)  # restored
    assert len(compiled["truths"]) > 2
    assert compiled == interpreted  # floats compared with ==: bit for bit


def test_the_digest_stops_pass_every_event_the_kernel_reports() -> None:
    """Lift-off and touch-down (with and without pitch), a tip-over, a stop, road changes."""
    names = set()
    for name in ("no_pitch", "pulse", "tip_over", "many_segments"):
        names |= {e[1].split(" ")[0] for e in _stop(name)["events"]}
    assert {"rear_lift_off", "rear_touch_down", "tip_over", "stopped", "road"} <= names


def test_the_switch_runs_the_kernel_interpreted_in_a_fresh_process() -> None:
    """``MOTOABS_JIT=0``: nothing compiled, the same stop to the last bit."""
    code = (
        "import json; from motoabs_ros.model import jit, plant; "
        "from motoabs_ros.ecu.ecu import load_ecu_config; "
        "from motoabs_ros.sim.closedloop import run_stop; "
        "r = run_stop(plant.load_plant_config(), load_ecu_config().make('smc_pwm')); "
        "x = plant.Plant(plant.load_plant_config())._x; "
        "print(json.dumps([jit.ENABLED, type(plant.substeps).__name__, type(x).__name__, "
        "r.distance_m, r.stop_time_s]))"
    )
    env = dict(os.environ, MOTOABS_JIT="0")
    res = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, env=env, timeout=120
    )
    assert res.returncode == 0, res.stderr[-500:]
    enabled, kind, state, distance, stop_s = json.loads(res.stdout.strip().splitlines()[-1])
    run = run_stop(load_plant_config(), load_ecu_config().make("smc_pwm"))
    assert (enabled, kind, state) == (False, "function", "list")
    assert (distance, stop_s) == (run.distance_m, run.stop_time_s)


def test_the_kernel_records_match_the_configured_parameters() -> None:
    """Each record the kernel takes carries its dataclass's values under the same names."""
    cfg = load_plant_config()
    p = cfg.params
    b = bike.packed(p.bike)
    assert b.mass_kg == p.bike.mass_kg and b.pitch_dof is p.bike.pitch_dof
    assert b.tip_over_rad == p.bike.tip_over_rad and b.cg_to_front_m == p.bike.cg_to_front_m
    t = tyre.packed(cfg.surfaces["slippery"])
    assert t._asdict() == dataclasses.asdict(cfg.surfaces["slippery"])
    m = hydraulics.packed(p.modulator)
    assert m.linear == (p.modulator.cam_law == "linear")
    assert m.cam_stall_torque_nm == p.modulator.cam_stall_torque_nm
    lever = cfg.levers["moderate"]
    assert lever.packed._asdict() == dataclasses.asdict(lever)


def test_load_kernel_leaves_the_plant_compiled_and_ready() -> None:
    cfg = load_plant_config()
    plant_module.load_kernel(cfg)
    assert plant_module.substeps.signatures  # a compiled entry exists in this process
    plant = plant_module.Plant(cfg)
    plant.advance(1.0)
    assert plant.tick == 1 and plant.distance_m > 0.0


_CACHED_STOP = (
    "import json; from motoabs_ros.model import plant; "
    "from motoabs_ros.ecu.ecu import load_ecu_config; "
    "from motoabs_ros.sim.closedloop import run_stop; "
    "r = run_stop(plant.load_plant_config(), load_ecu_config().make('smc_pwm')); "
    "s = plant.substeps.stats; "
    "print(json.dumps([r.distance_m, len(s.cache_hits), len(s.cache_misses)]))"
)


def _cached_stop(root: Path) -> tuple[float, bool]:
    """The default stop's distance in a fresh process on the package copy under ``root``, and
    whether its sub-step came from the on-disk cache."""
    env = {k: v for k, v in os.environ.items() if not k.startswith(("NUMBA_", "MOTOABS_"))}
    env["PYTHONPATH"] = str(root)
    res = subprocess.run(
        [sys.executable, "-c", _CACHED_STOP],
        capture_output=True,
        text=True,
        env=env,
        cwd=root,
        timeout=300,
    )
    assert res.returncode == 0, res.stderr[-800:]
    distance, hits, misses = json.loads(res.stdout.strip().splitlines()[-1])
    return distance, hits > 0 and misses == 0


@pytest.mark.slow  # conftest: not in the quick tier
def test_an_edit_to_a_module_the_kernel_calls_reaches_the_next_compiled_run(tmp_path: Path):
    """numba alone invalidates a cached function only when its own file changes; the sub-step in
    ``plant.py`` inlines ``bike.py``'s loads. The cache here is stamped with the whole package's
    source: flipping the wind term's sign in ``bike.py`` (not ``plant.py``) changes the next run,
    and undoing the edit gives the first figure back; a warm cache is used where nothing moved."""

    shutil.copytree(
        REPO / "motoabs_ros",
        tmp_path / "motoabs_ros",
        ignore=shutil.ignore_patterns("__pycache__"),
    )
    shutil.copytree(REPO / "config", tmp_path / "config")
    bike_py = tmp_path / "motoabs_ros" / "model" / "bike.py"
    clean = bike_py.read_text()
    line = "    n0 = (m * g * p.cg_to_rear_m - fw * p.wind_height_m) / big_l\n"
    assert clean.count(line) == 1
    first, cached = _cached_stop(tmp_path)
    assert not cached  # a fresh copy compiles
    assert _cached_stop(tmp_path) == (first, True)  # the next process loads the cache
    bike_py.write_text(clean.replace(line, line.replace("- fw", "+ fw")))
    edited, cached = _cached_stop(tmp_path)
    assert not cached and edited != first  # the edit recompiled and changed the stop
    assert _cached_stop(tmp_path) == (edited, True)
    bike_py.write_text(clean)
    assert _cached_stop(tmp_path) == (first, False)  # undone: compiled again, the first figure
