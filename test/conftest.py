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
