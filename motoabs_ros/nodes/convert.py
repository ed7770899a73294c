"""Messages <-> core signals. The only place that knows how a sample sits in a message."""

from __future__ import annotations

import math

from builtin_interfaces.msg import Time
from nav_msgs.msg import Odometry
from sensor_msgs.msg import FluidPressure, Imu, JointState

from ..signals import EcuOutput, SensorSample, Truth

WHEEL_NAMES = ["front_wheel", "rear_wheel"]
MOTOR_NAME = "modulator_motor"
ESTIMATE_NAMES = ["vehicle_speed_mps", "front_slip", "sliding_variable", "abs_active"]
BASE_FRAME = "base_link"
NS = 1_000_000_000


def time_msg(stamp_ns: int) -> Time:
    """builtin_interfaces/Time from integer nanoseconds."""
    return Time(sec=stamp_ns // NS, nanosec=stamp_ns % NS)


def stamp_ns(t: Time) -> int:
    """Integer nanoseconds of a builtin_interfaces/Time."""
    return t.sec * NS + t.nanosec


def sample_msgs(s: SensorSample, stamp: Time) -> tuple[JointState, Imu, FluidPressure, FluidPressure]:
    """One sensor sample as the four sensor messages, all with ``stamp``."""
    wheels = JointState(name=WHEEL_NAMES, velocity=[s.front_wheel_radps, s.rear_wheel_radps])
    wheels.header.stamp, wheels.header.frame_id = stamp, BASE_FRAME
    imu = Imu()
    imu.header.stamp, imu.header.frame_id = stamp, BASE_FRAME
    imu.orientation_covariance[0] = -1.0  # REP 145: no orientation estimate
    imu.angular_velocity_covariance[0] = -1.0
    imu.linear_acceleration.x = s.accel_x_mps2
    master = FluidPressure(fluid_pressure=s.master_pressure_pa)
    master.header.stamp, master.header.frame_id = stamp, "master_cylinder"
    caliper = FluidPressure(fluid_pressure=s.caliper_pressure_pa)
    caliper.header.stamp, caliper.header.frame_id = stamp, "front_caliper"
    return wheels, imu, master, caliper


def sample_from_msgs(wheels: JointState, imu: Imu, master: FluidPressure, caliper: FluidPressure) -> SensorSample:
    """The sensor sample carried by one tick's four messages."""
    return SensorSample(stamp_ns(wheels.header.stamp) / NS, float(wheels.velocity[0]), float(wheels.velocity[1]),
                        imu.linear_acceleration.x, master.fluid_pressure, caliper.fluid_pressure)


def output_msgs(out: EcuOutput, stamp: Time) -> tuple[JointState, JointState]:
    """The motor command (effort = U0) and the estimates, stamped with the sample they answer."""
    command = JointState(name=[MOTOR_NAME], effort=[out.command])
    command.header.stamp = stamp
    estimate = JointState(name=ESTIMATE_NAMES,
                          position=[out.speed_est_mps, out.slip_est, out.sliding, 1.0 if out.abs_active else 0.0])
    estimate.header.stamp = stamp
    return command, estimate


def command_value(msg: JointState) -> float:
    """U0 of a motor-command message."""
    return float(msg.effort[0])


def output_from_msgs(command: JointState, estimate: JointState, controller: str) -> EcuOutput:
    """The ECU output carried by one command and its estimate."""
    speed, slip, sliding, active = (float(x) for x in estimate.position)
    return EcuOutput(stamp_ns(command.header.stamp) / NS, command_value(command), speed, slip, sliding,
                     active > 0.5, controller)


def odometry(t: Truth, stamp: Time) -> Odometry:
    """Ground truth: distance along x, speed in twist.linear.x, front wheel spin in twist.angular.y."""
    msg = Odometry()
    msg.header.stamp, msg.header.frame_id, msg.child_frame_id = stamp, "road", BASE_FRAME
    msg.pose.pose.position.x = t.distance_m
    msg.pose.pose.orientation.w = 1.0
    msg.twist.twist.linear.x = t.speed_mps
    msg.twist.twist.angular.y = t.front_wheel_radps
    return msg


def truth_from_odometry(msg: Odometry, slip: float, master_pa: float, caliper_pa: float) -> Truth:
    """The ground truth a bag holds (fields the topic does not carry are NaN or given)."""
    return Truth(stamp_ns(msg.header.stamp) / NS, msg.pose.pose.position.x, msg.twist.twist.linear.x, math.nan,
                 msg.twist.twist.angular.y, slip, math.nan, math.nan, False, master_pa, caliper_pa, math.nan, False)
