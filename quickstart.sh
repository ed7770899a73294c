#!/usr/bin/env bash
# Fresh clone -> set up .venv and run the main job.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
bash "$here/scripts/setup_venv.sh"
exec "$here/.venv/bin/motoabs" paper "$@"
