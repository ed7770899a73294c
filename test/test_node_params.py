"""Every node takes its parameters one way (the dataclass path of nodes/params.py): a bad value
from ``-p`` or a file ends the node with one line naming the parameter, and exit 2."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

pytestmark = pytest.mark.graph  # every test here runs ROS 2 nodes or tools (conftest)


def _node(module: str, domain_id: int, *params: str) -> subprocess.CompletedProcess[str]:
    args = [sys.executable, "-m", f"motoabs_ros.nodes.{module}", "--ros-args"]
    for p in params:
        args += ["-p", p]
    env = dict(os.environ, ROS_DOMAIN_ID=str(domain_id))
    return subprocess.run(args, env=env, capture_output=True, text=True, timeout=60)


@pytest.mark.parametrize(
    ("module", "params", "words"),
    [
        ("logger_node", ("progress_every:=0",), "progress_every: 0 is out of range"),
        (
            "logger_node",
            ("bag_path:=/tmp/x", "flush_interval_s:=1"),
            "flush_interval_s: expected a double",
        ),
        ("logger_node", (), "bag_path: missing"),
        ("logger_node", ("bag_path:=/tmp/x", "topics:=5"), "topics: expected a list of strings"),
        ("logger_node", ("bag_path:=/tmp/x", "bogus_option:=1"), "bogus_option"),
        ("player_node", ("bag_path:=/tmp/x", "rate:=0.0"), "rate: 0.0 is out of range"),
        ("player_node", (), "bag_path: missing"),
        ("plant_node", ("scenario.v0_kmh:=65",), "scenario.v0_kmh: expected a double"),
        ("ecu_node", ("controller:=abs9",), "controller"),
    ],
)
def test_a_bad_node_parameter_is_one_line_and_exit_2(
    module: str, params: tuple[str, ...], words: str, domain_id: int, tmp_path: Path
) -> None:
    res = _node(module, domain_id, *(p.replace("/tmp/x", str(tmp_path / "b")) for p in params))
    lines = [ln for ln in res.stderr.splitlines() if ln.strip()]
    assert res.returncode == 2, res.stderr + res.stdout
    assert len(lines) == 1 and words in lines[0] and "Traceback" not in res.stderr, res.stderr
    assert not (tmp_path / "b").exists()  # nothing written


_INTERRUPTED_WHILE_BUILT = """
import sys
import rclpy
from std_msgs.msg import Header
from motoabs_ros.nodes.common import main_for

def make():
    node = rclpy.create_node("half_built")
    if sys.argv[1] == "interrupted":
        rclpy.shutdown()  # what rclpy's SIGINT handler does
    node.create_publisher(Header, "x", 1)  # fails on the shut-down context
    raise RuntimeError("a real fault while building")

sys.exit(main_for("half_built", make))
"""


@pytest.mark.parametrize("case", ["interrupted", "faulty"])
def test_an_interrupt_while_a_node_is_built_ends_it_quietly_and_a_fault_still_shows(
    case: str, domain_id: int
):
    env = dict(os.environ, ROS_DOMAIN_ID=str(domain_id))
    r = subprocess.run(
        [sys.executable, "-c", _INTERRUPTED_WHILE_BUILT, case],
        env=env,
        capture_output=True,
        text=True,
        timeout=60,
    )
    if case == "interrupted":
        assert r.returncode == 0 and "Traceback" not in r.stderr, r.stderr
    else:
        assert r.returncode == 1 and "RuntimeError: a real fault while building" in r.stderr


def test_a_plant_waiting_for_a_report_subscriber_that_never_comes_says_which(
    domain_id: int,
) -> None:
    """``run.report_to``: the plant holds tick 0 until that node subscribes to bike/run_state (the
    launcher names its own, so it never misses the stop report); one that never comes is named in
    one line, exit 2."""
    res = _node(
        "plant_node",
        domain_id,
        "run.report_to:=nobody_listens",
        "run.start_timeout_s:=1.0",
    )
    # the node's own log (its scenario) comes first; the error is one line of its own
    lines = [ln for ln in res.stderr.splitlines() if ln.strip() and not ln.startswith("[INFO]")]
    assert res.returncode == 2, res.stderr + res.stdout
    assert len(lines) == 1 and "Traceback" not in res.stderr, res.stderr
    assert "nobody_listens (run.report_to) to subscribe to bike/run_state" in lines[0]
