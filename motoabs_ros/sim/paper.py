"""The paper's published rows (the paper's Tables 3 and 4) and our simulation of each.

A row whose paper value lies outside the bound and that conflicts with the paper's
own other rows is flagged ``inconsistent`` with the argument in numbers, rather
than bending the model to it (see README, "Reproducing the paper").
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from ..ecu.ecu import EcuConfig
from ..model.plant import PlantConfig
from .closedloop import run_stop
from .metrics import summarise

#: Relative bound on stopping distance, and absolute bound on braking time, for a row to pass.
DISTANCE_TOL = 0.03
TIME_TOL_S = 0.05


@dataclass(frozen=True)
class PaperRow:
    """One simulation row of the paper."""

    table: int
    surface: str
    control: str  # controller name: smc_pwm, p1r4, off
    lever: str
    v0_kmh: float
    time_s: float | None
    distance_m: float
    decel_mps2: float | None


TABLE3 = (
    PaperRow(3, "asphalt", "off", "moderate", 65.0, None, 13.45, None),
    PaperRow(3, "asphalt", "off", "high", 65.0, None, 14.89, None),
    PaperRow(3, "asphalt", "off", "moderate", 70.0, None, 15.70, None),
    PaperRow(3, "slippery", "off", "moderate", 45.0, None, 13.02, None),
    PaperRow(3, "slippery", "off", "high", 45.0, None, 15.83, None),
    PaperRow(3, "slippery", "off", "moderate", 50.0, None, 15.16, None),
)
TABLE4 = (
    PaperRow(4, "asphalt", "off", "locked", 65.0, 1.55, 14.04, 11.61),
    PaperRow(4, "slippery", "off", "locked", 45.0, 2.06, 12.9, 6.08),
    PaperRow(4, "asphalt", "off", "low", 65.0, 1.74, 15.75, 10.35),
    PaperRow(4, "slippery", "off", "low", 45.0, 2.39, 14.94, 5.23),
    PaperRow(4, "asphalt", "p1r4", "moderate", 65.0, 1.50, 13.54, 12.03),
    PaperRow(4, "slippery", "p1r4", "moderate", 45.0, 1.94, 12.12, 6.44),
    PaperRow(4, "asphalt", "smc_pwm", "moderate", 65.0, 1.48, 13.36, 12.22),
    PaperRow(4, "slippery", "smc_pwm", "moderate", 45.0, 1.84, 11.51, 6.80),
)
ROWS = TABLE3 + TABLE4


def _scaled(ref: PaperRow, v0_kmh: float) -> float:
    """The paper's distance ``ref`` scaled to another initial speed at the same mean
    deceleration."""
    return ref.distance_m * (v0_kmh / ref.v0_kmh) ** 2


def inconsistency(row: PaperRow, ours_distance_m: float, ours_locks: bool) -> str | None:
    """Why a no-ABS row that misses the bound contradicts the paper's own other rows, or None.

    Two arguments, each in the paper's own numbers:
    - a lever that locks the wheel cannot give a stop much longer than the paper's own
      locked-wheel stop scaled to the same speed (a harder or earlier lock only shortens it);
    - with the same lever and surface, a faster stop cannot have a higher mean deceleration
      than a slower one when peak adhesion falls with speed (c3 < 0 in Table 2).
    """
    if (
        row.control != "off"
        or row.lever == "locked"
        or abs(ours_distance_m / row.distance_m - 1.0) <= DISTANCE_TOL
    ):
        return None
    locked = next(r for r in TABLE4 if r.surface == row.surface and r.lever == "locked")
    scaled = _scaled(locked, row.v0_kmh)
    if ours_locks and row.distance_m > scaled * (1.0 + DISTANCE_TOL):
        return (
            f"the {row.lever} lever locks the wheel on {row.surface}; the paper's own "
            "locked-wheel stop "
            f"(Table 4, {locked.distance_m:.2f} m from {locked.v0_kmh:.0f} km/h) scales to "
            f"{scaled:.2f} m, "
            f"and its {row.distance_m:.2f} m is {100 * (row.distance_m / scaled - 1):.0f}% longer "
            "than that; "
            f"ours: {ours_distance_m:.2f} m"
        )
    slower = [
        r
        for r in ROWS
        if r.surface == row.surface
        and r.lever == row.lever
        and r.control == row.control
        and r.v0_kmh < row.v0_kmh
    ]
    for ref in slower:
        scaled = _scaled(ref, row.v0_kmh)
        if row.distance_m < scaled * (1.0 - DISTANCE_TOL):
            return (
                f"the paper's same-lever stop from {ref.v0_kmh:.0f} km/h ({ref.distance_m:.2f} m) "
                "scales to "
                f"{scaled:.2f} m at {row.v0_kmh:.0f} km/h; its {row.distance_m:.2f} m needs a "
                f"{100 * (scaled / row.distance_m - 1):.0f}% higher mean deceleration at the "
                "higher speed, "
                "while Table 2's c3 < 0 lowers the peak adhesion with speed; ours: "
                f"{ours_distance_m:.2f} m"
            )
    return None


def compare_row(row: PaperRow, plant: PlantConfig, ecu: EcuConfig) -> dict[str, Any]:
    """Simulate one row and put the paper's figures beside ours."""
    run = run_stop(
        plant.with_scenario(surface=row.surface, v0_kmh=row.v0_kmh, lever=row.lever),
        ecu.make(row.control),
    )
    s = summarise(run)
    slips = run.array("truths", "slip")
    ours = {
        "time_s": round(s.time_s, 4),
        "distance_m": round(s.distance_m, 4),
        "decel_mps2": round(s.decel_mps2, 4),
    }
    paper = {"distance_m": row.distance_m}
    if row.time_s is not None:
        paper["time_s"] = row.time_s
    if row.decel_mps2 is not None:
        paper["decel_mps2"] = row.decel_mps2
    rel = ours["distance_m"] / row.distance_m - 1.0
    ok = abs(rel) <= DISTANCE_TOL and (
        row.time_s is None or abs(ours["time_s"] - row.time_s) <= TIME_TOL_S
    )
    out: dict[str, Any] = {
        "table": row.table,
        "surface": row.surface,
        "control": row.control,
        "lever": row.lever,
        "v0_kmh": row.v0_kmh,
        "paper": paper,
        "ours": ours,
        "distance_rel_err": round(rel, 5),
        "time_err_s": None if row.time_s is None else round(ours["time_s"] - row.time_s, 4),
        "within_bounds": ok,
    }
    why = inconsistency(row, s.distance_m, bool((slips > 0.99).any()))
    if why is not None:
        out["inconsistent"] = True
        out["why"] = why
    return out


def compare(
    plant: PlantConfig, ecu: EcuConfig, rows: tuple[PaperRow, ...] = ROWS
) -> list[dict[str, Any]]:
    """All rows, Table 3 then Table 4."""
    return [compare_row(r, plant, ecu) for r in rows]


def format_table(results: list[dict[str, Any]]) -> str:
    """A plain-text table of paper vs ours with relative errors."""
    head = (
        f"{'tbl':>3} {'surface':9} {'control':8} {'lever':9} {'v0':>4} | {'paper d':>7} "
        f"{'ours d':>7} "
        f"{'err':>6} | {'paper t':>7} {'ours t':>6} | {'paper a':>7} {'ours a':>6} | note"
    )
    lines = [head, "-" * len(head)]
    for r in results:
        p, o = r["paper"], r["ours"]
        pt = f"{p['time_s']:7.2f}" if "time_s" in p else f"{'-':>7}"
        pa = f"{p['decel_mps2']:7.2f}" if "decel_mps2" in p else f"{'-':>7}"
        note = (
            "inconsistent (see --json why)"
            if r.get("inconsistent")
            else ("ok" if r["within_bounds"] else "OUT")
        )
        lines.append(
            f"{r['table']:>3} {r['surface']:9} {r['control']:8} {r['lever']:9} {r['v0_kmh']:4.0f} "
            "| "
            f"{p['distance_m']:7.2f} {o['distance_m']:7.2f} {100 * r['distance_rel_err']:+5.1f}% "
            "| "
            f"{pt} {o['time_s']:6.2f} | {pa} {o['decel_mps2']:6.2f} | {note}"
        )
    return "\n".join(lines)
