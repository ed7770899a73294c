"""In-process closed loop: one plant, one ECU, the same objects the ROS nodes wrap."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..ecu.ecu import Ecu
from ..ecu.monitor import FaultRecord
from ..model.faults import FaultSpec
from ..model.plant import MAX_STOP_S, Event, Plant, PlantConfig
from ..signals import EcuOutput, SensorSample, Truth

#: A stop that has not ended after this long is cut off (a bike rolling with no brake).
MAX_DURATION_S = MAX_STOP_S


@dataclass
class Run:
    """Time histories of one stop: what the ECU read, answered, and what really happened."""

    samples: list[SensorSample] = field(default_factory=list)
    outputs: list[EcuOutput] = field(default_factory=list)
    truths: list[Truth] = field(default_factory=list)
    events: list[Event] = field(default_factory=list)
    stop_time_s: float | None = None
    outcome: str | None = None  # "stopped", "tipped over", or None (cut off)
    tip_over_s: float | None = None
    pitch_max_rad: float = 0.0
    rear_lifted_s: float = 0.0
    distance_m: float = 0.0
    v0_mps: float = 0.0
    wheel_radius_m: float = 0.0
    faults: tuple[FaultSpec, ...] = ()  # what was injected
    detections: list[FaultRecord] = field(
        default_factory=list
    )  # the ECU's fault memory at the end
    lamp_on_s: float | None = None
    failsafe_s: float | None = None

    def array(self, source: str, name: str) -> np.ndarray:
        """One field of ``samples``, ``outputs`` or ``truths`` as an array."""
        return np.array([getattr(x, name) for x in getattr(self, source)], dtype=float)


def ending(outcome: str | None, distance_m: float, tip_over_s: float | None) -> str:
    """How a stop ended, in a report's words: its distance, or when it went over the front wheel
    (with the distance covered until then), or that it was cut off (a Run or a Plant's figures)."""
    if outcome == "stopped":
        return f"{distance_m:.2f} m"
    if outcome == "tipped over":
        return f"over the front wheel at {tip_over_s:.2f} s ({distance_m:.2f} m)"
    return f"cut off at {distance_m:.2f} m"


def run_stop(
    plant_cfg: PlantConfig, ecu: Ecu, max_duration_s: float = MAX_DURATION_S, record: bool = True
) -> Run:
    """Brake from the scenario's speed to rest (or ``max_duration_s``) in lockstep."""
    plant = Plant(plant_cfg)
    run = Run(
        v0_mps=plant.speed_mps,
        wheel_radius_m=plant.bike.wheel_radius_m,
        faults=plant_cfg.scenario.fault_specs(),
    )
    while not plant.ended and plant.time_s < max_duration_s:
        sample = plant.sample()
        out = ecu.step(sample)
        if record:
            run.truths.append(plant.truth())
            run.samples.append(sample)
            run.outputs.append(out)
        plant.advance(out.command)
    if record:
        run.truths.append(plant.truth())
    run.stop_time_s = plant.stop_time_s
    run.outcome, run.tip_over_s = plant.outcome, plant.tip_over_s
    run.pitch_max_rad, run.rear_lifted_s = plant.pitch_max_rad, plant.lifted_s
    run.distance_m = plant.distance_m
    run.events = list(plant.events)
    run.detections = list(ecu.monitor.memory.values())
    run.lamp_on_s, run.failsafe_s = ecu.monitor.lamp_on_s, ecu.monitor.failsafe_s
    return run
