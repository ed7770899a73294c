"""Figures: adhesion curves (the paper's Figs. 12-13) and one stop's time history (Fig. 15).

Plotting stays apart from model and simulation: these functions only read a
:class:`~motoabs_ros.sim.closedloop.Run` or tyre parameters and draw.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from ..model.tyre import TyreParams, adhesion
from .closedloop import Run


def _pyplot() -> Any:
    """matplotlib with a file-only backend (no display on these machines)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def plot_adhesion(
    surfaces: dict[str, TyreParams],
    path: str | Path,
    speeds_kmh: tuple[float, ...] = (5.0, 15.0, 25.0, 35.0, 45.0, 55.0, 65.0, 75.0, 85.0, 95.0),
) -> Path:
    """mu_x against slip at several speeds, one panel per surface."""
    plt = _pyplot()
    slip = np.linspace(0.0, 1.0, 201)
    fig, axes = plt.subplots(1, len(surfaces), figsize=(5.5 * len(surfaces), 4.2), sharey=True)
    axes = np.atleast_1d(axes)
    cmap = plt.get_cmap("viridis")
    for ax, (name, tyre) in zip(axes, surfaces.items()):
        for i, v in enumerate(speeds_kmh):
            ax.plot(
                slip,
                adhesion(tyre, slip, v / 3.6),
                color=cmap(i / max(1, len(speeds_kmh) - 1)),
                label=f"{v:.0f} km/h",
            )
        ax.set_title(f"{name}: magic formula, speed-dependent (eq. 7)")
        ax.set_xlabel("slip ratio S")
        ax.grid(True, alpha=0.3)
    axes[0].set_ylabel("adhesion coefficient mu_x")
    axes[-1].legend(fontsize=7, ncol=2)
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def marks(run: Run) -> list[tuple[float, str, str, str]]:
    """The vertical lines of :func:`plot_run`: (time from the stop's start in s, colour, line
    style, label) of each injected fault, the warning lamp, the fail-safe when it came later than
    the lamp, and a tip-over."""
    out = [(e.stamp_s, "tab:red", ":", e.name) for e in run.events if e.name.startswith("fault ")]
    if run.lamp_on_s is not None:
        out.append((run.lamp_on_s, "tab:orange", "--", "warning lamp"))
    if run.failsafe_s is not None and run.failsafe_s != run.lamp_on_s:
        out.append((run.failsafe_s, "tab:purple", "--", "ABS off (fail-safe)"))
    if run.tip_over_s is not None:
        out.append((run.tip_over_s, "black", "-", "tipped over"))
    return out


def plot_run(run: Run, path: str | Path, title: str = "") -> Path:
    """Vehicle and wheel speed, slip, pressures, motor command and pitch of one stop; injected
    faults, the warning lamp, the fail-safe and a tip-over as vertical lines."""
    plt = _pyplot()
    t = run.array("truths", "stamp_s")
    ts = run.array("samples", "stamp_s")
    fig, axes = plt.subplots(5, 1, figsize=(8, 10.5), sharex=True)
    r = run.wheel_radius_m
    axes[0].plot(t, run.array("truths", "speed_mps") * 3.6, label="vehicle (true)")
    axes[0].plot(
        ts, run.array("outputs", "speed_est_mps") * 3.6, "--", label="vehicle (ECU estimate)"
    )
    axes[0].plot(t, run.array("truths", "front_wheel_radps") * r * 3.6, label="front wheel")
    axes[0].set_ylabel("speed, km/h")
    axes[1].plot(t, run.array("truths", "slip"), label="slip (true)")
    axes[1].plot(ts, run.array("outputs", "slip_est"), "--", label="slip (ECU estimate)")
    axes[1].axhspan(0.08, 0.30, color="green", alpha=0.1, label="good band 0.08-0.30")
    axes[1].set_ylim(-0.05, 1.05)
    axes[1].set_ylabel("slip ratio")
    axes[2].plot(t, run.array("truths", "master_pressure_pa") / 1e6, label="master (lever)")
    axes[2].plot(t, run.array("truths", "caliper_pressure_pa") / 1e6, label="caliper (disc)")
    axes[2].set_ylabel("pressure, MPa")
    axes[3].step(ts, run.array("outputs", "command"), where="post", label="U0")
    axes[3].set_ylabel("motor command U0")
    axes[3].set_ylim(-1.1, 1.1)
    guard = run.array("outputs", "lift_guard")
    if guard.any():
        axes[3].fill_between(
            ts,
            -1.1,
            1.1,
            where=guard > 0.5,
            step="post",
            color="tab:orange",
            alpha=0.15,
            label="rear-lift guard acting",
        )
    axes[4].plot(t, np.degrees(run.array("truths", "pitch_rad")), label="pitch (nose down)")
    axes[4].set_ylabel("pitch, deg")
    axes[4].set_xlabel("time, s")
    t0 = t[0] if t.size else 0.0  # realtime runs are stamped from the plant's start
    lines = marks(run)
    for ax in axes:
        for at, colour, style, label in lines:
            ax.axvline(
                t0 + at,
                color=colour,
                linestyle=style,
                linewidth=1.0,
                label=label if ax is axes[0] else None,
            )
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7, loc="upper right")
    if title:
        axes[0].set_title(title)
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path
