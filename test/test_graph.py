"""The ROS 2 graph with real processes and real DDS: launcher, bag contents, determinism, clocks.

Each test has its own ROS_DOMAIN_ID. The bags are read back with rosbags, a reader
independent of the project's own.
"""

from __future__ import annotations

import contextlib
import json
import os
import signal
import subprocess
import sys
import time
from collections import Counter, defaultdict
from pathlib import Path
from typing import Any

import pytest
import yaml
from conftest import next_domain_id
from rosbags.highlevel import AnyReader

from motoabs_ros.bag.run import read_summaries
from motoabs_ros.nodes import topics as T
from motoabs_ros.sim.closedloop import run_stop
from motoabs_ros.sim.metrics import summarise

REPO = Path(__file__).resolve().parent.parent
STAMPED_PER_TICK = [
    t.name for t in (*T.SENSOR_TOPICS, T.GROUND_TRUTH, T.MOTOR_COMMAND, T.ESTIMATE)
]


def launch(
    bag: Path, domain: int, *args: str, timeout: float = 180.0
) -> subprocess.CompletedProcess:
    """``motoabs run`` as a user starts it."""
    return subprocess.run(
        [
            sys.executable,
            "-m",
            "motoabs_ros.cli",
            "run",
            "--bag",
            str(bag),
            "--domain-id",
            str(domain),
            "--json",
            "--no-plot",
            *args,
        ],
        capture_output=True,
        text=True,
        cwd=REPO,
        timeout=timeout,
    )


def start_run(bag: Path, domain: int, *args: str, **popen: Any) -> subprocess.Popen:
    """``motoabs run --clock realtime`` in the background, returned once its plant is braking."""
    proc = subprocess.Popen(
        [sys.executable, "-m", "motoabs_ros.cli", "run", "--bag", str(bag), "--domain-id",
         str(domain), "--clock", "realtime", "--no-plot", "--json", *args],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=REPO, **popen,
    )  # fmt: skip
    log = bag.with_name(bag.name + ".logs") / "plant_node.log"
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and not (
        log.exists() and "graph connected" in log.read_text()
    ):
        time.sleep(0.005)
    assert log.exists(), "the run did not start"
    return proc


def read_bag(bag: Path) -> dict[str, list]:
    """Per topic: (msgtype, header-or-clock stamp ns, message, canonical CDR) in bag order, via
    rosbags.

    The canonical CDR is the message re-encoded by rosbags: the DDS encoder leaves padding
    bytes unset, so raw bytes of equal messages can differ in their padding.
    """
    out: dict[str, list] = defaultdict(list)
    with AnyReader([bag]) as reader:
        for conn, _, raw in reader.messages():
            msg = reader.deserialize(raw, conn.msgtype)
            stamp = msg.clock if conn.topic == "/clock" else getattr(msg, "header", None)
            stamp = getattr(stamp, "stamp", stamp)
            ns = None if stamp is None else stamp.sec * 10**9 + stamp.nanosec
            out[conn.topic].append(
                (conn.msgtype, ns, msg, bytes(reader.typestore.serialize_cdr(msg, conn.msgtype)))
            )
    return out


@pytest.fixture(scope="module")
def lockstep_bags() -> list[Path]:
    """Where lockstep_runs put its bags."""
    return []


def _lockstep_run(
    i: int, lockstep_bags: list[Path], tmp_path_factory: pytest.TempPathFactory
) -> tuple[dict, dict[str, list]]:
    """The default scenario through the launcher, its summary and its bag read back."""
    bag = tmp_path_factory.mktemp(f"lockstep{i}") / "bag"
    res = launch(bag, next_domain_id())
    assert res.returncode == 0, res.stderr + res.stdout
    lockstep_bags.append(bag)
    return json.loads(res.stdout.strip().splitlines()[-1]), read_bag(bag)


@pytest.fixture(scope="module")
def lockstep_runs(
    lockstep_bags: list[Path], tmp_path_factory: pytest.TempPathFactory
) -> list[tuple[dict, dict[str, list]]]:
    """The default scenario through the launcher, with its bag read back (the quick tier's one
    stop through the graph)."""
    return [_lockstep_run(0, lockstep_bags, tmp_path_factory)]


@pytest.fixture(scope="module")
def lockstep_repeat(
    lockstep_runs: list[tuple[dict, dict[str, list]]],
    lockstep_bags: list[Path],
    tmp_path_factory: pytest.TempPathFactory,
) -> tuple[dict, dict[str, list]]:
    """The same stop again (same seed), in a bag of its own."""
    return _lockstep_run(1, lockstep_bags, tmp_path_factory)


def test_every_design_topic_is_recorded_with_its_type_and_every_message_deserialises(
    lockstep_runs,
):
    summary, topics = lockstep_runs[0]
    for t in T.RECORDED:
        assert t.name in topics, f"{t.name} missing from the bag"
        assert {m[0] for m in topics[t.name]} == {t.msgtype}
    assert T.GROUND_TRUTH.name in topics and len(topics[T.WHEEL_SPEEDS.name]) > 100


def test_the_bag_holds_every_message_the_nodes_published(lockstep_runs):
    summary, topics = lockstep_runs[0]
    published: Counter[str] = Counter()
    # each from the node's own account in the bag (topics.summary_values: typed, not log text);
    # the logger publishes only its pacing topic, which is not recorded
    assert set(summary["published"]) == {"plant_node", "ecu_node"}
    for counts in summary["published"].values():
        published.update(counts)
    assert {k: len(v) for k, v in topics.items()} == dict(published)


def test_each_node_s_account_reads_back_from_the_bag(lockstep_runs, lockstep_bags):
    """The plant's and the ECU's summaries, read from the bag in this process (what the launcher
    reports as ``published`` and ``timing``): the same counts as the run's JSON, the plant's
    wall-clock figures, the ECU's answered ticks one per sample."""
    from motoabs_ros.bag.run import read_summaries

    summary, topics = lockstep_runs[0]
    got = read_summaries(lockstep_bags[0])
    assert set(got) == {"plant_node", "ecu_node"}
    assert {n: s.published for n, s in got.items()} == summary["published"]
    assert got["plant_node"].figures == summary["timing"]
    assert got["plant_node"].figures["realtime_factor"] > 1.0
    assert got["ecu_node"].figures["answered"] == len(topics[T.WHEEL_SPEEDS.name])


def test_stamps_strictly_increase_and_every_sample_has_its_command(lockstep_runs):
    _, topics = lockstep_runs[0]
    for name in [*STAMPED_PER_TICK, T.CLOCK.name]:
        stamps = [m[1] for m in topics[name]]
        assert all(b > a for a, b in zip(stamps, stamps[1:])), name
    sample_stamps = [m[1] for m in topics[T.WHEEL_SPEEDS.name]]
    for t in T.SENSOR_TOPICS:
        assert [m[1] for m in topics[t.name]] == sample_stamps
    assert [m[1] for m in topics[T.MOTOR_COMMAND.name]] == sample_stamps
    assert [m[1] for m in topics[T.ESTIMATE.name]] == sample_stamps
    by_source: dict[str, list[int]] = defaultdict(
        list
    )  # two publishers: each status in order, interleaved by arrival
    for m in topics[T.DIAGNOSTICS.name]:
        by_source[m[2].status[0].name].append(m[1])
    summaries = {T.summary_name("plant_node"), T.summary_name("ecu_node")}
    assert set(by_source) == {T.PLANT_STATUS, T.ECU_STATUS, T.EVENT_STATUS, *summaries}
    assert all(v == sorted(v) for v in by_source.values())
    last = max(m[1] for m in topics[T.GROUND_TRUTH.name])  # the stop's last tick
    assert all(by_source[name] == [last] for name in summaries), by_source  # one each, at it


def test_lockstep_graph_gives_the_numbers_of_the_in_process_run(lockstep_runs, plant_cfg, ecu_cfg):
    summary, topics = lockstep_runs[0]
    ref = summarise(run_stop(plant_cfg, ecu_cfg.make()))
    assert summary["misses"] == 0
    # a healthy stop: no lamp, no fail-safe, no watchdog trip, no detection at all
    assert (
        summary["lamp_on_s"],
        summary["failsafe_s"],
        summary["watchdog_trips"],
        summary["detections"],
    ) == (None, None, 0, [])
    assert abs(summary["distance_m"] - ref.distance_m) / ref.distance_m < 1e-9
    assert abs(summary["time_s"] - ref.time_s) / ref.time_s < 1e-9
    assert summary["slip_in_band_share"] == pytest.approx(ref.slip_in_band_share, abs=1e-6)
    # and from the raw ground truth in the bag, read by the independent reader
    last = topics[T.GROUND_TRUTH.name][-1][2]
    assert abs(last.pose.pose.position.x - ref.distance_m) / ref.distance_m < 1e-9
    assert last.twist.twist.linear.x == 0.0


@pytest.mark.graph  # conftest: not in the quick tier
def test_a_lift_off_and_its_touch_down_are_events_and_warn_in_the_bag(
    tmp_path, plant_cfg, ecu_cfg
):
    """No ABS, a hard squeeze on asphalt: the rear wheel rises twice and lands twice. The plant's
    per-tick status is WARN exactly while the rear is reported up (from the lift-off event to the
    touch-down, at the tick), OK otherwise; the events are the in-process ones."""
    lever = "t3_asphalt_65_off_high"
    ref = run_stop(plant_cfg.with_scenario(lever=lever), ecu_cfg.make("none"))
    lifts = [e.stamp_s for e in ref.events if e.name == "rear_lift_off"]
    lands = [e.stamp_s for e in ref.events if e.name == "rear_touch_down"]
    assert len(lifts) == len(lands) == 2 and ref.outcome == "stopped"
    bag = tmp_path / "bag"
    res = launch(bag, next_domain_id(), "--controller", "none", "--lever", lever)
    assert res.returncode == 0, res.stderr + res.stdout
    summary = json.loads(res.stdout.strip().splitlines()[-1])
    assert summary["lift_off_events"] == 2
    tick_ns = round(plant_cfg.params.integration.tick_s * 1e9)
    tick = plant_cfg.params.integration.tick_s
    warn_ticks, events = [], []
    for _, ns, msg, _ in read_bag(bag)[T.DIAGNOSTICS.name]:
        for status in msg.status:
            values = {kv.key: kv.value for kv in status.values}
            if status.name == T.EVENT_STATUS:  # an event: a status of its own, at its tick
                name, at = T.event_from_values(values)
                sent_s = msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9
                assert status.message == name and 0.0 <= sent_s - at <= tick + 1e-9
                events.append((name, at))
            elif status.name == T.PLANT_STATUS and status.level == 1:  # WARN
                warn_ticks.append(ns // tick_ns)
    assert [e for e in events if "rear" in e[0]] == sorted(
        [("rear_lift_off", t) for t in lifts] + [("rear_touch_down", t) for t in lands],
        key=lambda e: e[1],
    )
    assert events[-1][0] == "stopped"
    windows = []  # runs of consecutive WARN ticks
    for k in warn_ticks:
        if windows and k == windows[-1][1] + 1:
            windows[-1][1] = k
        else:
            windows.append([k, k])
    tick = plant_cfg.params.integration.tick_s
    assert len(windows) == 2, windows
    for (first, last), up, down in zip(windows, lifts, lands, strict=True):
        assert up <= first * tick <= up + tick + 1e-9  # WARN from the tick after the lift-off
        assert down <= (last + 1) * tick <= down + tick + 1e-9  # OK from the touch-down's tick


@pytest.mark.graph  # conftest: not in the quick tier (a second stop through the graph)
def test_lockstep_is_deterministic_payload_for_payload(lockstep_runs, lockstep_repeat):
    (_, a), (_, b) = lockstep_runs[0], lockstep_repeat
    assert a.keys() == b.keys()
    for name in a:
        if name == T.DIAGNOSTICS.name:
            continue
        assert [m[3] for m in a[name]] == [m[3] for m in b[name]], name

    # /diagnostics has two publishers: between them, arrival order is up to DDS; each one's is
    # fixed; the nodes' summaries carry wall-clock figures and are left out
    def per_source(msgs: list) -> dict[str, list[bytes]]:
        out: dict[str, list[bytes]] = defaultdict(list)
        for m in msgs:
            if not m[2].status[0].name.endswith(T.SUMMARY_SUFFIX):
                out[m[2].status[0].name].append(m[3])
        return dict(out)

    assert per_source(a[T.DIAGNOSTICS.name]) == per_source(b[T.DIAGNOSTICS.name])
    assert set(per_source(a[T.DIAGNOSTICS.name])) == {T.PLANT_STATUS, T.ECU_STATUS, T.EVENT_STATUS}


def test_each_message_s_log_time_is_the_clock_it_was_recorded_under(lockstep_runs, lockstep_bags):
    """In lockstep the logger's clock is ``/clock``: a ``/clock`` message is logged at its own
    time, every other message at a ``/clock`` value the bag holds (the last one the logger had
    seen, so 0 before the first), and a stamped message within one tick of its stamp (its
    ``/clock`` may come just before or after it; the estimate and the diagnostics are published
    after the tick's sample, sometimes once the clock has moved on)."""
    clock_ns: list[int] = []
    logged: list[tuple[str, int, int | None]] = []
    with AnyReader([lockstep_bags[0]]) as reader:
        for conn, log_ns, raw in reader.messages():
            msg = reader.deserialize(raw, conn.msgtype)
            stamp = msg.clock if conn.topic == T.CLOCK.name else getattr(msg, "header", None)
            stamp = getattr(stamp, "stamp", stamp)
            ns = None if stamp is None else stamp.sec * 10**9 + stamp.nanosec
            if conn.topic == T.CLOCK.name:
                assert log_ns == ns, "a /clock message logged at another time than its own"
                clock_ns.append(ns)
            else:
                logged.append((conn.topic, log_ns, ns))
    tick_ns = min(b - a for a, b in zip(clock_ns, clock_ns[1:]))
    assert tick_ns == 10_000_000
    known = {0, *clock_ns}
    stamped: Counter[str] = Counter()
    for topic, log_ns, ns in logged:
        assert log_ns in known, (topic, log_ns)
        if ns is not None:
            assert abs(log_ns - ns) <= tick_ns, (topic, log_ns, ns)
            stamped[topic] += 1
    assert all(stamped[name] > 100 for name in STAMPED_PER_TICK)


def realtime_books(bag: Path, topics: dict[str, list]) -> tuple[int, int]:
    """Check the books of a run's answers; returns (ticks the ECU answered from its own count,
    samples that came for such a tick, after its answer).

    Each tick is answered once: by a command carrying its sample's stamp, or, where no message
    had come a tick and the 5 ms timeout after the last answer, from the ECU's own count (in
    realtime a late plant timer or a loaded host does this); such a tick's sample, if it comes
    within half a tick of that answer's stamp, is late and not answered again. Holds at any
    load; whether every answer comes in time is the benchmark's (``benchmarks/bench_graph.py``:
    misses and latency beside the bare pattern)."""
    tick_ns = 10_000_000
    commands = [m[1] for m in topics[T.MOTOR_COMMAND.name]]
    samples = [m[1] for m in topics[T.WHEEL_SPEEDS.name]]
    assert commands == sorted(set(commands))  # no tick answered twice, in order
    own = sorted(set(commands) - set(samples))
    unanswered = sorted(set(samples) - set(commands))
    assert read_summaries(bag)["ecu_node"].figures["own_count_ticks"] == len(own)
    assert len(unanswered) <= len(own)
    for s in unanswered:  # each the sample of a tick answered from the count before it came
        assert any(-tick_ns < s - p <= tick_ns // 2 for p in own), (s, own)
    assert [m[1] for m in topics[T.ESTIMATE.name]] == commands  # an estimate with each answer
    return len(own), len(unanswered)


@pytest.mark.graph  # conftest: not in the quick tier
def test_a_realtime_run_brakes_the_in_process_bike_and_answers_each_tick_once(
    tmp_path: Path, domain_id: int, plant_cfg, ecu_cfg
):
    # No ABS, a light lever, 120 km/h: a stop of about three seconds at 100 Hz on the wall clock.
    # What is tested holds at any load (a shared machine delays some answers past their tick:
    # misses, counted; the zero-miss and latency figures are benchmarked); exit 3 is a degraded
    # stop: a tick answered without all its readings (the ECU's 5 ms sample timeout, on a loaded
    # machine) lights the lamp
    bag = tmp_path / "bag"
    args = ("--clock", "realtime", "--controller", "off", "--lever", "low", "--v0-kmh", "120")
    res = launch(bag, domain_id, *args)
    assert res.returncode in (0, 3), res.stderr + res.stdout
    out = json.loads(res.stdout.strip().splitlines()[-1])
    assert out["time_s"] > 2.0 and out["stopped"]
    topics = read_bag(bag)
    realtime_books(bag, topics)
    # without ABS no command moves the modulator, so neither a miss nor the timer's jitter
    # changes the bike: the stop is the in-process one (the plant integrates whole ticks)
    run = run_stop(plant_cfg.with_scenario(lever="low", v0_kmh=120.0), ecu_cfg.make("off"))
    ref = summarise(run)
    assert abs(out["distance_m"] - ref.distance_m) / ref.distance_m < 1e-9
    assert out["time_s"] == pytest.approx(ref.time_s, abs=1e-9)
    assert len(topics[T.WHEEL_SPEEDS.name]) == len(run.samples)
    assert out["timing"]["ticks_per_s"] == pytest.approx(100.0, rel=0.05)
    # true stamps: the node clock when the sample was taken, so the logger receives each a few
    # milliseconds after its stamp, not the start-up wait behind it (80 ms and more, when stamps
    # counted ticks from the node's start)
    lag = out["stamp_lag_ms"]
    assert 0.0 <= lag["p50_ms"] < 20.0, lag


@pytest.mark.graph  # conftest: not in the quick tier
def test_a_single_realtime_run_ends_on_the_plant_s_report(tmp_path: Path, domain_id: int):
    """The launcher follows the run on bike/run_state, not on output or on an exit alone: each of
    two realtime runs (where a stop is short against discovery) hands it the report, then the
    plant and the logger end by themselves (before ``run.report_to`` the launcher's own node
    missed the report in 4 of 10 such runs here: its match with the plant came too late)."""
    from motoabs_ros.launcher import run_graph

    for i in range(2):
        graph = run_graph(
            plant_overrides={"scenario.surface": "slippery", "scenario.v0_kmh": 45.0},
            ecu_overrides={},
            clock="realtime",
            bag=tmp_path / f"bag{i}",
            domain_id=domain_id,
        )
        assert graph.outcomes == ["stopped"]
        codes = {p.name: p.popen.returncode for p in graph.procs}
        assert codes["plant_node"] == 0 and codes["logger_node"] == 0, codes
        # the shipped discovery profile is read without complaint (Fast DDS logs XMLPARSER
        # errors for a profile it cannot read, and goes on with its defaults)
        assert not [p.name for p in graph.procs if "XMLPARSER" in p.log_path.read_text()]


def test_the_graph_gets_the_discovery_profile_unless_the_user_names_one(monkeypatch):
    """The launcher's Fast DDS profile (faster announcements) is a well-formed profile of the
    two announcement periods, used unless either of Fast DDS's variables is set already."""
    import xml.etree.ElementTree as ET

    from motoabs_ros.launcher import PROFILE_VARS, discovery_env

    for var in PROFILE_VARS:
        monkeypatch.delenv(var, raising=False)
    path = Path(discovery_env()["FASTRTPS_DEFAULT_PROFILES_FILE"])
    ns = {"f": "http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles"}
    found = ET.parse(path).getroot().find(".//f:discovery_config", ns)
    assert found is not None
    lease = found.find("f:leaseAnnouncement/f:nanosec", ns)
    assert lease is not None and int(lease.text or "") == 500_000_000
    for var in PROFILE_VARS:
        monkeypatch.setenv(var, "/home/user/my_profile.xml")
        assert discovery_env() == {}
        monkeypatch.delenv(var)


@pytest.mark.graph  # conftest: not in the quick tier
def test_a_node_that_fails_stops_the_run_and_is_named(tmp_path: Path, domain_id: int):
    bad = tmp_path / "ecu.yaml"
    import re

    text = re.sub(
        r"^(\s+boundary:) \S+", r"\1 0", (REPO / "config" / "ecu.yaml").read_text(), flags=re.M
    )
    assert "boundary: 0\n" in text or "boundary: 0 " in text
    bad.write_text(text)
    res = subprocess.run(
        [
            sys.executable,
            "-m",
            "motoabs_ros.cli",
            "--ecu-config",
            str(bad),
            "run",
            "--bag",
            str(tmp_path / "bag"),
            "--domain-id",
            str(domain_id),
        ],
        capture_output=True,
        text=True,
        cwd=REPO,
        timeout=120,
    )
    assert res.returncode == 2  # caught before anything starts: one line, no traceback
    assert "smc_pwm.boundary" in res.stderr and "Traceback" not in res.stderr
    assert not (tmp_path / "bag").exists()
    used = tmp_path / "used"  # a folder with something in it is never written into
    used.mkdir()
    (used / "keep.txt").write_text("keep")
    res = launch(used, domain_id)
    assert res.returncode == 2 and "--bag" in res.stderr and "Traceback" not in res.stderr
    assert [p.name for p in used.iterdir()] == ["keep.txt"]
    # a node that dies after start: the ECU refuses an unknown controller the launcher did not
    # check
    from motoabs_ros.launcher import LaunchError, run_graph

    env_before = dict(os.environ)
    with pytest.raises(
        LaunchError,
        match=(
            r"ecu_node exited with status 2 before the stop's report: "
            r".*controller: unknown value 'bogus'"
        ),
    ):
        run_graph(
            plant_overrides={},
            ecu_overrides={"controller": "bogus"},
            clock="lockstep",
            bag=tmp_path / "bag2",
            domain_id=domain_id,
            timeout_s=60,
        )
    assert dict(os.environ) == env_before
    # the bag was finished all the same: its metadata written, and true to the file
    meta = yaml.safe_load((tmp_path / "bag2" / "metadata.yaml").read_text())
    with AnyReader([tmp_path / "bag2"]) as reader:
        assert reader.message_count == meta["rosbag2_bagfile_information"]["message_count"]


@pytest.mark.graph  # conftest: not in the quick tier
def test_ctrl_c_ends_everything_and_finishes_the_bag(tmp_path: Path, domain_id: int):
    bag = tmp_path / "bag"
    proc = start_run(bag, domain_id, "--controller", "off", "--lever", "low")
    time.sleep(1.0)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    assert "interrupted" in err
    with AnyReader([bag]) as reader:
        names = {c.topic for c in reader.connections}
        assert reader.message_count > 0 and T.WHEEL_SPEEDS.name in names
    logs = bag.with_name("bag.logs")
    for node in ("plant_node", "ecu_node", "logger_node"):  # each was started, with its log
        assert (logs / f"{node}.log").is_file(), node
    assert "finished" in (logs / "logger_node.log").read_text()  # the bag was closed


def test_the_player_republishes_the_bag_with_its_timing(
    lockstep_runs, lockstep_bags, domain_id: int
):
    import rclpy
    from rclpy.executors import SingleThreadedExecutor

    _, recorded = lockstep_runs[0]
    bag = lockstep_bags[0]
    played: dict[str, list[bytes]] = defaultdict(list)
    arrival: list[tuple[str, float]] = []
    ctx = rclpy.Context()
    rclpy.init(context=ctx, domain_id=domain_id)
    node = rclpy.create_node("test_listener", context=ctx)
    names = [T.WHEEL_SPEEDS.name, T.MOTOR_COMMAND.name, T.GROUND_TRUTH.name]
    for name in names:
        topic = T.BY_NAME[name]
        node.create_subscription(
            T.message_class(topic.msgtype),
            name,
            lambda d, n=name: (played[n].append(bytes(d)), arrival.append((n, time.monotonic()))),
            T.qos(topic),
            raw=True,
        )
    executor = SingleThreadedExecutor(context=ctx)
    executor.add_node(node)
    env = dict(os.environ, ROS_DOMAIN_ID=str(domain_id))
    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "motoabs_ros.nodes.player_node",
            "--ros-args",
            "-p",
            f"bag_path:={bag}",
            "-p",
            f"topics:={names}",
            "-p",
            "rate:=2.0",
            "-p",
            "wait_for_subscribers_s:=20.0",
        ],
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )
    try:
        deadline = time.monotonic() + 60
        while proc.poll() is None:
            executor.spin_once(timeout_sec=0.05)
            assert time.monotonic() < deadline, "the player did not finish"
        for _ in range(20):
            executor.spin_once(timeout_sec=0.05)
    finally:
        node.destroy_node()
        rclpy.shutdown(context=ctx)
    out = proc.communicate()[0]
    assert proc.returncode == 0, out
    for name in names:  # every message, in order, with its recorded payload
        with AnyReader([bag]) as reader:
            raw = [bytes(r) for c, _, r in reader.messages() if c.topic == name]
        assert played[name] == raw, name
    # rate 2: each sample arrives at half its recorded time from the first. A least-squares
    # slope of arrival against stamp, so that one stall of a shared machine moves it little
    import numpy as np

    stamps_s = np.array([m[1] for m in recorded[T.WHEEL_SPEEDS.name]]) / 1e9
    came = np.array([t for n, t in arrival if n == T.WHEEL_SPEEDS.name])
    assert len(came) == len(stamps_s)
    slope = np.polyfit(stamps_s - stamps_s[0], came - came[0], 1)[0]
    assert slope == pytest.approx(0.5, rel=0.1), slope


def _process_tree(root: int) -> list[int]:
    """``root`` and every process below it, from /proc."""
    children: defaultdict[int, list[int]] = defaultdict(list)
    for d in Path("/proc").iterdir():
        if d.name.isdigit():
            try:
                stat = (d / "stat").read_text()
            except OSError:
                continue
            children[int(stat.rsplit(")", 1)[1].split()[1])].append(int(d.name))
    out, todo = [], [root]
    while todo:
        pid = todo.pop()
        out.append(pid)
        todo += children[pid]
    return out


def _signal(pids: list[int], sig: int) -> None:
    """Send ``sig`` to each of ``pids`` still there."""
    for pid in pids:
        with contextlib.suppress(ProcessLookupError):
            os.kill(pid, sig)


@pytest.mark.graph  # conftest: not in the quick tier
def test_a_lockstep_stop_frozen_whole_gives_the_numbers_of_the_in_process_run(
    tmp_path, plant_cfg, ecu_cfg
):
    """A loaded host or a throttled container stops every process of the graph at once, for
    longer than the plant's command timeout (1 s) and the ECU's sample timeout (0.5 s): after
    each freeze the nodes must go on where they were (no miss counted, no tick answered without
    its readings), so the stop is still the in-process one to the last digit."""
    bag = tmp_path / "bag"
    proc = subprocess.Popen(
        [sys.executable, "-m", "motoabs_ros.cli", "run", "--bag", str(bag), "--domain-id",
         str(next_domain_id()), "--json", "--no-plot"],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=REPO,
    )  # fmt: skip
    log = bag.with_name(bag.name + ".logs") / "plant_node.log"
    freezes = 0
    deadline = time.monotonic() + 120
    try:
        while proc.poll() is None and time.monotonic() < deadline:
            time.sleep(0.15)
            if not (log.exists() and "graph connected" in log.read_text()):
                continue  # braking: freeze it
            frozen = _process_tree(proc.pid)
            _signal(frozen, signal.SIGSTOP)
            time.sleep(1.3)
            _signal(frozen, signal.SIGCONT)
            freezes += 1
    finally:
        _signal(_process_tree(proc.pid), signal.SIGCONT)
    out, err = proc.communicate(timeout=60)
    assert proc.returncode == 0, err + out
    summary = json.loads(out.strip().splitlines()[-1])
    ref = summarise(run_stop(plant_cfg, ecu_cfg.make()))
    assert freezes >= 2  # the stop braked through several
    assert summary["misses"] == 0
    assert read_summaries(bag)["ecu_node"].figures["incomplete_ticks"] == 0
    assert abs(summary["distance_m"] - ref.distance_m) / ref.distance_m < 1e-9
    assert abs(summary["time_s"] - ref.time_s) / ref.time_s < 1e-9


def test_the_logger_s_drain_knows_which_nodes_reported_and_which_sent_their_summary():
    """After the stop's report the logger drains until every node whose diagnostics it recorded
    has sent its summary (a node starved past the drain's quiet time sends it late: the ECU's
    summary was missing from a clean-clone CI bag of the frozen-graph test above, the machine
    loaded, 2026-12-22). It reads that from the raw messages: the status names are CDR strings,
    verbatim in a serialised message."""
    from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
    from rclpy.serialization import serialize_message

    from motoabs_ros.nodes.logger_node import note_summaries

    def raw(*names: str) -> bytes:
        return serialize_message(
            DiagnosticArray(status=[DiagnosticStatus(name=n, message="x") for n in names])
        )

    reporting: set[bytes] = set()
    summarised: set[bytes] = set()
    note_summaries(raw("plant_node: bike", "ecu_node: abs"), reporting, summarised)
    assert reporting == {b"plant_node: ", b"ecu_node: "} and summarised == set()
    note_summaries(raw(T.summary_name("plant_node")), reporting, summarised)
    assert summarised == {b"plant_node: "}  # the ECU's still missing
    note_summaries(raw("other: summary"), reporting, summarised)  # not a node it waits for
    assert summarised == {b"plant_node: "} and len(reporting) == 2
    note_summaries(raw(T.summary_name("ecu_node")), reporting, summarised)
    assert reporting <= summarised
