"""Figures of an identification (the paper's Figs. 10-11): the measured points coloured by
speed band with the identified curves every 10 km/h, and the identified curve against the
plant's own. Only reads points and tyre parameters, and draws."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..model.tyre import TyreParams, adhesion
from ..sim.plots import _pyplot
from .points import Points

BAND_KMH = 10.0


def plot_identified(
    points: Points, tyre: TyreParams, truth: TyreParams | None, name: str, folder: Path
) -> list[Path]:
    """``identify_NAME_points.png`` and, with ``truth``, ``identify_NAME_vs_true.png``."""
    plt = _pyplot()
    slip = np.linspace(0.0, 1.0, 201)
    v_kmh = points.speed_mps * 3.6
    top = max(BAND_KMH, float(np.ceil(v_kmh.max() / BAND_KMH)) * BAND_KMH) if len(points) else 0
    bands = np.arange(0.0, top, BAND_KMH)
    cmap = plt.get_cmap("viridis")
    colour = {b: cmap(i / max(1, len(bands) - 1)) for i, b in enumerate(bands)}
    fig, ax = plt.subplots(figsize=(7.5, 5.0))
    for b in bands:
        inside = (v_kmh >= b) & (v_kmh < b + BAND_KMH)
        if inside.any():
            ax.scatter(points.slip[inside], points.mu[inside], s=5, color=colour[b], alpha=0.5)
        mid = (b + BAND_KMH / 2.0) / 3.6
        ax.plot(slip, adhesion(tyre, slip, mid), color=colour[b], label=f"{b:.0f}-{b + 10:.0f}")
    ax.set_title(f"{name}: {len(points)} points from the braking tests, identified curves")
    ax.set_xlabel("slip ratio S")
    ax.set_ylabel("adhesion coefficient mu_x")
    ax.set_xlim(-0.02, 1.02)
    ax.grid(True, alpha=0.3)
    ax.legend(title="km/h", fontsize=7, ncol=2)
    fig.tight_layout()
    folder.mkdir(parents=True, exist_ok=True)
    out = [folder / f"identify_{name}_points.png"]
    fig.savefig(out[0], dpi=110)
    plt.close(fig)
    if truth is None:
        return out
    fig, ax = plt.subplots(figsize=(7.5, 5.0))
    for b in bands[:: max(1, len(bands) // 4)]:
        mid = (b + BAND_KMH / 2.0) / 3.6
        ax.plot(slip, adhesion(truth, slip, mid), color=colour[b], lw=2.5, alpha=0.35)
        ax.plot(
            slip, adhesion(tyre, slip, mid), color=colour[b], ls="--", label=f"{mid * 3.6:.0f}"
        )
    ax.set_title(f"{name}: identified (dashed) against the plant's tyre (wide)")
    ax.set_xlabel("slip ratio S")
    ax.set_ylabel("adhesion coefficient mu_x")
    ax.grid(True, alpha=0.3)
    ax.legend(title="km/h", fontsize=7)
    fig.tight_layout()
    out.append(folder / f"identify_{name}_vs_true.png")
    fig.savefig(out[1], dpi=110)
    plt.close(fig)
    return out
