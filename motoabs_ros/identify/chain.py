"""The identification from end to end: bags (or a CSV) to points, points to a tyre, the tyre to
a plant-config section, and, for bags this project's plant made, the score against its tyre."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import fields
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from ..bag.reader import mcap_path
from ..bag.run import read_sensors
from ..errors import BagError, ConfigError, IdentifyError
from ..model.plant import PLANT_NODE, PlantConfig
from ..model.tyre import TyreParams
from ..nodes import topics as T
from .config import IdentifyConfig
from .fit import Fit, fit_ga, fit_lsq, measure_shape
from .points import Points, points_from_samples

#: What a surface name written into a plant config may look like (a ROS parameter name segment).
NAME_CHARS = set("abcdefghijklmnopqrstuvwxyz0123456789_")


def bag_folders(paths: Sequence[str | Path]) -> list[Path]:
    """Every bag named: a bag folder itself, or a folder whose sub-folders are bags (sorted)."""
    out: list[Path] = []
    for item in paths:
        path = Path(item)
        if not path.exists():
            raise IdentifyError(f"{path}: no such bag or folder; give bag folders (identify-test)")
        if _is_bag(path):
            out.append(path)
            continue
        inner = (
            sorted(p for p in path.iterdir() if p.is_dir() and _is_bag(p)) if path.is_dir() else []
        )
        if not inner:
            raise IdentifyError(f"{path}: neither a bag nor a folder of bags; give bag folders")
        out.extend(inner)
    return out


def _is_bag(path: Path) -> bool:
    try:
        mcap_path(path)
    except (BagError, ConfigError, OSError):
        return False
    return True


def points_from_bags(
    bags: Sequence[Path], plant: PlantConfig, cfg: IdentifyConfig
) -> tuple[Points, str | None]:
    """The points of every bag, and the surface they were recorded on (None if the bags do not
    say). The bike's geometry and the encoder come from ``plant`` (the identification knows its
    bike and sensors, not its tyre)."""
    parts = []
    surfaces: dict[str, Path] = {}
    p = plant.params
    for bag in bags:
        try:
            rec = read_sensors(bag)
        except BagError as exc:
            raise IdentifyError(str(exc)) from None
        for topic in (T.WHEEL_SPEEDS, T.IMU):
            if not rec.counts.get(topic.name):
                raise IdentifyError(
                    f"{bag}: no {topic.name} messages; the points need the wheel encoders and the "
                    "accelerometer (record the bike's sensor topics)"
                )
        surface = rec.plant_report.get("surface")
        if surface:
            surfaces.setdefault(surface, bag)
        if len(surfaces) > 1:
            (a, first), (b, _) = list(surfaces.items())[:2]
            raise IdentifyError(
                f"{bag}: recorded on {b!r}, but {first} on {a!r}; identify one surface at a time"
            )
        parts.append(
            points_from_samples(
                rec.samples, p.bike, p.sensors.encoder_ppr, cfg.points, p.integration.tick_s
            )
        )
    points = Points.join(parts)
    points.surfaces = set(surfaces)
    return points, next(iter(surfaces), None)


def check_name(name: str, recorded: str | None, plant: PlantConfig) -> str:
    """The surface name to write: a plain name, and not another shipped surface's."""
    if not name or not set(name) <= NAME_CHARS or not name[0].isalpha():
        raise IdentifyError(
            f"--surface-name: {name!r} is not a plain name; use lower-case letters, digits and _"
        )
    if recorded is not None and name != recorded and name in plant.surfaces:
        raise IdentifyError(
            f"--surface-name: {name!r} is another surface of the plant config, but the bags were "
            f"recorded on {recorded!r}; name it {recorded!r} or a new name"
        )
    return name


def identify(points: Points, cfg: IdentifyConfig, method: str, seed: int | None = None) -> Fit:
    """Fit the points with the GA (``ga``) or least squares (``lsq``)."""
    if method == "ga":
        return fit_ga(points, cfg, seed)
    if method == "lsq":
        return fit_lsq(points, cfg)
    raise IdentifyError(f"--method: unknown value {method!r}; accepted: ga, lsq")


def tyre_document(name: str, fit: Fit, points: Points, source: str) -> str:
    """A plant-config file holding one tyre section, to lay over a whole one (a second
    ``--plant-config``, or a second ``--params-file`` of the plant node)."""
    fit.tyre.validate(f"the identified tyre {name!r}: ")  # never a file the plant refuses
    values = {f.name: float(getattr(fit.tyre, f.name)) for f in fields(TyreParams)}
    head = (
        f"# Tyre {name!r} identified by motoabs identify ({fit.method}, seed {fit.seed}) from "
        f"{len(points)} points of {source}.\n"
        f"# Eq. 8 error {fit.eq8_sum:.4f} (rms {fit.rms:.4f}). Lay it over the shipped config:\n"
        f"#   motoabs --plant-config config/plant.yaml --plant-config THIS_FILE simulate "
        f"--surface {name}\n"
    )
    # keyed as the shipped files are: the plant node in any namespace
    doc = {f"/**/{PLANT_NODE}": {"ros__parameters": {"tyre": {name: values}}}}
    return head + str(yaml.safe_dump(doc, sort_keys=False))


def summary(
    fit: Fit, points: Points, cfg: IdentifyConfig, plant_truth: TyreParams | None = None
) -> dict[str, Any]:
    """The JSON of ``motoabs identify``: values, error, points, region (and the truth's score)."""
    from .compare import covered, curve_difference

    region = covered(points, cfg.cover, cfg.points.min_speed_kmh / 3.6)
    shape = fit.shape or measure_shape(points)  # the fit measured it at its start
    out: dict[str, Any] = {
        "method": fit.method,
        "seed": fit.seed,
        "values": fit.values(),
        "measured_first": {
            "mu_max": shape.mu_max,
            "mu_s": shape.mu_s,
            "slip_peak": shape.slip_peak,
            "slip_stiffness": shape.slip_stiffness,
        },
        "error": {"eq8_sum": fit.eq8_sum, "rms": fit.rms},
        "points": {"used": len(points), "left_out": dict(points.left_out)},
        "region": {**points.region(), **region.as_dict()},
        "seconds": fit.seconds,
        "evaluations": fit.evaluations,
    }
    if plant_truth is not None:
        out["against_truth"] = curve_difference(fit.tyre, plant_truth, region)
    return out


def finite_or_none(x: float) -> float | None:
    """JSON has no NaN."""
    return x if math.isfinite(x) else None


def clean(obj: Any) -> Any:
    """NaN to null and numpy scalars to floats, all the way down (for json.dumps)."""
    if isinstance(obj, dict):
        return {k: clean(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [clean(v) for v in obj]
    if isinstance(obj, (float, np.floating)):
        return finite_or_none(float(obj))
    if isinstance(obj, np.integer):
        return int(obj)
    return obj
