"""Tyre identification, both surfaces, from test sets recorded through the ROS graph.

For each surface: records the shipped test set (``motoabs identify-test``, sensor noise on) unless
its bags are already under ``--bags``; makes the points (sensors only); then
- the GA (the shipped config, seed 1) and least squares from the same start: eq. 8 error, rms,
  wall time, the curve against the plant's own over the covered region, the Table 4 SMC-PWM and
  locked stops on both tyres;
- points to yaml (``motoabs identify``'s whole work) timed;
- repeatability: the GA over ``--seeds`` seeds (the spread of the curves over the covered region,
  and of each gene), least squares from as many jittered starts;
- robustness: 5 % of the points replaced by outliers (uniform mu 0-1.5), the GA again;
- the GA's population evaluated at once with numpy against a plain loop over its individuals,
  timed in the same run.
Usage: python benchmarks/bench_identify.py [--bags DIR] [--seeds N] [--surface S] [--json]
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

from motoabs_ros.ecu.ecu import load_ecu_config
from motoabs_ros.identify.chain import bag_folders, clean, points_from_bags, tyre_document
from motoabs_ros.identify.compare import covered, curve_difference, table4_stops
from motoabs_ros.identify.config import GENES, load_identify_config
from motoabs_ros.identify.fit import Objective, eq8, fit_ga, fit_lsq, measure_shape, tyre_of
from motoabs_ros.identify.points import Points
from motoabs_ros.model.plant import load_plant_config
from motoabs_ros.model.tyre import adhesion, adhesion_and_slope, coefficients

REPO = Path(__file__).resolve().parent.parent


def record(surface: str, out: Path) -> None:
    """The shipped test set of ``surface`` through the graph."""
    subprocess.run(
        [
            sys.executable,
            "-m",
            "motoabs_ros.cli",
            "identify-test",
            "--surface",
            surface,
            "--out",
            str(out),
            "--domain-id",
            "87",
        ],
        check=True,
        cwd=REPO,
        stdout=subprocess.DEVNULL,
    )


def spread(tyres: list, region) -> float:
    """Largest difference in mu between any two of ``tyres`` over the region (nan: none)."""
    if not tyres:
        return float("nan")
    s, v = region.grid()
    mus = np.array([adhesion(t, s, v) for t in tyres])
    return float((mus.max(axis=0) - mus.min(axis=0)).max())


def loop_cost(obj: Objective, genes: np.ndarray) -> np.ndarray:
    """The population's cost one individual at a time (each still an array over the points)."""
    return np.array([obj.cost(x[None, :])[0] for x in genes])


def scalar_cost(obj: Objective, genes: np.ndarray) -> np.ndarray:
    """The plain loop: every individual at every point with the scalar tyre functions (the
    plant's), no arrays at all."""
    out = np.empty(len(genes))
    k = obj.k
    for i, x in enumerate(genes):
        p = tyre_of(x)
        total = 0.0
        for s, v, mu, sigma in zip(
            obj.s.tolist(), obj.v.tolist(), obj.mu.tolist(), obj.sigma.tolist()
        ):
            r = abs((adhesion_and_slope(s, coefficients(p, v))[0] - mu) / sigma)
            total += 0.5 * r * r if r <= k else k * r - 0.5 * k * k
        out[i] = total + 1e6 * max(0.0, p.mu_s - p.mu_max)
    return out


def population_speed(points: Points, cfg, x: np.ndarray) -> dict:
    """One population's cost: in blocks (what the GA does), all at once, one individual at a
    time, and in a plain scalar loop, timed in the same run on the same individuals."""
    import motoabs_ros.identify.fit as fit_module

    obj = Objective(points, cfg)
    obj.reweight(x)
    lo = np.array([cfg.box[g].lo for g in GENES])
    hi = np.array([cfg.box[g].hi for g in GENES])
    pop = lo + (hi - lo) * np.random.default_rng(2).random((cfg.ga.population, len(GENES)))

    def timed(f, repeat: int) -> tuple[np.ndarray, float]:
        t0 = time.perf_counter()
        for _ in range(repeat):
            c = f(obj, pop)
        return c, (time.perf_counter() - t0) / repeat

    block = fit_module.BLOCK
    batch, t_batch = timed(Objective.cost, 10)
    fit_module.BLOCK = 10**9
    whole, t_whole = timed(Objective.cost, 10)
    fit_module.BLOCK = block
    each, t_each = timed(loop_cost, 5)
    plain, t_plain = timed(scalar_cost, 1)
    ok = batch < 1e11  # the NaN of an invalid individual is priced differently by the two
    return {
        "individuals": len(pop),
        "points": len(points),
        "block": block,
        "batch_ms": 1e3 * t_batch,
        "all_at_once_ms": 1e3 * t_whole,
        "per_individual_ms": 1e3 * t_each,
        "plain_loop_ms": 1e3 * t_plain,
        "speedup_over_plain": t_plain / t_batch,
        "same_costs": bool(
            np.allclose(batch, each, rtol=1e-12)
            and np.allclose(batch, whole, rtol=1e-12)
            and np.allclose(batch[ok], plain[ok], rtol=1e-9)
        ),
    }


def surface_report(surface: str, bags_root: Path, seeds: int, speed_only: bool = False) -> dict:
    plant, ecu, cfg = load_plant_config(), load_ecu_config(), load_identify_config()
    truth = plant.surfaces[surface]
    folder = bags_root / surface
    if not folder.is_dir() or not any(folder.iterdir()):
        t0 = time.perf_counter()
        record(surface, folder)
        print(f"{surface}: recorded the test set in {time.perf_counter() - t0:.1f} s", flush=True)
    t0 = time.perf_counter()
    points, recorded = points_from_bags(bag_folders([folder]), plant, cfg)
    t_points = time.perf_counter() - t0
    region = covered(points, cfg.cover, cfg.points.min_speed_kmh / 3.6)
    shape = measure_shape(points)
    out: dict = {
        "surface": surface,
        "bags": len(bag_folders([folder])),
        "points": len(points),
        "left_out": dict(points.left_out),
        "region": {**points.region(), **region.as_dict()},
        "measured_first": {
            g: getattr(shape, g) for g in ("mu_max", "mu_s", "slip_peak", "slip_stiffness")
        },
        "points_s": t_points,
    }
    if speed_only:
        from motoabs_ros.identify.fit import search_box, start_point

        lo, hi = search_box(cfg)
        out["population_eval"] = population_speed(points, cfg, start_point(shape, lo, hi))
        return out
    fits = {}
    for method in ("ga", "lsq"):
        f = fit_ga(points, cfg) if method == "ga" else fit_lsq(points, cfg)
        fits[method] = f
        out[method] = {
            "eq8_sum": f.eq8_sum,
            "rms": f.rms,
            "cost": f.cost,
            "seconds": f.seconds,
            "against_truth": curve_difference(f.tyre, truth, region),
            "table4_stops": table4_stops(plant, ecu, surface, f.tyre, 5),
            "values": f.values(),
        }
        print(f"{surface} {method}: {json.dumps(clean(out[method]))}", flush=True)
    out["truth_values"] = {g: getattr(truth, g) for g in GENES}
    # Can the points tell the plant's own tyre at all? Its eq. 8 error on them, and least
    # squares started at it: where that fit leaves the truth, the data prefer another curve,
    # and no fit of these points can be asked to find the truth there.
    x_true = np.array([getattr(truth, g) for g in GENES])
    from_truth = fit_lsq(points, cfg, x_true)
    out["truth_on_points"] = {
        "eq8_sum": eq8(points, truth)[0],
        "lsq_from_truth": {
            "eq8_sum": from_truth.eq8_sum,
            "against_truth": curve_difference(from_truth.tyre, truth, region),
            "locked_mu_by_speed_kmh": {
                str(v): [float(adhesion(t, 1.0, v / 3.6)) for t in (truth, from_truth.tyre)]
                for v in (20, 25, 30, 35, 40)
            },
            "table4_stops": table4_stops(plant, ecu, surface, from_truth.tyre, 5),
        },
    }
    print(
        f"{surface} truth on the points: {json.dumps(clean(out['truth_on_points']))}", flush=True
    )
    out["points_to_yaml_s"] = t_points + fits["ga"].seconds + _yaml_s(surface, fits["ga"], points)
    # repeatability
    ga_runs = [fit_ga(points, cfg, seed) for seed in range(1, seeds + 1)]
    genes = np.array([f.genes for f in ga_runs])
    raw = np.array([f.unpolished for f in ga_runs if f.unpolished is not None])
    out["ga_seeds"] = {
        "seeds": seeds,
        "curve_spread": spread([f.tyre for f in ga_runs], region),
        "max_against_truth": max(
            curve_difference(f.tyre, truth, region)["max_abs"] for f in ga_runs
        ),
        "rms_against_truth": max(curve_difference(f.tyre, truth, region)["rms"] for f in ga_runs),
        "cost": [f.cost for f in ga_runs],
        # the same runs before their least-squares polish (ga.polish): the GA alone
        "curve_spread_unpolished": spread(
            [tyre_of(f.unpolished) for f in ga_runs if f.unpolished is not None], region
        ),
        "polished": sum(f.unpolished is not None for f in ga_runs),
        # what the data determine: the GA alone ends anywhere on the floor of a flat valley, so
        # its seeds spread along what the points leave free (the polish then settles them all
        # at one point of it: its spread is the method's, not the data's)
        "gene_sd_share_of_box_unpolished": {
            g: float(np.std(raw[:, i]) / (cfg.box[g].hi - cfg.box[g].lo))
            for i, g in enumerate(GENES)
        }
        if len(raw)
        else {},
        "gene_sd_share_of_box": {
            g: float(np.std(genes[:, i]) / (cfg.box[g].hi - cfg.box[g].lo))
            for i, g in enumerate(GENES)
        },
        "gene_range": {
            g: [float(genes[:, i].min()), float(genes[:, i].max())] for i, g in enumerate(GENES)
        },
    }
    rng = np.random.default_rng(1)
    lo = np.array([cfg.box[g].lo for g in GENES])
    hi = np.array([cfg.box[g].hi for g in GENES])
    lsq_runs = [fits["lsq"]] + [
        fit_lsq(points, cfg, lo + (hi - lo) * rng.random(len(GENES))) for _ in range(seeds - 1)
    ]
    out["lsq_starts"] = {
        "starts": seeds,
        "curve_spread": spread([f.tyre for f in lsq_runs], region),
        "max_against_truth": max(
            curve_difference(f.tyre, truth, region)["max_abs"] for f in lsq_runs
        ),
        "cost": [f.cost for f in lsq_runs],
    }
    print(f"{surface} repeatability: {json.dumps(clean(out['ga_seeds']))}", flush=True)
    # robustness: 5 % outliers
    bad = rng.choice(len(points), len(points) // 20, replace=False)
    mu = points.mu.copy()
    mu[bad] = rng.uniform(0.0, 1.5, bad.size)
    noisy = dataclasses.replace(points, mu=mu)
    f = fit_ga(noisy, cfg)
    out["outliers_5pct"] = {
        "replaced": int(bad.size),
        "ga_against_truth": curve_difference(f.tyre, truth, region),
        "lsq_against_truth": curve_difference(fit_lsq(noisy, cfg).tyre, truth, region),
    }
    # vectorised population against a plain loop
    out["population_eval"] = population_speed(points, cfg, fits["ga"].genes)
    print(
        f"{surface} robustness and speed: "
        f"{json.dumps(clean({k: out[k] for k in ('outliers_5pct', 'population_eval')}))}",
        flush=True,
    )
    return out


def _yaml_s(name: str, fit, points: Points) -> float:
    t0 = time.perf_counter()
    tyre_document(name, fit, points, "benchmark")
    return time.perf_counter() - t0


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bags", default=str(REPO / "bags" / "identify"), help="test sets (DIR/S)")
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--surface", action="append", help="asphalt, slippery (default: both)")
    ap.add_argument("--json", help="also write the figures to this file")
    ap.add_argument(
        "--speed-only", action="store_true", help="only the population's evaluation, timed"
    )
    args = ap.parse_args()
    results = [
        surface_report(s, Path(args.bags), args.seeds, args.speed_only)
        for s in (args.surface or ["asphalt", "slippery"])
    ]
    if args.speed_only:
        for r in results:
            pe = r["population_eval"]
            print(
                f"{r['surface']}: {pe['individuals']} individuals x {pe['points']} points: "
                f"blocks of {pe['block']} {pe['batch_ms']:.1f} ms, all at once "
                f"{pe['all_at_once_ms']:.1f} ms, one at a time {pe['per_individual_ms']:.1f} ms, "
                f"plain loop {pe['plain_loop_ms']:.0f} ms ({pe['speedup_over_plain']:.0f}x); "
                f"same costs {pe['same_costs']}"
            )
        return 0
    for r in results:
        ga, lsq, pe = r["ga"], r["lsq"], r["population_eval"]
        print(
            f"\n{r['surface']}: {r['points']} points from {r['bags']} bags "
            f"({sum(r['left_out'].values())} samples left out); covered "
            f"{r['region']['covered_cells']} of {r['region']['cells_in_span']} cells\n"
            f"  GA   eq8 {ga['eq8_sum']:.3f} rms {ga['rms']:.4f}  {ga['seconds']:.1f} s  vs truth "
            f"max {ga['against_truth']['max_abs']:.4f} rms {ga['against_truth']['rms']:.4f}\n"
            f"  LSQ  eq8 {lsq['eq8_sum']:.3f} rms {lsq['rms']:.4f}  {lsq['seconds']:.1f} s  vs "
            f"truth max {lsq['against_truth']['max_abs']:.4f} rms "
            f"{lsq['against_truth']['rms']:.4f}\n"
            f"  points to yaml {r['points_to_yaml_s']:.1f} s; {r['ga_seeds']['seeds']} GA seeds: "
            f"curves within {r['ga_seeds']['curve_spread']:.4f} (before the polish "
            f"{r['ga_seeds']['curve_spread_unpolished']:.4f}), worst vs truth "
            f"{r['ga_seeds']['max_against_truth']:.4f}; LSQ from {r['lsq_starts']['starts']} "
            f"starts: within {r['lsq_starts']['curve_spread']:.4f}\n"
            f"  5 % outliers: GA vs truth max "
            f"{r['outliers_5pct']['ga_against_truth']['max_abs']:.4f}; population of "
            f"{pe['individuals']} at once "
            f"{pe['batch_ms']:.1f} ms in blocks of {pe['block']}, {pe['all_at_once_ms']:.1f} ms "
            f"all at once, {pe['per_individual_ms']:.1f} ms one individual at a time, "
            f"{pe['plain_loop_ms']:.0f} ms in a plain loop "
            f"({pe['speedup_over_plain']:.0f}x)"
        )
        tp = r["truth_on_points"]
        print(
            f"  the plant's own tyre on these points: eq8 {tp['eq8_sum']:.3f}; least squares "
            f"started at it ends at eq8 {tp['lsq_from_truth']['eq8_sum']:.3f}, "
            f"{tp['lsq_from_truth']['against_truth']['max_abs']:.4f} from it"
        )
        for key in ("ga", "lsq"):
            for row in r[key]["table4_stops"]:
                print(
                    f"  {key:3s} Table 4 {row['row']:8s} identified "
                    f"{row['identified_tyre_m']:.2f} m, true {row['true_tyre_m']:.2f} m "
                    f"({100 * row['relative']:+.2f} %)"
                    + (" tipped over" if row["tipped_over"][1] else "")
                )
        for row in tp["lsq_from_truth"]["table4_stops"]:
            print(
                f"  least squares from the truth: Table 4 {row['row']:8s} "
                f"{row['identified_tyre_m']:.2f} m"
                + (" tipped over" if row["tipped_over"][1] else "")
            )
    if args.json:
        Path(args.json).write_text(json.dumps(clean(results), indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
