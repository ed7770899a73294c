"""``motoabs run``: start plant, ECU and logger as processes, wait for the stop, summarise from
the bag.

The nodes run as separate processes (``python -m motoabs_ros.nodes.<node> --ros-args
--params-file ...``), each in its own session so that a Ctrl-C reaches the launcher only,
which then ends them in order: plant, ECU, logger last (so the bag holds everything).
SIGTERM is handled like Ctrl-C. Each node also asks the kernel for a SIGTERM when the
launcher dies (Linux ``PR_SET_PDEATHSIG``), so a launcher killed outright leaves no node
behind, and the logger still finishes its bag.
Each node's output goes to ``<bag>.logs/<node>.log``. A node that dies or never comes up
stops the run: the others are ended, the bag finished, the node and its last error line
named, and the exit status is 1.
"""

from __future__ import annotations

import ctypes
import functools
import json
import os
import signal
import subprocess
import sys
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import IO, Any

from .config import config_dir, read_yaml_file
from .errors import ConfigError, MotoabsError
from .nodes.stamps import AwakeClock

#: How long a node may take to end after SIGINT before SIGTERM, then SIGKILL.
END_GRACE_S = 10.0
#: The launcher's own node, which follows the run on the plant's stop reports.
LAUNCHER_NODE = "motoabs_launcher"
#: After the plant has ended, how long its last report may still be on its way to the launcher.
REPORT_GRACE_S = 2.0
PACE_WINDOW_TICKS = 50
#: The Fast DDS profile of the graph's processes (faster discovery announcements; the file says
#: why), used unless the user names one of their own in either variable.
DISCOVERY_PROFILE = "fastdds_discovery.xml"
PROFILE_VARS = ("FASTRTPS_DEFAULT_PROFILES_FILE", "FASTDDS_DEFAULT_PROFILES_FILE")


def discovery_env() -> dict[str, str]:
    """The environment that gives the graph's processes this package's discovery profile ({} if
    the user has set one)."""
    if any(os.environ.get(v) for v in PROFILE_VARS):
        return {}
    return {PROFILE_VARS[0]: str(config_dir() / DISCOVERY_PROFILE)}


class LaunchError(MotoabsError):
    """A node of the graph failed; the message names it and its last error line."""


@dataclass
class Proc:
    """One node process and its log file."""

    name: str
    popen: subprocess.Popen
    log_path: Path
    log: IO[bytes]

    def lines(self) -> list[str]:
        """What the node has printed so far."""
        return self.log_path.read_text(errors="replace").splitlines()

    def last_error(self) -> str:
        """The most telling line of its output: the last error/exception line, else the last
        line."""
        lines = [ln for ln in self.lines() if ln.strip()]
        for ln in reversed(lines):
            if "error" in ln.lower() or "exception" in ln.lower() or "Traceback" in ln:
                return ln.strip()
        return lines[-1].strip() if lines else "(no output)"


@dataclass
class GraphRun:
    """Where a run's files went and how it ended."""

    bag: Path
    logs: Path
    procs: list[Proc] = field(default_factory=list)
    #: each stop's outcome as the plant reported it on bike/run_state (``stopped``, ...)
    outcomes: list[str] = field(default_factory=list)

    def summaries(self) -> dict[str, Any]:
        """Each node's last account of its run, as recorded in the bag (``bag.run.NodeSummary``
        by node name: the plant and the ECU publish one at the end of every stop)."""
        from .bag.run import read_summaries

        return read_summaries(self.bag)

    def published(self) -> dict[str, dict[str, int]]:
        """Per node (plant, ECU), the messages it published per topic."""
        return {name: s.published for name, s in self.summaries().items()}

    def timing(self) -> dict[str, float]:
        """The plant's wall-clock figures (rate, latency, jitter), {} if it recorded none."""
        plant = self.summaries().get("plant_node")
        return {} if plant is None else plant.figures


def default_bag(surface: str, controller: str) -> Path:
    """A new folder under ``bags/`` (of the working directory) named by time, surface and
    controller."""
    root = Path("bags")
    stamp = time.strftime("%Y%m%d-%H%M%S")
    path = root / f"{stamp}_{surface}_{controller}"
    n = 1
    while path.exists():
        n += 1
        path = root / f"{stamp}_{surface}_{controller}_{n}"
    return path


def ros_arg_value(value: object) -> str:
    """A value for ``-p name:=value`` that the ROS 2 YAML parser reads back with its type.

    Strings are quoted, so that ``off`` stays the controller's name and is not read as false.
    """
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return repr(value)
    if isinstance(value, int):
        return str(value)
    return json.dumps(str(value))


PR_SET_PDEATHSIG = 1


def _die_with_parent(parent_pid: int) -> Callable[[], None]:
    """A pre-exec hook: SIGTERM this child when the launcher dies (Linux), or end it now if it
    already has."""

    def hook() -> None:
        try:
            libc = ctypes.CDLL(None, use_errno=True)
            libc.prctl(PR_SET_PDEATHSIG, signal.SIGTERM, 0, 0, 0)
        except (
            OSError,
            AttributeError,
        ):  # not Linux: the launcher's own handlers still end the nodes
            return
        if os.getppid() != parent_pid:  # the launcher died before the request took effect
            os._exit(1)

    return hook


def _start(
    name: str,
    module: str,
    params_files: Path | list[Path] | None,
    overrides: dict[str, object],
    logs: Path,
    env: dict[str, str],
    remaps: Sequence[str] = (),
) -> Proc:
    cmd = [sys.executable, "-u", "-m", module, "--ros-args"]
    for rule in remaps:  # the namespace (__ns:=/NS) and the user's remaps, for every node
        cmd += ["-r", rule]
    files = [params_files] if isinstance(params_files, Path) else params_files or []
    for f in files:  # later files override earlier ones (ROS 2 semantics)
        cmd += ["--params-file", str(f)]
    for k, v in overrides.items():
        cmd += ["-p", f"{k}:={ros_arg_value(v)}"]
    log_path = logs / f"{name}.log"
    log = open(log_path, "wb")  # noqa: SIM115 - closed by the launcher when the node ends
    popen = subprocess.Popen(
        cmd,
        stdout=log,
        stderr=subprocess.STDOUT,
        env=env,
        start_new_session=True,
        preexec_fn=_die_with_parent(os.getpid()),
    )  # noqa: PLW1509 - no threads here
    return Proc(name, popen, log_path, log)


def _wait(p: Proc, timeout_s: float) -> None:
    """Give a node up to ``timeout_s`` to end by itself."""
    try:
        p.popen.wait(timeout_s)
    except subprocess.TimeoutExpired:
        pass


def _end(p: Proc) -> None:
    """SIGINT, then SIGTERM, then SIGKILL, each after a grace period."""
    for sig in (signal.SIGINT, signal.SIGTERM, signal.SIGKILL):
        if p.popen.poll() is not None:
            break
        p.popen.send_signal(sig)
        try:
            p.popen.wait(END_GRACE_S)
        except subprocess.TimeoutExpired:
            continue
    p.log.close()


def check_file_applies(path: Path, node: str, namespace: str) -> None:
    """A parameter file ROS 2 would skip in ``namespace`` is refused in one line: rcl applies a
    section to a node only by its full name or a wildcard, so ``plant_node:`` alone does not
    reach ``/bike2/plant_node``."""
    doc = read_yaml_file(path, "parameter file", "pass an existing --params-file")
    if not isinstance(doc, dict):
        return
    keys = {f"/**/{node}", "/**", f"{namespace}/{node}", f"{namespace.lstrip('/')}/{node}"}
    if namespace and not keys & set(doc):
        raise ConfigError(
            f"{path}: its sections ({', '.join(map(str, doc))}) do not apply to {node} in "
            f"namespace {namespace}: ROS 2 matches the full node name; key it '/**/{node}:' "
            f"(any namespace) or '{namespace}/{node}:'"
        )


def _at_least(items: list[int], n: int) -> bool:
    return len(items) >= n


def _conduct(
    graph: GraphRun,
    next_stops: Sequence[tuple[dict[str, object], dict[str, object]]],
    domain_id: int,
    namespace: str,
    timeout_s: float,
) -> None:
    """Follow the run on bike/run_state and brake every further stop on the running graph: wait
    for a stop's report, set the next stop's parameters on the plant and the ECU through their
    parameter services, call bike/start; return on the last stop's report (its outcome in
    ``graph.outcomes``). Until then a node that exits has failed; with the last report on its
    way, the plant and the logger may end first (0: they end with their stop)."""
    import rclpy
    from rcl_interfaces.srv import SetParameters
    from rclpy.parameter import Parameter
    from std_msgs.msg import Header
    from std_srvs.srv import Trigger

    from .nodes import topics as T

    ctx = rclpy.Context()
    rclpy.init(context=ctx, domain_id=domain_id)
    try:
        node = rclpy.create_node(
            LAUNCHER_NODE,
            namespace=namespace or "/",
            context=ctx,
            start_parameter_services=False,
        )
        executor = rclpy.executors.SingleThreadedExecutor(context=ctx)
        executor.add_node(node)
        reports: list[int] = []
        plant = next(p for p in graph.procs if p.name == "plant_node")

        def on_state(msg: Header) -> None:
            stamp = msg.stamp.sec * 1_000_000_000 + msg.stamp.nanosec
            if msg.frame_id in T.STOP_MESSAGES and (not reports or stamp > reports[-1]):
                reports.append(stamp)
                graph.outcomes.append(msg.frame_id)

        node.create_subscription(Header, T.RUN_STATE.ros_name, on_state, T.qos(T.RUN_STATE))
        setters = {
            name: node.create_client(SetParameters, f"{name}/set_parameters")
            for name in ("plant_node", "ecu_node")
        }
        start = node.create_client(Trigger, T.START_SERVICE)

        def wait(done: Callable[[], bool], what: str, last: bool = False) -> None:
            # on the awake clock: a host that froze the whole graph, the launcher too, does
            # not use up the grace of a report still in flight
            clock = AwakeClock()
            deadline = clock() + timeout_s
            while not done():
                for p in graph.procs:
                    code = p.popen.poll()
                    ending = last and code == 0 and p.name in ("plant_node", "logger_node")
                    if code is not None and not ending:
                        raise LaunchError(
                            f"{p.name} exited with status {code} {what}: {p.last_error()} "
                            f"(log: {p.log_path})"
                        )
                plant_ended = last and plant.popen.poll() == 0
                if plant_ended:  # its last report may still be in flight
                    deadline = min(deadline, clock() + REPORT_GRACE_S)
                if clock() > deadline:
                    if plant_ended:
                        raise LaunchError(
                            f"plant_node ended, but its stop report never reached the launcher "
                            f"({what}); check that nothing remaps or blocks bike/run_state"
                        )
                    raise LaunchError(f"no progress within {timeout_s:g} s {what}")
                executor.spin_once(timeout_sec=0.05)

        def call(client: Any, request: Any, what: str) -> Any:
            wait(client.service_is_ready, f"waiting for {client.srv_name}")
            future = client.call_async(request)
            wait(future.done, what)
            return future.result()

        for i, (plant_values, ecu_values) in enumerate(next_stops, start=1):
            wait(functools.partial(_at_least, reports, i), f"waiting for the report of stop {i}")
            for name, values in (("plant_node", plant_values), ("ecu_node", ecu_values)):
                if not values:
                    continue
                request = SetParameters.Request(
                    parameters=[
                        Parameter(k, value=v).to_parameter_msg() for k, v in values.items()
                    ]
                )
                result = call(setters[name], request, f"setting the parameters of stop {i + 1}")
                refused = [r.reason for r in result.results if not r.successful]
                if refused:
                    raise ConfigError(f"stop {i + 1}: {name} refused: {refused[0]}")
            answer = call(start, Trigger.Request(), f"starting stop {i + 1}")
            if not answer.success:
                raise LaunchError(f"stop {i + 1}: bike/start refused: {answer.message}")
        n = len(next_stops) + 1
        what = f"waiting for the report of stop {n}" if next_stops else "before the stop's report"
        wait(functools.partial(_at_least, reports, n), what, last=True)
        node.destroy_node()
    finally:
        rclpy.shutdown(context=ctx)


def check_param_files(
    plant_config: Sequence[Path] | None,
    ecu_config: Sequence[Path] | None,
    logger_config: Path | None,
    namespace: str,
) -> None:
    """Every parameter file the graph will be given applies in ``namespace`` (one line if not)."""
    cfg = config_dir()
    for path, node in (
        *((f, "plant_node") for f in plant_config or [cfg / "plant.yaml"]),
        *((f, "ecu_node") for f in ecu_config or [cfg / "ecu.yaml"]),
        (logger_config or cfg / "logger.yaml", "logger_node"),
    ):
        check_file_applies(path, node, namespace)


def run_graph(
    *,
    plant_overrides: dict[str, object],
    ecu_overrides: dict[str, object],
    clock: str,
    bag: Path,
    domain_id: int,
    plant_config: list[Path] | None = None,
    ecu_config: list[Path] | None = None,
    logger_config: Path | None = None,
    timeout_s: float = 120.0,
    namespace: str = "",
    remaps: Sequence[str] = (),
    next_stops: Sequence[tuple[dict[str, object], dict[str, object]]] = (),
) -> GraphRun:
    """Run one stop through the ROS graph; raise LaunchError if a node fails.

    Returns once the plant has reported the stop and every node has ended (bag finished).
    KeyboardInterrupt propagates after the nodes have been ended in order. ``namespace``
    (``/bike2``) puts every node and topic of this bike under it; in lockstep the bike's
    simulated time is then its own, ``/bike2/clock`` (the nodes' ``/clock`` remapped to it), so
    several bikes share a domain, each at its own pace. ``remaps`` (``FROM:=TO``) go to every
    node. ``next_stops``: further stops on the same graph, each (plant parameters, ECU
    parameters), set through the nodes' parameter services and started with ``bike/start``
    once the previous stop is reported; all of them go into the one bag.
    """
    cfg = config_dir()
    check_param_files(plant_config, ecu_config, logger_config, namespace)
    lockstep = clock == "lockstep"
    bag = bag.resolve()
    if bag.exists() and any(bag.iterdir()):
        raise ConfigError(f"--bag: folder {bag} exists and is not empty; pick a new one")
    logs = bag.with_name(bag.name + ".logs")
    logs.mkdir(parents=True, exist_ok=True)
    # the discovery profile for the nodes and the launcher's own participant (Fast DDS reads it
    # when this process first starts DDS)
    os.environ.update(discovery_env())
    env = dict(os.environ, ROS_DOMAIN_ID=str(domain_id), PYTHONUNBUFFERED="1")
    sim: dict[str, object] = {"use_sim_time": lockstep}
    plant_files = plant_config or [cfg / "plant.yaml"]
    graph = GraphRun(bag, logs)
    rules = list(remaps)
    if namespace:
        rules = [f"__ns:={namespace}", *rules]
        if lockstep:
            rules.append(f"/clock:={namespace}/clock")
    batch = bool(next_stops)
    plant_params = {
        **sim,
        **plant_overrides,
        "run.clock": clock,
        "run.wait_for_logger": True,
        "run.report_to": LAUNCHER_NODE,  # the run is followed on the stop reports
        "run.exit_after_stop": not batch,
        "run.pace_window_ticks": PACE_WINDOW_TICKS if lockstep else 0,
    }
    try:
        graph.procs.append(
            _start(
                "ecu_node",
                "motoabs_ros.nodes.ecu_node",
                ecu_config or [cfg / "ecu.yaml"],
                {**sim, **ecu_overrides},
                logs,
                env,
                rules,
            )
        )
        graph.procs.append(
            _start(
                "logger_node",
                "motoabs_ros.nodes.logger_node",
                logger_config or cfg / "logger.yaml",
                {**sim, "bag_path": str(bag), "close_after_stop": not batch},
                logs,
                env,
                rules,
            )
        )
        graph.procs.append(
            _start(
                "plant_node",
                "motoabs_ros.nodes.plant_node",
                plant_files,
                plant_params,
                logs,
                env,
                rules,
            )
        )
        plant = graph.procs[-1]
        logger = graph.procs[1]
        # The run is followed on the plant's reports (bike/run_state); a single run then ends with
        # the plant, which exits 0 once the logger has the report, and the logger, which closes
        # the bag on it and exits 0 too. A batch's nodes stay up until they are ended below.
        _conduct(graph, next_stops, domain_id, namespace, timeout_s)
        if not batch:
            _wait(plant, END_GRACE_S)
            code = plant.popen.poll()
            if code not in (None, 0):
                raise LaunchError(
                    f"plant_node exited with status {code} after its stop: {plant.last_error()} "
                    f"(log: {plant.log_path})"
                )
            _wait(logger, END_GRACE_S)  # it is closing the bag; past the grace it is told to
    finally:
        # a second Ctrl-C or SIGTERM must not cut the ending short (the logger is finishing the
        # bag)
        held = [
            (sig, signal.signal(sig, signal.SIG_IGN)) for sig in (signal.SIGINT, signal.SIGTERM)
        ]
        try:
            for p in sorted(
                graph.procs, key=lambda q: ["plant_node", "ecu_node", "logger_node"].index(q.name)
            ):
                _end(p)
        finally:
            for sig, handler in held:
                signal.signal(sig, handler)
    logger = next(p for p in graph.procs if p.name == "logger_node")
    if logger.popen.returncode not in (0, -signal.SIGINT):
        raise LaunchError(
            f"logger_node ended with status {logger.popen.returncode}: {logger.last_error()}"
        )
    return graph


def node_pids(node: str, domain_id: int) -> list[int]:
    """Process ids of ``node`` (e.g. ``ecu_node``) running on ROS domain ``domain_id`` (Linux
    /proc)."""
    pids = []
    for proc in Path("/proc").iterdir():
        if not proc.name.isdigit():
            continue
        try:
            cmdline = (proc / "cmdline").read_bytes().split(b"\0")
            env = (proc / "environ").read_bytes().split(b"\0")
        except OSError:
            continue
        if (
            f"motoabs_ros.nodes.{node}".encode() in cmdline
            and f"ROS_DOMAIN_ID={domain_id}".encode() in env
        ):
            pids.append(int(proc.name))
    return pids
