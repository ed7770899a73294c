"""JSON as every reader takes it: what the commands print and write (``--json``, ``<bag>.json``,
``summary.json``).

A figure that is undefined for a stop (the slip statistics of a stop in which ABS never acted)
is NaN inside the package; Python's ``json`` would write it as the bare word ``NaN``, which is
not JSON (``jq`` and most other readers refuse it). Here it is written as ``null``.
"""

from __future__ import annotations

import json
import math
from typing import Any

__all__ = ["finite", "json_text"]


def finite(value: Any) -> Any:
    """``value`` with every NaN or infinite float inside it (mappings, lists, tuples) as None."""
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, dict):
        return {k: finite(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [finite(v) for v in value]
    return value


def json_text(value: Any, indent: int | None = None) -> str:
    """Standard JSON of ``value`` (non-finite floats as null)."""
    return json.dumps(finite(value), indent=indent, allow_nan=False)
