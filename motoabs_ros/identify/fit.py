"""Fitting eq. 7 to measured points: the paper's genetic algorithm (eq. 8), and a gradient
least-squares fit from the same start to compare it with.

1. **Measured first** (paper s. 2.4: "obtained after the braking tests"): per 10 km/h speed band,
   the peak of the binned median curve (D), the slip where it lies (Sm), the median at slip
   >= 0.95 (mu_s) and the slope at small slip (B*C*D); each extrapolated to Vv = 0 by a straight
   line over the bands, which gives mu_max, Sm, mu_s and cs (and D's slope c3 as a start).
2. **The GA** (pygad) searches all eleven genes within the box of ``config/identify.yaml``, one
   individual of the first generation being the measured start. The four measured values are not
   held fixed as the paper does: on dry asphalt the bike lifts its rear wheel before the tyre
   peaks, so no point shows the peak and the measured "peak" is the lift limit (README). The
   whole population is evaluated at once with numpy (the tyre functions take arrays). Its
   objective is eq. 8's sum of squares with two changes a tyre engineer makes to noisy points:
   each residual is divided by its uncertainty (the mu noise, and the slip's encoder resolution
   times the curve's slope: on the steep flank one pulse of the encoder is a large mu), and
   residuals beyond ``huber_k`` sigmas count linearly (Huber), so a few wrong points pull
   little. The plain eq. 8 sum and rms are what is reported.
   With ``ga.polish`` the GA's best is then taken down to the floor of its valley by one
   least-squares descent (step 3) on the same objective, kept if it lowers the cost: the GA
   finds the valley, where a descent from the measured start alone may not; the descent
   finds the floor, which the GA's last mutations only come near (a hybrid, or memetic, GA).
3. **Least squares** (scipy ``least_squares``, trust-region reflective, Huber loss) minimises the
   same objective from the same start, inside the same box.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field, fields
from types import SimpleNamespace
from typing import Any, cast

import numpy as np

from ..errors import IdentifyError
from ..model.tyre import TyreParams, adhesion
from .config import GENES, SHAPE_GENES, IdentifyConfig
from .points import Points

#: Cost of an individual whose curve is not finite on some point (C <= 1, a pole of tan).
INVALID_COST = 1e12
#: Individuals evaluated in one array operation: blocks of this size keep the temporaries in the
#: cache (100 individuals: 10.6 ms in blocks of 32, 13.7 ms all at once, 17.0 ms one at a time;
#: ``benchmarks/bench_identify.py --speed-only``).
BLOCK = 32
#: Speed bands of the measurement, km/h wide, and the points a band needs.
BAND_KMH = 10.0
BAND_MIN_POINTS = 30
#: Where each shape value may lie at all (TyreParams' own ranges, narrowed to curves with a peak).
SHAPE_LIMITS = {
    "mu_max": (0.05, 3.0),
    "mu_s": (0.01, 3.0),
    "slip_peak": (0.02, 0.9),
    "slip_stiffness": (0.5, 200.0),
}


@dataclass
class Shape:
    """What the points say before any fit: per speed band, and extrapolated to Vv = 0."""

    mu_max: float
    mu_s: float
    slip_peak: float
    slip_stiffness: float
    c3: float
    bands: list[dict[str, float]] = field(default_factory=list)


def _line(x: np.ndarray, y: np.ndarray, w: np.ndarray) -> tuple[float, float]:
    """Weighted straight line y = a + b x (b = 0 from a single point)."""
    ok = np.isfinite(y)
    x, y, w = x[ok], y[ok], w[ok]
    if x.size == 0:
        return math.nan, 0.0
    if x.size == 1 or np.ptp(x) == 0.0:
        return float(np.average(y, weights=w)), 0.0
    b, a = np.polyfit(x, y, 1, w=np.sqrt(w))
    return float(a), float(b)


def measure_shape(points: Points) -> Shape:
    """mu_max, mu_s, Sm and cs measured from the points (module docstring, step 1)."""
    s, v, mu = points.slip, points.speed_mps, points.mu
    bins = np.linspace(0.0, 1.0, 41)
    centres = 0.5 * (bins[1:] + bins[:-1])
    rows = []
    top = float(v.max()) if v.size else 0.0
    for lo in np.arange(0.0, top + 1e-9, BAND_KMH / 3.6):
        band = (v >= lo) & (v < lo + BAND_KMH / 3.6)
        if band.sum() < BAND_MIN_POINTS:
            continue
        sb, mb = s[band], mu[band]
        med = np.full(centres.size, np.nan)
        for i in range(centres.size):
            inside = (sb >= bins[i]) & (sb < bins[i + 1])
            if inside.sum() >= 3:
                med[i] = np.median(mb[inside])
        peak_bins = np.where(np.isfinite(med) & (centres >= 0.02))[0]
        if peak_bins.size == 0:
            continue
        i_peak = peak_bins[np.argmax(med[peak_bins])]
        locked = sb >= 0.95
        small = (sb >= 0.0) & (sb <= max(0.03, 0.3 * centres[i_peak]))
        slope = math.nan
        if small.sum() >= 5 and np.ptp(sb[small]) > 0.0:
            slope = float(np.polyfit(sb[small], mb[small], 1)[0])
        rows.append(
            {
                "speed_mps": float(np.median(v[band])),
                "points": int(band.sum()),
                "peak_mu": float(med[i_peak]),
                "peak_slip": float(centres[i_peak]),
                "locked_mu": float(np.median(mb[locked])) if locked.sum() >= 3 else math.nan,
                "slope": slope,
            }
        )
    if not rows:
        raise IdentifyError(
            f"no speed band holds {BAND_MIN_POINTS} points with a peak; record tests that sweep "
            "the slip from 0 to 1 (motoabs identify-test)"
        )
    x = np.array([r["speed_mps"] for r in rows])
    w = np.array([r["points"] for r in rows], dtype=float)

    def at_rest(key: str) -> tuple[float, float]:
        return _line(x, np.array([r[key] for r in rows]), w)

    mu_max, c3 = at_rest("peak_mu")
    mu_s, _ = at_rest("locked_mu")
    sm, _ = at_rest("peak_slip")
    cs, _ = at_rest("slope")
    if not math.isfinite(mu_s):
        raise IdentifyError(
            "no points at slip >= 0.95: the tests never locked the wheel; lock it in every cycle"
        )
    if not math.isfinite(cs):
        cs = 10.0  # no points on the flank: a usual slip stiffness, left to the fit
    lim = SHAPE_LIMITS
    mu_max = float(np.clip(mu_max, *lim["mu_max"]))
    return Shape(
        mu_max=mu_max,
        mu_s=float(np.clip(mu_s, lim["mu_s"][0], mu_max)),
        slip_peak=float(np.clip(sm, *lim["slip_peak"])),
        slip_stiffness=float(np.clip(cs, *lim["slip_stiffness"])),
        c3=c3,
        bands=rows,
    )


def search_box(cfg: IdentifyConfig) -> tuple[np.ndarray, np.ndarray]:
    """(lo, hi) of every gene, from ``box.*`` of the config."""
    return (
        np.array([cfg.box[g].lo for g in GENES]),
        np.array([cfg.box[g].hi for g in GENES]),
    )


def start_point(shape: Shape, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """Where both fits start: the measured shape, c3 from the bands, the other c's mid-box."""
    x = 0.5 * (lo + hi)
    for i, g in enumerate(SHAPE_GENES):
        x[i] = getattr(shape, g)
    i3 = GENES.index("c3")
    x[i3] = shape.c3
    return np.asarray(np.clip(x, lo, hi), dtype=float)


def tyre_of(x: np.ndarray) -> TyreParams:
    """The TyreParams of one gene vector (GENES order)."""
    values = {g: float(v) for g, v in zip(GENES, x)}
    return TyreParams(**values)


def curves(genes: np.ndarray, slip: np.ndarray, speed_mps: np.ndarray) -> np.ndarray:
    """mu of every individual (rows of ``genes``) at every point: one array operation."""
    cols = {g: genes[:, i : i + 1] for i, g in enumerate(GENES)}
    p = cast(TyreParams, SimpleNamespace(**cols))
    with np.errstate(all="ignore"):
        return np.asarray(adhesion(p, slip[None, :], speed_mps[None, :]))


class Objective:
    """The weighted, robust eq. 8 over one point set; evaluates many individuals at once."""

    def __init__(self, points: Points, cfg: IdentifyConfig) -> None:
        self.s, self.v, self.mu = points.slip, points.speed_mps, points.mu
        self.slip_sigma = np.nan_to_num(points.slip_sigma)
        self.mu_sigma = cfg.points.mu_sigma
        self.k = cfg.ga.huber_k
        self.sigma = np.full(self.s.size, self.mu_sigma)

    def reweight(self, x: np.ndarray) -> None:
        """Each point's sigma from the slope of the curve ``x`` at its slip."""
        h = 1e-3
        up = curves(x[None, :], self.s + h, self.v)[0]
        down = curves(x[None, :], self.s - h, self.v)[0]
        slope = np.nan_to_num((up - down) / (2.0 * h))
        self.sigma = np.sqrt(self.mu_sigma**2 + (slope * self.slip_sigma) ** 2)

    def residuals(self, genes: np.ndarray) -> np.ndarray:
        """Weighted residuals, one row per individual."""
        r = (curves(genes, self.s, self.v) - self.mu[None, :]) / self.sigma[None, :]
        return np.asarray(r, dtype=float)

    def cost(self, genes: np.ndarray) -> np.ndarray:
        """The Huber cost of each individual (rows of ``genes``), a block at a time."""
        if len(genes) > BLOCK:
            return np.concatenate(
                [self.cost(genes[i : i + BLOCK]) for i in range(0, len(genes), BLOCK)]
            )
        r = np.abs(self.residuals(genes))
        k = self.k
        rho = np.where(r <= k, 0.5 * r * r, k * r - 0.5 * k * k)
        total = rho.sum(axis=1)
        # mu_s above mu_max is not a tyre (TyreParams refuses it): priced out
        over = np.maximum(0.0, genes[:, 1] - genes[:, 0])
        total = total + 1e6 * over
        return np.where(np.isfinite(total), total, INVALID_COST)


@dataclass
class Fit:
    """One fit's outcome."""

    method: str
    tyre: TyreParams
    genes: np.ndarray
    eq8_sum: float
    rms: float
    cost: float
    seconds: float
    evaluations: int
    seed: int | None = None
    history: list[float] = field(default_factory=list)
    #: what the points said before the fit (its start)
    shape: Shape | None = None
    #: the GA's own best before the least-squares polish (None: not polished)
    unpolished: np.ndarray | None = None

    def values(self) -> dict[str, float]:
        """The identified values, by name."""
        return {f.name: float(getattr(self.tyre, f.name)) for f in fields(self.tyre)}


def eq8(points: Points, tyre: TyreParams) -> tuple[float, float]:
    """Eq. 8's error sum and the rms of the residuals (unweighted)."""
    r = np.asarray(adhesion(tyre, points.slip, points.speed_mps)) - points.mu
    return float(np.sum(r * r)), float(np.sqrt(np.mean(r * r)))


def _check(points: Points, cfg: IdentifyConfig) -> None:
    if len(points) < cfg.points.min_points:
        raise IdentifyError(
            f"only {len(points)} usable points (at least {cfg.points.min_points}: "
            "points.min_points); record more or longer tests"
        )


def fit_ga(points: Points, cfg: IdentifyConfig, seed: int | None = None) -> Fit:
    """The genetic algorithm of eq. 8 (module docstring, step 2)."""
    import pygad

    _check(points, cfg)
    t0 = time.perf_counter()
    ga_p = cfg.ga
    seed = ga_p.seed if seed is None else seed
    shape = measure_shape(points)
    lo, hi = search_box(cfg)
    x = start_point(shape, lo, hi)
    obj = Objective(points, cfg)
    rng = np.random.default_rng(seed)
    history: list[float] = []
    span = hi - lo
    evals = [0]

    def decode(u: np.ndarray) -> np.ndarray:
        """Genes live in [0, 1] of their box, so one mutation step suits every gene."""
        return np.asarray(lo + span * np.clip(u, 0.0, 1.0), dtype=float)

    def fitness(_ga: Any, genes: np.ndarray, _idx: Any) -> np.ndarray:
        batch = np.atleast_2d(np.asarray(genes, dtype=float))
        evals[0] += len(batch)
        return -obj.cost(decode(batch))

    def shrink(ga: Any) -> None:
        """The mutation step of the next generation: geometric from the first to the last."""
        share = min(1.0, ga.generations_completed / max(1, ga_p.generations - 1))
        end = max(ga_p.mutation_step_end, 1e-9)
        step = ga_p.mutation_step * (end / max(ga_p.mutation_step, 1e-9)) ** share
        ga.random_mutation_min_val, ga.random_mutation_max_val = -step, step

    def island(start: np.ndarray) -> tuple[np.ndarray, float, list[float]]:
        """One GA run from a random population holding ``start``: its best, cost, history."""
        population = rng.random((ga_p.population, len(GENES)))
        population[0] = (start - lo) / span  # the start (and the best so far) is an individual
        ga = pygad.GA(
            num_generations=ga_p.generations,
            num_parents_mating=ga_p.parents,
            fitness_func=fitness,
            fitness_batch_size=ga_p.population,
            initial_population=population,
            gene_type=float,
            parent_selection_type="tournament",
            K_tournament=3,
            keep_elitism=ga_p.elitism,
            crossover_type="uniform",
            mutation_type="random",
            mutation_percent_genes=max(1.0, 100.0 * ga_p.mutation_share),
            random_mutation_min_val=-ga_p.mutation_step,
            random_mutation_max_val=ga_p.mutation_step,
            on_generation=shrink,
            random_seed=int(rng.integers(2**31)),
            suppress_warnings=True,
        )
        ga.run()
        best, fit, _ = ga.best_solution(ga.last_generation_fitness)
        return (
            decode(np.asarray(best, dtype=float)),
            -float(fit),
            [-float(f) for f in ga.best_solutions_fitness],
        )

    for _ in range(ga_p.passes):
        obj.reweight(x)
        # independent populations: one caught in a side valley does not decide the pass
        runs = [island(x) for _ in range(ga_p.islands)]
        x, cost, best_history = min(runs, key=lambda r: r[1])
        history.extend(best_history)
    unpolished = None
    if ga_p.polish:
        # the GA ends near the valley's floor, a step of its last mutation away at best:
        # a descent from there finds the floor itself, whichever seed led there
        y, n = _descend(obj, x, lo, hi, ga_p.huber_k)
        evals[0] += n
        polished = float(obj.cost(y[None, :])[0])
        if polished <= cost:
            unpolished, x = x, y
            history.append(polished)
    fit = _outcome("ga", points, obj, x, t0, evals[0], shape, seed, history)
    fit.unpolished = unpolished
    return fit


def _outcome(
    method: str,
    points: Points,
    obj: Objective,
    x: np.ndarray,
    t0: float,
    evaluations: int,
    shape: Shape,
    seed: int | None = None,
    history: list[float] | None = None,
) -> Fit:
    """The Fit of genes ``x``: its tyre, eq. 8's error, the objective's cost, the time since
    ``t0``."""
    tyre = tyre_of(x)
    total, rms = eq8(points, tyre)
    cost = float(obj.cost(x[None, :])[0])
    return Fit(
        method,
        tyre,
        x,
        total,
        rms,
        cost,
        time.perf_counter() - t0,
        evaluations,
        seed,
        history or [],
        shape,
    )


def _descend(
    obj: Objective, x: np.ndarray, lo: np.ndarray, hi: np.ndarray, huber_k: float
) -> tuple[np.ndarray, int]:
    """One least-squares descent (scipy, trust-region reflective, Huber loss) of ``obj`` from
    ``x`` inside the box: the genes it ends at and the evaluations it took."""
    from scipy.optimize import least_squares

    def residuals(genes: np.ndarray) -> np.ndarray:
        r = obj.residuals(genes[None, :])[0]
        # mu_s above mu_max is not a tyre (TyreParams refuses it): one more, large residual
        over = 1e3 * max(0.0, float(genes[1] - genes[0]))
        return np.append(np.where(np.isfinite(r), r, 1e6), over)

    sol = least_squares(
        residuals, x, bounds=(lo, hi), loss="huber", f_scale=huber_k, x_scale="jac"
    )
    return np.clip(sol.x, lo, hi), int(sol.nfev)


def fit_lsq(points: Points, cfg: IdentifyConfig, start: np.ndarray | None = None) -> Fit:
    """Least squares on the GA's objective, from the same start (or ``start``), inside the
    same box."""
    _check(points, cfg)
    t0 = time.perf_counter()
    shape = measure_shape(points)
    lo, hi = search_box(cfg)
    x = start_point(shape, lo, hi) if start is None else np.clip(start, lo, hi)
    obj = Objective(points, cfg)
    evaluations = 0
    for _ in range(cfg.ga.passes):
        obj.reweight(x)
        x, n = _descend(obj, x, lo, hi, cfg.ga.huber_k)
        evaluations += n
    return _outcome("lsq", points, obj, x, t0, evaluations, shape)
