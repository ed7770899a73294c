"""The motorcycle as the ECU sees it: stepped once per tick with a motor command.

Usage, the same in-process and in the plant node::

    plant = Plant(config, scenario)
    while not plant.ended:
        sample = plant.sample()        # sensors at tick k
        command = ecu.step(sample)     # answer to sample k
        plant.advance(command.command) # integrate k -> k+1 under that command

Inside a tick the plant takes fixed sub-steps. The front wheel's spin is integrated
linearly implicitly (its slip dynamics are stiff at low speed: the time constant
shrinks with speed), with Coulomb friction in the brake handled by clamping at
lock; body, hydraulics and rear wheel are explicit or exact.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ..config import (
    Layout,
    build,
    build_map,
    choose,
    load_param_file,
    param,
    param_files,
)
from ..errors import ConfigError
from ..signals import SensorSample, Truth
from . import bike as bike_model
from . import hydraulics, jit
from . import tyre as tyre_model
from .bike import GRAVITY_MPS2, BikeK, BikeParams, Loads, loads, loads_k, pitched_k
from .faults import FaultInjector, FaultSpec, parse_schedule
from .hydraulics import (
    LeverK,
    LeverProgramme,
    ModK,
    Modulator,
    ModulatorParams,
    lever_pressure,
    modulator_step,
)
from .jit import kernel
from .road import MU_SCALE_RANGE, Road, parse_road
from .sensors import SensorParams, SensorSuite
from .tyre import TyreK, TyreParams, adhesion_and_slope, coefficients_k

PLANT_NODE = "plant_node"
#: The longest stop: the in-process loop cuts an unfinished one off there, and a fault in any
#: scenario (command line, plant or scenario file, campaign, parameter service) must act before.
MAX_STOP_S = 30.0
#: Share of the weight the rear must carry again before a lift-off counts as over (no pitch).
TOUCH_DOWN_SHARE = 0.02
#: With pitch: the rear wheel must rise this far before a lift-off is reported (it lands at 0), so
#: a wheel skimming the road at the edge does not flood the events.
LIFT_OFF_HEIGHT_M = 0.002
#: How a stop ends: at rest, or over the front wheel (a named outcome: no stopping distance).
STOPPED, TIPPED_OVER = "stopped", "tipped over"


@dataclass(frozen=True)
class IntegrationParams:
    """Time base of the plant."""

    tick_s: float = param(
        "sample period of the sensors and the ECU (10 ms in the paper)", 1e-4, 1.0
    )
    step_s: float = param("internal integration step (a divisor of tick_s)", 1e-6, 1.0)
    slip_speed_floor_mps: float = param("slip denominator floor near standstill", 1e-3, 5.0)

    def validate(self, where: str) -> None:
        """tick_s must be a whole number of steps."""
        n = self.tick_s / self.step_s
        if abs(n - round(n)) > 1e-6 or round(n) < 1:
            raise ConfigError(
                f"{where}step_s: {self.step_s} does not divide tick_s {self.tick_s}; "
                "pick a divisor"
            )


@dataclass(frozen=True)
class DriverParams:
    """The modulator's motor driver, which applies the ECU's commands."""

    watchdog_ticks: int = param(
        "ticks a command is held when no fresh one arrives; then the watchdog trips "
        "(0: at the first missing command)",
        0,
        1000,
    )
    watchdog_home_s: float = param(
        "after a trip the driver turns the cam home (compress) this long, then "
        "switches the motor off (0: off at once)",
        0.0,
        10.0,
    )


@dataclass(frozen=True)
class PlantParams:
    """Everything about the bike that does not change between scenarios."""

    bike: BikeParams
    modulator: ModulatorParams
    sensors: SensorParams
    integration: IntegrationParams
    driver: DriverParams


@dataclass(frozen=True)
class Scenario:
    """One braking test: surface, speed when the lever is gripped, lever level, noise seed."""

    surface: str = param("road surface, a key of tyre.*")
    v0_kmh: float = param(
        "vehicle speed when the rider starts braking, km/h (the tyre model is stated to "
        "40 m/s = 144 km/h)",
        0.0,
        144.0,
    )
    lever: str = param("lever level, a key of lever.*")
    seed: int = param("seed of the sensor noise", 0, 2**31 - 1)
    noise: bool = param("add sensor noise (false: exact readings, still quantised)")
    faults: str = param("injected faults, 'TARGET:KIND[:ARG]@T_S' separated by ';' (empty: none)")
    road: str = param(
        "road whose grip changes: segments 'SURFACE[*SCALE][:LENGTH_M]' separated by ',', "
        "e.g. 'asphalt:8,slippery' (empty: the surface alone)"
    )
    mu_scale: float = param(
        "grip scale: the adhesion of every segment times this", *MU_SCALE_RANGE
    )

    def fault_specs(self) -> tuple[FaultSpec, ...]:
        """The fault schedule, parsed (ConfigError if malformed, or if a fault comes after the
        longest stop, where it could never act)."""
        return parse_schedule(self.faults, MAX_STOP_S)

    def road_of(self, surfaces: Mapping[str, Any]) -> Road:
        """The road of this scenario (``surface`` alone when ``road`` is empty), checked."""
        return parse_road(self.road or self.surface, surfaces, self.mu_scale, "scenario.")


@dataclass(frozen=True)
class PlantConfig:
    """Plant parameters plus the named surfaces and lever levels a scenario picks from."""

    params: PlantParams
    surfaces: dict[str, TyreParams]
    levers: dict[str, LeverProgramme]
    scenario: Scenario
    source: str = ""

    def with_scenario(self, **changes: Any) -> PlantConfig:
        """A copy with scenario fields replaced, checked like the file's values."""
        flat = {f"scenario.{k}": getattr(self.scenario, k) for k in Scenario.__dataclass_fields__}
        flat.update({f"scenario.{k}": v for k, v in changes.items() if v is not None})
        if changes.get("surface") is not None and changes.get("road") is None:
            flat["scenario.road"] = ""  # a surface asked for alone is the whole road
        cfg = PlantConfig(
            self.params,
            self.surfaces,
            self.levers,
            build(Scenario, flat, "scenario."),
            self.source,
        )
        cfg.check_scenario()
        return cfg

    def with_step(self, step_s: float) -> PlantConfig:
        """A copy integrating with sub-step ``step_s`` (the convergence checks halve it)."""
        p = self.params
        integ = dataclasses.replace(p.integration, step_s=step_s)
        return dataclasses.replace(self, params=dataclasses.replace(p, integration=integ))

    def with_bike(self, **changes: Any) -> PlantConfig:
        """A copy with bike parameters replaced (the pitch model off, a rider sitting higher)."""
        p = self.params
        bike = dataclasses.replace(p.bike, **changes)
        return dataclasses.replace(self, params=dataclasses.replace(p, bike=bike))

    def check_scenario(self) -> None:
        """Surface and lever must name configured entries."""
        choose("surface", self.scenario.surface, self.surfaces)
        choose("lever", self.scenario.lever, self.levers)
        self.scenario.fault_specs()
        self.scenario.road_of(self.surfaces)

    @property
    def road(self) -> Road:
        """The scenario's road, checked against the configured surfaces."""
        return self.scenario.road_of(self.surfaces)


#: Where each plant parameter lives in the plant node's flat parameter names.
PLANT_LAYOUT: Layout = (
    ("", PlantParams),
    ("tyre.*.", TyreParams),
    ("lever.*.", LeverProgramme),
    ("scenario.", Scenario),
)

CLOCKS = ("lockstep", "realtime")


@dataclass(frozen=True)
class RunParams:
    """How the plant node runs (not physics)."""

    clock: str = param(
        "lockstep (simulated time, waits for each command) or realtime (100 Hz wall clock)",
        choices=CLOCKS,
    )
    command_timeout_s: float = param(
        "lockstep: wall time to wait for a command before counting a miss (counted while the "
        "node runs: a frozen host is not a miss)",
        0.001,
        60.0,
    )
    pace_window_ticks: int = param(
        "lockstep: ticks the plant may run ahead of the logger (0: do not wait)", 0, 10000
    )
    wait_for_logger: bool = param("hold tick 0 until the logger reports ready on /logger/progress")
    report_to: str = param(
        "hold tick 0 until the node of this name subscribes to bike/run_state, so that it gets "
        "the stop report ('': none; the launcher names its own node)"
    )
    start_timeout_s: float = param(
        "wall time to wait for the ECU (and logger) before giving up", 0.1, 600.0
    )
    max_duration_s: float = param(
        "simulated time after which an unfinished stop is cut off", 0.1, 3600.0
    )
    diagnostics_period_s: float = param("simulated time between routine diagnostics", 0.01, 60.0)
    exit_after_stop: bool = param(
        "end the node once the stop is reported (false: stay up until ended)"
    )
    exit_linger_s: float = param(
        "wall time the node stays up after reporting the stop, at most, for "
        "the logger to say it has it (or for any subscriber)",
        0.0,
        60.0,
    )


#: Everything a plant parameter file may hold: the plant and how its node runs.
PLANT_FILE_LAYOUT: Layout = (*PLANT_LAYOUT, ("run.", RunParams))


def plant_config_from_params(flat: Mapping[str, Any], source: str = "") -> PlantConfig:
    """Build and check a PlantConfig from flat ROS parameter names."""
    where = f"{source}: " if source else ""
    cfg = PlantConfig(
        params=build(PlantParams, flat, "", where),
        surfaces=build_map(TyreParams, flat, "tyre.", where),
        levers=build_map(LeverProgramme, flat, "lever.", where),
        scenario=build(Scenario, flat, "scenario.", where),
        source=source,
    )
    try:
        cfg.check_scenario()
    except ConfigError as exc:
        raise ConfigError(f"{where}scenario.{exc}") from None
    return cfg


def load_plant_config(path: str | Path | Sequence[str | Path] | None = None) -> PlantConfig:
    """Read ``config/plant.yaml`` (or ``path``) into a checked PlantConfig.

    Several files: the first is a whole plant config, each further one is laid over it (as ROS 2
    reads several ``--params-file``), e.g. an identified tyre section over the shipped file."""
    paths = param_files(path, "plant.yaml")
    flat: dict[str, Any] = {}
    for p in paths:
        flat.update(load_param_file(p, PLANT_NODE, PLANT_FILE_LAYOUT))
    source = " + ".join(str(p) for p in paths)
    build(RunParams, flat, "run.", f"{source}: ")  # the node's part too: a file is checked whole
    return plant_config_from_params(flat, source)


def true_slip(speed_mps: float, wheel_radps: float, radius_m: float, floor_mps: float) -> float:
    """Longitudinal slip (V - w R) / max(V, floor) of the front wheel; 0 at rest."""
    if speed_mps <= 0.0:
        return 0.0
    return (speed_mps - wheel_radps * radius_m) / max(speed_mps, floor_mps)


#: Where the plant's state sits in its array (the kernel steps it in place; the Plant's attributes
#: read and write it): speeds, distance, encoder angles, pitch, the rear lift, how the stop ended,
#: the loads of the last sub-step, and the count of events waiting in the event buffer.
(
    SPEED,
    FRONT,
    REAR,
    DIST,
    FRONT_ANGLE,
    REAR_ANGLE,
    PITCH,
    PITCH_RATE,
    PITCH_MAX,
    LIFTED_S,
    LIFTED,
    OUTCOME,
    STOP_T,
    TIP_T,
    LOAD_FRONT,
    LOAD_REAR,
    LOAD_DECEL,
    LOAD_LIFTED,
    N_EVENTS,
) = range(19)
#: Outcome codes in the state array (0: the stop goes on).
_STOPPED, _TIPPED = 1.0, 2.0
#: Event codes in the event buffer, and their names.
EV_LIFT_OFF, EV_TOUCH_DOWN, EV_STOPPED, EV_TIP_OVER = 1.0, 2.0, 3.0, 4.0
EVENT_NAMES = {1: "rear_lift_off", 2: "rear_touch_down", 3: "stopped", 4: "tip_over"}
#: Rows of the event buffer; the kernel hands back before it can fill up (at most two events a
#: sub-step).
EVENT_ROOM = 64


def _push(x: Any, ev: Any, code: float, t_s: float) -> None:
    """Append an event to the buffer."""
    n = int(x[N_EVENTS])
    ev[2 * n], ev[2 * n + 1] = code, t_s
    x[N_EVENTS] = n + 1


_push = kernel(_push)


def _keep_loads(x: Any, ld: Loads) -> None:
    """The loads of this sub-step, kept for the truth."""
    x[LOAD_FRONT], x[LOAD_REAR], x[LOAD_DECEL] = ld.front_n, ld.rear_n, ld.decel_mps2
    x[LOAD_LIFTED] = 1.0 if ld.lifted else 0.0


_keep_loads = kernel(_keep_loads)


def body(
    x: Any,
    b: BikeK,
    v: float,
    mu: float,
    h: float,
    t_s: float,
    ld: Loads,
    lift_rad: float,
    ev: Any,
) -> Loads:
    """Loads and deceleration of one sub-step from eq. 4's ``ld``; pitch integrated while the rear
    is up. A tip-over in this sub-step sets the outcome (the stop has ended)."""
    if not b.pitch_dof:
        # No rotation: the front load is clamped at the weight. Lift-off is reported with
        # hysteresis: touch-down needs the rear to carry a real load.
        lifted = x[LIFTED] != 0.0
        if (
            ld.lifted
            and not lifted
            or lifted
            and ld.rear_n > TOUCH_DOWN_SHARE * b.mass_kg * GRAVITY_MPS2
        ):
            lifted = not lifted
            x[LIFTED] = 1.0 if lifted else 0.0
            _push(x, ev, EV_LIFT_OFF if lifted else EV_TOUCH_DOWN, t_s)
        if ld.lifted:
            x[LIFTED_S] += h
        _keep_loads(x, ld)
        return ld
    # here the rear is up (pitch above 0) or has just unloaded (eq. 4's rear load 0)
    ld, acc = pitched_k(b, v, mu, x[PITCH], x[PITCH_RATE])
    x[PITCH_RATE] += acc * h
    x[PITCH] += x[PITCH_RATE] * h
    x[LIFTED_S] += h
    _keep_loads(x, ld)
    if x[PITCH] <= 0.0:
        # The rear wheel lands; its tyre and suspension take the pitch rate.
        x[PITCH] = x[PITCH_RATE] = 0.0
        if x[LIFTED] != 0.0:
            x[LIFTED] = 0.0
            _push(x, ev, EV_TOUCH_DOWN, t_s + h)
        return ld
    x[PITCH_MAX] = max(x[PITCH_MAX], min(x[PITCH], b.tip_over_rad))
    if x[LIFTED] == 0.0 and x[PITCH] >= lift_rad:
        x[LIFTED] = 1.0
        _push(x, ev, EV_LIFT_OFF, t_s + h)
    if x[PITCH] >= b.tip_over_rad or math.isinf(acc):
        # the state at the tip-over (a divergent pitch leaves no finite one of its own)
        x[PITCH] = min(x[PITCH], b.tip_over_rad)
        if not math.isfinite(x[PITCH_RATE]):
            x[PITCH_RATE] = 0.0
        x[OUTCOME], x[TIP_T] = _TIPPED, t_s + h
        _push(x, ev, EV_TIP_OVER, t_s + h)
    return ld


body = kernel(body)


def step_motion(
    x: Any,
    b: BikeK,
    tyre: TyreK,
    k: float,
    caliper_pa: float,
    h: float,
    t_s: float,
    floor: float,
    lift_rad: float,
    next_segment_m: float,
    ev: Any,
) -> bool:
    """One sub-step of body, front wheel (implicit) and rear wheel. True when the front wheel has
    reached the next segment of the road (at ``next_segment_m``)."""
    r = b.wheel_radius_m
    v, w = x[SPEED], x[FRONT]
    vs = floor if floor > v else v
    coeffs = coefficients_k(tyre, v)
    mu = k * adhesion_and_slope((v - w * r) / vs, coeffs)[0]
    rolling = tyre.c1 + tyre.c2 * v
    ld = loads_k(b, v, mu, rolling)  # the rear on the road: eq. 4 as it stands
    if x[PITCH] > 0.0 or ld.lifted or not b.pitch_dof:
        ld = body(x, b, v, mu, h, t_s, ld, lift_rad, ev)
        if x[OUTCOME] != 0.0:
            return False
    else:
        _keep_loads(x, ld)
    v_new = v - ld.decel_mps2 * h
    # Front wheel: Iw dw/dt = Fx R - Kb Ps, implicit in w and taken against the speed at the
    # step's end (slip is relative to it), linearised in w (dS/dw = -R/V). The unstable branch
    # past the peak (positive Jacobian) is taken explicitly.
    vs_end = floor if floor > v_new else v_new
    mu_w, dmu_w = adhesion_and_slope((v_new - w * r) / vs_end, coeffs)
    mu_w, dmu_w = k * mu_w, k * dmu_w
    inertia = b.front_inertia_kgm2
    rate = (ld.front_n * mu_w * r - b.brake_gain_nm_per_pa * caliper_pa) / inertia
    jac = -ld.front_n * r * r * dmu_w / (inertia * vs_end)
    jac = jac if jac < 0.0 else 0.0
    w_new = w + h * rate / (1.0 - h * jac)
    w_new = w_new if w_new > 0.0 else 0.0
    if v_new <= 0.0:
        frac = v / (ld.decel_mps2 * h)
        x[DIST] += 0.5 * v * frac * h
        x[FRONT_ANGLE] += 0.5 * w * frac * h
        x[SPEED] = x[FRONT] = x[REAR] = 0.0
        x[STOP_T] = t_s + frac * h
        x[OUTCOME] = _STOPPED
        _push(x, ev, EV_STOPPED, x[STOP_T])
        return False
    x[DIST] += 0.5 * (v + v_new) * h
    x[FRONT_ANGLE] += 0.5 * (w + w_new) * h
    x[SPEED], x[FRONT] = v_new, w_new
    if ld.lifted:
        rear = x[REAR] - b.rear_spin_down_radps2 * h
        x[REAR] = rear if rear > 0.0 else 0.0
    else:
        x[REAR] = v_new / r
    x[REAR_ANGLE] += x[REAR] * h
    return x[DIST] >= next_segment_m  # type: ignore[no-any-return]


step_motion = kernel(step_motion)


def substeps(
    x: Any,
    mx: Any,
    ev: Any,
    bike_t: tuple[Any, ...],
    mod_t: tuple[Any, ...],
    lever_t: tuple[Any, ...],
    tyre_t: tuple[Any, ...],
    mu_scale: float,
    next_segment_m: float,
    first: int,
    n_steps: int,
    h: float,
    time_s: float,
    on_s: float,
    sign: float,
    floor: float,
    lift_rad: float,
    motor_gain: float,
    valve_decay: float,
) -> tuple[int, bool]:
    """Sub-steps ``first`` to ``n_steps - 1`` of the tick from ``time_s``, the motor driven for
    ``on_s`` of it in direction ``sign``: plant state ``x``, modulator state ``mx``, events into
    ``ev``. The parameters come as plain tuples (cheap to hand over) of the kernel's records.

    Returns (the next sub-step, whether the road's next segment was reached): the caller changes
    the tyre and calls again for the rest of the tick, as it does when the event buffer is
    nearly full."""
    b, mod, lever, tyre = BikeK(*bike_t), ModK(*mod_t), LeverK(*lever_t), TyreK(*tyre_t)
    for i in range(first, n_steps):
        duty = (on_s - i * h) / h
        drive = sign * (1.0 if duty > 1.0 else duty if duty > 0.0 else 0.0)
        master_pa = lever_pressure(lever, time_s + (i + 1) * h)
        caliper_pa = modulator_step(mod, mx, drive, master_pa, h, motor_gain, valve_decay)
        if x[OUTCOME] == 0.0:
            t_s = time_s + i * h
            if step_motion(
                x, b, tyre, mu_scale, caliper_pa, h, t_s, floor, lift_rad, next_segment_m, ev
            ):
                return i + 1, True
        if x[N_EVENTS] > EVENT_ROOM - 4:
            return i + 1, False
    return n_steps, False


substeps = kernel(substeps)


class _Moment(jit.Slot):
    """A time in the state array that may not have come yet (NaN there, None here)."""

    def __get__(self, obj: Any, owner: object = None) -> float | None:  # type: ignore[override]
        t = float(getattr(obj, self.vector)[self.index])
        return None if math.isnan(t) else t

    def __set__(self, obj: Any, value: float | None) -> None:
        getattr(obj, self.vector)[self.index] = math.nan if value is None else value


@dataclass
class Event:
    """Something worth reporting during a stop."""

    stamp_s: float
    # rear_lift_off, rear_touch_down, stopped, tip_over, watchdog_trip,
    # "fault TARGET:KIND[:ARG]@T_S"
    name: str


@dataclass
class Plant:
    """Bike, tyre, hydraulics and sensors, advanced one tick at a time.

    The sub-steps of a tick run in the compiled kernel (:func:`substeps`, docs/model.md); the
    state lives in an array the kernel steps in place, read and written through the attributes
    below. Sensors, faults and the motor driver's watchdog stay in Python, once a tick."""

    config: PlantConfig
    events: list[Event] = field(default_factory=list)

    speed_mps = jit.Slot("_x", SPEED)
    front_radps = jit.Slot("_x", FRONT)
    rear_radps = jit.Slot("_x", REAR)
    distance_m = jit.Slot("_x", DIST)
    front_angle_rad = jit.Slot("_x", FRONT_ANGLE)
    rear_angle_rad = jit.Slot("_x", REAR_ANGLE)
    pitch_rad = jit.Slot("_x", PITCH)  # nose down positive: the rear is up by L sin(pitch)
    pitch_radps = jit.Slot("_x", PITCH_RATE)
    pitch_max_rad = jit.Slot("_x", PITCH_MAX)
    lifted_s = jit.Slot("_x", LIFTED_S)  # time with the rear wheel in the air
    stop_time_s = _Moment("_x", STOP_T)
    tip_over_s = _Moment("_x", TIP_T)

    def __post_init__(self) -> None:
        cfg = self.config
        p = cfg.params
        self._x = jit.state(N_EVENTS + 1)
        self._x[STOP_T] = self._x[TIP_T] = math.nan
        self._ev = jit.state(2 * EVENT_ROOM)  # (code, time) of each event, in a row
        self.road = cfg.road
        self._segment = -1
        self._next_segment_m = 0.0
        self.tyre, self.mu_scale = cfg.surfaces[self.road.segments[0].surface], 1.0
        self._tyre_t: tuple[Any, ...] = ()
        self._enter_segment(0.0)  # the first segment: tyre and grip scale, no event
        self.lever = cfg.levers[cfg.scenario.lever]
        self.bike = p.bike
        self.modulator = Modulator(p.modulator)
        self._bike_t = tuple(bike_model.packed(p.bike))
        self._mod_t = tuple(hydraulics.packed(p.modulator))
        self._lever_t = tuple(self.lever.packed)
        self.sensors = SensorSuite(p.sensors, cfg.scenario.seed, cfg.scenario.noise)
        self.faults = FaultInjector(
            cfg.scenario.fault_specs(), cfg.scenario.seed, p.sensors.pressure_range_pa
        )
        self.watchdog_ticks = p.driver.watchdog_ticks
        self.watchdog_home_s = p.driver.watchdog_home_s
        self.watchdog_trips = 0
        self.stale_ticks = 0  # ticks since the last fresh command
        self.last_command = 0.0
        self.tick_s = p.integration.tick_s
        self.n_steps = int(round(p.integration.tick_s / p.integration.step_s))
        self.step_s = self.tick_s / self.n_steps
        self.tick = 0
        self.time_s = 0.0
        self.speed_mps = cfg.scenario.v0_kmh / 3.6
        self.distance_m = 0.0
        self.front_radps = self.speed_mps / p.bike.wheel_radius_m
        self.rear_radps = self.front_radps
        # The bike was rolling before the lever: the encoders' first window already counts.
        self.front_angle_rad = self.front_radps * self.tick_s
        self.rear_angle_rad = self.rear_radps * self.tick_s
        if self.speed_mps <= 0.0:
            self.stop_time_s, self._x[OUTCOME] = 0.0, _STOPPED
        self._decel_mps2 = 0.0
        self._loads = loads(p.bike, self.speed_mps, 0.0, 0.0)
        self._lift_rad = math.asin(min(1.0, LIFT_OFF_HEIGHT_M / p.bike.wheelbase_m))
        self._floor_mps = p.integration.slip_speed_floor_mps

    def _enter_segment(self, t_s: float) -> None:
        """The front wheel has reached the next segment of the road: its tyre and grip from now.

        A change after the start is an event (``road SURFACE xSCALE at D m``)."""
        self._segment += 1
        seg = self.road.segments[self._segment]
        self.tyre, self.mu_scale = self.config.surfaces[seg.surface], seg.mu_scale
        self._tyre_t = tuple(tyre_model.packed(self.tyre))
        starts = self.road.starts_m
        nxt = self._segment + 1
        self._next_segment_m = starts[nxt] if nxt < len(starts) else math.inf
        if self._segment > 0:
            at = starts[self._segment]
            self.events.append(Event(t_s, f"road {seg.surface} x{seg.mu_scale:g} at {at:g} m"))

    @property
    def outcome(self) -> str | None:
        """STOPPED or TIPPED_OVER once the stop has ended, None while it goes on."""
        code = self._x[OUTCOME]
        return None if code == 0.0 else STOPPED if code == _STOPPED else TIPPED_OVER

    @property
    def lifted(self) -> bool:
        """True while the rear wheel is off the road (as reported: with hysteresis)."""
        return bool(self._x[LIFTED] != 0.0)

    @lifted.setter
    def lifted(self, value: bool) -> None:
        self._x[LIFTED] = 1.0 if value else 0.0

    @property
    def _loads(self) -> Loads:
        """Normal loads and deceleration of the last sub-step."""
        x = self._x
        return Loads(
            float(x[LOAD_FRONT]), float(x[LOAD_REAR]), float(x[LOAD_DECEL]), bool(x[LOAD_LIFTED])
        )

    @_loads.setter
    def _loads(self, ld: Loads) -> None:
        jit.python_of(_keep_loads)(self._x, ld)

    @property
    def stopped(self) -> bool:
        """True once the vehicle is at rest."""
        return self.stop_time_s is not None

    @property
    def ended(self) -> bool:
        """True once the stop is over: at rest or tipped over."""
        return self.outcome is not None

    def sample(self) -> SensorSample:
        """Read the sensors at the current tick (call once per tick: encoders count per window)."""
        front, rear, acc, pm, pc = self.sensors.read(
            self.front_angle_rad,
            self.rear_angle_rad,
            self.tick_s,
            -self._decel_mps2,
            self.lever.pressure_pa(self.time_s),
            self.modulator.caliper_pa,
        )
        sample = SensorSample(self.time_s, front, rear, acc, pm, pc)
        if self.faults.specs:
            before = len(self.faults.injected_s)
            sample = self.faults.apply_sample(sample)
            self._note_faults(before)
        return sample

    def _note_faults(self, before: int) -> None:
        """An event for each fault that acted for the first time."""
        for label in list(self.faults.injected_s)[before:]:
            self.events.append(Event(self.faults.injected_s[label], f"fault {label}"))

    def drive(self, command: float | None) -> float:
        """The motor drive of this tick: the fresh command, or the watchdog's choice without one.

        Without a fresh command the last one is held for ``driver.watchdog_ticks`` ticks; then the
        watchdog trips (counted once per outage): the driver turns the cam home for
        ``driver.watchdog_home_s`` and switches the motor off. A stale decompress command is never
        held longer, and a decompressed cam is not left where it was: the gearbox holds the cam
        when the motor is off, and the check valve's orifice alone would refill the caliper at
        about 3 MPa/s (README, "Faults and the fail-safe")."""
        if command is not None:
            if not -1.0 <= command <= 1.0 or math.isnan(command):
                raise ValueError(f"motor command {command!r} is outside [-1, 1]")
            self.stale_ticks = 0
            self.last_command = command
        else:
            self.stale_ticks += 1
            if self.stale_ticks == self.watchdog_ticks + 1:
                self.watchdog_trips += 1
                self.events.append(Event(self.time_s, "watchdog_trip"))
            if self.stale_ticks > self.watchdog_ticks:
                tripped_s = (self.stale_ticks - self.watchdog_ticks - 1) * self.tick_s
                self.last_command = 1.0 if tripped_s < self.watchdog_home_s - 1e-9 else 0.0
        if not self.faults.specs:
            return self.last_command
        before = len(self.faults.injected_s)
        applied = self.faults.apply_command(self.time_s, self.last_command)
        self._note_faults(before)
        return applied

    def truth(self) -> Truth:
        """Ground truth at the current tick."""
        x, m = jit.values(self._x), jit.values(self.modulator.x)  # one read of each state
        v, w = x[SPEED], x[FRONT]
        slip = true_slip(v, w, self.bike.wheel_radius_m, self._floor_mps)
        return Truth(
            self.time_s,
            x[DIST],
            v,
            self._decel_mps2,
            w,
            slip,
            x[LOAD_FRONT],
            x[LOAD_REAR],
            x[LIFTED] != 0.0,
            self.lever.pressure_pa(self.time_s),
            m[hydraulics.CALIPER],
            m[hydraulics.CAM],
            not math.isnan(x[STOP_T]),
            x[PITCH],
        )

    def advance(self, command: float | None) -> None:
        """Integrate one tick with the motor driven for |command| of it, direction by sign.

        ``None``: no fresh command arrived for this tick (see :meth:`drive`)."""
        command = self.drive(command)
        h = self.step_s
        on_s = abs(command) * self.tick_s
        sign = 1.0 if command > 0 else -1.0
        start_speed = self.speed_mps
        gain, decay = self.modulator.factors(h)
        x, i = self._x, 0
        while i < self.n_steps:
            i, reached = substeps(
                x,
                self.modulator.x,
                self._ev,
                self._bike_t,
                self._mod_t,
                self._lever_t,
                self._tyre_t,
                self.mu_scale,
                self._next_segment_m,
                i,
                self.n_steps,
                h,
                self.time_s,
                on_s,
                sign,
                self._floor_mps,
                self._lift_rad,
                gain,
                decay,
            )
            if x[N_EVENTS] != 0.0:
                self._take_events()
            if reached:
                t_s = self.time_s + (i - 1) * h  # the sub-step that reached it
                while self.distance_m >= self._next_segment_m:
                    self._enter_segment(t_s + h)
        self.tick += 1
        self.time_s = self.tick * self.tick_s
        self._decel_mps2 = (start_speed - self.speed_mps) / self.tick_s

    def _take_events(self) -> None:
        """The kernel's events, in the order they came, into :attr:`events`."""
        n = int(self._x[N_EVENTS])
        ev = jit.values(self._ev[: 2 * n])
        for code, t_s in zip(ev[::2], ev[1::2]):
            self.events.append(Event(t_s, EVENT_NAMES[int(code)]))
        self._x[N_EVENTS] = 0.0


def load_kernel(config: PlantConfig) -> None:
    """Make the compiled kernel ready in this process: a throwaway plant of ``config`` advances
    one tick. numba loads the cached kernel on first use (a fraction of a second) and compiles it
    after an install (seconds); a realtime clock's first tick must wait for neither."""
    Plant(config).advance(0.0)
