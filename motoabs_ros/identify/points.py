"""(mu, S, V) points from a braking test's sensors, as the paper made them (s. 3.1, eq. 8).

Per sample of a stop:

- **vehicle speed** from the accelerometer: the deceleration integrated from the start. Its
  two unknowns, the speed at the start and the accelerometer's bias, are fitted by least squares
  to the unbraked rear wheel over the samples where it rolls on the road (the wheel only anchors
  the integral; the speed's shape is the accelerometer's). Each reading is the mean over the
  sample's window, so the speed is taken at the window's middle, where the encoders read too.
- **normal loads** from eq. 4 with the measured deceleration and speed (wind included);
- **front tyre force** from the longitudinal balance ``M a = Fw + Fxf + Fxr``, the rear's rolling
  force ``Fxr`` from a stated coefficient;
- **slip** from the front encoder against that speed; its uncertainty from the encoder's
  resolution (one pulse per window, triangular: q / sqrt(6)).

Samples where a point means nothing are left out and counted by reason: the first sample (its
window is before the lever), below the ABS speed or at rest, a reading missing, and the rear
wheel off the road (it reads faster than the vehicle, or eq. 4 leaves it no load): eq. 4 has
no pitch, and with the body rotating the accelerometer reads more than the tyre's force over the
mass. Ground truth is never read here.
"""

from __future__ import annotations

import csv
import math
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..errors import IdentifyError
from ..model.bike import GRAVITY_MPS2, BikeParams
from ..signals import SensorSample
from .config import PointParams

#: Reasons a sample makes no point, as the counts name them.
FIRST_SAMPLE = "first sample (its window is before the lever)"
SLOW = "below the ABS speed or at rest"
MISSING = "a reading missing"
REAR_UP = "rear wheel off the road (eq. 4 has no pitch)"
NOT_FINITE = "not a finite number"

CSV_COLUMNS = ("slip", "speed_mps", "mu")


@dataclass
class Points:
    """Measured adhesion points, and how many samples made none (and why)."""

    slip: np.ndarray
    speed_mps: np.ndarray
    mu: np.ndarray
    #: uncertainty of each point's slip (0 where unknown, e.g. points from a CSV)
    slip_sigma: np.ndarray
    left_out: Counter[str] = field(default_factory=Counter)
    #: the surface the stops were recorded on, where the source says so
    surfaces: set[str] = field(default_factory=set)

    def __len__(self) -> int:
        return int(self.slip.size)

    @staticmethod
    def join(parts: list[Points]) -> Points:
        """All points of several stops in one set."""
        left: Counter[str] = Counter()
        for p in parts:
            left.update(p.left_out)
        return Points(
            np.concatenate([p.slip for p in parts]) if parts else np.zeros(0),
            np.concatenate([p.speed_mps for p in parts]) if parts else np.zeros(0),
            np.concatenate([p.mu for p in parts]) if parts else np.zeros(0),
            np.concatenate([p.slip_sigma for p in parts]) if parts else np.zeros(0),
            left,
            set().union(*(p.surfaces for p in parts)) if parts else set(),
        )

    def region(self) -> dict[str, list[float]]:
        """The slip and speed ranges the points span."""
        if not len(self):
            return {"slip": [], "speed_mps": []}
        return {
            "slip": [float(self.slip.min()), float(self.slip.max())],
            "speed_mps": [float(self.speed_mps.min()), float(self.speed_mps.max())],
        }


def _column(samples: list[SensorSample], name: str) -> np.ndarray:
    return np.array(
        [math.nan if getattr(s, name) is None else getattr(s, name) for s in samples], dtype=float
    )


def vehicle_speed(
    decel_mps2: np.ndarray,
    rear_mps: np.ndarray,
    tick_s: float,
    tol_mps: float,
    min_speed_mps: float,
) -> np.ndarray:
    """The vehicle speed at each window's middle: the deceleration integrated, with the start
    speed and a constant bias fitted to the rear wheel where it rolls (within ``tol_mps``)."""
    a = np.nan_to_num(decel_mps2)
    # decel[k] is the mean over window k (from sample k-1 to k); its middle is half a window back
    cum = np.cumsum(a) * tick_s - a * tick_s / 2.0
    cum -= cum[0] + a[0] * tick_s / 2.0  # the first window is before the start
    t_mid = np.arange(a.size) * tick_s - tick_s / 2.0
    usable = np.isfinite(rear_mps)
    if not usable.any():
        raise IdentifyError("no rear-wheel readings: the vehicle speed needs them as its anchor")
    first = rear_mps[np.argmax(usable)]
    v = first - cum
    for _ in range(6):  # the rolling set depends on the speed it anchors
        rolling = usable & (np.abs(rear_mps - v) < tol_mps) & (v > min_speed_mps)
        if rolling.sum() < 3:
            break
        design = np.c_[np.ones(rolling.sum()), t_mid[rolling]]
        (v0, bias), *_ = np.linalg.lstsq(design, rear_mps[rolling] + cum[rolling], rcond=None)
        v = v0 - cum + bias * t_mid
    return np.asarray(v, dtype=float)


def points_from_samples(
    samples: list[SensorSample],
    bike: BikeParams,
    encoder_ppr: int,
    p: PointParams,
    tick_s: float,
) -> Points:
    """The points of one stop (the samples in order, one per tick)."""
    n = len(samples)
    left: Counter[str] = Counter()
    empty = Points(np.zeros(0), np.zeros(0), np.zeros(0), np.zeros(0), left)
    if n < 2:
        left[FIRST_SAMPLE] += n
        return empty
    r = bike.wheel_radius_m
    front = _column(samples, "front_wheel_radps") * r
    rear = _column(samples, "rear_wheel_radps") * r
    decel = -_column(samples, "accel_x_mps2")  # REP 103: braking reads negative
    speed = vehicle_speed(decel, rear, tick_s, p.speed_anchor_tol_mps, p.min_speed_kmh / 3.6)
    m, g = bike.mass_kg, GRAVITY_MPS2
    weight = m * g
    wind = bike.wind_coeff_n_per_m2s2 * speed * speed
    front_n = (
        weight * bike.cg_to_rear_m + m * decel * bike.cg_height_m - wind * bike.wind_height_m
    ) / bike.wheelbase_m
    rear_n = weight - front_n
    rear_force = p.rear_rolling_resistance * np.maximum(rear_n, 0.0)
    with np.errstate(divide="ignore", invalid="ignore"):
        mu = (m * decel - wind - rear_force) / front_n
        slip = (speed - front) / speed
    pulse_mps = 2.0 * math.pi / encoder_ppr / tick_s * r
    with np.errstate(divide="ignore", invalid="ignore"):
        slip_sigma = pulse_mps / math.sqrt(6.0) / speed
    # after the first moment at rest nothing is a braking point any more
    at_rest = np.cumsum(speed <= p.min_speed_kmh / 3.6) > 0
    # off the road: the rear reads faster than the vehicle, or eq. 4 itself leaves it no load
    rear_up = (np.isfinite(rear) & (rear - speed > p.rear_rolling_tol_mps)) | (rear_n <= 0.0)
    reasons = np.full(n, "", dtype=object)
    reasons[0] = FIRST_SAMPLE
    missing = ~(np.isfinite(front) & np.isfinite(decel))
    for k in range(1, n):
        if missing[k]:
            reasons[k] = MISSING
        elif at_rest[k]:
            reasons[k] = SLOW
        elif rear_up[k]:
            reasons[k] = REAR_UP
        elif not (math.isfinite(mu[k]) and math.isfinite(slip[k])):
            reasons[k] = NOT_FINITE
    keep = reasons == ""
    left.update(str(x) for x in reasons[~keep])
    return Points(slip[keep], speed[keep], mu[keep], slip_sigma[keep], left)


def read_points_csv(path: str | Path) -> Points:
    """Points from a CSV with the columns slip, speed_mps, mu (and optionally slip_sigma)."""
    path = Path(path)
    try:
        with path.open(newline="", encoding="utf-8") as f:
            rows = list(csv.DictReader(f))
            header = rows[0].keys() if rows else []
    except FileNotFoundError:
        raise IdentifyError(f"{path}: no such file; give a CSV of points") from None
    except (OSError, UnicodeDecodeError, csv.Error) as exc:
        raise IdentifyError(f"{path}: cannot be read as CSV ({exc}); give a UTF-8 CSV") from None
    if not rows:
        raise IdentifyError(f"{path}: no rows; give a header {','.join(CSV_COLUMNS)} and points")
    missing = [c for c in CSV_COLUMNS if c not in header]
    if missing:
        raise IdentifyError(
            f"{path}: column {missing[0]!r} is missing; the CSV needs {', '.join(CSV_COLUMNS)}"
        )
    cols = {c: [] for c in (*CSV_COLUMNS, "slip_sigma")}  # type: dict[str, list[float]]
    for line, row in enumerate(rows, start=2):
        for c in cols:
            text = row.get(c)
            if c == "slip_sigma" and (text is None or text == ""):
                cols[c].append(0.0)
                continue
            try:
                value = float(text) if text is not None else math.nan
            except ValueError:
                raise IdentifyError(
                    f"{path}: line {line}, {c}: {text!r} is not a number; fix the value"
                ) from None
            if not math.isfinite(value):
                raise IdentifyError(
                    f"{path}: line {line}, {c}: {text!r} is not finite; remove the row or fix it"
                )
            cols[c].append(value)
    return Points(
        np.array(cols["slip"]),
        np.array(cols["speed_mps"]),
        np.array(cols["mu"]),
        np.array(cols["slip_sigma"]),
    )


def write_points_csv(points: Points, path: str | Path) -> Path:
    """The points as a CSV that :func:`read_points_csv` reads back."""
    path = Path(path)
    with path.open("w", newline="", encoding="utf-8") as f:
        w = csv.writer(f)
        w.writerow((*CSV_COLUMNS, "slip_sigma"))
        for row in zip(points.slip, points.speed_mps, points.mu, points.slip_sigma):
            w.writerow([repr(float(x)) for x in row])
    return path
