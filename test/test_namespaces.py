"""Namespaces, several bikes in one domain, remaps, and the names a bag records (real
processes)."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time
from pathlib import Path

import pytest
from conftest import next_domain_id
from test_cli import REPO, motoabs

from motoabs_ros.bag.reader import read_messages, read_metadata
from motoabs_ros.bag.run import read_run
from motoabs_ros.bag.writer import BagWriter
from motoabs_ros.errors import BagError
from motoabs_ros.model.plant import load_plant_config
from motoabs_ros.nodes import topics as T
from motoabs_ros.sim.closedloop import run_stop

pytestmark = pytest.mark.graph  # every test here runs ROS 2 nodes or tools (conftest)


def recorded(bag: Path) -> set[str]:
    return {t["topic_metadata"]["name"] for t in read_metadata(bag)["topics_with_message_count"]}


def start_run(tmp_path: Path, name: str, domain: int, *extra: str) -> subprocess.Popen:
    return subprocess.Popen(
        [
            sys.executable,
            "-m",
            "motoabs_ros.cli",
            "run",
            "--bag",
            str(tmp_path / name),
            "--no-plot",
            "--json",
            "--domain-id",
            str(domain),
            *extra,
        ],
        cwd=REPO,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )


def test_two_bikes_in_one_domain_each_record_only_their_own_and_stop_as_in_process(
    tmp_path, plant_cfg, ecu_cfg
):
    """Lockstep, one domain: /b1 with SMC-PWM and /b2 with P1R4 run at the same time; each bag
    holds its bike's topics alone (its own simulated clock /NS/clock included), and each
    stop is the in-process stop of its controller to 1e-9."""
    domain = next_domain_id()
    procs = {
        ns: start_run(tmp_path, ns, domain, "--namespace", ns, "--controller", c)
        for ns, c in (("b1", "smc_pwm"), ("b2", "p1r4"))
    }
    out = {}
    for ns, p in procs.items():
        stdout, stderr = p.communicate(timeout=240)
        assert p.returncode == 0, stderr
        out[ns] = json.loads(stdout.strip().splitlines()[-1])
    for ns, controller in (("b1", "smc_pwm"), ("b2", "p1r4")):
        names = recorded(tmp_path / ns)
        own = {t.under(f"/{ns}") for t in T.RECORDED if t is not T.CLOCK}
        assert names == own | {f"/{ns}/clock"}, names
        alone = run_stop(plant_cfg, ecu_cfg.make(controller))
        assert out[ns]["distance_m"] == pytest.approx(alone.distance_m, rel=1e-9, abs=1e-9)
        assert out[ns]["controller"] == controller and out[ns]["namespace"] == f"/{ns}"
        # every tick was answered once, by its own ECU
        assert out[ns]["misses"] == 0
        cmds = [m for m in read_messages(tmp_path / ns) if m.topic.endswith("abs/motor_command")]
        samples = [m for m in read_messages(tmp_path / ns) if m.topic.endswith("bike/imu")]
        assert len(cmds) == len(samples) > 100
    assert out["b1"]["distance_m"] != out["b2"]["distance_m"]


def test_a_node_started_with_ns_publishes_what_the_namespaced_bag_records(tmp_path):
    """`-r __ns:=/nsq` by hand gives the topics `motoabs run --namespace nsq` records."""
    domain = next_domain_id()
    env = dict(os.environ, ROS_DOMAIN_ID=str(domain))
    plant = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "motoabs_ros.nodes.plant_node",
            "--ros-args",
            "-r",
            "__ns:=/nsq",
            "-p",
            "run.start_timeout_s:=30.0",
        ],
        cwd=REPO,
        env=env,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    try:
        import rclpy

        rclpy.init(args=["--ros-args"], domain_id=domain)
        try:
            node = rclpy.create_node("probe")
            seen: set[str] = set()
            deadline = time.monotonic() + 20.0
            want = {t.under("/nsq") for t in (*T.SENSOR_TOPICS, T.GROUND_TRUTH, T.DIAGNOSTICS)}
            while time.monotonic() < deadline and not want <= seen:
                rclpy.spin_once(node, timeout_sec=0.2)
                seen = {n for n, _ in node.get_topic_names_and_types()}
            node.destroy_node()
        finally:
            rclpy.shutdown()
    finally:
        plant.kill()
        plant.wait()
    assert want <= seen
    assert not {t.name for t in T.SENSOR_TOPICS} & seen  # nothing in the root namespace
    res = motoabs(
        "run",
        "--namespace",
        "nsq",
        "--bag",
        str(tmp_path / "bag"),
        "--no-plot",
        "--domain-id",
        str(next_domain_id()),
    )
    assert res.returncode == 0, res.stderr
    assert want <= recorded(tmp_path / "bag")


def test_a_remapped_topic_is_recorded_remapped_and_still_read(tmp_path, plant_cfg, ecu_cfg):
    res = motoabs(
        "run",
        "--remap",
        "bike/imu:=bike/imu_raw",
        "--bag",
        str(tmp_path / "bag"),
        "--no-plot",
        "--json",
        "--domain-id",
        str(next_domain_id()),
    )
    assert res.returncode == 0, res.stderr
    names = recorded(tmp_path / "bag")
    assert "/bike/imu_raw" in names and "/bike/imu" not in names
    out = json.loads(res.stdout.strip().splitlines()[-1])
    assert out["distance_m"] == pytest.approx(
        run_stop(plant_cfg, ecu_cfg.make()).distance_m, rel=1e-9
    )
    # read as the IMU it was: the accelerometer is in every sample
    run = read_run(tmp_path / "bag", plant_cfg, {"/bike/imu_raw": "/bike/imu"}).run
    assert all(s.accel_x_mps2 is not None for s in run.samples)
    bare = read_run(tmp_path / "bag", plant_cfg).run  # without the rename: no accelerometer
    assert all(s.accel_x_mps2 is None for s in bare.samples)


def test_a_bag_with_two_bikes_is_refused_in_one_line(tmp_path):
    res = motoabs(
        "run",
        "--namespace",
        "b1",
        "--bag",
        str(tmp_path / "one"),
        "--no-plot",
        "--domain-id",
        str(next_domain_id()),
    )
    assert res.returncode == 0, res.stderr
    mixed = tmp_path / "mixed"
    with BagWriter(mixed) as out:
        for m in read_messages(tmp_path / "one"):
            for ns in ("/b1", "/b9"):
                name = m.topic.replace("/b1", ns, 1)
                if name not in out.topics:
                    out.add_topic(name, m.msgtype, [])
                out.write(name, m.data, m.log_time_ns)
    with pytest.raises(BagError) as err:
        read_run(mixed, load_plant_config())
    assert "several bikes (namespaces /b1, /b9)" in str(err.value)


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (("--namespace", "2bike"), "--namespace: '2bike' is not a ROS 2 namespace"),
        (("--namespace", "/a//b"), "is not a ROS 2 namespace"),
        (("--namespace", "bike-2"), "is not a ROS 2 namespace"),
        (("--remap", "bike/imu"), "--remap: 'bike/imu' is not FROM:=TO"),
        (("--remap", "bike/imu:=1x"), "is not FROM:=TO"),
    ],
)
def test_a_bad_namespace_or_remap_is_one_line_and_exit_2(tmp_path, args, message):
    res = motoabs("run", *args, "--bag", str(tmp_path / "bag"), "--domain-id", "0")
    assert res.returncode == 2 and message in res.stderr
    assert len(res.stderr.strip().splitlines()) == 1
    assert not (tmp_path / "bag").exists()


def test_a_params_file_that_ros_would_skip_in_the_namespace_is_refused(tmp_path):
    """`plant_node:` alone does not reach /b3/plant_node (rcl matches the full name): refused,
    where ROS 2 would silently run on the shipped values; `/**/plant_node:` applies."""
    shipped = (REPO / "config" / "plant.yaml").read_text()
    old_style = tmp_path / "plant.yaml"
    old_style.write_text(shipped.replace("/**/plant_node:", "plant_node:", 1))
    res = motoabs(
        "--plant-config",
        str(old_style),
        "run",
        "--namespace",
        "b3",
        "--bag",
        str(tmp_path / "bag"),
        "--domain-id",
        "0",
    )
    assert res.returncode == 2
    assert "do not apply to plant_node in namespace /b3" in res.stderr
    assert "key it '/**/plant_node:'" in res.stderr
    assert not (tmp_path / "bag").exists()
