"""``ecu_node``: the ABS ECU. Gathers each tick's four sensor messages by stamp, answers with a command.

It never reads ground truth. ``controller`` and every gain can be changed while it runs
(``ros2 param set /ecu_node controller p1r4``): the next sample is answered by the new law.
"""

from __future__ import annotations

import functools
import sys
from collections import Counter
from typing import Any

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rclpy.node import Node
from sensor_msgs.msg import FluidPressure, Imu, JointState
from std_msgs.msg import String

from ..config import config_dir, load_param_file
from ..ecu.ecu import ECU_LAYOUT, ECU_NODE, EcuConfig, ecu_config_from_params
from . import topics as T
from .common import CountingPublisher, main_for, spin_while_up
from .convert import OutputEncoder, sample_from_msgs, stamp_ns
from .params import NodeParams

STATUS_NAME = "ecu_node: abs"
#: Samples between routine diagnostics (1 s at 100 Hz).
DIAGNOSTICS_EVERY = 100
#: Incomplete ticks older than this many newer ones are dropped (a sensor message lost).
PENDING_LIMIT = 100


class EcuNode(Node):
    """Wraps one :class:`~motoabs_ros.ecu.ecu.Ecu`."""

    def __init__(self) -> None:
        super().__init__(ECU_NODE)
        self.published: Counter[str] = Counter()
        self.params = NodeParams(self, ECU_LAYOUT, load_param_file(config_dir() / "ecu.yaml", ECU_NODE),
                                 ecu_config_from_params, self._apply)
        self.ecu = self.params.config.make()
        self.pub_command = CountingPublisher(self, JointState, T.MOTOR_COMMAND, self.published)
        self.pub_estimate = CountingPublisher(self, JointState, T.ESTIMATE, self.published)
        self.pub_controller = CountingPublisher(self, String, T.CONTROLLER, self.published)
        self.pub_diag = CountingPublisher(self, DiagnosticArray, T.DIAGNOSTICS, self.published)
        self.pending: dict[int, list[Any]] = {}
        self.encoder = OutputEncoder()
        self.answered = 0
        self.incomplete = 0
        slots = {T.WHEEL_SPEEDS.name: 0, T.IMU.name: 1, T.MASTER_PRESSURE.name: 2, T.CALIPER_PRESSURE.name: 3}
        for topic, typ in zip(T.SENSOR_TOPICS, (JointState, Imu, FluidPressure, FluidPressure)):
            self.create_subscription(typ, topic.name, functools.partial(self._on_part, slots[topic.name]),
                                     T.qos(topic))
        self.pub_controller.publish(String(data=self.ecu.controller.name))

    def _apply(self, cfg: EcuConfig, changed: set[str]) -> None:
        """Take accepted parameter changes between two samples."""
        if any(n.startswith("ecu.") for n in changed):
            self.ecu.retune(cfg.params)
        active = cfg.controller
        if "controller" in changed or any(n.startswith(f"{active}.") for n in changed):
            self.ecu.select(cfg.make_controller(active))
            self.pub_controller.publish(String(data=active))
            self.get_logger().info(f"controller {active}")

    def _on_part(self, slot: int, msg: Any) -> None:
        """Collect one sensor message; answer the tick once all four are in."""
        key = stamp_ns(msg.header.stamp)
        parts = self.pending.setdefault(key, [None] * 4)
        parts[slot] = msg
        if any(p is None for p in parts):
            if len(self.pending) > PENDING_LIMIT:
                oldest = min(self.pending)
                del self.pending[oldest]
                self.incomplete += 1
            return
        del self.pending[key]
        out = self.ecu.step(sample_from_msgs(*parts))
        command, estimate = self.encoder.encode(out, parts[0].header.stamp)
        self.pub_command.publish(command)
        self.pub_estimate.publish(estimate)
        if self.answered % DIAGNOSTICS_EVERY == 0:
            self.publish_diagnostics(out.abs_active, parts[0].header.stamp)
        self.answered += 1

    def publish_diagnostics(self, abs_active: bool, stamp: Any) -> None:
        """ABS state and the warning lamp (on if sensor messages went missing)."""
        lamp = self.incomplete > 0
        status = DiagnosticStatus(
            level=DiagnosticStatus.WARN if lamp else DiagnosticStatus.OK, name=STATUS_NAME,
            message="warning lamp: sensor samples lost" if lamp else ("ABS active" if abs_active else "ABS standby"),
            hardware_id="motoabs_ecu",
            values=[KeyValue(key="controller", value=self.ecu.controller.name),
                    KeyValue(key="answered", value=str(self.answered)),
                    KeyValue(key="incomplete_ticks", value=str(self.incomplete)),
                    KeyValue(key="warning_lamp", value=str(lamp))])
        arr = DiagnosticArray(status=[status])
        arr.header.stamp = stamp
        self.pub_diag.publish(arr)

    def run(self) -> None:
        """Answer samples until shutdown."""
        spin_while_up(self)

    def close(self) -> None:
        """Nothing to flush."""


def main(args: list[str] | None = None) -> int:
    """Console script ``ecu_node``."""
    return main_for(ECU_NODE, EcuNode, args)


if __name__ == "__main__":
    sys.exit(main())
