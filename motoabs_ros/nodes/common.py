"""What every node's ``main()`` shares: the Jazzy init/spin/shutdown pattern and published
counts."""

from __future__ import annotations

import gc
import os
import signal
import sys
from collections import Counter
from collections.abc import Callable
from typing import Any, Protocol

import rclpy
import rclpy.signals
from rclpy.executors import Executor, ExternalShutdownException, SingleThreadedExecutor
from rclpy.node import Node

from ..errors import ConfigError, MotoabsError
from .stamps import AwakeClock
from .topics import qos, summary_name, summary_values


class GraphNode(Protocol):
    """A node with its own run loop and a count of what it published."""

    published: Counter[str]

    def run(self) -> None:
        """Work until shutdown."""

    def close(self) -> None:
        """Finish (flush files, final reports)."""

    def destroy_node(self) -> Any:
        """rclpy's: release the node's entities."""


class CountingPublisher:
    """A publisher that counts what it sends into a shared Counter (for the bag completeness
    check)."""

    def __init__(self, node: Node, msg_type: Any, topic: Any, counts: Counter[str]) -> None:
        self._pub = node.create_publisher(msg_type, topic.ros_name, qos(topic))
        self.topic = self._pub.topic_name  # as resolved: namespace and remaps applied
        self._counts = counts

    def publish(self, msg: Any) -> None:
        """Publish and count."""
        self._pub.publish(msg)
        self._counts[self.topic] += 1

    def wait_for_all_acked(self, timeout_s: float) -> bool:
        """Until every reliable subscriber has what was published (True), or the timeout: wall
        seconds this process was awake (``AwakeClock``), so a host frozen whole during the
        wait does not end it before the subscribers, frozen too, had their chance."""
        from rclpy.duration import Duration

        clock = AwakeClock()
        deadline = clock() + timeout_s
        while True:
            left = deadline - clock()
            step = Duration(nanoseconds=int(max(0.0, min(left, 0.05)) * 1e9))
            if self._pub.wait_for_all_acked(step):
                return True
            if left <= 0.0:
                return False

    def get_subscription_count(self) -> int:
        """Matched subscriptions."""
        return self._pub.get_subscription_count()


def publish_summary(
    name: str,
    pub_diag: CountingPublisher,
    published: Counter[str],
    figures: dict[str, float],
    stamp: Any,
    wait_s: float = 1.0,
) -> None:
    """``name``'s account of its run so far (``topics.summary_values``, this message counted) on
    /diagnostics, held up to ``wait_s`` until the logger has it (a node that ends right after)."""
    from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue

    counts = Counter(published)
    counts[pub_diag.topic] += 1
    values = summary_values(counts, figures)
    status = DiagnosticStatus(
        level=DiagnosticStatus.OK,
        name=summary_name(name),
        message="summary",
        values=[KeyValue(key=k, value=v) for k, v in values.items()],
    )
    msg = DiagnosticArray(status=[status])
    msg.header.stamp = stamp
    pub_diag.publish(msg)
    if wait_s > 0.0:
        pub_diag.wait_for_all_acked(wait_s)


#: Environment variable choosing the executor: ``events`` (default) or ``single``.
EXECUTOR_ENV = "MOTOABS_EXECUTOR"


def make_executor() -> Executor:
    """The executor the nodes spin: rclpy's C++ EventsExecutor (about twice the message rate of
    the SingleThreadedExecutor here; see the README's benchmarks), or the latter with
    ``MOTOABS_EXECUTOR=single``."""
    kind = os.environ.get(EXECUTOR_ENV, "events")
    if kind == "single":
        return SingleThreadedExecutor()
    if kind != "events":
        raise ConfigError(f"{EXECUTOR_ENV}={kind!r}: unknown executor; accepted: events, single")
    from rclpy.experimental import EventsExecutor

    return EventsExecutor()


def spin_while_up(node: Node, executor: Executor | None = None) -> None:
    """Spin ``node`` until its context shuts down (Ctrl-C, SIGTERM). The EventsExecutor's own
    ``spin()`` never woke here, so every node loops on ``spin_once``."""
    if executor is None:
        executor = make_executor()
        executor.add_node(node)
    while rclpy.ok(context=node.context):
        executor.spin_once(timeout_sec=0.1)


class StopFlag:
    """Set by SIGINT/SIGTERM for a node that finishes its work itself before the context goes
    down."""

    def __init__(self) -> None:
        self.set = False
        for sig in (signal.SIGINT, signal.SIGTERM):
            signal.signal(sig, self._handle)

    def _handle(self, signum: int, frame: Any) -> None:
        self.set = True


def main_for(
    name: str,
    make: Callable[..., GraphNode],
    args: list[str] | None = None,
    own_signals: bool = False,
) -> int:
    """Run one node the Jazzy way; bad parameters end it with one line and status 2.

    ``own_signals``: the node is built as ``make(stop_flag)`` and watches the flag itself, so
    that on SIGINT/SIGTERM it can still take what is queued (the logger) before rclpy shuts down.
    """
    node = None
    status = 0
    if own_signals:
        rclpy.init(args=args, signal_handler_options=rclpy.signals.SignalHandlerOptions.NO)
    else:
        rclpy.init(args=args)
    try:
        node = make(StopFlag()) if own_signals else make()
        # Everything built so far lives as long as the node: keep it out of the collector's full
        # passes, which otherwise stall a tick by tens of milliseconds now and then.
        gc.freeze()
        node.run()
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except MotoabsError as exc:
        print(f"{name}: error: {exc}", file=sys.stderr, flush=True)
        status = 2
    except Exception:
        if rclpy.ok():
            raise
        # Ctrl-C or SIGTERM shut the context down under the node (seen while it was being
        # built): the rcl call that then failed did so on that, an interrupt, not a fault
    finally:
        if node is not None:
            node.close()
            node.destroy_node()
        rclpy.try_shutdown()
    return status
