"""The paper's published rows (the paper's Tables 3 and 4) and our simulation of each.

A row whose paper deceleration lies beyond what the bike can sustain without going over its
front wheel (Table 1's geometry: the rear unloads at g La / HG) is marked ``beyond_tip_over``
from the paper's own numbers, and shown beside the same stop without the pitch model (README,
"Pitch and the rear lift"); it is still compared, never hidden. ABS rows are medians over noise
seeds: a threshold law switches on ticks that the encoder's quantisation decides.
"""

from __future__ import annotations

import math
import statistics
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from ..ecu.ecu import EcuConfig
from ..model.bike import GRAVITY_MPS2, BikeParams
from ..model.plant import PlantConfig
from .closedloop import Run, run_stop
from .metrics import summarise

#: Relative bound on stopping distance, and absolute bound on braking time, for a row to pass.
DISTANCE_TOL = 0.01
TIME_TOL_S = 0.03
#: Noise seeds an ABS row is the median of (``motoabs paper --seeds``).
DEFAULT_SEEDS = 20


@dataclass(frozen=True)
class PaperRow:
    """One simulation row of the paper, with the road test beside it where the paper gives one."""

    table: int
    surface: str
    control: str  # the row's law: smc_pwm, p1r4, or off (no ABS: the controller none)
    lever: str
    v0_kmh: float
    time_s: float | None
    distance_m: float
    decel_mps2: float | None
    #: the road test's (time_s, distance_m, decel_mps2); Table 3 gives the distance only
    experiment: tuple[float | None, float, float | None] | None = None

    @property
    def programme(self) -> str:
        """The key of this row's own rider input in ``lever.*`` (config/plant.yaml): the paper
        measured master pressure in every test, and no two tests were squeezed alike."""
        return f"t{self.table}_{self.surface}_{self.v0_kmh:.0f}_{self.control}_{self.lever}"

    def mean_decel_mps2(self) -> float:
        """The paper's mean deceleration: its column, or v0^2 / 2d where it gives none."""
        if self.decel_mps2 is not None:
            return self.decel_mps2
        v0 = self.v0_kmh / 3.6
        return v0 * v0 / (2.0 * self.distance_m)


TABLE3 = (
    PaperRow(3, "asphalt", "off", "moderate", 65.0, None, 13.45, None, (None, 13.44, None)),
    PaperRow(3, "asphalt", "off", "high", 65.0, None, 14.89, None, (None, 14.85, None)),
    PaperRow(3, "asphalt", "off", "moderate", 70.0, None, 15.70, None, (None, 15.78, None)),
    PaperRow(3, "slippery", "off", "moderate", 45.0, None, 13.02, None, (None, 13.13, None)),
    PaperRow(3, "slippery", "off", "high", 45.0, None, 15.83, None, (None, 15.63, None)),
    PaperRow(3, "slippery", "off", "moderate", 50.0, None, 15.16, None, (None, 15.29, None)),
)
TABLE4 = (
    PaperRow(4, "asphalt", "off", "locked", 65.0, 1.55, 14.04, 11.61),
    PaperRow(4, "slippery", "off", "locked", 45.0, 2.06, 12.9, 6.08),
    PaperRow(4, "asphalt", "off", "low", 65.0, 1.74, 15.75, 10.35, (1.74, 15.71, 10.37)),
    PaperRow(4, "slippery", "off", "low", 45.0, 2.39, 14.94, 5.23, (2.36, 14.75, 5.30)),
    PaperRow(4, "asphalt", "p1r4", "moderate", 65.0, 1.50, 13.54, 12.03, (1.49, 13.45, 12.12)),
    PaperRow(4, "slippery", "p1r4", "moderate", 45.0, 1.94, 12.12, 6.44, (1.95, 12.19, 6.41)),
    PaperRow(4, "asphalt", "smc_pwm", "moderate", 65.0, 1.48, 13.36, 12.22, (1.47, 13.27, 12.27)),
    PaperRow(4, "slippery", "smc_pwm", "moderate", 45.0, 1.84, 11.51, 6.80, (1.86, 11.63, 6.72)),
)
ROWS = TABLE3 + TABLE4


def sustained_limit_mps2(bike: BikeParams, v0_kmh: float) -> float:
    """The highest mean deceleration a stop from ``v0_kmh`` can have with the rear on the road.

    The rear unloads at g La / HG + k v^2 Hw / (M HG) (``BikeParams.unload_decel_mps2``); over a
    stop at steady deceleration the time-mean of v^2 is v0^2 / 3, so the mean limit is the one at
    v0 / sqrt(3). A stop whose mean exceeds it must spend time with the rear in the air, and a
    sustained lift only pitches further (the limit falls with pitch): it ends over the bars.
    """
    return bike.unload_decel_mps2(v0_kmh / 3.6 / math.sqrt(3.0))


def lift_limited_distance_m(plant: PlantConfig, row: PaperRow, dt_s: float = 1e-4) -> float:
    """The shortest stop any ABS could make from ``row``'s squeeze with the rear on the road.

    An ABS only takes pressure away from the lever's, and the rear must stay down: at each
    instant the deceleration is at most the lever's caliper pressure as brake force (the front
    wheel's own inertia and the hydraulics' lag left out, both of which only lower it) plus the
    wind and the rear's rolling resistance at the whole weight, and at most the lift limit
    (``BikeParams.unload_decel_mps2``, at the speed of the moment). The
    integral of that is a lower bound on every ABS stop from the squeeze that keeps the rear
    down (README, "Pitch and the rear lift")."""
    b = plant.params.bike
    lever, tyre = plant.levers[row.programme], plant.surfaces[row.surface]
    v, t, x = row.v0_kmh / 3.6, 0.0, 0.0
    while v > 0.0:
        wind = b.wind_coeff_n_per_m2s2 * v * v / b.mass_kg
        rolling = (tyre.c1 + tyre.c2 * v) * GRAVITY_MPS2
        brake = lever.pressure_pa(t) * b.brake_gain_nm_per_pa / (b.wheel_radius_m * b.mass_kg)
        a = max(min(brake + wind + rolling, b.unload_decel_mps2(v)), 1e-6)
        x += v * dt_s
        v -= a * dt_s
        t += dt_s
    return x


def without_pitch(plant: PlantConfig) -> PlantConfig:
    """The same plant with the body clamped (the front load at most the weight, no rotation)."""
    return plant.with_bike(pitch_dof=False)


def row_seeds(row: PaperRow, seeds: int) -> range:
    """The noise seeds of a row: 1..N for an ABS row (a threshold law switches on ticks the
    noise decides), seed 1 alone for a stop without ABS."""
    return range(1, (seeds if row.control != "off" else 1) + 1)


def row_scenario(row: PaperRow, seed: int) -> dict[str, Any]:
    """The plant's scenario of one stop of a row, every field set (a graph that brakes many stops
    keeps nothing from the one before)."""
    return {
        "surface": row.surface,
        "road": "",
        "mu_scale": 1.0,
        "v0_kmh": row.v0_kmh,
        "lever": row.programme,
        "seed": seed,
        "noise": True,
        "faults": "",
    }


#: How a row's stops are run: in-process (:func:`row_stops`) or read back from a graph.
Runner = Callable[[PaperRow, PlantConfig, EcuConfig, int], list[Run]]


def row_stops(row: PaperRow, plant: PlantConfig, ecu: EcuConfig, seeds: int) -> list[Run]:
    """The row's stops in-process, one per noise seed (:func:`row_seeds`)."""
    return [
        run_stop(plant.with_scenario(**row_scenario(row, seed)), ecu.make(row.control))
        for seed in row_seeds(row, seeds)
    ]


def stop_figures(runs: list[Run]) -> dict[str, Any]:
    """Median time, distance and deceleration of the stops that ended at rest, their spread,
    how many went over the front wheel instead (those have no stopping distance), the largest
    pitch and the median time with the rear in the air."""
    done = [r for r in runs if r.outcome == "stopped" and r.stop_time_s]
    out: dict[str, Any] = {
        "stops": len(runs),
        "tipped_over": sum(r.outcome == "tipped over" for r in runs),
        "pitch_max_deg": round(math.degrees(max(r.pitch_max_rad for r in runs)), 2),
        "rear_lifted_s": round(statistics.median(r.rear_lifted_s for r in runs), 4),
    }
    if done:
        dist = [r.distance_m for r in done]
        times = [r.stop_time_s or 0.0 for r in done]
        out.update(
            time_s=round(statistics.median(times), 4),
            distance_m=round(statistics.median(dist), 4),
            decel_mps2=round(statistics.median(r.v0_mps / t for r, t in zip(done, times)), 4),
            distance_spread_m=[round(min(dist), 4), round(max(dist), 4)],
            slip_in_band_share=round(
                statistics.median(summarise(r).slip_in_band_share for r in done), 4
            ),
        )
    return out


def compare_row(
    row: PaperRow,
    plant: PlantConfig,
    ecu: EcuConfig,
    seeds: int = DEFAULT_SEEDS,
    runner: Runner = row_stops,
) -> dict[str, Any]:
    """Simulate one row (``runner``; without pitch in-process) and put the paper's figures
    beside ours."""
    ours = stop_figures(runner(row, plant, ecu, seeds))
    clamped = stop_figures(row_stops(row, without_pitch(plant), ecu, seeds))
    paper: dict[str, Any] = {"distance_m": row.distance_m}
    if row.time_s is not None:
        paper["time_s"] = row.time_s
    if row.decel_mps2 is not None:
        paper["decel_mps2"] = row.decel_mps2
    limit = sustained_limit_mps2(plant.params.bike, row.v0_kmh)
    rel = ours["distance_m"] / row.distance_m - 1.0 if "distance_m" in ours else None
    ok = (
        rel is not None
        and ours["tipped_over"] == 0
        and abs(rel) <= DISTANCE_TOL
        and (row.time_s is None or abs(ours["time_s"] - row.time_s) <= TIME_TOL_S)
    )
    out: dict[str, Any] = {
        "table": row.table,
        "surface": row.surface,
        "control": row.control,
        "lever": row.lever,
        "v0_kmh": row.v0_kmh,
        "paper": paper,
        "experiment": None
        if row.experiment is None
        else dict(zip(("time_s", "distance_m", "decel_mps2"), row.experiment)),
        "ours": ours,
        "without_pitch": clamped,
        "distance_rel_err": None if rel is None else round(rel, 5),
        "time_err_s": None
        if row.time_s is None or "time_s" not in ours
        else round(ours["time_s"] - row.time_s, 4),
        "within_bounds": ok,
        "sustained_limit_mps2": round(limit, 3),
        "beyond_tip_over": row.mean_decel_mps2() > limit,
    }
    return out


def compare(
    plant: PlantConfig,
    ecu: EcuConfig,
    rows: tuple[PaperRow, ...] = ROWS,
    seeds: int = DEFAULT_SEEDS,
    runner: Runner = row_stops,
) -> list[dict[str, Any]]:
    """All rows, Table 3 then Table 4."""
    return [compare_row(r, plant, ecu, seeds, runner) for r in rows]


def _cell(x: float | None, fmt: str, width: int) -> str:
    return f"{'-':>{width}}" if x is None else f"{x:{width}{fmt}}"


def format_table(results: list[dict[str, Any]]) -> str:
    """A plain-text table of paper vs ours (median over seeds for ABS rows), the road test, and
    the same stop without pitch."""
    head = (
        f"{'tbl':>3} {'surface':8} {'control':7} {'lever':8} {'v0':>3} | {'exp d':>5} "
        f"{'paper d':>7} {'ours d':>7} {'err':>6} {'nopitch':>7} | {'exp t':>5} {'paper t':>7} "
        f"{'ours t':>6} | {'paper a':>7} {'ours a':>6} | note"
    )
    lines = [head, "-" * len(head)]
    for r in results:
        p, o, e, c = r["paper"], r["ours"], r["experiment"] or {}, r["without_pitch"]
        err = r["distance_rel_err"]
        notes = []
        if o["tipped_over"]:
            notes.append(f"tipped over {o['tipped_over']}/{o['stops']}")
        if r["beyond_tip_over"]:
            notes.append(f"paper beyond tip-over limit {r['sustained_limit_mps2']:.2f} m/s^2")
        notes.insert(0, "ok" if r["within_bounds"] else "OUT")
        lines.append(
            f"{r['table']:>3} {r['surface']:8} {r['control']:7} {r['lever']:8} "
            f"{r['v0_kmh']:3.0f} | {_cell(e.get('distance_m'), '.2f', 5)} "
            f"{p['distance_m']:7.2f} {_cell(o.get('distance_m'), '.2f', 7)} "
            f"{'     -' if err is None else f'{100 * err:+5.1f}%'} "
            f"{_cell(c.get('distance_m'), '.2f', 7)} | {_cell(e.get('time_s'), '.2f', 5)} "
            f"{_cell(p.get('time_s'), '.2f', 7)} {_cell(o.get('time_s'), '.2f', 6)} | "
            f"{_cell(p.get('decel_mps2'), '.2f', 7)} {_cell(o.get('decel_mps2'), '.2f', 6)} | "
            + "; ".join(notes)
        )
    return "\n".join(lines)
