#!/usr/bin/env bash
# Mutation testing of the pure core (model/, ecu/, sim/metrics.py) against the pure tests, with
# mutmut (configured in setup.cfg, [mutmut]). Not run by CI: hours on two cores, more than one
# sitting (--resume goes on from the verdicts kept in scripts/mutation_verdicts.json).
#
#   bash scripts/mutation.sh            # a fresh run, then the report
#   bash scripts/mutation.sh --resume   # go on where an interrupted run stopped, then the report;
#                                       # in a fresh clone, from scripts/mutation_verdicts.json
#   bash scripts/mutation.sh --sample N [SEED]  # a seeded random sample: N mutants from each of
#                                       # model/ and ecu/, N/4 from sim/metrics.py (minutes, not hours)
#   bash scripts/mutation.sh --sample-resume     # the sample's mutants not run yet, then its report
#   bash scripts/mutation.sh --report [--sample]  # the report of the last run only
#   bash scripts/mutation.sh --check-order  # the selection in a mutant's test order, unmutated
#
# The report (scripts/mutation_report.py) prints the score per package and every surviving
# mutant that scripts/mutation_equivalents.yaml does not explain, and writes docs/mutation.md.
set -euo pipefail
# mutmut swaps each function for a trampoline in Python: the kernel must run interpreted (the
# same source; model/jit.py) for a mutant of it to act
export MOTOABS_JIT=0
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
[ -x .venv/bin/python ] || bash scripts/setup_venv.sh
.venv/bin/python -c "import mutmut" 2>/dev/null || .venv/bin/pip install -q 'mutmut==3.8.1'
case "${1:-}" in
  --report) .venv/bin/python scripts/mutation_report.py "${@:2}"; exit ;;
  --check-order)
    # the mutation selection in the order a mutant runs it (cheapest first, test/conftest.py), on
    # the unmutated code (a mutant name that matches no function): an order that broke a test
    # would count as a kill
    [ -d mutants ] || { echo "mutation.sh: no mutants/ yet; run bash scripts/mutation.sh first" >&2; exit 2; }
    # shellcheck disable=SC2046
    cd mutants && MUTANT_UNDER_TEST=motoabs_ros.none.x_none__mutmut_1 ../.venv/bin/python -m pytest \
      -x -q -p no:randomly -p no:cacheprovider --no-cov --rootdir=. \
      $(../.venv/bin/python -c "import configparser; c = configparser.ConfigParser(); c.read('../setup.cfg'); print(c['mutmut']['pytest_add_cli_args_test_selection'])") \
      "${@:2}"
    exit ;;
  --sample)
    # a first run generates the mutants (a name that matches none: nothing else is run)
    [ -d mutants ] || .venv/bin/mutmut run --max-children "$(nproc)" "motoabs_ros.nothing*"
    .venv/bin/python scripts/mutation_sample.py "${2:?give N}" "${3:-0}" >/dev/null
    # shellcheck disable=SC2046
    .venv/bin/mutmut run --max-children "$(nproc)" $(cat mutants/sample.txt)
    .venv/bin/python scripts/mutation_report.py --sample
    exit ;;
  --sample-resume)
    # the sample's mutants whose status is "not checked", matched by their whole names (a
    # substring match would take mutmut_10..19 for mutmut_1)
    # shellcheck disable=SC2046
    .venv/bin/mutmut run --max-children "$(nproc)" $(.venv/bin/mutmut results --all true \
      | sed 's/^ *//' | awk -F': ' 'NR == FNR { s[$0]; next } ($1 in s) && $2 == "not checked" { print $1 }' \
        mutants/sample.txt -)
    .venv/bin/python scripts/mutation_report.py --sample
    exit ;;
  --resume)
    # a fresh clone has no mutants/: the saved verdicts go in first, and mutmut keeps those
    # whose function is unchanged (scripts/mutation_state.py)
    .venv/bin/python scripts/mutation_state.py restore
    status=0
    # the survivors not listed as equivalent first: tests may have been written for them since
    # (a mutant named is run again; the rest keep their verdicts)
    open=$(.venv/bin/python scripts/mutation_report.py --open-names 2>/dev/null || true)
    # shellcheck disable=SC2086
    [ -z "$open" ] || .venv/bin/mutmut run --max-children "$(nproc)" $open || status=$?
    [ "$status" -ne 0 ] || .venv/bin/mutmut run --max-children "$(nproc)" || status=$?
    .venv/bin/python scripts/mutation_state.py save
    [ "$status" -eq 0 ] || exit "$status" ;;
  *)
    rm -rf mutants
    status=0
    .venv/bin/mutmut run --max-children "$(nproc)" || status=$?
    .venv/bin/python scripts/mutation_state.py save
    [ "$status" -eq 0 ] || exit "$status" ;;
esac
.venv/bin/python scripts/mutation_report.py
