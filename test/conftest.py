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


@pytest.fixture
def domain_id() -> int:
    """A ROS_DOMAIN_ID of this test alone (0-101 is the safe range on Linux; 0 and 1 are left to users)."""
    import os
    return 2 + (os.getpid() * 13 + next(_DOMAINS)) % 99
