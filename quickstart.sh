#!/usr/bin/env bash
# Fresh clone -> set up .venv, then the main job: the default stop through the ROS 2 graph
# (plant, ECU and logger nodes, lockstep clock), recorded to a new bag under bags/.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
bash "$here/scripts/setup_venv.sh"
cd "$here"
exec "$here/.venv/bin/motoabs" run "$@"
