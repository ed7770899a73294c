"""Campaigns: many stops from one file, in-process, serially, on all cores or on a Dask cluster.

A campaign file holds a ``base`` scenario (sim/scenario.py) and what varies:

- ``cases``: a list of scenarios, each laid over the base (values that go together: a surface
  with its start speed and rider);
- ``grid``: lists of values whose product is run (``v0_kmh: [20.0, 30.0]``);
- ``random``: values drawn for every stop from a distribution with bounds, seeded
  (``{dist: normal, mean: 0.0, sd: 1.5, min: -4.0, max: 4.0, op: add}``; ``op`` set, add or
  scale says how the draw meets the base value);
- ``repeat``: each point this many times, repeat r with noise seed ``seed + r``.

The stops are expanded in the parent process in one fixed order, with every random draw made
there from the campaign's seed, so a stop is a pure function of its row: the same file gives the
same table whichever way the stops are run (tested).
"""

from __future__ import annotations

import itertools
import math
import os
import sys
from collections.abc import Callable, Mapping, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ..config import check_value, flatten
from ..ecu.ecu import EcuConfig
from ..errors import ConfigError
from ..model.plant import PlantConfig
from .closedloop import run_stop
from .metrics import StopSummary, fault_detected, summarise
from .scenario import (
    GAIN,
    RIDER_FIELD,
    apply,
    check_entry,
    check_key,
    check_scenario,
    defaults,
    read_yaml,
    spec_of,
)

#: A campaign of more stops than this asks for ``--yes`` (about 4 minutes on two cores).
MAX_STOPS = 20000
DISTRIBUTIONS = ("normal", "uniform")
OPS = ("set", "add", "scale")
#: The columns every row starts with, in this order (then the other varied keys, sorted).
SCENARIO_COLUMNS = (
    "stop",
    "repeat",
    "road",
    "mu_scale",
    "v0_kmh",
    "rider",
    "rider_scale",
    "controller",
    "faults",
    "seed",
    "noise",
)
#: The figures of each stop (StopSummary, flattened), then its error (empty when it ran).
RESULT_COLUMNS = (
    "outcome",
    "time_s",
    "distance_m",
    "decel_mps2",
    "abs_active_share",
    "slip_in_band_share",
    "lock_share",
    "lock_longest_s",
    "slip_mean_abs",
    "lift_off_events",
    "rear_lifted_s",
    "pitch_max_deg",
    "tip_over_s",
    "speed_est_err_max_mps",
    "faults_injected",
    "faults_detected",
    "fault_codes",
    "lamp_on_s",
    "failsafe_s",
    "watchdog_trips",
    "error",
)
_KEYS = ("name", "description", "base", "cases", "grid", "random", "repeat", "seed", "summary")


@dataclass(frozen=True)
class Draw:
    """One random value per stop: a bounded normal (resampled until within the bounds) or a
    uniform, met with the base value by ``op``."""

    key: str
    dist: str
    lo: float
    hi: float
    mean: float = 0.0
    sd: float = 0.0
    op: str = "set"

    def sample(self, rng: np.random.Generator) -> float:
        """One draw within [lo, hi]."""
        if self.dist == "uniform":
            return float(rng.uniform(self.lo, self.hi))
        while True:  # bounded at parse time to at least 1 % acceptance
            x = float(rng.normal(self.mean, self.sd))
            if self.lo <= x <= self.hi:
                return x

    def meet(self, base: float, x: float) -> float:
        """The stop's value from the base value and the draw."""
        return x if self.op == "set" else base + x if self.op == "add" else base * x


@dataclass(frozen=True)
class Campaign:
    """A campaign file, checked: the stops it stands for come from :meth:`stops`."""

    name: str
    description: str
    base: Mapping[str, Any]
    cases: tuple[Mapping[str, Any], ...]
    grid: tuple[tuple[str, tuple[Any, ...]], ...]
    random: tuple[Draw, ...]
    repeat: int
    seed: int
    group_by: tuple[str, ...]
    bins: int | tuple[float, ...]
    source: str = ""
    #: The summary's stopping-distance histogram, m a bin (None: no histogram in the summary).
    bin_width_m: float | None = None

    @property
    def size(self) -> int:
        """How many stops the campaign runs."""
        return len(self.cases) * math.prod(len(v) for _, v in self.grid) * self.repeat

    @property
    def varied(self) -> tuple[str, ...]:
        """Every key that is not the same for all stops."""
        keys = {k for c in self.cases for k in c} if len(self.cases) > 1 else set()
        keys |= {k for k, v in self.grid if len(v) > 1} | {d.key for d in self.random}
        if self.repeat > 1:
            keys.add("seed")
        return tuple(sorted(keys))

    def stops(self, plant: PlantConfig, ecu: EcuConfig) -> list[dict[str, Any]]:
        """Every stop's full scenario, in the campaign's order: case, grid point (the last key
        fastest), repeat; random values drawn in that order from the campaign's seed."""
        rng = np.random.default_rng(self.seed)
        start = {**defaults(plant, ecu), **self.base}
        keys = [k for k, _ in self.grid]
        out: list[dict[str, Any]] = []
        for case in self.cases:
            for point in itertools.product(*(v for _, v in self.grid)):
                for r in range(self.repeat):
                    values = {**start, **case, **dict(zip(keys, point, strict=True))}
                    values["seed"] = values["seed"] + r
                    for d in self.random:
                        base = _base_value(d.key, values, plant, ecu)
                        values[d.key] = d.meet(base, d.sample(rng))
                    out.append({"stop": len(out), "repeat": r, **values})
        return out


def _base_value(key: str, values: Mapping[str, Any], plant: PlantConfig, ecu: EcuConfig) -> Any:
    """What a random draw is added to or scales: the stop's value, else the configuration's
    (the rider programme's field, the ECU parameter)."""
    if key in values:
        return values[key]
    if key.startswith(RIDER_FIELD):
        return getattr(plant.levers[values["rider"]], key[len(RIDER_FIELD) :])
    return ecu.flat[key[len(GAIN) :]]


def _draw(key: str, spec: Any, ecu: EcuConfig, where: str) -> Draw:
    """A ``random`` entry, checked: a float key, a known distribution, both bounds."""
    w = f"{where}random.{key}: "
    if not isinstance(spec, Mapping):
        raise ConfigError(f"{w}expected a mapping {{dist: normal, mean, sd, min, max}}")
    check_key(key, ecu, where)
    if spec_of(key, ecu)[0] is not float:
        raise ConfigError(f"{w}only numbers are drawn at random; vary {key} in grid or cases")
    unknown = set(spec) - {"dist", "mean", "sd", "min", "max", "op"}
    if unknown:
        raise ConfigError(
            f"{w}unknown field {sorted(unknown)[0]!r}; accepted: dist, mean, sd, min, max, op"
        )
    dist = spec.get("dist")
    if dist not in DISTRIBUTIONS:
        raise ConfigError(f"{w}dist {dist!r} unknown; accepted: {', '.join(DISTRIBUTIONS)}")
    if "min" not in spec or "max" not in spec:
        raise ConfigError(f"{w}a distribution needs both bounds; add min and max")
    op = spec.get("op", "set")
    if op not in OPS:
        raise ConfigError(f"{w}op {op!r} unknown; accepted: {', '.join(OPS)}")
    lo = check_value(f"{w}min", spec["min"], float, {})
    hi = check_value(f"{w}max", spec["max"], float, {})
    if not lo < hi:
        raise ConfigError(f"{w}min {lo} is not below max {hi}; give min < max")
    if dist == "uniform":
        if "mean" in spec or "sd" in spec:
            raise ConfigError(f"{w}a uniform draw has no mean or sd; give min and max only")
        return Draw(key, dist, lo, hi, op=op)
    for name in ("mean", "sd"):
        if name not in spec:
            raise ConfigError(f"{w}a normal draw needs {name}; add it")
    mean = check_value(f"{w}mean", spec["mean"], float, {})
    sd = check_value(f"{w}sd", spec["sd"], float, {"lo": 1e-12})
    accept = 0.5 * (
        math.erf((hi - mean) / (sd * math.sqrt(2))) - math.erf((lo - mean) / (sd * math.sqrt(2)))
    )
    if accept < 0.01:
        raise ConfigError(
            f"{w}the bounds [{lo}, {hi}] hold under 1 % of normal({mean}, {sd}); "
            "bring the mean inside them or widen them"
        )
    return Draw(key, dist, lo, hi, mean, sd, op)


def _bins(value: Any, where: str) -> int | tuple[float, ...]:
    """Histogram bins: a count (1-200) or increasing edges in metres."""
    if isinstance(value, int) and not isinstance(value, bool):
        if not 1 <= value <= 200:
            raise ConfigError(f"{where}bins: {value} is out of range; give 1 to 200 bins")
        return value
    if isinstance(value, str):
        try:
            value = [float(x) for x in value.split(",")] if "," in value else int(value)
        except ValueError:
            raise ConfigError(
                f"{where}bins: {value!r} is neither a count nor edges; e.g. 20 or 13.0,13.5,14.0"
            ) from None
        return _bins(value, where)
    if isinstance(value, Sequence) and len(value) >= 2:
        edges = tuple(float(x) for x in value)
        if all(a < b for a, b in itertools.pairwise(edges)) and all(map(math.isfinite, edges)):
            return edges
        raise ConfigError(f"{where}bins: edges {list(value)} do not increase; sort them")
    raise ConfigError(
        f"{where}bins: {value!r} is neither a count nor edges; e.g. 20 or [13.0, 13.5, 14.0]"
    )


def parse_bins(text: str) -> int | tuple[float, ...]:
    """``--bins``: a count or comma-separated edges."""
    return _bins(text, "--")


def parse_campaign(doc: Mapping[str, Any], ecu: EcuConfig, source: str = "") -> Campaign:
    """A campaign mapping (the part under ``campaign:``), checked key by key in one line each."""
    where = f"{source}: " if source else ""
    for key in doc:
        if key not in _KEYS:
            raise ConfigError(f"{where}{key}: unknown campaign key; accepted: {', '.join(_KEYS)}")
    name = doc.get("name", Path(source).stem if source else "campaign")
    if not isinstance(name, str) or not name or not all(c.isalnum() or c in "_-" for c in name):
        raise ConfigError(f"{where}name: {name!r}; give letters, digits, '_' or '-'")
    description = doc.get("description", "")
    if not isinstance(description, str):
        raise ConfigError(f"{where}description: expected text, got {description!r}")
    base_doc = doc.get("base", {})
    if not isinstance(base_doc, Mapping):
        raise ConfigError(f"{where}base: expected a scenario mapping")
    base = check_scenario(flatten(base_doc), ecu, f"{where}base.")
    cases_doc = doc.get("cases", [{}])
    if (
        not isinstance(cases_doc, list)
        or not cases_doc
        or not all(isinstance(c, Mapping) for c in cases_doc)
    ):
        raise ConfigError(f"{where}cases: expected a non-empty list of scenario mappings")
    cases = tuple(
        check_scenario(flatten(c), ecu, f"{where}cases[{i}].") for i, c in enumerate(cases_doc)
    )
    grid_doc = doc.get("grid", {})
    if not isinstance(grid_doc, Mapping):
        raise ConfigError(f"{where}grid: expected a mapping of key: [values]")
    grid = []
    for key, values in flatten(grid_doc).items():
        if not isinstance(values, list) or not values:
            raise ConfigError(f"{where}grid.{key}: expected a non-empty list of values")
        if len(set(map(repr, values))) != len(values):
            raise ConfigError(f"{where}grid.{key}: a value is listed twice; keep one")
        grid.append((key, tuple(check_entry(key, v, ecu, f"{where}grid.") for v in values)))
    random_doc = doc.get("random", {})
    if not isinstance(random_doc, Mapping):
        raise ConfigError(f"{where}random: expected a mapping of key: {{dist, ...}}")
    draws = tuple(_draw(k, v, ecu, where) for k, v in _flatten_draws(random_doc).items())
    seen: dict[str, str] = {}
    for part, keys in (("grid", [k for k, _ in grid]), ("random", [d.key for d in draws])):
        for k in keys:
            if k in seen:
                raise ConfigError(
                    f"{where}{part}.{k}: also varied in {seen[k]}; vary it in one place"
                )
            seen[k] = part
    repeat = check_value(f"{where}repeat", doc.get("repeat", 1), int, {"lo": 1, "hi": MAX_STOPS})
    seed = check_value(f"{where}seed", doc.get("seed", 0), int, {"lo": 0, "hi": 2**31 - 1})
    summary = doc.get("summary", {})
    if not isinstance(summary, Mapping) or set(summary) - {"group_by", "bins", "bin_width_m"}:
        raise ConfigError(
            f"{where}summary: expected {{group_by: [keys], bins: N or [edges], bin_width_m: W}}"
        )
    group_by = summary.get("group_by", ["road", "controller"])
    if not isinstance(group_by, list) or not all(isinstance(g, str) for g in group_by):
        raise ConfigError(f"{where}summary.group_by: expected a list of scenario keys")
    named = {*SCENARIO_COLUMNS, *base, *(k for c in cases for k in c), *(k for k, _ in grid)}
    named |= {d.key for d in draws}
    for g in group_by:
        if g not in named:
            raise ConfigError(
                f"{where}summary.group_by: {g!r} is not a column of the table; accepted: "
                f"{', '.join(sorted(named))}"
            )
    bins = _bins(summary.get("bins", 20), f"{where}summary.")
    width = summary.get("bin_width_m")
    if width is not None:
        width = check_value(f"{where}summary.bin_width_m", width, float, {"lo": 0.01, "hi": 50.0})
    return Campaign(
        name,
        description,
        base,
        cases,
        tuple(grid),
        draws,
        repeat,
        seed,
        tuple(group_by),
        bins,
        source,
        width,
    )


def _flatten_draws(doc: Mapping[str, Any]) -> dict[str, Any]:
    """``random`` flattened down to the mappings that hold ``dist``."""
    out: dict[str, Any] = {}
    for key, value in doc.items():
        if (
            isinstance(value, Mapping)
            and "dist" not in value
            and all(isinstance(v, Mapping) for v in value.values())
        ):
            out.update({f"{key}.{k}": v for k, v in _flatten_draws(value).items()})
        else:
            out[key] = value
    return out


def load_campaign(path: str | Path, plant: PlantConfig, ecu: EcuConfig) -> Campaign:
    """Read and check a campaign file; every case and grid value is also tried on the base
    scenario, so an unknown surface or rider is one line now, not a failed stop later."""
    source = str(path)
    camp = parse_campaign(read_yaml(path, "campaign"), ecu, source)
    start = {**defaults(plant, ecu), **camp.base}
    for i, case in enumerate(camp.cases):
        apply(plant, ecu, {**start, **case}, f"{source}: cases[{i}]: ")
        for key, values in camp.grid:
            for v in values:
                apply(plant, ecu, {**start, **case, key: v}, f"{source}: grid.{key}={v!r}: ")
    return camp


# ---------------------------------------------------------------------------------------------
# Running the stops


def result_columns(s: StopSummary) -> dict[str, Any]:
    """One stop's figures as table columns (the fault list as counts and codes)."""
    d = s.as_dict()
    codes = sorted({f["code"] for f in d["faults"] if f["code"]})
    row = {k: d[k] for k in RESULT_COLUMNS if k in d}
    row["faults_injected"] = sum(f["injected_s"] is not None for f in d["faults"])
    row["faults_detected"] = sum(fault_detected(f) for f in d["faults"])
    row["fault_codes"] = " ".join(codes)
    row["error"] = ""
    return row


def run_row(plant: PlantConfig, ecu: EcuConfig, stop: Mapping[str, Any]) -> dict[str, Any]:
    """One stop of a campaign as a table row; a stop that fails is a row with its error."""
    try:
        values = {k: v for k, v in stop.items() if k not in ("stop", "repeat")}
        cfg, machine, _ = apply(plant, ecu, values)
        return {**stop, **result_columns(summarise(run_stop(cfg, machine)))}
    except Exception as exc:  # noqa: BLE001 - one stop's failure is its row, the campaign goes on
        message = str(exc).splitlines()[0] if str(exc) else ""
        return {
            **stop,
            **{k: None for k in RESULT_COLUMNS},
            "outcome": "failed",
            "error": f"{type(exc).__name__}: {message}",
        }


#: The configuration a pool worker runs its stops with (set once per worker process).
_WORKER: dict[str, Any] = {}


def _init_worker(plant: PlantConfig, ecu: EcuConfig) -> None:
    _WORKER["plant"], _WORKER["ecu"] = plant, ecu


def _pool_chunk(chunk: list[dict[str, Any]]) -> list[dict[str, Any]]:
    return [run_row(_WORKER["plant"], _WORKER["ecu"], s) for s in chunk]


def run_chunk(
    plant: PlantConfig, ecu: EcuConfig, chunk: list[dict[str, Any]]
) -> list[dict[str, Any]]:
    """Rows of a list of stops (the unit of work sent to a Dask worker)."""
    return [run_row(plant, ecu, s) for s in chunk]


def _chunks(stops: list[dict[str, Any]], workers: int) -> list[list[dict[str, Any]]]:
    """Chunks small enough to balance the load (stops differ tenfold in length), large enough
    that sending them costs little: about 8 a worker, at most 32 stops each."""
    size = max(1, min(32, math.ceil(len(stops) / (8 * max(1, workers)))))
    return [stops[i : i + size] for i in range(0, len(stops), size)]


def default_workers() -> int:
    """All the cores this process may use."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        return os.cpu_count() or 1


def connect(address: str) -> Any:
    """A ``distributed.Client`` of the scheduler at ``address``, or a one-line ConfigError."""
    try:
        from distributed import Client
    except ImportError:
        raise ConfigError(
            "--scheduler: dask.distributed is not installed; pip install 'dask[distributed]'"
        ) from None
    try:
        return Client(address, timeout="5s")  # type: ignore[no-untyped-call]
    except (OSError, TimeoutError, ValueError) as exc:
        reason = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise ConfigError(
            f"--scheduler: cannot reach {address!r} ({reason}); check the address "
            "(tcp://HOST:8786) and that its scheduler runs"
        ) from None


def execute(
    plant: PlantConfig,
    ecu: EcuConfig,
    stops: list[dict[str, Any]],
    workers: int = 1,
    client: Any = None,
    progress: Callable[[int], None] | None = None,
) -> list[dict[str, Any]]:
    """Every stop's row, in stop order: serially (``workers`` 1), on a process pool of
    ``workers``, or on the Dask cluster of ``client``. ``progress(n)`` is told of each n done."""
    tick = progress or (lambda n: None)
    rows: list[dict[str, Any]] = []
    if client is not None:
        from distributed import as_completed as dask_completed

        plant_f, ecu_f = client.scatter([plant, ecu], broadcast=True, hash=False)
        n_workers = max(1, len(client.scheduler_info().get("workers", {})))
        futures = [
            client.submit(run_chunk, plant_f, ecu_f, c, pure=False)
            for c in _chunks(stops, n_workers)
        ]
        for fut in dask_completed(futures):  # type: ignore[no-untyped-call]
            done = fut.result()
            rows.extend(done)
            tick(len(done))
    elif workers <= 1:
        for s in stops:
            rows.append(run_row(plant, ecu, s))
            tick(1)
    else:
        import multiprocessing

        method = "fork" if "fork" in multiprocessing.get_all_start_methods() else "spawn"
        with ProcessPoolExecutor(
            workers, multiprocessing.get_context(method), _init_worker, (plant, ecu)
        ) as pool:
            for fut in as_completed(
                [pool.submit(_pool_chunk, c) for c in _chunks(stops, workers)]
            ):
                done = fut.result()
                rows.extend(done)
                tick(len(done))
    return sorted(rows, key=lambda r: r["stop"])


def columns(rows: Sequence[Mapping[str, Any]]) -> list[str]:
    """The table's columns: the scenario's, the other varied keys (sorted), the results."""
    extra = sorted({k for r in rows for k in r} - set(SCENARIO_COLUMNS) - set(RESULT_COLUMNS))
    return [*SCENARIO_COLUMNS, *extra, *RESULT_COLUMNS]


def on_terminal() -> bool:
    """True when stderr is a terminal (the progress bar goes there)."""
    return sys.stderr.isatty()
