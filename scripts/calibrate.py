"""Fit the values the paper leaves out to its Tables 3 and 4 (a developer tool).

Three stages, as the paper's own procedure suggests (a tyre per surface, a rider input per test):

0. ``tyre``: the tyre of a surface whose ABS rows lie beyond the tip-over limit (asphalt), with
   the rider inputs of its locked-wheel row and its SMC-PWM row, to the locked-wheel row's
   figures and the SMC-PWM row's bounds (slip band, first cycle, pitch, step): the ABS rows'
   distances are shaped by the guard that keeps the rear down, not by the tyre, but the slip
   they brake at is the tyre's.
1. ``shared``: the tyre of each other surface (mu_max, mu_s, Sm, cs), the cam speed and the ECU
   gains (SMC-PWM lambda and boundary, P1R4 k1 and duties, the wheel-acceleration filter), together
   with the rider inputs of the rows that decide them (the locked-wheel rows and the ABS rows),
   by random-perturbation search. ABS rows score as the median over ``--seeds`` noise seeds.
2. ``riders``: each remaining row's rider input alone (the tyre and the ECU now fixed), by a
   bounded Nelder-Mead search from a few starts (scipy).

Scores: each row's distance error / 1 % and time error / 0.03 s, squared, plus a steep hinge
past 85 % of the bound; a row whose paper figures lie beyond the tip-over limit
(``sim/paper.py``) counts plain squares at one fifth (it cannot be met, and must not pull the
others); a stop that tips over, 1000, and a tyre whose locked-wheel adhesion exceeds La / HG
at some speed a steep penalty (the cliff of a tip-over gives the search no slope). ABS rows: the
same squeeze without ABS locks the wheel (slip above 0.9; else the law would idle). SMC-PWM rows:
slip in 0.08-0.30 for at least 87 % of the ABS phase, no slip above 0.88 and no caliper below
0.3 MPa in the first cycle. P1R4 rows: at least three release/apply cycles. Every row: the
median moving by under 0.3 % when the integration step is halved (a threshold law can hang on
the tick it switches, a stoppie on the edge of a tip-over; the bound is 0.5 %), and the
bike pitches at most 3 degrees (a road test keeps the rear on the road, lifting it briefly at
most; a held stoppie sits on the edge of a tip-over, where halving the step tipped one over).
On each surface SMC-PWM < P1R4, and where the ABS rows lie within the tip-over limit P1R4 <
Table 4's locked-wheel stop (on asphalt the locked wheel brakes at the limit itself, which an
ABS whose guard keeps the rear down does not beat: README).

Bounds on a rider input (a human hand on this bike): ramp at least 30 ms; peak at most 12 MPa
(an 11 mm master cylinder, lever ratio 5, a 200 N squeeze gives 10.5 MPa); easing off only on
high-lever rows, at least 0.1 s after the wheel first locks or the rear first lifts (the rider
feels either), to a hold level below the peak; a locked-wheel row keeps its wheel locked from
the first lock to the stop (98 % of the samples).

    python scripts/calibrate.py --write        # both stages, then config/*.yaml updated
    python scripts/calibrate.py shared --iterations 600 --seed 1 [--start best.json]
    python scripts/calibrate.py riders [--write]
"""

from __future__ import annotations

import argparse
import json
import math
import random
import re
import statistics
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
from scipy.optimize import minimize

from motoabs_ros.config import load_param_file
from motoabs_ros.ecu.ecu import ECU_FILE_LAYOUT, ECU_NODE, ecu_config_from_params
from motoabs_ros.errors import ConfigError
from motoabs_ros.model.plant import PLANT_FILE_LAYOUT, PLANT_NODE, plant_config_from_params
from motoabs_ros.model.tyre import adhesion
from motoabs_ros.sim.closedloop import Run, run_stop
from motoabs_ros.sim.metrics import summarise
from motoabs_ros.sim.paper import (
    DISTANCE_TOL,
    ROWS,
    TIME_TOL_S,
    PaperRow,
    row_scenario,
    row_stops,
    sustained_limit_mps2,
)

ROOT = Path(__file__).resolve().parent.parent
PLANT_FILE, ECU_FILE = ROOT / "config" / "plant.yaml", ROOT / "config" / "ecu.yaml"

#: Shared parameters: name -> (low, high, lives in the plant file).
SHARED = {
    "tyre.asphalt.mu_max": (1.0, 1.5, True),
    "tyre.asphalt.mu_s": (0.6, 1.3, True),
    "tyre.asphalt.slip_peak": (0.08, 0.35, True),
    "tyre.asphalt.slip_stiffness": (5.0, 40.0, True),
    "tyre.slippery.mu_max": (0.7, 1.2, True),
    "tyre.slippery.mu_s": (0.4, 1.1, True),
    "tyre.slippery.slip_peak": (0.08, 0.35, True),
    "tyre.slippery.slip_stiffness": (5.0, 40.0, True),
    "modulator.cam_no_load_speed_radps": (8.0, 40.0, True),
    "smc_pwm.lambda_s": (0.0, 0.1, False),
    "smc_pwm.boundary": (0.05, 1.0, False),
    "p1r4.k1_mps2": (13.0, 60.0, False),
    "p1r4.release_duty": (0.1, 1.0, False),
    "p1r4.apply_duty": (0.1, 1.0, False),
    "ecu.accel_filter_s": (0.0, 0.05, False),
    "lift.hold_decel_mps2": (10.0, 11.8, False),
}
RAMP = (0.03, 0.6)
PEAK = (0.5e6, 1.2e7)
EASE_AFTER_LOCK_S = 0.1
BAND_SHARE = 0.87
FIRST_CYCLE_MAX_SLIP = 0.88
FIRST_CYCLE_MIN_PA = 3.0e5
MIN_CYCLES = 3
#: slip the same squeeze must reach without ABS for an ABS row (the wheel would lock)
LOCK_SLIP = 0.9
MAX_PITCH_DEG = 3.0
STEP_TOL = 0.005
STEEP = 30.0
TIPPED = 1000.0


def hinge(z: float) -> float:
    """Squared normalised error, steep past 85 % of the bound."""
    return z * z + STEEP * max(0.0, abs(z) - 0.85) ** 2


def easing(row: PaperRow) -> bool:
    """Rows whose rider may ease off: a high lever (the wheel locks or the rear lifts there). A
    locked-wheel row keeps its wheel locked: its rider only squeezes."""
    return row.lever == "high"


def reference(row: PaperRow) -> PaperRow | None:
    """The moderate-lever row a high or low lever is ordered against (Table 3, same surface and
    speed; for Table 4's low rows, Table 3's moderate row of that surface at that speed)."""
    if row.lever not in ("high", "low"):
        return None
    return next(
        (
            r
            for r in ROWS
            if r.table == 3
            and r.surface == row.surface
            and r.v0_kmh == row.v0_kmh
            and r.lever == "moderate"
        ),
        None,
    )


def rider_space(
    row: PaperRow, x: dict[str, float] | None = None
) -> dict[str, tuple[float, float]]:
    """The bounds of one row's rider input (flat names under lever.<programme>.): a high lever
    peaks no lower, a low lever no higher, than the moderate row it is named against."""
    k = f"lever.{row.programme}."
    peak = PEAK
    ref = reference(row)
    if ref is not None and x is not None:
        moderate = x[f"lever.{ref.programme}.plateau_pa"]
        peak = (moderate, PEAK[1]) if row.lever == "high" else (PEAK[0], moderate)
    space = {k + "plateau_pa": peak, k + "ramp_s": RAMP}
    if easing(row):
        space.update({k + "ease_at_s": (0.0, 1.5), k + "hold_pa": (0.0, PEAK[1])})
    return space


def first_cycle(run: Run) -> tuple[float, float]:
    """Highest slip and lowest caliper pressure of the first ABS cycle (the first 0.5 s after the
    caliper passed 1 MPa)."""
    t = run.array("truths", "stamp_s")
    slip = run.array("truths", "slip")
    pc = run.array("truths", "caliper_pressure_pa")
    up = np.nonzero(pc > 1e6)[0]
    if not up.size:
        return 0.0, 0.0
    window = (t >= t[up[0]]) & (t <= t[up[0]] + 0.5)
    return float(slip[window].max()), float(pc[window].min())


class Fit:
    """The paper's rows scored against one choice of parameters."""

    def __init__(self, seeds: int) -> None:
        self.plant_flat = load_param_file(PLANT_FILE, PLANT_NODE, PLANT_FILE_LAYOUT)
        self.ecu_flat = load_param_file(ECU_FILE, ECU_NODE, ECU_FILE_LAYOUT)
        self.seeds = seeds
        pc = plant_config_from_params(self.plant_flat)
        #: surfaces whose ABS rows lie within the tip-over limit (sim/paper.py): only there can an
        #: ABS stop beat the locked wheel, which on asphalt brakes at the limit itself
        self.reachable = {
            r.surface
            for r in ROWS
            if r.control != "off"
            and r.mean_decel_mps2() <= sustained_limit_mps2(pc.params.bike, r.v0_kmh)
        }

    def take(self, x: dict[str, float]) -> None:
        """Keep a stage's result as the base of the next stage."""
        for k, v in x.items():
            (self.ecu_flat if k in self.ecu_flat else self.plant_flat)[k] = v

    def flats(self, x: dict[str, float]) -> tuple[dict[str, Any], dict[str, Any]]:
        """The plant and ECU parameters with ``x`` in, each rider input made consistent: a row
        that does not ease off holds its peak, a hold level at most the peak, easing after it."""
        fp, fe = dict(self.plant_flat), dict(self.ecu_flat)
        for k, v in x.items():
            (fe if k.split(".")[0] in ("smc_pwm", "p1r4", "ecu", "lift") else fp)[k] = v
        for row in ROWS:
            k = f"lever.{row.programme}."
            if fp[k + "ease_at_s"] <= 0.0 or not easing(row):
                fp[k + "ease_at_s"], fp[k + "hold_pa"] = 0.0, fp[k + "plateau_pa"]
            fp[k + "hold_pa"] = min(fp[k + "hold_pa"], fp[k + "plateau_pa"])
            if fp[k + "ease_at_s"] > 0.0:
                fp[k + "ease_at_s"] = max(fp[k + "ease_at_s"], fp[k + "ramp_s"])
        return fp, fe

    def configs(self, x: dict[str, float]) -> tuple[Any, Any]:
        fp, fe = self.flats(x)
        return plant_config_from_params(fp), ecu_config_from_params(fe)

    def settled(self, x: dict[str, float]) -> dict[str, Any]:
        """``x`` as :meth:`flats` makes it (what is written into config/)."""
        fp, fe = self.flats(x)
        return {k: fe[k] if k in fe else fp[k] for k in x}

    def runs(self, pc: Any, ec: Any, row: PaperRow, step_factor: float = 1.0) -> list[Run]:
        if step_factor != 1.0:
            pc = pc.with_step(pc.params.integration.step_s * step_factor)
        return row_stops(row, pc, ec, self.seeds)

    def row_score(
        self, x: dict[str, float], row: PaperRow, verbose: bool = False, figures: bool = True
    ) -> tuple[float, float | None]:
        """(score, median distance) of one row; ``figures`` False scores its bounds only (slip
        band, first cycle, pitch, step...), not its distance and time."""
        pc, ec = self.configs(x)
        runs = self.runs(pc, ec, row)
        weight = (
            0.2
            if row.mean_decel_mps2() > sustained_limit_mps2(pc.params.bike, row.v0_kmh)
            else 1.0
        )
        if not figures:
            # scored on its bounds only (a surface's SMC-PWM row when its tyre is fitted to the
            # locked wheel): no pull from its distance and time
            weight = 0.0
        tipped = sum(r.outcome != "stopped" for r in runs)
        done = [r for r in runs if r.outcome == "stopped"]
        # a road test keeps the rear on the road, lifting it at most briefly: a held stoppie sits
        # on the edge of a tip-over (halving the step tipped one over) and is no braking test
        pitch = max(math.degrees(r.pitch_max_rad) for r in runs)
        lifted = STEEP * max(0.0, (pitch - MAX_PITCH_DEG) / 0.5) ** 2
        if not done:
            if verbose:
                print(f"{row.programme:32s} tipped over in every stop")
            return TIPPED * len(runs) + lifted, None
        d = statistics.median(r.distance_m for r in done)
        t = statistics.median(r.stop_time_s or 0.0 for r in done)
        # a row beyond the tip-over limit cannot be met: plain squares, a fifth of the weight
        score = hinge if weight == 1.0 else (lambda z: z * z)
        err = weight * score((d / row.distance_m - 1.0) / DISTANCE_TOL) + TIPPED * tipped
        if row.time_s is not None:
            err += weight * score((t - row.time_s) / TIME_TOL_S)
        err += lifted
        extra = f" pitch {pitch:.1f} deg"
        if row.control == "smc_pwm":
            band = statistics.median(summarise(r).slip_in_band_share for r in done)
            peak, low = zip(*(first_cycle(r) for r in done))
            err += STEEP * max(0.0, (BAND_SHARE - band) / 0.05) ** 2
            err += STEEP * max(0.0, (max(peak) - FIRST_CYCLE_MAX_SLIP) / 0.05) ** 2
            err += STEEP * max(0.0, (FIRST_CYCLE_MIN_PA - min(low)) / 1e5) ** 2
            extra += (
                f" band {band:.2f} first-cycle slip {max(peak):.2f} "
                f"caliper {min(low) / 1e6:.2f} MPa"
            )
        if row.control != "off":
            # an ABS row is a stop the ABS must act in: the same squeeze without it locks the
            # wheel (a squeeze that stays below the lock brakes as well with the law idle)
            bare = run_stop(pc.with_scenario(**row_scenario(row, 1)), ec.make("off"))
            slip_max = float(bare.array("truths", "slip").max())
            err += STEEP * max(0.0, (LOCK_SLIP - slip_max) / 0.05) ** 2
            extra += f" slip without ABS {slip_max:.2f}"
        if row.control == "p1r4":
            cycles = []
            for r in done:
                u = r.array("outputs", "command")[r.array("outputs", "abs_active").astype(bool)]
                cycles.append(int(np.sum((u[1:] < 0) & (u[:-1] > 0))))
            err += STEEP * max(0, MIN_CYCLES - min(cycles))
            extra += f" cycles {min(cycles)}"
        # no row may hang on the integration step (a threshold law's switching tick, a stoppie on
        # the edge of a tip-over): its median with the step halved within STEP_TOL
        fine = [r.distance_m for r in self.runs(pc, ec, row, 0.5) if r.outcome == "stopped"]
        moved = statistics.median(fine) / d - 1.0 if len(fine) == len(runs) else 1.0
        err += STEEP * max(0.0, (abs(moved) - 0.6 * STEP_TOL) / (0.1 * STEP_TOL)) ** 2
        extra += f" step-halved {100 * moved:+.2f} %"
        if row.lever == "locked":
            slip = done[0].array("truths", "slip")[:-1]
            locked = np.nonzero(slip > 0.9)[0]
            share = float(np.mean(slip[locked[0] :] > 0.9)) if locked.size else 0.0
            err += STEEP * max(0.0, (0.98 - share) / 0.01) ** 2
            extra += f" locked {100 * share:.0f} % after the first lock"
        if easing(row):
            ease = pc.levers[row.programme].ease_at_s
            if ease > 0.0:
                # the rider feels the front lock, or the rear rise
                slip = done[0].array("truths", "slip")
                locked = np.nonzero(slip > 0.9)[0]
                felt = [done[0].truths[locked[0]].stamp_s] if locked.size else []
                felt += [e.stamp_s for e in done[0].events if e.name == "rear_lift_off"][:1]
                first = min(felt) if felt else None
                if first is None or ease < first + EASE_AFTER_LOCK_S:
                    late = ease - (first if first is not None else 10.0) - EASE_AFTER_LOCK_S
                    err += STEEP * (1.0 + (late / 0.05) ** 2)
                extra += f" eases at {ease:.2f} s (lock or lift at {first})"
        if verbose:
            print(
                f"{row.programme:32s} d {d:6.3f} vs {row.distance_m:6.2f}  t {t:5.3f} vs "
                f"{row.time_s}  tipped {tipped}/{len(runs)}{extra}"
            )
        return err, d

    def tip_margin(self, x: dict[str, float]) -> float:
        """Penalty for a tyre whose locked-wheel adhesion would pitch the bike over (mu at full
        slip above La / HG at some speed): a cheap guide toward the stops that end at
        rest, which the tipped-over score (a cliff) does not give."""
        pc, _ = self.configs(x)
        b = pc.params.bike
        limit = b.cg_to_front_m / b.cg_height_m
        worst = max(
            float(np.max(adhesion(tyre, 1.0, np.linspace(0.0, 25.0, 51))))
            for tyre in pc.surfaces.values()
        )
        return STEEP * max(0.0, (worst - limit) / 0.01) ** 2

    def shared_score(
        self, x: dict[str, float], rows: list[PaperRow], verbose: bool = False
    ) -> float:
        try:
            total, dist = self.tip_margin(x), {}
            for row in rows:
                e, d = self.row_score(x, row, verbose)
                total += e
                dist[(row.surface, row.control, row.lever, row.v0_kmh)] = d
            for surface in ("asphalt", "slippery"):
                v0 = 65.0 if surface == "asphalt" else 45.0
                smc = dist.get((surface, "smc_pwm", "moderate", v0))
                p1r4 = dist.get((surface, "p1r4", "moderate", v0))
                off = [
                    d
                    for (s, c, _, v), d in dist.items()
                    if s == surface and c == "off" and v == v0 and d is not None
                ]
                if smc is not None and p1r4 is not None:
                    total += STEEP * max(0.0, (smc - p1r4) / 0.05 + 1.0)
                    if off and surface in self.reachable:
                        total += STEEP * max(0.0, (p1r4 - min(off)) / 0.05 + 1.0)
            return total
        except ConfigError:
            return float("inf")


def current(fit: Fit, names: list[str]) -> dict[str, float]:
    flat = {**fit.plant_flat, **fit.ecu_flat}
    return {k: float(flat[k]) for k in names}


def search(
    score: Callable[[dict[str, float]], float],
    x: dict[str, float],
    space: dict[str, tuple[float, float]],
    iterations: int,
    seed: int,
    step: float,
    out: Path | None = None,
) -> dict[str, float]:
    """Random-perturbation search: move 1-3 parameters, keep the move if the score falls (the
    best so far is kept in ``out``)."""
    rng = random.Random(seed)
    x = {k: min(space[k][1], max(space[k][0], v)) for k, v in x.items()}
    best = score(x)
    print("start", round(best, 3), flush=True)
    keys = list(space)
    for i in range(iterations):
        y = dict(x)
        for k in rng.sample(keys, rng.randint(1, min(3, len(keys)))):
            lo, hi = space[k]
            y[k] = min(hi, max(lo, y[k] + rng.gauss(0.0, step) * (hi - lo)))
        e = score(y)
        if e < best:
            moved = sorted(k for k in y if y[k] != x[k])
            best, x = e, y
            print(i, round(best, 3), " ".join(moved), flush=True)
            if out is not None:
                out.write_text(json.dumps(x, indent=1))
    return x


def locked_row(surface: str) -> PaperRow:
    return next(r for r in ROWS if r.surface == surface and r.lever == "locked")


def fit_tyres(
    fit: Fit,
    iterations: int,
    seed: int,
    start: dict[str, float] | None = None,
    out: Path | None = None,
) -> dict[str, float]:
    """Stage 0: each surface outside ``fit.reachable``, its tyre to its locked-wheel row, with
    the rider inputs of that row and of the surface's SMC-PWM row, which is scored on its bounds
    only (slip band, first cycle, pitch, step): its figures lie beyond the tip-over limit, but
    the slip it brakes at under the lift guard is the tyre's (a tyre that gives the guard's
    deceleration at a slip below 0.08 leaves the band)."""
    x: dict[str, float] = {}
    for surface in sorted({r.surface for r in ROWS} - fit.reachable):
        row = locked_row(surface)
        smc = next(r for r in ROWS if r.surface == surface and r.control == "smc_pwm")
        space = {
            k: (lo, hi) for k, (lo, hi, _) in SHARED.items() if k.startswith(f"tyre.{surface}.")
        }
        space.update(rider_space(row))
        space.update(rider_space(smc))
        y = current(fit, list(space))
        y.update({k: v for k, v in (start or {}).items() if k in space})

        def score(z: dict[str, float], row: PaperRow = row, smc: PaperRow = smc) -> float:
            try:
                return (
                    fit.tip_margin(z)
                    + fit.row_score(z, row)[0]
                    + fit.row_score(z, smc, figures=False)[0]
                )
            except ConfigError:
                return float("inf")

        y = search(score, y, space, iterations, seed, 0.05, out)
        fit.row_score(y, row, verbose=True)
        fit.row_score(y, smc, verbose=True, figures=False)
        x.update(y)
    return x


def fit_shared(
    fit: Fit,
    iterations: int,
    seed: int,
    step: float,
    start: dict[str, float],
    out: Path | None = None,
) -> dict[str, float]:
    rows = [r for r in ROWS if r.control != "off" or r.lever == "locked"]
    fixed = tuple(f"tyre.{s}." for s in {r.surface for r in ROWS} - fit.reachable)
    space: dict[str, tuple[float, float]] = {
        k: (lo, hi) for k, (lo, hi, _) in SHARED.items() if not k.startswith(fixed)
    }
    for r in rows:
        if r.surface in fit.reachable or r.lever != "locked":
            space.update(rider_space(r))
    x = current(fit, list(space))
    x.update({k: v for k, v in start.items() if k in space})
    x = search(lambda y: fit.shared_score(y, rows), x, space, iterations, seed, step, out)
    fit.shared_score(x, rows, verbose=True)
    return x


def fit_riders(fit: Fit, x: dict[str, float], rows: list[PaperRow]) -> dict[str, float]:
    """Each row's rider input alone, bounded Nelder-Mead from a few starting peaks."""
    for row in sorted(rows, key=lambda r: reference(r) is not None):  # moderate rows first
        space = rider_space(row, x)
        names = list(space)
        bounds = [space[k] for k in names]
        scale = np.array([hi - lo for lo, hi in bounds])
        lo = np.array([b[0] for b in bounds])

        def score(
            z: np.ndarray,
            names: list[str] = names,
            row: PaperRow = row,
            lo: np.ndarray = lo,
            scale: np.ndarray = scale,
        ) -> float:
            y = dict(x)
            y.update(dict(zip(names, lo + np.clip(z, 0.0, 1.0) * scale)))
            try:
                return fit.row_score(y, row)[0]
            except ConfigError:
                return float("inf")

        best_z, best = None, float("inf")
        base = np.clip(
            np.array([(x.get(k, b[0]) - b[0]) / (b[1] - b[0]) for k, b in zip(names, bounds)]),
            0.0,
            1.0,
        )
        starts = [base] + [
            np.array([peak, *base[1:2], *extra])
            for peak in (0.05, 0.3, 0.6, 0.95)
            for extra in ([(0.3, 0.2), (0.6, 0.5)] if len(names) == 4 else [()])
        ]
        for z0 in starts:
            res = minimize(
                score,
                z0,
                method="Nelder-Mead",
                bounds=[(0.0, 1.0)] * len(names),
                options={"xatol": 1e-4, "fatol": 1e-4, "maxfev": 250},
            )
            if res.fun < best:
                best, best_z = float(res.fun), res.x
        assert best_z is not None
        x.update(dict(zip(names, (lo + best_z * scale).tolist())))
        fit.row_score(x, row, verbose=True)
    return x


def write(values: dict[str, float]) -> None:
    """Put fitted values into config/*.yaml in place (comments kept)."""
    written: set[str] = set()
    for path in (PLANT_FILE, ECU_FILE):
        lines = path.read_text().splitlines(keepends=True)
        stack: list[tuple[int, str]] = []
        for i, line in enumerate(lines):
            m = re.match(r"^(\s*)([A-Za-z0-9_]+):(\s*)([^#\n]*?)(\s*#.*)?$", line.rstrip("\n"))
            if not m:
                continue
            indent = len(m.group(1))
            while stack and stack[-1][0] >= indent:
                stack.pop()
            stack.append((indent, m.group(2)))
            keys = [k for _, k in stack]
            # the node's own line (``/**/plant_node:``) is no plain key: names start after
            # ros__parameters
            if "ros__parameters" not in keys:
                continue
            name = ".".join(keys[keys.index("ros__parameters") + 1 :])
            if name in values and m.group(4):
                v = values[name]
                text = repr(float(v)) if isinstance(v, float) else str(v)
                comment = f"  {m.group(5).strip()}" if m.group(5) else ""
                lines[i] = f"{m.group(1)}{m.group(2)}: {text}{comment}\n"
                written.add(name)
        path.write_text("".join(lines))
    missing = sorted(set(values) - written)
    if missing:
        raise SystemExit(f"calibrate: {len(missing)} values have no line in config/: {missing}")
    print(f"wrote {len(written)} values into {PLANT_FILE.name} and {ECU_FILE.name}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("stage", nargs="?", choices=("all", "tyre", "shared", "riders"), default="all")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--iterations", type=int, default=600)
    ap.add_argument("--seeds", type=int, default=5, help="noise seeds an ABS row is the median of")
    ap.add_argument("--step", type=float, default=0.08, help="perturbation, share of each range")
    ap.add_argument(
        "--start", help="JSON object of values to start the tyre and shared stages from"
    )
    ap.add_argument("--write", action="store_true", help="write the result into config/*.yaml")
    ap.add_argument("--out", type=Path, help="keep the best shared values so far in this file")
    ap.add_argument(
        "--rows",
        nargs="*",
        default=[],
        help="riders: only these programmes (default: every row without ABS but the locked ones)",
    )
    args = ap.parse_args()
    fit = Fit(args.seeds)
    x: dict[str, float] = {}
    given = json.loads(Path(args.start).read_text()) if args.start else {}
    if args.stage in ("all", "tyre"):
        x = fit.settled(fit_tyres(fit, args.iterations, args.seed, given))
        fit.take(x)
        if args.write:
            write(x)
    if args.stage in ("all", "shared"):
        start = {**x, **given}
        x = {**x, **fit_shared(fit, args.iterations, args.seed, args.step, start, args.out)}
        x = fit.settled(x)
        fit.take(x)
        if args.write:
            write(x)
    if args.stage in ("all", "riders"):
        rows = [
            r
            for r in ROWS
            if r.programme in args.rows
            or not args.rows
            and r.control == "off"
            and r.lever != "locked"
        ]
        names = [k for r in rows for k in rider_space(r)]
        refs = [f"lever.{ref.programme}.plateau_pa" for r in rows if (ref := reference(r))]
        x = {**current(fit, names + refs), **x}
        x = fit.settled(fit_riders(fit, x, rows))
        if args.write:
            write({k: v for k, v in x.items() if k in names})
    print(json.dumps(x))


if __name__ == "__main__":
    main()
