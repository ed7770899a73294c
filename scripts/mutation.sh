#!/usr/bin/env bash
# Mutation testing of the pure core (model/, ecu/, sim/metrics.py) against the pure tests, with
# mutmut (configured in setup.cfg, [mutmut]). Not run by CI: about an hour on two cores.
#
#   bash scripts/mutation.sh            # a fresh run, then the report
#   bash scripts/mutation.sh --resume   # go on where an interrupted run stopped, then the report
#   bash scripts/mutation.sh --report   # the report of the last run only
#
# The report (scripts/mutation_report.py) prints the score per package and every surviving
# mutant that scripts/mutation_equivalents.yaml does not explain, and writes docs/mutation.md.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
[ -x .venv/bin/python ] || bash scripts/setup_venv.sh
.venv/bin/python -c "import mutmut" 2>/dev/null || .venv/bin/pip install -q 'mutmut==3.8.1'
case "${1:-}" in
  --report) ;;
  --resume) .venv/bin/mutmut run --max-children "$(nproc)" ;;
  *) rm -rf mutants && .venv/bin/mutmut run --max-children "$(nproc)" ;;
esac
.venv/bin/python scripts/mutation_report.py
