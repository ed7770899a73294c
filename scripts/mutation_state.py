"""Keep mutmut's verdicts in the repository, so that a mutation run can go on from a fresh clone.

mutmut keeps each mutant's verdict in ``mutants/<source>.meta``, beside the hash of the function
it mutates; ``mutants/`` is a work directory (git-ignored, gone with the clone). The full run
takes longer than one sitting, so this script carries the verdicts over:

    python scripts/mutation_state.py save     # mutants/**/*.meta -> scripts/mutation_verdicts.json
    python scripts/mutation_state.py restore  # the reverse, for files mutants/ holds no meta of

mutmut itself decides what still stands: when it generates the mutants of a file, it keeps a
restored verdict only where the function's hash is unchanged and runs every other mutant again
(``create_mutants_for_file``). A source file whose function changed since the save therefore
loses that function's verdicts and nothing else.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
MUTANTS = REPO / "mutants"
VERDICTS = REPO / "scripts" / "mutation_verdicts.json"


class StateError(Exception):
    """A verdicts file or a work directory this script cannot use."""


def collect(mutants: Path = MUTANTS) -> dict[str, dict[str, dict[str, object]]]:
    """Each source file's verdicts and function hashes, keyed by its path in the repository."""
    state: dict[str, dict[str, dict[str, object]]] = {}
    for meta in sorted(mutants.rglob("*.py.meta")):
        try:
            data = json.loads(meta.read_text())
            verdicts = data["exit_code_by_key"]
            hashes = data.get("hash_by_function_name", {})
        except (OSError, ValueError, KeyError) as exc:
            raise StateError(f"{meta}: not a mutmut meta file ({exc}); run mutmut again") from exc
        source = meta.relative_to(mutants).as_posix()[: -len(".meta")]
        state[source] = {"exit_code_by_key": dict(sorted(verdicts.items())), "hashes": hashes}
    return state


def save(mutants: Path = MUTANTS, out: Path = VERDICTS) -> int:
    """Write the verdicts of ``mutants`` to ``out``; the number of mutants with a verdict."""
    state = collect(mutants)
    if not state:
        raise StateError(
            f"no mutmut meta files under {mutants}: run bash scripts/mutation.sh first"
        )
    out.write_text(json.dumps(state, indent=1, sort_keys=True) + "\n")
    return sum(
        v is not None
        for file in state.values()
        for v in file["exit_code_by_key"].values()  # type: ignore[union-attr]
    )


def restore(source: Path = VERDICTS, mutants: Path = MUTANTS) -> int:
    """Write a meta file for every saved source file that ``mutants`` has none of; the number of
    verdicts written (mutmut then drops those of changed functions)."""
    try:
        state = json.loads(source.read_text())
    except FileNotFoundError:
        return 0
    except ValueError as exc:
        raise StateError(f"{source}: not JSON ({exc}); restore it from git") from exc
    written = 0
    for path, file in state.items():
        meta = mutants / f"{path}.meta"
        if meta.exists():
            continue
        meta.parent.mkdir(parents=True, exist_ok=True)
        meta.write_text(
            json.dumps(
                {
                    "exit_code_by_key": file["exit_code_by_key"],
                    "hash_by_function_name": file["hashes"],
                    "type_check_error_by_key": {},
                    "durations_by_key": {},
                    "estimated_durations_by_key": {},
                }
            )
        )
        written += sum(v is not None for v in file["exit_code_by_key"].values())
    return written


def main(argv: list[str]) -> int:
    if argv not in (["save"], ["restore"]):
        print("usage: python scripts/mutation_state.py save|restore", file=sys.stderr)
        return 2
    try:
        if argv == ["save"]:
            print(f"{save()} verdicts saved to {VERDICTS.relative_to(REPO)}")
        else:
            print(f"{restore()} verdicts restored into {MUTANTS.relative_to(REPO)}/")
    except StateError as exc:
        print(f"mutation_state: {exc}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
