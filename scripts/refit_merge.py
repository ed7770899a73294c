"""Lay the two copies ``scripts/refit.sh`` calibrated together and compare them with config/.

The values a copy's calibration moved (against the unchanged copy ``base``): asphalt's tyre and
rider inputs from the asphalt copy; the slippery tyre, its rider inputs and every other value
(the ECU gains) from the slippery copy, as the refit of 2026-12-22 was laid together. Prints
each that differs from config/ with both figures; ``--write`` lays them into config/ (comments
kept). Exit 1 when values differ and were not written. The values of the rear-lift guard the
refit fitted are listed apart and never written: the guard became a pressure regulator after
the refit (``REPLACED``), and its gains are set in config/ecu.yaml with their reasons.

    python scripts/refit_merge.py WORK_DIR [--write]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

import calibrate  # scripts/calibrate.py: its files are this checkout's config/

from motoabs_ros.config import load_param_file
from motoabs_ros.ecu.ecu import ECU_FILE_LAYOUT, ECU_NODE
from motoabs_ros.model.plant import PLANT_FILE_LAYOUT, PLANT_NODE

#: Values the refit fitted for a guard that has since been replaced (ecu/lift.py): the
#: threshold guard's hold level and release gain. The regulator holds 2 % below the lift limit.
REPLACED = frozenset({"lift.hold_decel_mps2", "lift.excess_gain_per_mps2"})


def flat(root: Path, checked: bool = True) -> dict[str, Any]:
    """Every value of a tree's config/plant.yaml and config/ecu.yaml, by its flat name; checked
    against this checkout's parameters (the scratch trees hold the older checkout's, which may
    have names this one has replaced)."""
    return {
        **load_param_file(
            root / "config" / "plant.yaml", PLANT_NODE, PLANT_FILE_LAYOUT if checked else None
        ),
        **load_param_file(
            root / "config" / "ecu.yaml", ECU_NODE, ECU_FILE_LAYOUT if checked else None
        ),
    }


def merged(work: Path) -> dict[str, Any]:
    """The values the calibration moved: asphalt's from the asphalt copy, all others from the
    slippery copy."""
    base, a, s = (flat(work / side, checked=False) for side in ("base", "asphalt", "slippery"))
    out = {}
    for k, v in base.items():
        fitted = (a if "asphalt" in k else s)[k]
        if fitted != v:
            out[k] = fitted
    return out


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("work", type=Path, help="the folder scripts/refit.sh calibrated in")
    ap.add_argument("--write", action="store_true", help="lay the merged values into config/")
    args = ap.parse_args()
    new, now = merged(args.work), flat(calibrate.ROOT)
    for k in sorted(REPLACED & set(new)):
        print(f"{k:52} refit {new.pop(k)!r:>22}  (the guard it was fitted for is replaced)")
    differ = {k: v for k, v in new.items() if now.get(k) != v}
    for k, v in sorted(differ.items()):
        print(f"{k:52} config {now.get(k)!r:>22}  refit {v!r:>22}")
    print(f"{len(differ)} of the {len(new)} values the calibration moved differ from config/")
    if args.write and differ:
        calibrate.write(differ)
        print("written into config/")
        return 0
    return 1 if differ else 0


if __name__ == "__main__":
    sys.exit(main())
