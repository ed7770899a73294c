"""The fault campaign: every sensor x kind (and the motor faults) injected into one SMC-PWM stop a
surface (the paper's Table 4 row, with its rider input).

Each row sets the stop with the fault beside the healthy ABS stop and the stop without ABS
from the same start and lever, and says whether the ECU detected the fault, how fast, with
which code, and whether the stop after detection stayed within the bound of the no-ABS stop.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from ..ecu.ecu import EcuConfig
from ..model.faults import MODULATOR, MODULATOR_KINDS, SENSOR_KINDS, SENSORS, FaultSpec
from ..model.plant import Plant, PlantConfig
from .closedloop import MAX_DURATION_S, Run, run_stop
from .metrics import StopSummary, fault_detected, summarise

#: The two stops of the campaign: surface -> start speed, km/h (the paper's ABS rows).
STOPS = {"asphalt": 65.0, "slippery": 45.0}


def abs_lever(surface: str) -> str:
    """The rider input of the paper's SMC-PWM row on ``surface`` (Table 4): the campaign's stop."""
    from .paper import ROWS

    return next(r for r in ROWS if r.surface == surface and r.control == "smc_pwm").programme


INJECT_AT_S = 0.3
#: The argument of the parametric kinds, per sensor (SI units): a clear fault, not a tolerance.
ARGS: dict[str, dict[str, float]] = {
    "offset": {
        "front_wheel": -10.0,
        "rear_wheel": -10.0,
        "accel": 2.0,
        "master_pressure": 1.0e6,
        "caliper_pressure": 1.0e6,
    },
    "gain": {s: 0.7 for s in SENSORS},
    "noise": {
        "front_wheel": 5.0,
        "rear_wheel": 5.0,
        "accel": 2.0,
        "master_pressure": 5.0e5,
        "caliper_pressure": 5.0e5,
    },
}
#: After detection a stop may be this much longer than the no-ABS stop from the same start.
NO_ABS_BOUND = 0.03
#: Detection within this many seconds of injection, for the kinds that must be caught at once.
FAST_KINDS = ("nan", "out_of_range", "spike", "dropout", "zero")
FAST_LATENCY_S = 0.02


def campaign_specs(at_s: float = INJECT_AT_S) -> list[FaultSpec]:
    """Every sensor x kind, then the modulator's kinds, all at ``at_s``."""
    specs = [
        FaultSpec(s, k, at_s, ARGS[k][s] if k in ARGS else None)
        for s in SENSORS
        for k in SENSOR_KINDS
    ]
    return specs + [FaultSpec(MODULATOR, k, at_s) for k in MODULATOR_KINDS]


def run_campaign(
    plant: PlantConfig,
    ecu: EcuConfig,
    surfaces: tuple[str, ...] = tuple(STOPS),
    specs: list[FaultSpec] | None = None,
    controller: str = "smc_pwm",
) -> list[dict[str, Any]]:
    """One row per surface and fault."""
    rows = []
    for surface in surfaces:
        base = plant.with_scenario(
            surface=surface, v0_kmh=STOPS[surface], lever=abs_lever(surface), faults=""
        )
        healthy = summarise(run_stop(base, ecu.make(controller)))
        no_abs = summarise(run_stop(base, ecu.make("off")))
        for spec in specs if specs is not None else campaign_specs():
            s = summarise(run_stop(base.with_scenario(faults=spec.label()), ecu.make(controller)))
            f = s.faults[0]
            detected = fault_detected(f)
            latency = f["detected_s"] - f["injected_s"] if f["detected_s"] is not None else None
            confirmed = (
                f["confirmed_s"] - f["injected_s"] if f["confirmed_s"] is not None else None
            )
            row = {
                "surface": surface,
                "v0_kmh": STOPS[surface],
                "sensor": spec.target,
                "kind": spec.kind,
                "arg": spec.arg,
                "injected_s": f["injected_s"],
                "detected": detected,
                "latency_s": latency,
                "confirmed_latency_s": confirmed,
                "code": f["code"],
                "lamp_on_s": s.lamp_on_s,
                "failsafe_s": s.failsafe_s,
                "distance_m": s.distance_m,
                "outcome": s.outcome,
                "healthy_m": healthy.distance_m,
                "no_abs_m": no_abs.distance_m,
                "no_abs_outcome": no_abs.outcome,
                "vs_no_abs": None
                if s.distance_m is None or no_abs.distance_m is None
                else s.distance_m / no_abs.distance_m - 1.0,
                "stopped": s.stopped,
            }
            row["within_no_abs_bound"] = no_worse_than_no_abs(s, no_abs)
            rows.append(row)
    return rows


def no_worse_than_no_abs(s: StopSummary, no_abs: StopSummary) -> bool:
    """A stop no worse than the no-ABS stop from the same start: within NO_ABS_BOUND of its
    distance, or at rest where no ABS goes over the front wheel; over the front wheel only where
    no ABS goes over too."""
    if s.distance_m is None:
        return no_abs.distance_m is None
    return no_abs.distance_m is None or s.distance_m <= no_abs.distance_m * (1.0 + NO_ABS_BOUND)


def _metres(x: float | None, width: int) -> str:
    """A distance, or TIP where the stop went over the front wheel."""
    return f"{'TIP':>{width}}" if x is None else f"{x:{width}.2f}"


def format_campaign(rows: list[dict[str, Any]]) -> str:
    """A plain-text table of the campaign."""
    head = (
        f"{'surface':9} {'sensor':17} {'kind':12} {'arg':>8} | {'det':3} {'lat ms':>6} "
        f"{'conf':>5} {'code':24} "
        f"{'lamp':>5} | {'dist m':>6} {'ABS m':>6} {'noABS m':>7} {'vs noABS':>8}"
    )
    lines = [head, "-" * len(head)]
    for r in rows:
        arg = f"{r['arg']:.3g}" if r["arg"] is not None else "-"
        lat = f"{1e3 * r['latency_s']:6.0f}" if r["latency_s"] is not None else f"{'-':>6}"
        conf = (
            f"{1e3 * r['confirmed_latency_s']:5.0f}"
            if r["confirmed_latency_s"] is not None
            else f"{'-':>5}"
        )
        lamp = f"{r['lamp_on_s']:5.2f}" if r["lamp_on_s"] is not None else f"{'off':>5}"
        det = "yes" if r["detected"] else "no"
        lines.append(
            f"{r['surface']:9} {r['sensor']:17} {r['kind']:12} {arg:>8} | {det:3} "
            f"{lat} {conf} {str(r['code'] or '-'):24} {lamp} | {_metres(r['distance_m'], 6)} "
            f"{_metres(r['healthy_m'], 6)} {_metres(r['no_abs_m'], 7)} "
            + (f"{'-':>8}" if r["vs_no_abs"] is None else f"{100 * r['vs_no_abs']:+7.1f}%")
        )
    return "\n".join(lines)


def healthy_stops(
    seeds: int = 100, speeds_kmh: tuple[float, ...] = tuple(range(10, 131, 10))
) -> list[dict[str, Any]]:
    """The healthy stops a monitor must pass without a false alarm: the paper's rows (every
    controller on its lever), ``seeds`` noise seeds a surface and controller, and a speed sweep."""
    from .paper import ROWS

    stops = [
        {
            "surface": r.surface,
            "v0_kmh": r.v0_kmh,
            "lever": r.programme,
            "controller": c,
            "seed": 1,
        }
        for r in ROWS
        for c in ("smc_pwm", "p1r4", "off")
    ]
    stops += [
        {"surface": s, "v0_kmh": STOPS[s], "lever": abs_lever(s), "controller": c, "seed": seed}
        for s in STOPS
        for c in ("smc_pwm", "p1r4", "off")
        for seed in range(seeds)
    ]
    stops += [
        {"surface": s, "v0_kmh": float(v), "lever": lever, "controller": c, "seed": 1}
        for s in STOPS
        for v in speeds_kmh
        for lever in ("low", "moderate", "high", "locked")
        for c in ("smc_pwm", "p1r4", "off")
    ]
    return stops


def false_alarms(
    plant: PlantConfig,
    ecu: EcuConfig,
    stops: list[dict[str, Any]],
    tipped: list[dict[str, Any]] | None = None,
) -> list[dict[str, Any]]:
    """Every healthy stop in which the monitor saw anything (a detection, the lamp, fail-safe).
    The stops that went over the front wheel are left out, and appended to ``tipped`` (with
    their ``tip_over_s``) where it is given."""
    out = []
    for st in stops:
        cfg = plant.with_scenario(
            surface=st["surface"],
            v0_kmh=st["v0_kmh"],
            lever=st["lever"],
            seed=st["seed"],
            faults="",
        )
        s = summarise(run_stop(cfg, ecu.make(st["controller"])))
        if s.outcome == "tipped over":
            # over the front wheel the body flips and the accelerometer leaves its range for
            # real: an accident, not a healthy stop
            if tipped is not None:
                tipped.append({**st, "tip_over_s": s.tip_over_s})
            continue
        if s.detections or s.lamp_on_s is not None or s.failsafe_s is not None:
            out.append(
                {
                    **st,
                    "lamp_on_s": s.lamp_on_s,
                    "failsafe_s": s.failsafe_s,
                    "detections": s.detections,
                }
            )
    return out


@dataclass
class EcuDeath:
    """An ECU that stops answering for good in the middle of a release (:func:`ecu_dies`)."""

    plant: Plant  # the plant at the end of the stop
    no_abs: Run  # the stop without ABS from the same start and lever
    died_s: float  # when the ECU fell silent, s
    cam_at_death_rad: float
    caliper: dict[float, float]  # caliper pressure by time, Pa

    def refill_pa_per_s(self, from_s: float, to_s: float) -> float:
        """The caliper's mean rise between the ticks nearest ``from_s`` and ``to_s``."""
        t0 = min(self.caliper, key=lambda t: abs(t - from_s))
        t1 = min(self.caliper, key=lambda t: abs(t - to_s))
        return (self.caliper[t1] - self.caliper[t0]) / (t1 - t0)


def ecu_dies(
    plant: PlantConfig, ecu: EcuConfig, surface: str, motor_dies_too: bool, after_s: float = 0.03
) -> EcuDeath:
    """The Table 4 SMC-PWM stop of ``surface`` (noise off); ``after_s`` into its first release (a
    decompress command) the ECU stops answering, and, if ``motor_dies_too``, the modulator's
    motor circuit opens at the same instant (the cam stays where it is)."""
    base = plant.with_scenario(
        surface=surface, v0_kmh=STOPS[surface], lever=abs_lever(surface), noise=False, faults=""
    )
    healthy = run_stop(base, ecu.make("smc_pwm"))
    dies = round(next(o.stamp_s for o in healthy.outputs if o.command <= -0.5) + after_s, 2)
    cfg = base.with_scenario(faults=f"modulator:motor_open@{dies}") if motor_dies_too else base
    p, machine = Plant(cfg), ecu.make("smc_pwm")
    cam: float | None = None
    caliper: dict[float, float] = {}
    while not p.ended and p.time_s < MAX_DURATION_S:
        out = machine.step(p.sample())
        alive = p.time_s < dies - 1e-9
        if not alive and cam is None:
            cam = p.modulator.cam_rad
        caliper[p.time_s] = p.truth().caliper_pressure_pa
        p.advance(out.command if alive else None)
    at_death = p.modulator.cam_rad if cam is None else cam  # (a stop over before it died)
    return EcuDeath(p, run_stop(base, ecu.make("none")), dies, at_death, caliper)
