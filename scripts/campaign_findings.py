"""The figures the README's "Campaigns" section quotes beside the campaign tables: what the
repeatability spread comes from, what locks the wheel on the robustness map (the modulator's
stroke), and the integration step across a grip step.

Runs the two campaigns in-process (a few seconds each on two cores) unless their tables are
given; with ``--figures DIR`` it also draws the README's two campaign figures from the runs
(``campaign_repeatability.png``, ``campaign_robustness_distance.png``).
Usage: python scripts/campaign_findings.py [--repeatability CSV] [--robustness CSV] [--figures DIR]
"""

from __future__ import annotations

import argparse
import csv
import tempfile
from pathlib import Path

import numpy as np

from motoabs_ros.config import config_dir
from motoabs_ros.ecu.ecu import load_ecu_config
from motoabs_ros.model.plant import load_plant_config
from motoabs_ros.sim.campaign import default_workers, execute, load_campaign
from motoabs_ros.sim.campaign_report import plot_heatmaps, plot_histograms, write_table
from motoabs_ros.sim.closedloop import run_stop

RIDER = "t4_asphalt_65_smc_pwm_moderate"


#: The README's figure of each campaign: (file, what it draws).
FIGURES = {
    "repeatability": "campaign_repeatability.png",
    "robustness": "campaign_robustness_distance.png",
}


def table(
    name: str, given: str | None, tmp: Path, figures: Path | None = None
) -> list[dict[str, str]]:
    """The campaign's table: the one given, or run now (and its README figure drawn into
    ``figures`` when given: the histogram of a campaign without a grid, else the distance map)."""
    if given is None:
        plant, ecu = load_plant_config(), load_ecu_config()
        camp = load_campaign(config_dir() / "campaigns" / f"{name}.yaml", plant, ecu)
        rows = execute(plant, ecu, camp.stops(plant, ecu), default_workers())
        given = str(write_table(rows, tmp / f"{name}.csv"))
        if figures is not None:
            path = figures / FIGURES[name]
            if plot_heatmaps(camp, rows, "distance_m", path) is None:
                plot_histograms(rows, camp.bins, path, camp.name)
            print(f"figure {path}")
    with open(given, newline="", encoding="utf-8") as fh:
        return list(csv.DictReader(fh))


def repeatability(rows: list[dict[str, str]]) -> None:
    for road in dict.fromkeys(r["road"] for r in rows):
        here = [r for r in rows if r["road"] == road and r["distance_m"]]
        d = np.array([float(r["distance_m"]) for r in here])
        v0 = np.array([float(r["v0_kmh"]) for r in here])
        sq = np.array([float(r["rider_scale"]) for r in here])
        a = np.array([float(r["decel_mps2"]) for r in here])
        print(
            f"repeatability {road}: v0 {v0.min():.1f}-{v0.max():.1f} km/h, squeeze x"
            f"{sq.min():.2f}-{sq.max():.2f}; corr(distance, v0) {np.corrcoef(d, v0)[0, 1]:.2f}, "
            f"corr(distance, squeeze) {np.corrcoef(d, sq)[0, 1]:.2f}; deceleration sd "
            f"{100 * a.std(ddof=1) / a.mean():.1f} % of its mean"
        )


def robustness(rows: list[dict[str, str]]) -> None:
    for law in ("smc_pwm", "p1r4", "none"):
        mine = [r for r in rows if r["controller"] == law]
        tipped = [r for r in mine if r["outcome"] == "tipped over"]
        where = ", ".join(f"{r['road']} {r['v0_kmh']} km/h x{r['mu_scale']}" for r in tipped[:4])
        print(f"robustness {law}: {len(mine)} stops, {len(tipped)} tipped over ({where or '-'})")
    smc = [r for r in rows if r["controller"] == "smc_pwm" and r["outcome"] == "stopped"]
    for label, part in (
        ("shorter than 2 s", [r for r in smc if float(r["time_s"]) < 2.0]),
        ("2 s or longer", [r for r in smc if float(r["time_s"]) >= 2.0]),
    ):
        locked = sum(float(r["lock_longest_s"]) > 0.1 for r in part)
        print(f"robustness smc_pwm, stops {label}: {locked} of {len(part)} lock longer than 0.1 s")
    plant, ecu = load_plant_config(), load_ecu_config()
    cfg = plant.with_scenario(road="slippery", v0_kmh=120.0, lever=RIDER)
    run = run_stop(cfg, ecu.make("smc_pwm"))
    t = run.array("truths", "stamp_s")
    cam = run.array("truths", "cam_rad")
    slip = run.array("truths", "slip")
    travel = cfg.params.modulator.cam_travel_rad
    at = ", ".join(f"{cam[np.searchsorted(t, x)]:.2f} rad at {x:.1f} s" for x in (0.5, 1.0, 1.5))
    later = t > 0.4  # after the first cycle, which may touch full lift once
    full = t[later][np.argmax(cam[later] >= travel - 1e-9)]
    lock = t[later][np.argmax(slip[later] >= 0.9)]
    print(
        f"slippery from 120 km/h, SMC-PWM: cam {at}; full travel ({travel:.2f} rad) from "
        f"{full:.2f} s, wheel locked from {lock:.2f} s"
    )


def step_convergence() -> None:
    plant, ecu = load_plant_config(), load_ecu_config()
    for road in ("slippery", "asphalt:6,slippery", "slippery:6,asphalt"):
        med = []
        for step in (1e-3, 5e-4, 2.5e-4):
            d = [
                run_stop(
                    plant.with_scenario(road=road, v0_kmh=65.0, lever=RIDER, seed=s).with_step(
                        step
                    ),
                    ecu.make("smc_pwm"),
                    record=False,
                ).distance_m
                for s in range(1, 12)
            ]
            med.append(float(np.median(d)))
        print(
            f"step, SMC-PWM {road} from 65 km/h (median of 11 seeds): {med[0]:.3f} / {med[1]:.3f} "
            f"/ {med[2]:.3f} m at 1 / 0.5 / 0.25 ms ({100 * (med[1] / med[0] - 1):+.2f} %, "
            f"{100 * (med[2] / med[1] - 1):+.2f} %)"
        )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeatability", help="stops.csv of config/campaigns/repeatability.yaml")
    ap.add_argument("--robustness", help="stops.csv of config/campaigns/robustness.yaml")
    ap.add_argument("--figures", type=Path, help="draw the README's campaign figures here")
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        repeatability(table("repeatability", args.repeatability, Path(tmp), args.figures))
        robustness(table("robustness", args.robustness, Path(tmp), args.figures))
    step_convergence()


if __name__ == "__main__":
    main()
