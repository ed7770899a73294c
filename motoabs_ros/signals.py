"""The data that crosses between plant and ECU: one sensor sample per tick, one command back.

These are what the ROS topics carry; the nodes convert them to and from messages.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class SensorSample:
    """Everything the ECU may read at one tick (never ground truth). ``None``: no reading
    arrived."""

    stamp_s: float
    front_wheel_radps: float | None
    rear_wheel_radps: float | None
    accel_x_mps2: float | None  # REP 103: x forward, so braking reads negative
    master_pressure_pa: float | None
    caliper_pressure_pa: float | None


@dataclass(frozen=True)
class EcuOutput:
    """The ECU's answer to one sample: the motor command and what it estimated."""

    stamp_s: float
    command: float  # U0 in [-1, 1]: +1 compress (pressure up), -1 decompress
    speed_est_mps: float
    slip_est: float
    sliding: float  # the controller's switching variable (NaN where it has none)
    abs_active: bool
    controller: str
    lamp: bool = False  # the ABS warning lamp
    failsafe: bool = False  # ABS switched off by the monitor (latched to the end of the run)
    lift_guard: bool = False  # the rear-lift guard capped the law's command (ecu/lift.py)


@dataclass(frozen=True)
class Truth:
    """Ground truth at one tick, for evaluation only."""

    stamp_s: float
    distance_m: float
    speed_mps: float
    decel_mps2: float
    front_wheel_radps: float
    slip: float
    front_load_n: float
    rear_load_n: float
    lifted: bool
    master_pressure_pa: float
    caliper_pressure_pa: float
    cam_rad: float
    stopped: bool
    pitch_rad: float  # nose down positive (the rear wheel up); 0 with both wheels on the road
