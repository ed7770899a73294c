"""ament_python package setup: colcon builds it for ROS 2; pip installs it into a venv."""

from glob import glob

from setuptools import find_packages, setup

PACKAGE = "motoabs_ros"

setup(
    name=PACKAGE,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    data_files=[
        ("share/ament_index/resource_index/packages", [f"resource/{PACKAGE}"]),
        (f"share/{PACKAGE}", ["package.xml"]),
        (f"share/{PACKAGE}/config", glob("config/*.yaml") + glob("config/*.xml")),
    ],
    install_requires=[
        "setuptools",
        "numpy>=2.0,<3",
        # the plant's sub-step compiled from its one Python source (model/jit.py)
        "numba>=0.60,<1",
        "PyYAML>=6,<7",
        "matplotlib>=3.7,<4",
        "mcap>=1.2,<2",
        # rosbags: the Jazzy message definitions that decode a recorded stop without rclpy
        "rosbags>=0.10,<0.12",
        # the tyre identification: pygad (the genetic algorithm), scipy (the least-squares fit)
        "pygad>=3.3,<4",
        "scipy>=1.11,<2",
        # campaigns: dask.distributed (a user's cluster; tests use a LocalCluster), tqdm (progress)
        "dask[distributed]>=2024.1",
        "tqdm>=4.60,<5",
    ],
    # rosbags is also the tests' independent bag reader; colcon: the build test of the ROS package;
    # pytest-cov: the core's line coverage, printed by every run;
    # hypothesis: fuzzing of bad input; ruff and mypy: lint and types, run by the suite.
    extras_require={
        "test": [
            "pytest>=8,<10",
            "pytest-cov>=6,<8",
            "colcon-common-extensions>=0.3,<0.4",
            "hypothesis>=6.100,<7",
            "ruff==0.17.7",
            "mypy>=2.4,<3",
        ],
    },
    zip_safe=True,
    maintainer="motoabs_ros maintainers",
    maintainer_email="maintainers@motoabs.invalid",
    description="Motorcycle ABS (ECU and bike) after Lu and Shih (2004) as ROS 2 nodes",
    license="Apache-2.0",
    entry_points={
        "console_scripts": [
            "motoabs = motoabs_ros.cli:main",
            "plant_node = motoabs_ros.nodes.plant_node:main",
            "ecu_node = motoabs_ros.nodes.ecu_node:main",
            "logger_node = motoabs_ros.nodes.logger_node:main",
            "player_node = motoabs_ros.nodes.player_node:main",
        ],
    },
)
