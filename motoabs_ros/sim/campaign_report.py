"""What a campaign leaves behind: the table of stops (CSV), the summary by group (JSON) and the
figures (a histogram of stopping distance per road, heatmaps over a two-variable grid).

CSV rather than Parquet: it needs no further library, diffs as text, and
``pandas.read_csv(path)`` opens it with the right types (empty cells are NaN). Floats are
written with ``repr``, so a table read back is the table that was run, to the last bit.
"""

from __future__ import annotations

import csv
import itertools
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from .campaign import Campaign, columns

#: The figures the summary gives count, mean, sd and percentiles of, per group.
FIGURES = (
    "distance_m",
    "time_s",
    "decel_mps2",
    "slip_in_band_share",
    "lock_share",
    "lock_longest_s",
    "rear_lifted_s",
    "pitch_max_deg",
)
PERCENTILES = (5, 50, 95)


def _cell(value: Any) -> str:
    if value is None:
        return ""
    if isinstance(value, float):
        return repr(value)
    return str(value)


def write_table(rows: Sequence[Mapping[str, Any]], path: Path) -> Path:
    """One row per stop, the scenario's columns first (:func:`campaign.columns`)."""
    cols = columns(rows)
    with path.open("w", newline="", encoding="utf-8") as fh:
        out = csv.writer(fh)
        out.writerow(cols)
        for r in rows:
            out.writerow([_cell(r.get(c)) for c in cols])
    return path


def read_table(path: Path) -> list[dict[str, str]]:
    """The table as written (strings), for comparing two runs cell by cell."""
    with path.open(newline="", encoding="utf-8") as fh:
        return list(csv.DictReader(fh))


def _stats(values: list[float]) -> dict[str, float | int | None]:
    """count, mean, sd (n - 1), min, percentiles and max of the finite values."""
    x = np.array([v for v in values if v is not None and math.isfinite(v)], dtype=float)
    if not x.size:
        return {"count": 0, "mean": None, "sd": None, "min": None, "max": None}
    out: dict[str, float | int | None] = {
        "count": int(x.size),
        "mean": float(x.mean()),
        "sd": float(x.std(ddof=1)) if x.size > 1 else 0.0,
        "min": float(x.min()),
    }
    for p in PERCENTILES:
        out[f"p{p}"] = float(np.percentile(x, p))
    out["max"] = float(x.max())
    return out


def width_edges(values: Sequence[float], width_m: float) -> list[float]:
    """Histogram edges ``width_m`` apart on multiples of it, spanning the finite ``values``."""
    x = [v for v in values if v is not None and math.isfinite(v)]
    if not x:
        return []
    lo, hi = math.floor(min(x) / width_m), math.floor(max(x) / width_m) + 1
    return [round(k * width_m, 9) for k in range(lo, hi + 1)]


def histogram(values: Sequence[float], width_m: float) -> dict[str, Any]:
    """Counts of the finite ``values`` in bins ``width_m`` wide (a value on an edge counts in
    the bin above it)."""
    x = [v for v in values if v is not None and math.isfinite(v)]
    edges = width_edges(x, width_m)
    counts = [0] * max(len(edges) - 1, 0)
    if x:
        first = math.floor(min(x) / width_m)
        for v in x:
            counts[math.floor(v / width_m) - first] += 1
    return {"bin_width_m": width_m, "edges_m": edges, "counts": counts}


def summary(campaign: Campaign, rows: Sequence[Mapping[str, Any]]) -> dict[str, Any]:
    """The campaign's summary: counts, outcomes, and the statistics of each figure per group."""
    groups: dict[tuple[Any, ...], list[Mapping[str, Any]]] = {}
    for r in rows:
        groups.setdefault(tuple(r[g] for g in campaign.group_by), []).append(r)
    out_groups = []
    for key, members in groups.items():
        outcomes: dict[str, int] = {}
        for r in members:
            outcomes[r["outcome"]] = outcomes.get(r["outcome"], 0) + 1
        out_groups.append(
            {
                "group": dict(zip(campaign.group_by, key, strict=True)),
                "stops": len(members),
                "outcomes": outcomes,
                "lamp_lit": sum(r["lamp_on_s"] is not None for r in members),
                "figures": {f: _stats([r[f] for r in members]) for f in FIGURES},
            }
        )
        if campaign.bin_width_m is not None:
            out_groups[-1]["distance_histogram"] = histogram(
                [r["distance_m"] for r in members], campaign.bin_width_m
            )
    failed = [r for r in rows if r["error"]]
    return {
        "campaign": campaign.name,
        "description": campaign.description,
        "source": campaign.source,
        "stops": len(rows),
        "failed": len(failed),
        "errors": sorted({r["error"] for r in failed})[:10],
        "tipped_over": sum(r["outcome"] == "tipped over" for r in rows),
        "varied": list(campaign.varied),
        "group_by": list(campaign.group_by),
        "groups": out_groups,
    }


def summary_lines(s: Mapping[str, Any]) -> list[str]:
    """The summary as a table for the terminal: one line per group."""
    keys = s["group_by"]
    head = " ".join(f"{k:>12}" for k in keys)
    lines = [
        f"{head} | stops failed tipped | distance m: mean     sd     p5    p50    p95 | "
        "slip band %",
    ]
    for g in s["groups"]:
        d, band = g["figures"]["distance_m"], g["figures"]["slip_in_band_share"]
        name = " ".join(f"{str(g['group'][k])[:12]:>12}" for k in keys)

        def num(x: float | None, scale: float = 1.0, width: int = 6) -> str:
            return f"{x * scale:{width}.2f}" if x is not None else " " * (width - 1) + "-"

        lines.append(
            f"{name} | {g['stops']:5d} {g['outcomes'].get('failed', 0):6d} "
            f"{g['outcomes'].get('tipped over', 0):6d} |            {num(d['mean'], width=6)} "
            f"{num(d['sd'])} {num(d.get('p5'))} {num(d.get('p50'))} {num(d.get('p95'))} | "
            f"{num(band['mean'], 100.0, 8)}"
        )
    for g in s["groups"]:
        h = g.get("distance_histogram")
        if not h or not h["counts"]:
            continue
        name = ", ".join(str(g["group"][k]) for k in keys)
        d = g["figures"]["distance_m"]
        lines.append(
            f"{name}: stopping distance in {h['bin_width_m']:g} m bins (sd {d['sd']:.2f} m, "
            f"range {d['min']:.2f}-{d['max']:.2f} m)"
        )
        edges = h["edges_m"]
        for lo, hi, n in zip(edges, edges[1:], h["counts"], strict=False):
            lines.append(f"  {lo:7.2f}-{hi:<7.2f} {n:4d} {'#' * n}")
    return lines


def plot_histograms(
    rows: Sequence[Mapping[str, Any]],
    bins: int | tuple[float, ...],
    path: Path,
    title: str,
    width_m: float | None = None,
) -> Path:
    """Stopping distance per road (one panel each), one histogram per controller; with
    ``width_m``, in bins that wide on each panel's own span (as the summary counts them)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    roads = list(dict.fromkeys(r["road"] for r in rows))
    fig, axes = plt.subplots(len(roads), 1, figsize=(7, 2.6 * len(roads)), squeeze=False)
    for ax, road in zip(axes[:, 0], roads, strict=True):
        here = [r for r in rows if r["road"] == road]
        if width_m is not None:
            bins = tuple(width_edges([r["distance_m"] for r in here], width_m)) or bins
        for ctrl in dict.fromkeys(r["controller"] for r in here):
            d = [r["distance_m"] for r in here if r["controller"] == ctrl and r["distance_m"]]
            if d:
                ax.hist(
                    d,
                    bins=bins if isinstance(bins, int) else list(bins),
                    histtype="step",
                    linewidth=1.5,
                    label=f"{ctrl} (n={len(d)})",
                )
        ax.set_title(f"{road}", fontsize=9)
        ax.set_xlabel("stopping distance, m")
        ax.set_ylabel("stops")
        ax.legend(fontsize=8)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def heatmap_axes(campaign: Campaign) -> tuple[str, str] | None:
    """The first two numeric grid keys with more than one value, or None."""
    numeric = [k for k, v in campaign.grid if len(v) > 1 and all(isinstance(x, float) for x in v)]
    return (numeric[0], numeric[1]) if len(numeric) >= 2 else None


@dataclass
class HeatmapPanel:
    """One panel of a heatmap: the values of the other varied keys, and per cell (row: y value,
    column: x value) the figure's mean over the cell's stops (NaN: none has it) and whether a
    stop of the cell tipped over."""

    panel: tuple[Any, ...]
    grid: np.ndarray
    tipped: np.ndarray


def heatmap_panels(
    campaign: Campaign, rows: Sequence[Mapping[str, Any]], figure: str, axes_keys: tuple[str, str]
) -> tuple[list[str], list[HeatmapPanel]]:
    """What :func:`plot_heatmaps` draws: the keys that tell the panels apart (``road`` first when
    the campaign has several cases) and the panels, in the rows' order."""
    xk, yk = axes_keys
    xs, ys = dict(campaign.grid)[xk], dict(campaign.grid)[yk]
    others = [k for k, v in campaign.grid if k not in axes_keys and len(v) > 1]
    if len(campaign.cases) > 1:
        others = ["road", *[k for k in others if k != "road"]]
    cells: dict[tuple[Any, ...], list[Mapping[str, Any]]] = {}  # (panel, x, y) -> its stops
    for r in rows:
        cells.setdefault((tuple(r[k] for k in others), r[xk], r[yk]), []).append(r)
    out = []
    for panel in dict.fromkeys(tuple(r[k] for k in others) for r in rows):
        grid = np.full((len(ys), len(xs)), np.nan)
        tipped = np.zeros_like(grid, dtype=bool)
        for i, y in enumerate(ys):
            for j, x in enumerate(xs):
                cell = cells.get((panel, x, y), [])
                vals = [r[figure] for r in cell if r[figure] is not None]
                grid[i, j] = float(np.mean(vals)) if vals else np.nan
                tipped[i, j] = any(r["outcome"] == "tipped over" for r in cell)
        out.append(HeatmapPanel(panel, grid, tipped))
    return others, out


def plot_heatmaps(
    campaign: Campaign, rows: Sequence[Mapping[str, Any]], figure: str, path: Path
) -> Path | None:
    """``figure`` (mean over repeats) over the first two numeric grid keys, one panel per value
    of the other grid keys (:func:`heatmap_panels`); a cell whose stops tipped over is hatched
    grey."""
    axes_keys = heatmap_axes(campaign)
    if axes_keys is None:
        return None
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Rectangle

    xk, yk = axes_keys
    xs, ys = dict(campaign.grid)[xk], dict(campaign.grid)[yk]
    _, panels = heatmap_panels(campaign, rows, figure, axes_keys)
    ncol = min(3, len(panels))
    nrow = math.ceil(len(panels) / ncol)
    fig, axes = plt.subplots(
        nrow, ncol, figsize=(4.2 * ncol, 3.4 * nrow), squeeze=False, layout="constrained"
    )
    values = [r[figure] for r in rows if r[figure] is not None]
    vmin, vmax = (min(values), max(values)) if values else (0.0, 1.0)
    image = None
    for ax, hp in itertools.zip_longest(axes.flat, panels):
        if hp is None:
            ax.set_visible(False)
            continue
        panel, grid, tipped = hp.panel, hp.grid, hp.tipped
        image = ax.imshow(
            grid,
            origin="lower",
            aspect="auto",
            vmin=vmin,
            vmax=vmax,
            cmap="viridis",
            extent=(-0.5, len(xs) - 0.5, -0.5, len(ys) - 0.5),
        )
        for i, j in zip(*np.nonzero(tipped), strict=True):
            ax.add_patch(
                Rectangle(
                    (j - 0.5, i - 0.5), 1, 1, fill=False, hatch="xx", edgecolor="0.6", linewidth=0
                )
            )
        ax.set_xticks(range(len(xs)), [f"{x:g}" for x in xs], fontsize=7)
        ax.set_yticks(range(len(ys)), [f"{y:g}" for y in ys], fontsize=7)
        ax.set_xlabel(xk)
        ax.set_ylabel(yk)
        ax.set_title(", ".join(str(p) for p in panel) or campaign.name, fontsize=9)
    if image is not None:
        fig.colorbar(image, ax=axes.ravel().tolist(), label=figure)
    fig.suptitle(f"{campaign.name}: {figure} (hatched: tipped over in a stop)", fontsize=10)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
