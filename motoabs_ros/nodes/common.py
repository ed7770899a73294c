"""What every node's ``main()`` shares: the Jazzy init/spin/shutdown pattern and published counts."""

from __future__ import annotations

import json
import sys
from collections import Counter
from typing import Any, Callable, Protocol, Sequence

import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node

from ..errors import MotoabsError

#: The line each node prints on exit with how many messages it published per topic.
COUNTS_PREFIX = "motoabs-published "


class GraphNode(Protocol):
    """A node with its own run loop and a count of what it published."""

    published: Counter[str]

    def run(self) -> None:
        """Work until shutdown."""

    def close(self) -> None:
        """Finish (flush files, final reports)."""


class CountingPublisher:
    """A publisher that counts what it sends into a shared Counter (for the bag completeness check)."""

    def __init__(self, node: Node, msg_type: Any, topic: Any, counts: Counter[str]) -> None:
        from .topics import qos
        self._pub = node.create_publisher(msg_type, topic.name, qos(topic))
        self.topic = topic.name
        self._counts = counts

    def publish(self, msg: Any) -> None:
        """Publish and count."""
        self._pub.publish(msg)
        self._counts[self.topic] += 1

    def get_subscription_count(self) -> int:
        """Matched subscriptions."""
        return self._pub.get_subscription_count()


def main_for(name: str, make: Callable[[], Any], args: Sequence[str] | None = None) -> int:
    """Run one node the Jazzy way; bad parameters end it with one line and status 2."""
    rclpy.init(args=args)
    node = None
    status = 0
    try:
        node = make()
        node.run()
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except MotoabsError as exc:
        print(f"{name}: error: {exc}", file=sys.stderr, flush=True)
        status = 2
    finally:
        if node is not None:
            node.close()
            print(COUNTS_PREFIX + json.dumps(dict(node.published)), flush=True)
            node.destroy_node()
        rclpy.try_shutdown()
    return status
