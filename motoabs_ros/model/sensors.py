"""Sensors sampled every tick: wheel encoders, accelerometer, two pressure transmitters."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..config import param


@dataclass(frozen=True)
class SensorParams:
    """Resolution, noise and range of the sensors (docs/model.md s. 7)."""

    encoder_ppr: int = param("encoder pulses per wheel revolution", 1, 100000)
    accel_noise_mps2: float = param("accelerometer white noise, standard deviation", 0.0, 10.0)
    accel_bias_mps2: float = param("accelerometer constant bias", -5.0, 5.0)
    pressure_noise_pa: float = param("pressure transmitter noise, standard deviation", 0.0, 1e6)
    pressure_range_pa: float = param(
        "pressure transmitter full scale (readings clip here)", 1e5, 1e8
    )


class Encoder:
    """Counts whole pulses; speed = pulses in the last window times angle per pulse over the
    window. ``phase`` (0 to 1 pulse) is where the wheel stood within a pulse when braking began:
    unknown in a road test, it decides on which ticks the counts step."""

    def __init__(self, ppr: int, phase: float = 0.0) -> None:
        self._rad_per_pulse = 2.0 * math.pi / ppr
        self._phase = phase
        self._last = math.floor(phase)

    def read(self, angle_rad: float, window_s: float) -> float:
        """Angular speed, rad/s, from the pulses counted since the previous read."""
        count = math.floor(angle_rad / self._rad_per_pulse + self._phase)
        pulses, self._last = count - self._last, count
        return pulses * self._rad_per_pulse / window_s


class SensorSuite:
    """All sensors of the bike, with one seeded random stream so a run is repeatable. With noise
    on, the seed also sets the encoders' starting phase within a pulse (without, both start on a
    pulse edge)."""

    def __init__(self, p: SensorParams, seed: int, noise: bool) -> None:
        self.p = p
        self._rng = np.random.default_rng(seed)
        self._noise = noise
        front, rear = self._rng.random(2).tolist() if noise else (0.0, 0.0)
        self.front = Encoder(p.encoder_ppr, front)
        self.rear = Encoder(p.encoder_ppr, rear)

    def read(
        self,
        front_angle_rad: float,
        rear_angle_rad: float,
        window_s: float,
        accel_x_mps2: float,
        master_pa: float,
        caliper_pa: float,
    ) -> tuple[float, float, float, float, float]:
        """(front rad/s, rear rad/s, accel m/s^2, master Pa, caliper Pa) as the ECU sees them."""
        p = self.p
        if self._noise:
            n_acc, n_pm, n_pc = self._rng.standard_normal(3).tolist()
            accel = accel_x_mps2 + p.accel_bias_mps2 + p.accel_noise_mps2 * n_acc
            pm = master_pa + p.pressure_noise_pa * n_pm
            pc = caliper_pa + p.pressure_noise_pa * n_pc
        else:
            accel, pm, pc = accel_x_mps2, master_pa, caliper_pa
        return (
            self.front.read(front_angle_rad, window_s),
            self.rear.read(rear_angle_rad, window_s),
            accel,
            min(max(pm, 0.0), p.pressure_range_pa),
            min(max(pc, 0.0), p.pressure_range_pa),
        )
