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
from pathlib import Path

from rcl_interfaces.msg import FloatingPointRange, ParameterDescriptor
from rclpy.node import Node
from rosgraph_msgs.msg import Clock as ClockMsg

from ..bag.reader import ScanReport, read_messages, read_metadata
from ..errors import BagError, ConfigError
from . import topics as T
from .common import CountingPublisher, main_for, make_executor, spin_while_up
from .convert import time_msg

PLAYER_NODE = "player_node"


class PlayerNode(Node):
    """Plays one bag once."""

    def __init__(self) -> None:
        super().__init__(PLAYER_NODE)
        self.published: Counter[str] = Counter()
        ro = {"read_only": True}
        self.bag = Path(
            self.declare_parameter(
                "bag_path", "", ParameterDescriptor(description="bag folder to play", **ro)
            ).value
        )
        self.rate = self.declare_parameter(
            "rate",
            1.0,
            ParameterDescriptor(
                description="playback speed factor (2.0: twice as fast)",
                floating_point_range=[
                    FloatingPointRange(from_value=0.01, to_value=1000.0, step=0.0)
                ],
                **ro,
            ),
        ).value
        wanted = self.declare_parameter(
            "topics", [""], ParameterDescriptor(description="topics to play (empty: all)", **ro)
        ).value
        self.clock = self.declare_parameter(
            "publish_clock",
            False,
            ParameterDescriptor(description="publish the recorded log time on /clock", **ro),
        ).value
        self.exit_when_done = self.declare_parameter(
            "exit_when_done",
            True,
            ParameterDescriptor(description="end the node when the bag has been played", **ro),
        ).value
        self.wait_s = self.declare_parameter(
            "wait_for_subscribers_s",
            0.0,
            ParameterDescriptor(
                description="wait this long for a subscriber on every played topic "
                "before starting",
                floating_point_range=[
                    FloatingPointRange(from_value=0.0, to_value=600.0, step=0.0)
                ],
                **ro,
            ),
        ).value
        if not str(self.bag) or str(self.bag) == ".":
            raise ConfigError("bag_path: missing; pass -p bag_path:=<bag folder>")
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
