"""The ECU node alone, driven by this test as the plant: live controller swap and refused
values."""

from __future__ import annotations

import os
import subprocess
import sys
import time
from pathlib import Path

import pytest
import rclpy
from rcl_interfaces.msg import Parameter as ParameterMsg
from rcl_interfaces.msg import ParameterType, ParameterValue
from rcl_interfaces.srv import GetParameters, SetParameters
from sensor_msgs.msg import FluidPressure, Imu, JointState

from motoabs_ros.ecu.controllers import make_controller
from motoabs_ros.nodes import topics as T
from motoabs_ros.nodes.convert import NS, SampleEncoder, command_value, time_msg
from motoabs_ros.sim.closedloop import run_stop

pytestmark = pytest.mark.graph  # every test here runs ROS 2 nodes or tools (conftest)

REPO = Path(__file__).resolve().parent.parent
SWAP_AT = 60  # sample index at which the controller is changed
RETUNE_AT = 90  # sample index at which a gain of the active controller is changed
NEW_APPLY_DUTY = 0.5  # after the swap, P1R4 applies (and holds no release)


def string_param(name: str, value: str) -> ParameterMsg:
    return ParameterMsg(
        name=name, value=ParameterValue(type=ParameterType.PARAMETER_STRING, string_value=value)
    )


def double_param(name: str, value: float) -> ParameterMsg:
    return ParameterMsg(
        name=name, value=ParameterValue(type=ParameterType.PARAMETER_DOUBLE, double_value=value)
    )


@pytest.fixture
def ecu_graph(domain_id: int):
    """An ecu_node process and a test node (the 'plant') on a domain of their own."""
    env = dict(os.environ, ROS_DOMAIN_ID=str(domain_id))
    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "motoabs_ros.nodes.ecu_node",
            "--ros-args",
            "--params-file",
            str(REPO / "config" / "ecu.yaml"),
            # lockstep, paced by the samples: the test pauses between two of them to change
            # parameters, and a realtime ECU would answer the tick that falls due meanwhile on
            # its own, from held readings (as it must when a plant goes quiet)
            "-p",
            "use_sim_time:=true",
            "-p",
            "node.lockstep_sample_timeout_s:=5.0",
        ],
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )
    ctx = rclpy.Context()
    rclpy.init(context=ctx, domain_id=domain_id)
    node = rclpy.create_node("test_plant", context=ctx)
    try:
        yield node, proc
    finally:
        node.destroy_node()
        rclpy.shutdown(context=ctx)
        proc.terminate()
        proc.communicate(timeout=20)


def call(node, client, request, timeout_s: float = 10.0):
    future = client.call_async(request)
    executor = rclpy.executors.SingleThreadedExecutor(context=node.context)
    executor.add_node(node)
    executor.spin_until_future_complete(future, timeout_sec=timeout_s)
    executor.remove_node(node)
    assert future.done(), "no answer from the parameter service"
    return future.result()


def test_controller_and_gains_change_while_running_and_bad_values_are_refused(
    ecu_graph, plant_cfg, ecu_cfg
):
    node, proc = ecu_graph
    # the samples a real stop produced: on the slippery floor, where the tyre and not the lift
    # limit sets the pressure (on asphalt the rear-lift guard caps every apply)
    slippery = plant_cfg.with_scenario(
        surface="slippery", v0_kmh=45.0, lever="t4_slippery_45_smc_pwm_moderate"
    )
    samples = run_stop(slippery, ecu_cfg.make()).samples
    # the same samples answered in-process, with the swap at the same sample
    ecu = ecu_cfg.make("smc_pwm")
    expected = []
    for i, s in enumerate(samples):
        if i == SWAP_AT:
            ecu.select(ecu_cfg.make_controller("p1r4"))
        if i == RETUNE_AT:
            ecu.select(
                make_controller("p1r4", {**ecu_cfg.flat, "p1r4.apply_duty": NEW_APPLY_DUTY})
            )
        expected.append(ecu.step(s).command)
    unretuned = ecu_cfg.make("smc_pwm")
    without_retune = []
    for i, s in enumerate(samples):
        if i == SWAP_AT:
            unretuned.select(ecu_cfg.make_controller("p1r4"))
        without_retune.append(unretuned.step(s).command)
    assert (
        without_retune[RETUNE_AT:] != expected[RETUNE_AT:]
    )  # the new gain does change the commands

    got: dict[int, float] = {}
    node.create_subscription(
        JointState,
        T.MOTOR_COMMAND.name,
        lambda m: got.__setitem__(
            m.header.stamp.sec * NS + m.header.stamp.nanosec, command_value(m)
        ),
        T.qos(T.MOTOR_COMMAND),
    )
    pubs = [
        node.create_publisher(typ, t.name, T.qos(t))
        for typ, t in zip((JointState, Imu, FluidPressure, FluidPressure), T.SENSOR_TOPICS)
    ]
    set_client = node.create_client(SetParameters, "/ecu_node/set_parameters")
    get_client = node.create_client(GetParameters, "/ecu_node/get_parameters")
    executor = rclpy.executors.SingleThreadedExecutor(context=node.context)
    executor.add_node(node)
    deadline = time.monotonic() + 30
    while not (all(p.get_subscription_count() for p in pubs) and set_client.service_is_ready()):
        assert time.monotonic() < deadline, "ecu_node did not come up"
        executor.spin_once(timeout_sec=0.1)

    encoder = SampleEncoder()
    for i, s in enumerate(samples):
        if i == SWAP_AT:
            executor.remove_node(node)
            res = call(
                node,
                set_client,
                SetParameters.Request(parameters=[string_param("controller", "bogus")]),
            )
            assert not res.results[0].successful
            assert (
                "unknown value 'bogus'" in res.results[0].reason
                and "p1r4" in res.results[0].reason
            )
            res = call(
                node,
                set_client,
                SetParameters.Request(parameters=[double_param("smc_pwm.boundary", -1.0)]),
            )
            assert not res.results[0].successful
            # `ros2 param set /ecu_node controller none` as typed: the CLI reads the value as
            # YAML, and none stays a string (off would be false)
            import yaml

            typed = yaml.safe_load("none")
            assert isinstance(typed, str) and yaml.safe_load("off") is False
            res = call(
                node,
                set_client,
                SetParameters.Request(parameters=[string_param("controller", typed)]),
            )
            assert res.results[0].successful, res.results[0].reason
            res = call(
                node,
                set_client,
                SetParameters.Request(parameters=[string_param("controller", "p1r4")]),
            )
            assert res.results[0].successful, res.results[0].reason
            now = call(
                node, get_client, GetParameters.Request(names=["controller", "smc_pwm.boundary"])
            )
            assert [now.values[0].string_value, now.values[1].double_value] == [
                "p1r4",
                ecu_cfg.flat["smc_pwm.boundary"],
            ]
            executor.add_node(node)
        if i == RETUNE_AT:
            executor.remove_node(node)
            res = call(
                node,
                set_client,
                SetParameters.Request(
                    parameters=[double_param("p1r4.apply_duty", NEW_APPLY_DUTY)]
                ),
            )
            assert res.results[0].successful, res.results[0].reason
            executor.add_node(node)
        stamp_ns = round(s.stamp_s * 1e9)
        for p, m in zip(pubs, encoder.encode(s, time_msg(stamp_ns))):
            p.publish(m)
        deadline = time.monotonic() + 10
        while stamp_ns not in got:
            assert time.monotonic() < deadline, f"no command for sample {i}"
            executor.spin_once(timeout_sec=0.05)
    assert len(got) == len(samples)  # a command for every sample, none missed across the swap
    # equal up to rounding: stamps travel as integer nanoseconds, so dt differs in the last bits
    assert [got[round(s.stamp_s * 1e9)] for s in samples] == pytest.approx(
        expected, rel=1e-9, abs=1e-12
    )
    smc_only = ecu_cfg.make(
        "smc_pwm"
    )  # and after the swap they are not what smc_pwm would have given
    assert [smc_only.step(s).command for s in samples][SWAP_AT:] != pytest.approx(
        expected[SWAP_AT:], rel=1e-6
    )
    assert proc.poll() is None  # refused values did not end the node
