"""Faults through the ROS graph: a sensor topic that stops, an ECU that stalls, bad fault options.

Real processes on real DDS, each test on its own ROS_DOMAIN_ID; bags read back with rosbags.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path

import pytest
from test_graph import REPO, launch, read_bag, realtime_books, start_run

from motoabs_ros.launcher import node_pids
from motoabs_ros.nodes import topics as T
from motoabs_ros.nodes.stamps import TickStamps
from motoabs_ros.sim.closedloop import run_stop
from motoabs_ros.sim.faultcampaign import NO_ABS_BOUND
from motoabs_ros.sim.metrics import summarise

pytestmark = pytest.mark.graph  # every test here runs ROS 2 nodes or tools (conftest)

DEGRADED = 3


def _tick_time(topics: dict[str, list]) -> Callable[[int], float]:
    """Simulated time (s) of a stamp, mapped to its tick as the plant maps an answer's stamp
    (``TickStamps``): the ground truth has one message a tick, and a stamp no sample has (a tick
    the ECU answered from its own count) maps to the nearest tick. (A realtime stamp is the
    node clock when the sample was taken, not t0 + k ticks.)"""
    stamps = [ns for _, ns, _, _ in topics[T.GROUND_TRUTH.name]]
    ticks = TickStamps(stamps[0], 10_000_000, clock=iter(stamps).__next__)
    ticks.stamp(len(stamps) - 1)  # every tick's stamp, as sent
    return lambda ns: ticks.tick(ns) * 0.01


def _lamp_stamps(topics: dict[str, list]) -> list[float]:
    """Simulated times of the ECU estimates that show the lamp lit."""
    at = _tick_time(topics)
    out = []
    for _, ns, msg, _ in topics[T.ESTIMATE.name]:
        values = dict(zip(msg.name, msg.position))
        if values["warning_lamp"] > 0.5:
            out.append(at(ns))
    return out


@pytest.mark.parametrize("clock", ["lockstep", "realtime"])
def test_a_sensor_topic_that_stops_lights_the_lamp_within_two_ticks(
    tmp_path: Path, domain_id: int, clock: str, plant_cfg, ecu_cfg
):
    # realtime on a loaded host: a sensor message that comes after its 5 ms timeout twice running
    # is a true *_TIMEOUT, confirmed, and would light the lamp before the fault (not seen so far:
    # the lamp a clean-clone CI run lit at 0.43 s was the monitor judging held pressures, fixed);
    # such an attempt, and only such, is run again, twice at most, and the checks judge the
    # attempt kept
    for attempt in range(1 if clock == "lockstep" else 3):
        bag = tmp_path / f"bag{attempt}"
        res = launch(bag, domain_id, "--clock", clock, "--fault", "accel:dropout@1.0")
        assert res.returncode == DEGRADED, res.stderr + res.stdout
        out = json.loads(res.stdout.strip().splitlines()[-1])
        if not any(
            d["code"].endswith("_TIMEOUT") and (d["confirmed_s"] or 1.0) < 0.999
            for d in out["detections"]
        ):
            break
    topics = read_bag(bag)
    # every tick answered once (realtime: some perhaps from the ECU's own count, a late plant
    # timer on a loaded host); the ECU's clock counts its answers, so each such tick not
    # standing for a sample puts its times a tick ahead of the plant's
    own, matched = realtime_books(bag, topics)
    if clock == "lockstep":
        assert own == 0
    ahead_s = 1e-6 + 0.01 * (own - matched)
    at = _tick_time(topics)
    imu = [at(ns) for _, ns, _, _ in topics[T.IMU.name]]
    wheels = [at(ns) for _, ns, _, _ in topics[T.WHEEL_SPEEDS.name]]
    assert max(imu) < 1.0 - 1e-6 < max(wheels)  # the topic stopped; the others did not
    lamp = _lamp_stamps(topics)
    assert lamp and 1.0 - 1e-6 <= lamp[0] <= 1.02 + 1e-6 + 0.01 * own
    ecu_status = [
        m[2].status[0]
        for m in topics[T.DIAGNOSTICS.name]
        if m[2].status[0].name == "ecu_node: abs"
    ]
    last = {kv.key: kv.value for kv in ecu_status[-1].values}
    assert ecu_status[-1].level == 2 and "ACCEL_TIMEOUT" in last["active_codes"]  # ERROR: ABS off
    assert "fault.ACCEL_TIMEOUT" in last and last["warning_lamp"] == "True"
    # realtime on a loaded host: a message after its 5 ms timeout is a true ACCEL_TIMEOUT, seen
    # and healed, and the fault memory keeps that first detection (the row has none then)
    early = [
        d for d in out["detections"] if d["code"] == "ACCEL_TIMEOUT" and d["detected_s"] < 0.999
    ]
    assert not early or clock == "realtime"
    assert out["faults"] == [
        {
            "sensor": "accel",
            "kind": "dropout",
            "arg": None,
            "injected_s": pytest.approx(1.0),
            "detected_s": None if early else pytest.approx(1.0, abs=ahead_s),
            "confirmed_s": pytest.approx(1.01, abs=ahead_s),
            "code": "ACCEL_TIMEOUT",
        }
    ]
    assert out["lamp_on_s"] == pytest.approx(1.01, abs=ahead_s)
    assert out["failsafe_s"] == pytest.approx(1.01, abs=ahead_s)
    if clock == "lockstep":  # the same stop as in-process, to the last digit
        ref = summarise(
            run_stop(plant_cfg.with_scenario(faults="accel:dropout@1.0"), ecu_cfg.make())
        )
        assert abs(out["distance_m"] - ref.distance_m) / ref.distance_m < 1e-9
        assert out["lamp_on_s"] == ref.lamp_on_s


SLIPPERY_ABS_LEVER = "t4_slippery_45_smc_pwm_moderate"


def test_an_ecu_that_stalls_half_a_second_trips_the_watchdog_and_the_bike_still_stops(
    tmp_path: Path, domain_id: int, plant_cfg, ecu_cfg
):
    # the slippery floor: on dry asphalt the hard squeeze of the default rider, back on the
    # caliper once the cam is home, can pitch the bike over (README, "Watchdogs on both sides")
    bag = tmp_path / "bag"
    scenario = ("--surface", "slippery", "--v0-kmh", "45", "--lever", SLIPPERY_ABS_LEVER)
    proc = start_run(bag, domain_id, *scenario)
    pids = node_pids("ecu_node", domain_id)
    assert len(pids) == 1
    time.sleep(0.3)
    os.kill(pids[0], signal.SIGSTOP)
    time.sleep(0.5)
    os.kill(pids[0], signal.SIGCONT)
    stdout, stderr = proc.communicate(timeout=120)
    assert proc.returncode == DEGRADED, stderr + stdout
    out = json.loads(stdout.strip().splitlines()[-1])
    assert out["watchdog_trips"] >= 1 and out["misses"] >= 30  # 50 ticks without an answer
    assert "ECU_OVERRUN" in [d["code"] for d in out["detections"]]
    assert out["lamp_on_s"] is not None and out["failsafe_s"] is not None
    start = plant_cfg.with_scenario(surface="slippery", v0_kmh=45.0, lever=SLIPPERY_ABS_LEVER)
    no_abs = summarise(run_stop(start, ecu_cfg.make("off")))
    assert out["outcome"] == "stopped"
    assert out["distance_m"] <= no_abs.distance_m * (1.0 + NO_ABS_BOUND)
    # in the bag: the plant said its motor was off by the watchdog, and reported the trip as an
    # event
    topics = read_bag(bag)
    plant = [
        {kv.key: kv.value for kv in m[2].status[0].values}
        for m in topics[T.DIAGNOSTICS.name]
        if m[2].status[0].name == "plant_node: bike"
    ]
    assert any(p.get("watchdog_holds_motor") == "True" for p in plant)
    events = [
        T.event_from_values({kv.key: kv.value for kv in st.values})
        for m in topics[T.DIAGNOSTICS.name]
        for st in m[2].status
        if st.name == T.EVENT_STATUS
    ]
    assert [e for e in events if e[0] == "watchdog_trip"], events
    assert "watchdog trips" in stdout and "warning lamp       at" in stdout


@pytest.mark.parametrize(
    "fault,words",
    [
        ("wheel:zero@0.3", "unknown target 'wheel'"),
        ("accel:zero", "malformed"),
        ("accel:zero@99", "outside the run"),
    ],
)
def test_a_bad_fault_option_starts_nothing(tmp_path: Path, domain_id: int, fault: str, words: str):
    res = launch(tmp_path / "bag", domain_id, "--fault", fault, timeout=60)
    assert res.returncode == 2 and words in res.stderr, res.stderr
    assert len(res.stderr.strip().splitlines()) == 1 and "Traceback" not in res.stderr
    assert not (tmp_path / "bag").exists() and not (tmp_path / "bag.logs").exists()


def test_the_plant_node_refuses_a_bad_fault_schedule_in_one_line(domain_id: int):
    env = dict(os.environ, ROS_DOMAIN_ID=str(domain_id))
    res = subprocess.run(
        [
            sys.executable,
            "-m",
            "motoabs_ros.nodes.plant_node",
            "--ros-args",
            "-p",
            'scenario.faults:="front_wheel:melt@0.3"',
        ],
        capture_output=True,
        text=True,
        env=env,
        timeout=60,
    )
    assert res.returncode == 2
    err = [ln for ln in (res.stdout + res.stderr).splitlines() if "error" in ln]
    assert len(err) == 1 and "unknown kind 'melt' for front_wheel; accepted: dropout" in err[0], (
        res.stderr
    )


NODES = ("plant_node", "ecu_node", "logger_node")


@pytest.mark.parametrize("sig", [signal.SIGKILL, signal.SIGTERM])
def test_no_node_outlives_the_launcher(tmp_path: Path, domain_id: int, sig: int):
    bag = tmp_path / "bag"
    proc = start_run(bag, domain_id, "--controller", "off", "--lever", "low", "--v0-kmh", "120")
    assert all(node_pids(n, domain_id) for n in NODES)
    time.sleep(0.5)
    proc.send_signal(sig)
    proc.communicate(timeout=60)
    assert proc.returncode == (-signal.SIGKILL if sig == signal.SIGKILL else 143)
    deadline = time.monotonic() + 2.0
    while time.monotonic() < deadline and any(node_pids(n, domain_id) for n in NODES):
        time.sleep(0.05)
    assert not any(node_pids(n, domain_id) for n in NODES)  # no orphan 2 s later
    from motoabs_ros.bag.reader import check

    assert check(bag)[1] == []  # and the logger, told by SIGTERM, finished its bag
    assert read_bag(bag)[T.WHEEL_SPEEDS.name]


def test_a_run_started_with_sigint_ignored_still_ends_on_ctrl_c(tmp_path: Path, domain_id: int):
    """As from ``motoabs run &`` in a script, which starts it with SIGINT ignored."""
    bag = tmp_path / "bag"
    proc = start_run(
        bag,
        domain_id,
        "--controller",
        "off",
        "--lever",
        "low",
        "--v0-kmh",
        "120",
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_IGN),
    )
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130 and "interrupted" in err
    assert not any(node_pids(n, domain_id) for n in NODES)


@pytest.mark.parametrize("after_s", [0.8, 1.5, 4.5])
def test_a_logger_killed_outright_loses_at_most_its_flush_interval(
    tmp_path: Path, domain_id: int, after_s: float, plant_cfg, ecu_cfg
):
    """SIGKILL of the logger during a 6 s realtime stop; then `motoabs bag recover`.

    The first kill lands a little after the first flush interval of the braking has passed (a
    kill inside it may leave no sample, as the bound allows: a clean-clone CI run at 0.5 s
    kept none)."""
    from rosbags.highlevel import AnyReader

    from motoabs_ros.bag.writer import FLUSH_INTERVAL_S

    # the kill must land well inside the stop (a kill at its very end races the stop's report)
    scenario = dict(surface="slippery", lever="low", v0_kmh=130.0)
    stop_s = run_stop(plant_cfg.with_scenario(**scenario), ecu_cfg.make("off")).stop_time_s
    assert stop_s is not None and stop_s > after_s + 1.0
    bag = tmp_path / "bag"
    proc = start_run(
        bag,
        domain_id,
        "--surface",
        "slippery",
        "--controller",
        "off",
        "--lever",
        "low",
        "--v0-kmh",
        "130",
    )
    time.sleep(after_s)
    [logger] = node_pids("logger_node", domain_id)
    killed_ns = time.time_ns()
    os.kill(logger, signal.SIGKILL)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 1 and "logger_node exited" in err  # the run is ended and says why
    res = subprocess.run(
        [sys.executable, "-m", "motoabs_ros.cli", "bag", "recover", str(bag)],
        capture_output=True,
        text=True,
        cwd=REPO,
        timeout=60,
    )
    assert res.returncode == 0 and "rewritten with" in res.stdout, res.stdout + res.stderr
    with AnyReader([bag]) as reader:  # an independent reader opens the recovered bag
        logged, ticks = [], []
        for conn, log_ns, raw in reader.messages():
            if conn.topic == T.WHEEL_SPEEDS.name:
                logged.append(log_ns)
            elif conn.topic == T.DIAGNOSTICS.name:  # the plant counts its ticks on every status
                status = reader.deserialize(raw, conn.msgtype).status[0]
                if status.name == "plant_node: bike":
                    ticks.append(int({kv.key: kv.value for kv in status.values}["tick"]))
    # no tick missing: the plant's per-tick statuses run without a gap up to the last one kept
    assert logged and sorted(set(ticks)) == list(range(min(ticks), max(ticks) + 1))
    # every sample logged more than the flush interval (and one tick) before the kill is there
    assert max(logged) >= killed_ns - int((FLUSH_INTERVAL_S + 0.05) * 1e9)
    assert (
        subprocess.run(
            [sys.executable, "-m", "motoabs_ros.cli", "bag", "check", str(bag)],
            capture_output=True,
            cwd=REPO,
            timeout=60,
        ).returncode
        == 0
    )


def test_the_nodes_started_alone_end_with_the_stop_and_the_bag_is_closed(
    tmp_path: Path, domain_id: int
) -> None:
    """Without the launcher (as with ros2 run): the plant ends after the stop, the logger closes
    its bag on the plant's stop report; only the ECU is left to be ended. Lockstep (every node on
    the plant's /clock), so that a loaded host cannot make the stop one the ECU gave up on: in
    realtime under the parallel suite the ECU's sensor timeouts once switched ABS off and the
    default squeeze tipped the bike over at 0.5 s, a bag of 456 messages."""
    from motoabs_ros.bag.reader import check

    env = dict(os.environ, ROS_DOMAIN_ID=str(domain_id))
    bag = tmp_path / "bag"
    start = [sys.executable, "-m"]
    ecu = subprocess.Popen(
        [*start, "motoabs_ros.nodes.ecu_node", "--ros-args", "-p", "use_sim_time:=true"],
        env=env,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    logger = subprocess.Popen(
        [
            *start,
            "motoabs_ros.nodes.logger_node",
            "--ros-args",
            "-p",
            f"bag_path:={bag}",
            "-p",
            "use_sim_time:=true",
        ],
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )
    plant = subprocess.Popen(
        [
            *start,
            "motoabs_ros.nodes.plant_node",
            "--ros-args",
            "-p",
            "run.clock:=lockstep",
            "-p",
            "run.wait_for_logger:=true",
        ],
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )
    try:
        assert plant.wait(60) == 0, plant.communicate()[0]
        assert logger.wait(30) == 0, logger.communicate()[0]
    finally:
        ecu.send_signal(signal.SIGINT)
        ecu.wait(30)
        for p in (plant, logger):
            if p.poll() is None:
                p.kill()
    report, problems = check(bag)
    assert problems == [] and report.messages > 1000
