"""The ECU node's gathering of a tick's messages by stamp, driven in-process: realtime stamps
with a late timer's jitter, and ticks the watch answers from the ECU's own count."""

from __future__ import annotations

from collections.abc import Iterator

import pytest
import rclpy

from motoabs_ros.nodes.convert import SampleEncoder, time_msg
from motoabs_ros.nodes.ecu_node import EcuNode
from motoabs_ros.sim.closedloop import run_stop

MS = 1_000_000
T0 = 1_000_000_000_000  # ns: a realtime stamp, the node clock when the sample was taken


class FakeWall:
    """The node's wall clock (s), moved by the test."""

    def __init__(self) -> None:
        self.s = 0.0

    def __call__(self) -> float:
        return self.s


@pytest.fixture
def ecu(domain_id: int) -> Iterator[tuple[EcuNode, FakeWall, list[int]]]:
    """A realtime EcuNode in this process, its wall clock the test's, and the stamps of the
    commands it publishes."""
    rclpy.init(domain_id=domain_id)
    node = EcuNode()
    wall = FakeWall()
    node.wall = wall
    node.last_answer_wall = wall()
    stamps: list[int] = []
    publish = node.pub_command.publish

    def record(msg) -> None:  # type: ignore[no-untyped-def]
        stamps.append(msg.header.stamp.sec * 10**9 + msg.header.stamp.nanosec)
        publish(msg)

    node.pub_command.publish = record  # type: ignore[method-assign]
    try:
        yield node, wall, stamps
    finally:
        node.destroy_node()
        rclpy.shutdown()


@pytest.fixture(scope="module")
def samples(plant_cfg, ecu_cfg) -> list:
    """The first samples of a real stop, the bike moving fast."""
    return run_stop(plant_cfg, ecu_cfg.make()).samples[:12]


def send(node: EcuNode, sample, stamp_ns: int) -> None:
    """All four messages of one sample, as the plant sends them."""
    for slot, msg in enumerate(SampleEncoder().encode(sample, time_msg(stamp_ns))):
        node._on_part(slot, msg)


def test_two_samples_less_than_half_a_tick_apart_are_both_answered(ecu, samples):
    # a plant timer 6 ms late on one tick and on time on the next: its true stamps lie 4 ms
    # apart; both are samples of their own ticks, and neither is a late message
    node, wall, stamps = ecu
    sent = [T0, T0 + 10 * MS, T0 + 26 * MS, T0 + 30 * MS, T0 + 40 * MS]
    for s, ns in zip(samples, sent):
        send(node, s, ns)
        wall.s += 0.001
    assert stamps == sent and node.late == 0 and node.own_count_ticks == 0


def test_a_sample_that_comes_after_the_tick_answered_from_the_ecu_s_count_is_late(ecu, samples):
    node, wall, stamps = ecu
    send(node, samples[0], T0)
    send(node, samples[1], T0 + 10 * MS)
    wall.s += 0.016  # no message for the timeout and a tick: the watch answers from its count
    node._watch()
    assert stamps == [T0, T0 + 10 * MS, T0 + 20 * MS] and node.own_count_ticks == 1
    # that tick's sample, taken 3 ms late, comes now: it is the tick answered, not a new one
    send(node, samples[2], T0 + 23 * MS)
    assert node.late == 4 and len(stamps) == 3
    # the next sample, on time and only 7 ms after it, is answered as a tick of its own
    send(node, samples[3], T0 + 30 * MS)
    assert stamps[-1] == T0 + 30 * MS and len(stamps) == 4 and node.late == 4


def test_a_sample_well_past_the_tick_answered_from_the_count_is_a_tick_of_its_own(ecu, samples):
    # the plant itself was late: the watch's answer stood for a tick not yet sampled, and the
    # sample that then comes is answered (the summary's own_count_ticks accounts for the extra)
    node, wall, stamps = ecu
    send(node, samples[0], T0)
    send(node, samples[1], T0 + 10 * MS)
    wall.s += 0.016
    node._watch()
    send(node, samples[2], T0 + 28 * MS)
    assert stamps == [T0, T0 + 10 * MS, T0 + 20 * MS, T0 + 28 * MS]
    assert node.late == 0 and node.own_count_ticks == 1
    # and the next sample is not mistaken for that tick's: the watch's tick is settled
    send(node, samples[3], T0 + 31 * MS)
    assert stamps[-1] == T0 + 31 * MS and node.late == 0


def test_a_message_of_a_tick_answered_with_its_sample_is_late_whatever_its_slot(ecu, samples):
    node, wall, stamps = ecu
    msgs = SampleEncoder().encode(samples[0], time_msg(T0))
    for slot in (0, 2, 3):
        node._on_part(slot, msgs[slot])
    wall.s += 0.006  # past the 5 ms sample timeout: answered with what has come
    node._watch()
    assert stamps == [T0] and node.incomplete == 1
    node._on_part(1, msgs[1])
    assert node.late == 1 and stamps == [T0]


def test_no_tick_is_answered_from_the_count_before_the_stop_s_second_sample(ecu, samples):
    # the plant holds sample 0 for its answer, then starts its clock: that wait is no tick
    node, wall, stamps = ecu
    send(node, samples[0], T0)
    wall.s += 0.05
    node._watch()
    assert stamps == [T0] and node.own_count_ticks == 0
    send(node, samples[1], T0 + 40 * MS)
    wall.s += 0.016  # once the ticks run, silence is answered
    node._watch()
    assert stamps == [T0, T0 + 40 * MS, T0 + 50 * MS] and node.own_count_ticks == 1


def test_the_console_is_told_once_a_stop_when_the_lamp_lights_and_when_abs_goes_off(ecu):
    """/diagnostics says it every tick; the node's console says it once: the lamp (degraded)
    with its codes, then the fail-safe; a new stop's ECU is told of afresh."""
    from types import SimpleNamespace

    node, _, _ = ecu
    said: list[tuple[str, str]] = []
    logger = SimpleNamespace(
        warning=lambda m: said.append(("warning", m)), error=lambda m: said.append(("error", m))
    )
    node.get_logger = lambda: logger  # type: ignore[method-assign]

    def monitor(lamp_s, failsafe_s, codes):  # type: ignore[no-untyped-def]
        return SimpleNamespace(
            lamp=lamp_s is not None, lamp_on_s=lamp_s, failsafe=failsafe_s is not None,
            failsafe_s=failsafe_s, active_codes=lambda: codes,
        )  # fmt: skip

    healthy = monitor(None, None, [])
    node._say_lamp(healthy)
    assert said == []
    degraded = monitor(0.31, None, ["CALIPER_PRESSURE_RANGE"])
    for _ in range(3):
        node._say_lamp(degraded)
    assert said == [
        ("warning", "warning lamp on at 0.31 s: ABS degraded (CALIPER_PRESSURE_RANGE)")
    ]
    degraded.failsafe, degraded.failsafe_s = True, 0.5
    degraded.active_codes = lambda: ["CALIPER_PRESSURE_RANGE", "FRONT_WHEEL_TIMEOUT"]
    node._say_lamp(degraded)
    node._say_lamp(degraded)
    assert said[1:] == [
        (
            "error",
            "fail-safe at 0.50 s: ABS off, warning lamp on "
            "(CALIPER_PRESSURE_RANGE, FRONT_WHEEL_TIMEOUT)",
        )
    ]
    node._say_lamp(monitor(0.2, 0.2, ["ACCEL_TIMEOUT"]))  # the next stop's ECU, off at once
    assert said[2:] == [("error", "fail-safe at 0.20 s: ABS off, warning lamp on (ACCEL_TIMEOUT)")]
