"""How good an identified tyre is: the covered region, the curve against the plant's own, and
the paper's Table 4 stops on both (scoring only: nothing here makes points)."""

from __future__ import annotations

import dataclasses
import statistics
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..ecu.ecu import EcuConfig
from ..model.plant import PlantConfig
from ..model.tyre import TyreParams, adhesion
from ..sim.paper import TABLE4, row_stops
from .config import CoverParams
from .points import Points

#: Grid points per cell edge where curves are compared.
CELL_GRID = 5


@dataclass(frozen=True)
class Region:
    """The covered cells: (slip_lo, slip_hi, speed_lo_mps, speed_hi_mps) each."""

    cells: tuple[tuple[float, float, float, float], ...]
    total_cells: int  # cells of the rectangle the points span

    def grid(self) -> tuple[np.ndarray, np.ndarray]:
        """(slip, speed) sample points covering every cell, for curve comparisons."""
        if not self.cells:
            return np.zeros(0), np.zeros(0)
        ss, vv = [], []
        for s0, s1, v0, v1 in self.cells:
            a, b = np.meshgrid(np.linspace(s0, s1, CELL_GRID), np.linspace(v0, v1, CELL_GRID))
            ss.append(a.ravel())
            vv.append(b.ravel())
        return np.concatenate(ss), np.concatenate(vv)

    def as_dict(self) -> dict[str, Any]:
        """How many cells hold points, of those in the span the points lie in (for the JSON)."""
        return {"covered_cells": len(self.cells), "cells_in_span": self.total_cells}


def covered(points: Points, cover: CoverParams, min_speed_mps: float) -> Region:
    """The cells of ``cover``'s grid (slip 0-1, speed from ``min_speed_mps``) that hold at least
    ``cover.min_points`` points."""
    if not len(points):
        return Region((), 0)
    s = np.clip(points.slip, 0.0, 1.0 - 1e-12)
    v = points.speed_mps
    dv = cover.speed_width_kmh / 3.6
    ds = cover.slip_width
    n_s = int(np.ceil(1.0 / ds - 1e-9))
    n_v = int(np.ceil(v.max() / dv))
    counts, _, _ = np.histogram2d(s, v, [np.arange(n_s + 1) * ds, np.arange(n_v + 1) * dv])
    cells = []
    span = 0
    lo_s, hi_s = int(s.min() / ds), int(s.max() / ds)
    lo_v = int(max(v.min(), min_speed_mps) / dv)
    for i in range(n_s):
        for j in range(n_v):
            if lo_s <= i <= hi_s and j >= lo_v:
                span += 1
            if counts[i, j] >= cover.min_points:
                cells.append(
                    (
                        i * ds,
                        min(1.0, (i + 1) * ds),
                        max(j * dv, min_speed_mps),
                        (j + 1) * dv,
                    )
                )
    return Region(tuple(cells), span)


def curve_difference(a: TyreParams, b: TyreParams, region: Region) -> dict[str, float]:
    """Max and rms of |mu_a - mu_b| over the region."""
    s, v = region.grid()
    if not s.size:
        return {"max_abs": float("nan"), "rms": float("nan")}
    d = np.asarray(adhesion(a, s, v)) - np.asarray(adhesion(b, s, v))
    i = int(np.argmax(np.abs(d)))
    return {
        "max_abs": float(np.abs(d).max()),
        "rms": float(np.sqrt(np.mean(d * d))),
        "worst_slip": float(s[i]),
        "worst_speed_mps": float(v[i]),
    }


#: The Table 4 rows the identified tyre is tried on.
STOP_CONTROLS = ("smc_pwm", "locked")


def table4_stops(
    plant: PlantConfig,
    ecu: EcuConfig,
    surface: str,
    tyre: TyreParams,
    seeds: int,
) -> list[dict[str, Any]]:
    """Table 4's SMC-PWM and locked-wheel stops of ``surface`` on the plant's tyre and on
    ``tyre``, as medians over ``seeds`` noise seeds (the ABS row; the locked row is one stop)."""
    trial = dataclasses.replace(plant, surfaces={**plant.surfaces, surface: tyre})
    rows = []
    for row in TABLE4:
        if row.surface != surface:
            continue
        kind = "locked" if row.lever == "locked" else row.control
        if kind not in STOP_CONTROLS:
            continue
        true_runs = row_stops(row, plant, ecu, seeds)
        ident_runs = row_stops(row, trial, ecu, seeds)
        true_d = statistics.median(r.distance_m for r in true_runs)
        ident_d = statistics.median(r.distance_m for r in ident_runs)
        rows.append(
            {
                "row": kind,
                "true_tyre_m": true_d,
                "identified_tyre_m": ident_d,
                "relative": ident_d / true_d - 1.0,
                # a tipped-over stop's distance is where it went over, not a stop
                "tipped_over": [
                    sum(r.outcome == "tipped over" for r in runs)
                    for runs in (true_runs, ident_runs)
                ],
            }
        )
    return rows
