"""Many stops on one graph: bike/start, parameters between stops, one bag, `paper --graph`."""

from __future__ import annotations

import json
import threading
import time
from pathlib import Path

import pytest
from conftest import next_domain_id
from test_cli import motoabs

from motoabs_ros.bag.run import read_run, read_runs
from motoabs_ros.errors import BagError, ConfigError
from motoabs_ros.launcher import GraphRun, run_graph
from motoabs_ros.nodes import topics as T
from motoabs_ros.sim.closedloop import run_stop

pytestmark = pytest.mark.graph  # every test here runs ROS 2 nodes or tools (conftest)

STOPS = [
    ("asphalt", 65.0, "t4_asphalt_65_smc_pwm_moderate", "smc_pwm", 1),
    ("slippery", 45.0, "t4_slippery_45_p1r4_moderate", "p1r4", 2),
    ("slippery", 45.0, "t4_slippery_45_off_low", "none", 1),
]


def params(surface: str, v0: float, lever: str, seed: int) -> dict[str, object]:
    return {
        "scenario.surface": surface,
        "scenario.road": "",
        "scenario.v0_kmh": v0,
        "scenario.lever": lever,
        "scenario.seed": seed,
    }


def batch(bag: Path, rest: list[tuple[dict[str, object], dict[str, object]]]) -> GraphRun:
    """The first of STOPS, then ``rest`` (plant, ECU parameters), through one lockstep graph."""
    first = STOPS[0]
    return run_graph(
        plant_overrides=params(*first[:3], first[4]),
        ecu_overrides={"controller": first[3]},
        clock="lockstep",
        bag=bag,
        domain_id=next_domain_id(),
        next_stops=rest,
    )


def test_one_graph_brakes_several_stops_each_as_in_process(tmp_path, plant_cfg, ecu_cfg):
    """Three stops, three controllers, one graph and one bag: each stop read back equals its
    in-process stop (1e-9), its stamps from 0 s, the stops a second apart in the bag."""
    graph = batch(
        tmp_path / "bag", [(params(*s[:3], s[4]), {"controller": s[3]}) for s in STOPS[1:]]
    )
    assert graph.outcomes == ["stopped"] * 3  # the launcher followed the run on the reports
    runs = read_runs(tmp_path / "bag", plant_cfg)
    assert len(runs) == 3
    for (surface, v0, lever, controller, seed), got in zip(STOPS, runs, strict=True):
        cfg = plant_cfg.with_scenario(surface=surface, v0_kmh=v0, lever=lever, seed=seed)
        alone = run_stop(cfg, ecu_cfg.make(controller))
        assert got.run.distance_m == pytest.approx(alone.distance_m, rel=1e-9)
        assert got.run.stop_time_s == pytest.approx(alone.stop_time_s, rel=1e-9)
        assert len(got.run.samples) == len(alone.samples)
        assert got.run.samples[0].stamp_s == 0.0
        assert got.run.outputs[-1].controller == controller
    starts = [float(r.plant_report["t0_s"]) for r in runs]
    assert starts[0] == 0.0 and all(b - a > 1.0 for a, b in zip(starts, starts[1:]))
    with pytest.raises(BagError, match="holds 3 stops; read them with read_runs"):
        read_run(tmp_path / "bag", plant_cfg)


def test_a_scenario_the_plant_refuses_ends_the_batch_in_one_line(tmp_path, plant_cfg):
    """The second stop asks for a surface the plant does not have: the parameter service refuses
    it with the plant's own reason, the launcher says so and ends the graph; the bag is finished
    and holds the first stop."""
    with pytest.raises(ConfigError) as err:
        batch(tmp_path / "bag", [(params("ice", 45.0, "low", 1), {})])
    assert "stop 2: plant_node refused: scenario.surface: unknown value 'ice'" in str(err.value)
    assert len(read_runs(tmp_path / "bag", plant_cfg)) == 1


def test_bike_start_is_refused_while_a_stop_runs_and_the_graph_runs_on(tmp_path, plant_cfg):
    """A second caller asks for the next stop while the first is braking (realtime, from 120
    km/h on the slippery floor: 5 s of wall time): refused, naming why; the graph goes on and
    the batch completes."""
    import rclpy
    from std_srvs.srv import Trigger

    domain = next_domain_id()
    first = STOPS[0]
    answers: list[object] = []

    def intrude() -> None:
        """Ask for the next stop as soon as the plant offers the service."""
        ctx = rclpy.Context()
        rclpy.init(context=ctx, domain_id=domain)
        try:
            node = rclpy.create_node("intruder", context=ctx)
            client = node.create_client(Trigger, T.START_SERVICE)
            executor = rclpy.executors.SingleThreadedExecutor(context=ctx)
            executor.add_node(node)
            deadline = time.monotonic() + 30.0
            while not client.service_is_ready() and time.monotonic() < deadline:
                executor.spin_once(timeout_sec=0.05)
            future = client.call_async(Trigger.Request())
            while not future.done() and time.monotonic() < deadline:
                executor.spin_once(timeout_sec=0.05)
            answers.append(future.result())
            node.destroy_node()
        finally:
            rclpy.shutdown(context=ctx)

    worker = threading.Thread(target=intrude)
    worker.start()
    run_graph(  # the launcher (main thread) ends its nodes on signals
        plant_overrides=params("slippery", 120.0, first[2], 1),
        ecu_overrides={"controller": first[3]},
        clock="realtime",
        bag=tmp_path / "bag",
        domain_id=domain,
        next_stops=[(params(*STOPS[2][:3], 1), {"controller": "none"})],
    )
    worker.join(timeout=60)
    [answer] = answers
    assert not answer.success and "a stop is running" in answer.message
    assert len(read_runs(tmp_path / "bag", plant_cfg)) == 2


def test_paper_through_one_graph_equals_the_in_process_table(tmp_path):
    inproc = motoabs("paper", "--seeds", "1", "--json")
    graph = motoabs(
        "paper",
        "--graph",
        "--seeds",
        "1",
        "--json",
        "--bag",
        str(tmp_path / "bag"),
        "--domain-id",
        str(next_domain_id()),
    )
    assert inproc.returncode == graph.returncode == 0, graph.stderr
    a, b = json.loads(inproc.stdout), json.loads(graph.stdout)
    assert len(a) == len(b) == 14
    assert a == b  # every figure of every row (rounded as the table rounds them)
    assert Path(tmp_path / "bag" / "metadata.yaml").is_file()
