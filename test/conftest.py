"""Shared fixtures and the suite's machinery: the shipped parameter files, loaded once; the
tiers; ROS domain ids per pytest-xdist worker; the core-coverage check.

Tiers: a test is marked ``graph`` (ROS 2 nodes over DDS, the launcher, colcon), ``sweep`` or
``slow``, or else it is ``quick`` (``pytest -m quick --no-cov``: the edit-test loop's run).
Sweeps (a test that repeats many stops along paths other tests cover) are marked
``@pytest.mark.sweep`` and run with coverage paused: the coverage tracer slows the stop loop
about 3.7x (one false-alarm sweep: 60 s traced, 16 s not), and coverage is counted by every
other test. (pytest-cov's own ``no_cover`` mark fails under ``--no-cov``, as mutmut runs.)
"""

from __future__ import annotations

import functools
from collections.abc import Callable, Iterator
from types import ModuleType
from typing import Any

import pytest

from motoabs_ros.ecu.ecu import EcuConfig, load_ecu_config
from motoabs_ros.model.plant import PlantConfig, load_plant_config


@pytest.fixture(scope="session")
def plant_cfg() -> PlantConfig:
    return load_plant_config()


@pytest.fixture(scope="session")
def ecu_cfg() -> EcuConfig:
    return load_ecu_config()


#: The tiers a test can be in besides the quick one (``pytest -m quick``: every test marked
#: none of these, the edit-test loop's run).
SLOW_MARKERS = {
    "sweep": "repeats many stops along covered paths; runs with coverage paused",
    "graph": "runs ROS 2 nodes over DDS, the launcher or colcon",
    "slow": "takes seconds on its own (a tool run, many stops, a compile)",
}


def pytest_configure(config: pytest.Config) -> None:
    for name, what in SLOW_MARKERS.items():
        config.addinivalue_line("markers", f"{name}: {what}")
    config.addinivalue_line(
        "markers", "quick: marked none of " + ", ".join(SLOW_MARKERS) + " (set by conftest)"
    )


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_call(item: pytest.Item) -> Iterator[None]:
    """A sweep's call runs with pytest-cov's measurement paused (when it measures at all)."""
    controller = None
    if item.get_closest_marker("sweep") is not None:
        plugin = item.config.pluginmanager.getplugin("_cov")
        controller = getattr(plugin, "cov_controller", None)
    if controller is not None:
        controller.pause()
    yield
    if controller is not None:
        controller.resume()


#: Left out of a mutant's run (from the mutation run's sixth sitting, 2026-12-20): sweeps of
#: many closed-loop stops, up to 34 s each under mutmut's trampolines, 107 s of the 137 s a
#: surviving mutant of the sub-step re-ran. They guard statistics of many stops (convergence
#: over every paper row, no false alarm at the robustness grid's corners, the step across a
#: road's jump, a campaign table per worker count), not single lines; a mutant only they would
#: kill survives the smaller run and is answered like any other survivor.
LEFT_OUT_UNDER_A_MUTANT = (
    "test/test_paper.py::test_halving_the_step_moves_every_row_by_under_half_a_percent",
    "test/test_faults.py::test_no_false_alarm_at_the_corners_of_the_robustness_grid[",
    "test/test_road.py::test_the_integration_step_still_converges_across_a_jump[",
    "test/test_campaign.py::test_the_command_writes_the_same_table_whatever_the_workers",
)


def pytest_itemcollected(item: pytest.Item) -> None:
    """A test that carries none of :data:`SLOW_MARKERS` is ``quick``."""
    if not any(item.get_closest_marker(name) for name in SLOW_MARKERS):
        item.add_marker(pytest.mark.quick)


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    """Under a mutant of a mutation run, the tests run cheapest first, without the sweeps of
    :data:`LEFT_OUT_UNDER_A_MUTANT`. mutmut passes a mutant's tests in no set order and stops
    at the first failure, so a killed mutant costs the tests that ran before the one that
    failed, and cheapest first those are the cheap ones. The durations are those mutmut
    measured on the clean code (``mutmut-stats.json`` in its work directory); a test it has not
    timed runs last."""
    import os

    if "__mutmut_" not in os.environ.get("MUTANT_UNDER_TEST", ""):
        return
    left_out = [item for item in items if item.nodeid.startswith(LEFT_OUT_UNDER_A_MUTANT)]
    if left_out:
        config.hook.pytest_deselected(items=left_out)
        items[:] = [item for item in items if item not in left_out]
    durations = _mutmut_durations(str(config.rootpath / "mutmut-stats.json"))
    items.sort(key=lambda item: durations.get(item.nodeid, float("inf")))


@functools.cache
def _mutmut_durations(path: str) -> dict[str, float]:
    """Each test's duration in seconds from mutmut's stats file (empty if there is none)."""
    import json

    try:
        with open(path) as f:
            return dict(json.load(f)["duration_by_test"])
    except (OSError, ValueError, KeyError):
        return {}


def advance_watching_substeps(
    plant: Any, at_start: Callable[[Any, float, float], None], until: Callable[[], bool]
) -> None:
    """Advance ``plant`` tick by tick (no motor command) until ``until()``, the kernel as Python,
    calling ``at_start(x, t_s, h)`` with the plant's state as each sub-step begins (its start
    time and length): the tests that watch the sub-step's own arithmetic."""
    from motoabs_ros.model import plant as plant_module
    from motoabs_ros.model.jit import interpreted

    with interpreted():
        step = plant_module.step_motion

        def watched(x, b, tyre, k, caliper_pa, h, t_s, *rest):  # type: ignore[no-untyped-def]
            at_start(x, t_s, h)
            return step(x, b, tyre, k, caliper_pa, h, t_s, *rest)

        plant_module.step_motion = watched
        try:
            while not until():
                plant.advance(0.0)
        finally:
            plant_module.step_motion = step


def load_script(name: str) -> ModuleType:
    """The module ``scripts/<name>.py`` (scripts are no package), loaded by path and registered
    under ``name``, for the tests of its functions."""
    import importlib.util
    import sys
    from pathlib import Path

    path = Path(__file__).resolve().parent.parent / "scripts" / f"{name}.py"
    spec = importlib.util.spec_from_file_location(name, path)
    if spec is None or spec.loader is None:
        raise ImportError(f"{path}: not a Python module")
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    spec.loader.exec_module(module)
    return module


def _worker() -> tuple[int, int]:
    """(index, count) of this pytest-xdist worker; (0, 1) in a run without workers."""
    import os

    name = os.environ.get("PYTEST_XDIST_WORKER", "")
    if not name.startswith("gw"):
        return 0, 1
    return int(name[2:]), max(1, int(os.environ.get("PYTEST_XDIST_WORKER_COUNT", "1")))


#: The most workers ``-n auto`` starts: ROS has 100 free domain ids here, and a graph test
#: wants a few of its own (more workers than this share the machine's DDS traffic to no gain).
MAX_AUTO_WORKERS = 16


def pytest_xdist_auto_num_workers(config: pytest.Config) -> int:
    """``-n auto``: one worker a core, at most :data:`MAX_AUTO_WORKERS`."""
    import os

    return max(1, min(os.cpu_count() or 1, MAX_AUTO_WORKERS))


def _domain_block() -> range:
    """The ROS_DOMAIN_IDs this process may use: 2-101 (0-101 is the safe range on Linux; 0 and
    1 are left to users), split into one block per xdist worker so that workers never share a
    domain; a run without workers takes the whole range."""
    index, count = _worker()
    if count > 50:
        raise pytest.UsageError(
            f"{count} xdist workers: ROS has 100 free domain ids, two a worker at the least; "
            "run with -n 50 or fewer"
        )
    size = 100 // count
    return range(2 + index * size, 2 + (index + 1) * size)


_BLOCK = _domain_block()
_DOMAINS = iter(range(10**9))


def _default_domain() -> None:
    """Under xdist, this worker's first id is ROS_DOMAIN_ID for every process a test starts
    without naming a domain (the graph would take domain 0, which the other worker shares);
    :func:`next_domain_id` hands out the rest of the block."""
    import os

    if _worker()[1] > 1:
        os.environ["ROS_DOMAIN_ID"] = str(_BLOCK[0])


_default_domain()


def next_domain_id() -> int:
    """A ROS_DOMAIN_ID no other test of this run uses at the same time: the next of this
    worker's block (after its default), cycling; without workers, the process id spreads
    parallel runs apart."""
    import os

    index, count = _worker()
    if count == 1:
        return 2 + (os.getpid() * 13 + next(_DOMAINS)) % 99
    rest = _BLOCK[1:]
    return rest[next(_DOMAINS) % len(rest)]


@pytest.fixture
def domain_id() -> int:
    """A ROS_DOMAIN_ID of this test alone."""
    return next_domain_id()


#: The pure core whose line coverage the suite reports, and the least it must reach when the
#: whole suite runs (pytest.ini turns coverage on; ``--no-cov`` turns it off).
CORE_PACKAGES = ("model", "ecu", "sim", "bag", "identify")
CORE_COVERAGE_TARGET = 95.0
_core_coverage: dict[str, float] = {}


@pytest.hookimpl(hookwrapper=True)
def pytest_sessionfinish(session, exitstatus) -> Iterator[None]:  # type: ignore[no-untyped-def]
    """Line coverage of each core package, read once pytest-cov has saved (and, under xdist,
    combined the workers') data; below the target, a run of the whole suite fails. (This
    wrapper is registered after pytest-cov's, so it wraps it: the code after ``yield`` runs
    after pytest-cov's own.) Workers leave it to the controller."""
    import io

    from coverage.exceptions import NoDataError

    yield
    if hasattr(session.config, "workerinput"):  # an xdist worker: its data is not the suite's
        return
    plugin = session.config.pluginmanager.getplugin("_cov")
    controller = getattr(plugin, "cov_controller", None)
    cov = getattr(controller, "cov", None)
    if cov is None:
        return
    for name in CORE_PACKAGES:
        try:
            _core_coverage[name] = cov.report(
                include=[f"*/motoabs_ros/{name}/*"], file=io.StringIO()
            )
        except NoDataError:  # nothing of the package ran (a run of a few tests)
            _core_coverage[name] = 0.0
    opt = session.config.option
    whole = session.config.args_source == pytest.Config.ArgsSource.TESTPATHS and not (
        opt.keyword or opt.markexpr or getattr(opt, "deselect", None) or getattr(opt, "lf", False)
    )  # the whole suite: no paths, -k, -m, --deselect or --lf
    if whole and exitstatus == 0 and min(_core_coverage.values()) < CORE_COVERAGE_TARGET:
        session.exitstatus = pytest.ExitCode.TESTS_FAILED


def pytest_terminal_summary(terminalreporter) -> None:  # type: ignore[no-untyped-def]
    """Count the bad-input corpus in the test output (test_bad_input.py); print the core's line
    coverage."""
    if _core_coverage:
        parts = ", ".join(f"{k}/ {v:.1f} %" for k, v in _core_coverage.items())
        low = [k for k, v in _core_coverage.items() if v < CORE_COVERAGE_TARGET]
        terminalreporter.write_line(
            f"pure-core line coverage: {parts} (target {CORE_COVERAGE_TARGET:.0f} %"
            + (f"; BELOW in {', '.join(low)})" if low else ", met)")
        )
    reports = [
        r
        for key in ("passed", "failed")
        for r in terminalreporter.stats.get(key, [])
        if "test_bad_input.py::test_a_b" in r.nodeid and r.when == "call"
    ]
    if reports:
        ok = sum(r.passed for r in reports)
        terminalreporter.write_line(
            f"bad-input corpus: {ok} of {len(reports)} inputs refused in one "
            "line with exit 2, no traceback"
        )
