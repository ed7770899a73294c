"""Shared fixtures: the shipped parameter files, loaded once."""

from __future__ import annotations

import pytest

from motoabs_ros.ecu.ecu import EcuConfig, load_ecu_config
from motoabs_ros.model.plant import PlantConfig, load_plant_config


@pytest.fixture(scope="session")
def plant_cfg() -> PlantConfig:
    return load_plant_config()


@pytest.fixture(scope="session")
def ecu_cfg() -> EcuConfig:
    return load_ecu_config()


_DOMAINS = iter(range(1000))


def next_domain_id() -> int:
    """A ROS_DOMAIN_ID no other test of this run uses (0-101 is the safe range on Linux; 0 and 1
    are left to users; the process id spreads parallel runs apart)."""
    import os

    return 2 + (os.getpid() * 13 + next(_DOMAINS)) % 99


@pytest.fixture
def domain_id() -> int:
    """A ROS_DOMAIN_ID of this test alone."""
    return next_domain_id()


def pytest_terminal_summary(terminalreporter) -> None:  # type: ignore[no-untyped-def]
    """Count the bad-input corpus in the test output (test_bad_input.py)."""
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
