"""Roads whose grip changes along the way: segments by distance, each a surface and a grip scale.

A road is written ``SURFACE[*SCALE][:LENGTH_M],...``: ``asphalt`` (one surface for the whole
stop), ``asphalt:8,slippery`` (dry asphalt for 8 m, then the slippery floor to the end),
``asphalt*0.8:8,slippery*1.1``. The last segment runs to the end of the road and has no length.
A scale multiplies the whole adhesion curve of its surface (peak, slide and slope alike), as a
wet or worn patch of the same surface does to first order. The plant's tyre follows the segment
under the front contact patch; the ECU is never told (docs/model.md s. 11).
"""

from __future__ import annotations

import math
import re
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from ..errors import ConfigError

#: A grip scale outside this range is no longer the same surface (and 0 is no road at all).
MU_SCALE_RANGE = (0.05, 3.0)
_SEGMENT = re.compile(
    r"^(?P<surface>[A-Za-z_][A-Za-z0-9_]*)(?:\*(?P<scale>[^:]+))?(?::(?P<length>.+))?$"
)


@dataclass(frozen=True)
class Segment:
    """One stretch of road: a surface (a key of the plant config's ``tyre.*``), the factor its
    adhesion is scaled by, and its length in metres (None for the last: to the end)."""

    surface: str
    mu_scale: float = 1.0
    length_m: float | None = None

    def text(self) -> str:
        """The segment as it is written in a road."""
        scale = "" if self.mu_scale == 1.0 else f"*{self.mu_scale:g}"
        length = "" if self.length_m is None else f":{self.length_m:g}"
        return f"{self.surface}{scale}{length}"


@dataclass(frozen=True)
class Road:
    """Segments in the order the bike meets them, from the point where the rider starts braking."""

    segments: tuple[Segment, ...]

    @property
    def starts_m(self) -> tuple[float, ...]:
        """Distance from the start at which each segment begins, m."""
        out, at = [], 0.0
        for seg in self.segments:
            out.append(at)
            at += seg.length_m if seg.length_m is not None else math.inf
        return tuple(out)

    def text(self) -> str:
        """The road as it is written (``asphalt:8,slippery``)."""
        return ",".join(s.text() for s in self.segments)

    @property
    def surfaces(self) -> tuple[str, ...]:
        """The surfaces of the segments, in order (repeats kept)."""
        return tuple(s.surface for s in self.segments)


def _number(text: str, what: str, where: str, road: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise ConfigError(
            f"{where}road {road!r}: {what} {text!r} is not a number; write e.g. asphalt*0.8:8"
        ) from None
    if not math.isfinite(value):
        raise ConfigError(f"{where}road {road!r}: {what} {text!r} is not finite; give a number")
    return value


def parse_road(
    text: str, surfaces: Mapping[str, Any], mu_scale: float = 1.0, where: str = ""
) -> Road:
    """Read a road written ``SURFACE[*SCALE][:LENGTH_M],...``; ``mu_scale`` multiplies every
    segment's own scale. Raises a one-line ConfigError naming the bad part and the fix."""
    lo, hi = MU_SCALE_RANGE
    if not lo <= mu_scale <= hi:
        raise ConfigError(f"{where}mu_scale: {mu_scale!r} is out of range; accepted {lo} to {hi}")
    parts = [p.strip() for p in text.split(",")]
    if not text.strip() or any(not p for p in parts):
        raise ConfigError(
            f"{where}road {text!r}: an empty segment; write SURFACE[*SCALE][:LENGTH_M] separated "
            "by ',' (e.g. asphalt:8,slippery)"
        )
    segments = []
    for i, part in enumerate(parts):
        m = _SEGMENT.match(part)
        if m is None:
            raise ConfigError(
                f"{where}road {text!r}: cannot read segment {part!r}; write "
                "SURFACE[*SCALE][:LENGTH_M] (e.g. asphalt*0.8:8)"
            )
        surface = m["surface"]
        if surface not in surfaces:
            raise ConfigError(
                f"{where}road {text!r}: unknown surface {surface!r}; accepted: "
                f"{', '.join(surfaces)}"
            )
        scale = 1.0 if m["scale"] is None else _number(m["scale"], "scale", where, text)
        if not lo <= scale * mu_scale <= hi:
            raise ConfigError(
                f"{where}road {text!r}: grip scale {scale * mu_scale:g} of {part!r} is out of "
                f"range; accepted {lo} to {hi}"
            )
        length = None if m["length"] is None else _number(m["length"], "length", where, text)
        last = i == len(parts) - 1
        if length is not None and last:
            raise ConfigError(
                f"{where}road {text!r}: the last segment {part!r} has a length; it runs to the "
                "end of the road, drop ':LENGTH'"
            )
        if length is None and not last:
            raise ConfigError(
                f"{where}road {text!r}: segment {part!r} has no length; give it one in metres "
                f"({part}:8) or make it the last"
            )
        if length is not None and length <= 0.0:
            raise ConfigError(
                f"{where}road {text!r}: segment {part!r} has length {length:g} m; give a "
                "positive length"
            )
        segments.append(Segment(surface, scale * mu_scale, length))
    return Road(tuple(segments))
