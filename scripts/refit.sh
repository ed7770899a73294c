#!/usr/bin/env bash
# Re-run the calibration that gave config/ its tyres, rider inputs and four ECU gains
# (2026-12-22, README "Reproducing the paper"), from the checkout before it (git commit
# 90c897a: its code and its config), in two scratch copies of that tree, one per surface, and
# lay the two results together as they were laid: asphalt's tyre and rider inputs from the
# first, the slippery tyre, its rider inputs and the ECU gains from the second. Prints every
# value that differs from config/ (none when the run reproduces it); --write lays them into
# config/ instead. 5.5 minutes on two cores when quiet, about 12 shared (the two surfaces run
# side by side).
#
#   bash scripts/refit.sh [--write]
set -euo pipefail

BASE=90c897a
REPO="$(cd "$(dirname "$0")/.." && pwd)"
PY="${PYTHON:-$REPO/.venv/bin/python}"
WORK="$(mktemp -d)"
trap 'rm -rf "$WORK"' EXIT
STARTS="$REPO/scripts/calibration_starts"

for side in base asphalt slippery; do
  mkdir -p "$WORK/$side"
  git -C "$REPO" archive "$BASE" | tar -x -C "$WORK/$side"
done

calibrate() {  # calibrate SIDE ARGS...: scripts/calibrate.py in that copy, on its own code
  local side=$1
  shift
  (cd "$WORK/$side" && PYTHONPATH="$WORK/$side" "$PY" scripts/calibrate.py "$@" --write \
    > "$WORK/$side.log" 2>&1) || { echo "refit: $side failed:"; tail -5 "$WORK/$side.log"; exit 1; }
}

(
  calibrate asphalt tyre --start "$STARTS/asphalt.json" --iterations 300
  calibrate asphalt riders --rows t3_asphalt_65_off_high t3_asphalt_65_off_moderate \
    t3_asphalt_70_off_moderate t4_asphalt_65_off_low t4_asphalt_65_p1r4_moderate
) &
asphalt=$!
(
  calibrate slippery shared --iterations 700 --seed 2 --start "$STARTS/slippery.json"
  calibrate slippery riders --rows t3_slippery_45_off_high t3_slippery_45_off_moderate \
    t3_slippery_50_off_moderate t4_slippery_45_off_low
) &
slippery=$!
wait "$asphalt"
wait "$slippery"

"$PY" "$REPO/scripts/refit_merge.py" "$WORK" "$@"
