"""``player_node``: republishes a recorded bag with its original timing.

The CDR of each message goes out as it was recorded (never re-encoded), spaced by the
recorded log times divided by ``rate``. ``topics`` selects what to play (empty: all);
``publish_clock`` republishes the recorded simulated time on ``/clock`` (a bag that holds
``/clock`` plays it like any other topic). When the bag is done the node logs it and,
with ``exit_when_done``, ends.
"""

from __future__ import annotations

import sys
import time
from collections import Counter
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from rclpy.node import Node
from rosgraph_msgs.msg import Clock as ClockMsg

from ..bag.reader import ScanReport, read_messages, read_metadata
from ..config import STRINGS, Layout, build, param
from ..errors import BagError, ConfigError
from . import topics as T
from .common import CountingPublisher, main_for, make_executor, spin_while_up
from .convert import time_msg
from .params import NODE_OPTIONS, NodeParams

PLAYER_NODE = "player_node"


@dataclass(frozen=True)
class PlayerParams:
    """The player's parameters (``-p NAME:=VALUE``), read-only."""

    bag_path: str = param("bag folder to play")
    rate: float = param("playback speed factor (2.0: twice as fast)", 0.01, 1000.0)
    topics: STRINGS = param("topics to play, as recorded ([''], the default: all)")
    publish_clock: bool = param("publish the recorded log time on /clock")
    exit_when_done: bool = param("end the node when the bag has been played")
    wait_for_subscribers_s: float = param(
        "wait this long for a subscriber on every played topic before starting", 0.0, 600.0
    )

    def validate(self, where: str) -> None:
        """A bag is required."""
        if not self.bag_path or self.bag_path == ".":
            raise ConfigError(f"{where}bag_path: missing; pass -p bag_path:=<bag folder>")


PLAYER_LAYOUT: Layout = (("", PlayerParams),)
#: An empty string array cannot be declared (rclpy cannot tell its type): [''] means all topics.
PLAYER_DEFAULTS: dict[str, Any] = {
    "bag_path": "",
    "rate": 1.0,
    "topics": [""],
    "publish_clock": False,
    "exit_when_done": True,
    "wait_for_subscribers_s": 0.0,
}


class PlayerNode(Node):
    """Plays one bag once."""

    def __init__(self) -> None:
        super().__init__(PLAYER_NODE, **NODE_OPTIONS)
        self.published: Counter[str] = Counter()
        self.params = NodeParams(
            self, PLAYER_LAYOUT, PLAYER_DEFAULTS, lambda flat: build(PlayerParams, flat)
        )
        cfg: PlayerParams = self.params.config
        self.bag, self.rate, wanted = Path(cfg.bag_path), cfg.rate, cfg.topics
        self.clock, self.exit_when_done = cfg.publish_clock, cfg.exit_when_done
        self.wait_s = cfg.wait_for_subscribers_s
        meta = read_metadata(self.bag)
        recorded = {
            t["topic_metadata"]["name"]: t["topic_metadata"]["type"]
            for t in meta["topics_with_message_count"]
        }
        self.selected = {t for t in wanted if t} or set(recorded)
        missing = sorted(self.selected - set(recorded))
        if missing:
            raise ConfigError(
                f"topics: {', '.join(missing)} not in {self.bag}; "
                f"recorded: {', '.join(sorted(recorded))}"
            )
        if self.clock and T.CLOCK.name in self.selected:
            raise ConfigError(
                "publish_clock: the bag's own /clock is selected; drop one of the two"
            )
        self.pubs = {}
        for name in sorted(self.selected):
            # replayed under the recorded name (relative: into the player's own namespace), with
            # the QoS of the graph's topic it is, under whatever namespace it was recorded
            found = T.split_namespace(name)
            like = found[1] if found is not None else None
            topic = T.Topic(
                name,
                recorded[name],
                1,
                latched=like is not None and like.latched,
                global_name=like is not None and like.global_name,
            )
            self.pubs[name] = CountingPublisher(
                self, T.message_class(recorded[name]), topic, self.published
            )
        self.pub_clock = (
            CountingPublisher(self, ClockMsg, T.CLOCK, self.published) if self.clock else None
        )

    def run(self) -> None:
        """Play the bag once, then stay up unless ``exit_when_done``."""
        executor = make_executor()
        executor.add_node(self)
        deadline = time.monotonic() + self.wait_s
        while time.monotonic() < deadline and not all(
            p.get_subscription_count() for p in self.pubs.values()
        ):
            executor.spin_once(timeout_sec=0.05)
        start_wall = time.monotonic()
        first_ns: int | None = None
        scanned = ScanReport()
        for m in read_messages(self.bag, self.selected, scanned):
            first_ns = m.log_time_ns if first_ns is None else first_ns
            due = start_wall + (m.log_time_ns - first_ns) / 1e9 / self.rate
            while (left := due - time.monotonic()) > 0:
                executor.spin_once(timeout_sec=min(left, 0.05))
            if self.pub_clock is not None:
                self.pub_clock.publish(ClockMsg(clock=time_msg(m.log_time_ns)))
            self.pubs[m.topic].publish(m.data)
        played = sum(self.published.values())
        if (
            not scanned.intact
        ):  # what could be played was; what could not is said, and the exit says so
            raise BagError(
                f"{self.bag}: played {played} messages; " + "; ".join(scanned.problems())
            )
        self.get_logger().info(f"played {played} messages from {self.bag}")
        if not self.exit_when_done:
            spin_while_up(self, executor)

    def close(self) -> None:
        """Nothing to flush."""


def main(args: list[str] | None = None) -> int:
    """Console script ``player_node``."""
    return main_for(PLAYER_NODE, PlayerNode, args)


if __name__ == "__main__":
    sys.exit(main())
