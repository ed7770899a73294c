"""The identification's parameter file (``config/identify.yaml``): how points are made, the
genetic algorithm's settings and search box, and the test sets ``identify-test`` records."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..config import Layout, build, build_map, config_dir, load_param_file, param
from ..errors import ConfigError

IDENTIFY_NODE = "identify"

#: The genes of eq. 8, in the order of TyreParams (the four shape values, then c1..c7).
SHAPE_GENES = ("mu_max", "mu_s", "slip_peak", "slip_stiffness")
C_GENES = ("c1", "c2", "c3", "c4", "c5", "c6", "c7")
GENES = SHAPE_GENES + C_GENES


@dataclass(frozen=True)
class PointParams:
    """Which samples make points, and the two values the longitudinal balance needs."""

    min_speed_kmh: float = param(
        "samples slower than this are left out (the ABS speed: the slip is ill-defined near rest)",
        0.0,
        100.0,
    )
    rear_rolling_tol_mps: float = param(
        "the rear wheel reading faster than the vehicle by more than this is off the road "
        "(lifted, or skidding back after landing)",
        0.01,
        10.0,
    )
    speed_anchor_tol_mps: float = param(
        "rear-wheel samples within this of the integrated speed anchor its start and bias (a "
        "wheel spinning down after a lift is not the road speed)",
        0.01,
        10.0,
    )
    rear_rolling_resistance: float = param(
        "rear tyre force per newton of rear load (the balance Fxf = M a - Fw - Fxr needs it)",
        0.0,
        0.2,
    )
    mu_sigma: float = param(
        "uncertainty of one point's mu apart from its slip (accelerometer noise over g, load)",
        1e-4,
        1.0,
    )
    min_points: int = param("fewer usable points than this are refused", 10, 1000000)


@dataclass(frozen=True)
class GaParams:
    """The genetic algorithm (pygad) and the robust objective it minimises."""

    seed: int = param("random seed (same seed, same result)", 0, 2**31 - 1)
    population: int = param("individuals per generation", 4, 10000)
    generations: int = param("generations per pass", 1, 100000)
    parents: int = param("parents chosen for mating each generation", 2, 10000)
    elitism: int = param("best individuals carried over unchanged", 0, 10000)
    mutation_share: float = param("share of the genes mutated in a child", 0.0, 1.0)
    mutation_step: float = param(
        "largest mutation, as a share of the gene's box (a uniform step either way)", 0.0, 1.0
    )
    mutation_step_end: float = param(
        "the largest mutation in the last generation: the step shrinks geometrically from "
        "mutation_step, searching wide first and fine at the end",
        0.0,
        1.0,
    )
    islands: int = param(
        "independent populations per pass, the best of them kept (a population caught in a "
        "side valley does not decide the pass)",
        1,
        16,
    )
    passes: int = param(
        "fits, each weighting the points by the slope of the previous pass's curve", 1, 10
    )
    polish: bool = param(
        "after the GA, a least-squares descent from its best on the same objective, kept if "
        "it lowers the cost: the GA finds the valley, the gradient its floor"
    )
    huber_k: float = param(
        "weighted residuals beyond this many sigmas count linearly (robust to outliers)",
        0.1,
        100.0,
    )


@dataclass(frozen=True)
class GeneBox:
    """The search range of one coefficient."""

    lo: float = param("lowest value searched")
    hi: float = param("highest value searched")

    def validate(self, where: str) -> None:
        """A box must have room."""
        if not self.lo < self.hi:
            raise ConfigError(f"{where}lo: {self.lo} is not below hi {self.hi}; widen the box")


@dataclass(frozen=True)
class TestSet:
    """The braking tests ``motoabs identify-test`` records for one surface."""

    levers: str = param(
        "the plant's lever programmes (pulsing ones), comma-separated: each start speed is "
        "tested with each"
    )
    v0_kmh: float = param("start speed of the first test", 5.0, 144.0)
    step_kmh: float = param("each further test starts this much slower", 0.0, 100.0)
    speeds: int = param("number of start speeds", 1, 100)

    def lever_names(self) -> list[str]:
        """The lever programmes, in order."""
        return [n.strip() for n in self.levers.split(",") if n.strip()]

    def validate(self, where: str) -> None:
        """At least one lever."""
        if not self.lever_names():
            raise ConfigError(
                f"{where}levers: empty; name a pulsing lever programme of plant.yaml"
            )


@dataclass(frozen=True)
class CoverParams:
    """The covered region: the cells of the slip-speed plane that hold enough points."""

    slip_width: float = param("slip width of a cell", 0.005, 1.0)
    speed_width_kmh: float = param("speed width of a cell, km/h", 0.5, 100.0)
    min_points: int = param("points a cell must hold to count as covered", 1, 100000)


@dataclass(frozen=True)
class IdentifyConfig:
    """Everything ``motoabs identify`` and ``identify-test`` read."""

    points: PointParams
    ga: GaParams
    box: dict[str, GeneBox]
    tests: dict[str, TestSet]
    cover: CoverParams
    source: str = ""


IDENTIFY_LAYOUT: Layout = (
    ("points.", PointParams),
    ("ga.", GaParams),
    ("box.*.", GeneBox),
    ("test.*.", TestSet),
    ("cover.", CoverParams),
)


def identify_config_from_params(flat: Mapping[str, Any], source: str = "") -> IdentifyConfig:
    """Build and check the identification's settings from flat parameter names."""
    where = f"{source}: " if source else ""
    box = build_map(GeneBox, flat, "box.", where)
    missing = [g for g in GENES if g not in box]
    if missing:
        raise ConfigError(f"{where}box.{missing[0]}: missing; give every gene of eq. 7 a box")
    extra = [g for g in box if g not in GENES]
    if extra:
        raise ConfigError(f"{where}box.{extra[0]}: not a gene of eq. 7; use {', '.join(GENES)}")
    cover = build(CoverParams, flat, "cover.", where)
    ga = build(GaParams, flat, "ga.", where)
    if ga.parents > ga.population or ga.elitism > ga.population:
        raise ConfigError(
            f"{where}ga.parents: {ga.parents} (elitism {ga.elitism}) exceeds the population "
            f"{ga.population}; lower it"
        )
    return IdentifyConfig(
        points=build(PointParams, flat, "points.", where),
        ga=ga,
        box=box,
        tests=build_map(TestSet, flat, "test.", where),
        cover=cover,
        source=source,
    )


def load_identify_config(path: str | Path | None = None) -> IdentifyConfig:
    """Read ``config/identify.yaml`` (or ``path``)."""
    path = Path(path) if path is not None else config_dir() / "identify.yaml"
    flat = load_param_file(path, IDENTIFY_NODE, IDENTIFY_LAYOUT)
    return identify_config_from_params(flat, str(path))
