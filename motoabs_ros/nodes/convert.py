"""Messages <-> core signals. The only place that knows how a sample sits in a message."""

from __future__ import annotations

import math
from typing import Any

from builtin_interfaces.msg import Time
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from nav_msgs.msg import Odometry
from sensor_msgs.msg import FluidPressure, Imu, JointState

from ..signals import EcuOutput, SensorSample, Truth

WHEEL_NAMES = ["front_wheel", "rear_wheel"]
MOTOR_NAME = "modulator_motor"
ESTIMATE_NAMES = [
    "vehicle_speed_mps",
    "front_slip",
    "sliding_variable",
    "abs_active",
    "warning_lamp",
    "failsafe",
    "lift_guard",
]
BASE_FRAME = "base_link"
NS = 1_000_000_000


def time_msg(stamp_ns: int) -> Time:
    """builtin_interfaces/Time from integer nanoseconds."""
    return Time(sec=stamp_ns // NS, nanosec=stamp_ns % NS)


def stamp_ns(t: Time) -> int:
    """Integer nanoseconds of a builtin_interfaces/Time."""
    return int(t.sec * NS + t.nanosec)


class SampleEncoder:
    """Writes each sensor sample into the same four messages.

    Building a message costs more than setting its fields (Imu carries three covariance
    arrays), and publish() serialises at once, so the messages are made once and refilled.
    """

    def __init__(self) -> None:
        self.wheels = JointState(name=WHEEL_NAMES, velocity=[0.0, 0.0])
        self.wheels.header.frame_id = BASE_FRAME
        self.imu = Imu()
        self.imu.header.frame_id = BASE_FRAME
        self.imu.orientation_covariance[0] = -1.0  # REP 145: no orientation estimate
        self.imu.angular_velocity_covariance[0] = -1.0
        self.master = FluidPressure()
        self.master.header.frame_id = "master_cylinder"
        self.caliper = FluidPressure()
        self.caliper.header.frame_id = "front_caliper"

    def encode(
        self, s: SensorSample, stamp: Time
    ) -> tuple[JointState | None, Imu | None, FluidPressure | None, FluidPressure | None]:
        """The four sensor messages of one sample, all with ``stamp`` (valid until the next call).

        A missing reading is not sent: its message is None, and a missing wheel is left out of
        the wheel-speed message (JointState lists only the joints it reports)."""
        self.wheels.header.stamp = self.imu.header.stamp = self.master.header.stamp = stamp
        self.caliper.header.stamp = stamp
        wheels: JointState | None = self.wheels
        front, rear = s.front_wheel_radps, s.rear_wheel_radps
        if front is not None and rear is not None:
            if len(self.wheels.name) != 2:
                self.wheels.name = WHEEL_NAMES
            self.wheels.velocity = [front, rear]
        elif front is None and rear is None:
            wheels = None
        else:
            self.wheels.name = [WHEEL_NAMES[0 if front is not None else 1]]
            self.wheels.velocity = [front if front is not None else rear]
        if s.accel_x_mps2 is not None:
            self.imu.linear_acceleration.x = s.accel_x_mps2
        if s.master_pressure_pa is not None:
            self.master.fluid_pressure = s.master_pressure_pa
        if s.caliper_pressure_pa is not None:
            self.caliper.fluid_pressure = s.caliper_pressure_pa
        return (
            wheels,
            self.imu if s.accel_x_mps2 is not None else None,
            self.master if s.master_pressure_pa is not None else None,
            self.caliper if s.caliper_pressure_pa is not None else None,
        )


def sample_from_msgs(
    stamp_s: float,
    wheels: JointState | None,
    imu: Imu | None,
    master: FluidPressure | None,
    caliper: FluidPressure | None,
) -> SensorSample:
    """The sample carried by one tick's messages; a message (or a wheel) that did not come is
    None."""
    front = rear = None
    if wheels is not None:
        speeds = dict(zip(wheels.name, wheels.velocity))
        front, rear = speeds.get(WHEEL_NAMES[0]), speeds.get(WHEEL_NAMES[1])
    return SensorSample(
        stamp_s,
        None if front is None else float(front),
        None if rear is None else float(rear),
        None if imu is None else imu.linear_acceleration.x,
        None if master is None else master.fluid_pressure,
        None if caliper is None else caliper.fluid_pressure,
    )


class OutputEncoder:
    """Writes each ECU output into the same command and estimate messages (see SampleEncoder)."""

    def __init__(self) -> None:
        self.command = JointState(name=[MOTOR_NAME], effort=[0.0])
        self.estimate = JointState(name=ESTIMATE_NAMES, position=[0.0] * len(ESTIMATE_NAMES))

    def encode(self, out: EcuOutput, stamp: Time) -> tuple[JointState, JointState]:
        """The motor command (effort = U0) and the estimates, stamped with the sample they
        answer."""
        self.command.header.stamp = self.estimate.header.stamp = stamp
        self.command.effort = [out.command]
        self.estimate.position = [
            out.speed_est_mps,
            out.slip_est,
            out.sliding,
            1.0 if out.abs_active else 0.0,
            1.0 if out.lamp else 0.0,
            1.0 if out.failsafe else 0.0,
            1.0 if out.lift_guard else 0.0,
        ]
        return self.command, self.estimate


def command_value(msg: JointState) -> float:
    """U0 of a motor-command message."""
    return float(msg.effort[0])


def output_from_msgs(command: JointState, estimate: JointState, controller: str) -> EcuOutput:
    """The ECU output carried by one command and its estimate."""
    values = dict(zip(estimate.name, (float(x) for x in estimate.position)))
    return EcuOutput(
        stamp_ns(command.header.stamp) / NS,
        command_value(command),
        values["vehicle_speed_mps"],
        values["front_slip"],
        values["sliding_variable"],
        values["abs_active"] > 0.5,
        controller,
        values.get("warning_lamp", 0.0) > 0.5,
        values.get("failsafe", 0.0) > 0.5,
        values.get("lift_guard", 0.0) > 0.5,
    )


class TruthEncoder:
    """Ground truth into one Odometry, refilled each tick (see SampleEncoder): distance along x,
    pitch as the orientation (about y, nose down positive as REP 103 has it), speed in
    twist.linear.x, front wheel spin in twist.angular.y."""

    def __init__(self) -> None:
        self.msg = Odometry()
        self.msg.header.frame_id, self.msg.child_frame_id = "road", BASE_FRAME
        self.msg.pose.pose.orientation.w = 1.0

    def encode(self, t: Truth, stamp: Time) -> Odometry:
        """The ground-truth message of one tick (valid until the next call)."""
        m = self.msg
        m.header.stamp = stamp
        m.pose.pose.position.x = t.distance_m
        half = 0.5 * t.pitch_rad
        m.pose.pose.orientation.y, m.pose.pose.orientation.w = math.sin(half), math.cos(half)
        m.twist.twist.linear.x = t.speed_mps
        m.twist.twist.angular.y = t.front_wheel_radps
        return m


def truth_from_odometry(msg: Odometry, slip: float, master_pa: float, caliper_pa: float) -> Truth:
    """The ground truth a bag holds (fields the topic does not carry are NaN or given)."""
    return Truth(
        stamp_ns(msg.header.stamp) / NS,
        msg.pose.pose.position.x,
        msg.twist.twist.linear.x,
        math.nan,
        msg.twist.twist.angular.y,
        slip,
        math.nan,
        math.nan,
        False,
        master_pa,
        caliper_pa,
        math.nan,
        False,
        2.0 * math.atan2(msg.pose.pose.orientation.y, msg.pose.pose.orientation.w),
    )


class StatusEncoder:
    """One node's status into one DiagnosticArray, refilled while its keys stay the same (see
    SampleEncoder), built anew when they change."""

    def __init__(self, name: str, hardware_id: str) -> None:
        self.name, self.hardware_id = name, hardware_id
        self._keys: tuple[str, ...] = ()
        self.msg: DiagnosticArray | None = None

    def encode(self, values: dict[str, str], level: bytes, message: str, stamp: Time) -> Any:
        """The status message (valid until the next call)."""
        keys = tuple(values)
        if self.msg is None or keys != self._keys:
            self._keys = keys
            self.msg = DiagnosticArray(
                status=[
                    DiagnosticStatus(
                        name=self.name,
                        hardware_id=self.hardware_id,
                        values=[KeyValue(key=k) for k in keys],
                    )
                ]
            )
        status = self.msg.status[0]
        for kv, v in zip(status.values, values.values()):
            kv.value = v
        status.level, status.message = level, message
        self.msg.header.stamp = stamp
        return self.msg


def event_array(events: list[tuple[str, float]], level: bytes, stamp: Time) -> Any:
    """The plant's events of one tick, a status each (the contract: ``topics.EVENT_STATUS``)."""
    from . import topics as T

    msg = DiagnosticArray(
        status=[
            DiagnosticStatus(
                level=level,
                name=T.EVENT_STATUS,
                message=name,
                hardware_id="motoabs_bike",
                values=[KeyValue(key=k, value=v) for k, v in T.event_values(name, at).items()],
            )
            for name, at in events
        ]
    )
    msg.header.stamp = stamp
    return msg
