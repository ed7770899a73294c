"""Mutation testing of the compiled path: physics mutants run with the kernel compiled (a
developer tool, not run by CI).

mutmut swaps each function for a Python trampoline, so its run (``scripts/mutation.sh``) has
the kernel interpreted (``MOTOABS_JIT=0``) and never sees what numba compiles. Here the
functions the kernel compiles (each ``f = kernel(f)`` in ``motoabs_ros/model/``) are mutated in
a copy of the repository, one mutant per copy, and mutmut's tests (``setup.cfg``, without the
sweeps it leaves out of a mutant's run, ``test/conftest.py``) run against it with the kernel
compiled into a fresh numba cache (``NUMBA_CACHE_DIR`` of its own). The operators are mutmut's
arithmetic and comparison ones: ``+``/``-`` and ``*``/``/`` swapped, ``<``/``<=`` and ``>``/``>=``
swapped, a number plus one, a unary minus dropped. A mutant is killed when a test
fails or hangs (past three times the unmutated run plus a minute); the unmutated copy must pass
first, or nothing is scored.

Usage: python scripts/mutation_compiled.py [--sample N] [--seed S] [--jobs J] [--list | --report]
Writes scripts/mutation_compiled.json and the compiled-path section of docs/mutation.md
(``--report``: the section again from the saved results, after an equivalent is listed).
"""

from __future__ import annotations

import argparse
import ast
import concurrent.futures
import json
import os
import random
import shutil
import subprocess
import sys
import tempfile
import time
from dataclasses import asdict, dataclass
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
MODEL = REPO / "motoabs_ros" / "model"
RESULTS = REPO / "scripts" / "mutation_compiled.json"
#: Surviving mutants that no test can see, each with the reason (name: reason).
EQUIVALENTS = REPO / "scripts" / "mutation_compiled_equivalents.yaml"
PAGE = REPO / "docs" / "mutation.md"
#: Set for a mutant's run: test/conftest.py then runs the tests cheapest first and leaves out
#: the sweeps of many stops, as under mutmut (any name with ``__mutmut_`` in it).
MUTANT_ENV = "compiled.path__mutmut_0"


def mutmut_tests() -> list[str]:
    """The tests (and deselections) mutmut runs a mutant against (setup.cfg, ``[mutmut]``):
    the same selection on both paths, so their scores compare."""
    import configparser

    cfg = configparser.ConfigParser()
    cfg.read(REPO / "setup.cfg")
    return cfg["mutmut"]["pytest_add_cli_args_test_selection"].split()


#: What a copy of the repository needs for those tests.
COPIED = ("motoabs_ros", "test", "config", "scripts", "pytest.ini", "setup.cfg", "package.xml")
SECTION = "## Compiled path"
SWAP_BIN = {ast.Add: ("+", "-"), ast.Sub: ("-", "+"), ast.Mult: ("*", "/"), ast.Div: ("/", "*")}
SWAP_CMP = {ast.Lt: ("<", "<="), ast.LtE: ("<=", "<"), ast.Gt: (">", ">="), ast.GtE: (">=", ">")}


@dataclass(frozen=True)
class Mutant:
    """One edit of a compiled function: the file, byte span and replacement text."""

    file: str  # relative to the repository
    function: str
    line: int
    column: int  # of the edit, in bytes from the line's start
    start: int  # byte offsets in the file
    end: int
    old: str
    new: str

    @property
    def name(self) -> str:
        return (
            f"{Path(self.file).stem}.{self.function}:{self.line}:{self.column}:"
            f"{self.old}->{self.new}"
        )


def compiled_functions(tree: ast.Module) -> set[str]:
    """The names a module hands to the kernel (``f = kernel(f)`` at module level)."""
    names = set()
    for node in tree.body:
        if (
            isinstance(node, ast.Assign)
            and isinstance(node.value, ast.Call)
            and isinstance(node.value.func, ast.Name)
            and node.value.func.id == "kernel"
            and len(node.targets) == 1
            and isinstance(node.targets[0], ast.Name)
        ):
            names.add(node.targets[0].id)
    return names


def _offsets(source: bytes) -> list[int]:
    """The byte offset at which each line (1-based, index 0 unused) starts."""
    starts = [0, 0]
    for i, byte in enumerate(source):
        if byte == 0x0A:
            starts.append(i + 1)
    return starts


def _operator_span(source: bytes, lo: int, hi: int, token: str) -> tuple[int, int] | None:
    """Where ``token`` stands between two operands (``lo``..``hi``), outside brackets' insides
    and comments; ``*`` is not half of ``**``."""
    text = source[lo:hi].decode()
    i = 0
    while i < len(text):
        if text[i] == "#":
            i = text.find("\n", i)
            if i < 0:
                return None
            continue
        if text.startswith(token, i):
            after = text[i + len(token) : i + len(token) + 1]
            before = text[i - 1 : i] if i else ""
            if token in ("*", "/") and (after == token or before == token):
                i += 1
                continue
            if token in ("<", ">") and after == "=":
                i += 1
                continue
            start = lo + len(text[:i].encode())
            return start, start + len(token.encode())
        i += 1
    return None


def mutants_of(path: Path) -> list[Mutant]:
    """Every mutant of the compiled functions of one module, in source order."""
    source = path.read_bytes()
    tree = ast.parse(source)
    starts = _offsets(source)
    rel = path.relative_to(REPO).as_posix()
    wanted = compiled_functions(tree)
    out: list[Mutant] = []

    def at(line: int, col: int) -> int:
        return starts[line] + col

    for fn in tree.body:
        if not (isinstance(fn, ast.FunctionDef) and fn.name in wanted):
            continue
        body = fn.body[1:] if ast.get_docstring(fn) is not None else fn.body
        for stmt in body:
            for node in ast.walk(stmt):
                spans: list[tuple[int, int, str, str]] = []
                if isinstance(node, ast.BinOp) and type(node.op) in SWAP_BIN:
                    old, new = SWAP_BIN[type(node.op)]
                    lo = at(node.left.end_lineno or 0, node.left.end_col_offset or 0)
                    hi = at(node.right.lineno, node.right.col_offset)
                    span = _operator_span(source, lo, hi, old)
                    if span:
                        spans.append((*span, old, new))
                elif isinstance(node, ast.Compare) and len(node.ops) == 1:
                    pair = SWAP_CMP.get(type(node.ops[0]))
                    if pair:
                        lo = at(node.left.end_lineno or 0, node.left.end_col_offset or 0)
                        hi = at(node.comparators[0].lineno, node.comparators[0].col_offset)
                        span = _operator_span(source, lo, hi, pair[0])
                        if span:
                            spans.append((*span, *pair))
                elif (
                    isinstance(node, ast.Constant)
                    and isinstance(node.value, (int, float))
                    and not isinstance(node.value, bool)
                ):
                    lo = at(node.lineno, node.col_offset)
                    hi = at(node.end_lineno or 0, node.end_col_offset or 0)
                    spans.append((lo, hi, source[lo:hi].decode(), repr(node.value + 1)))
                elif isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.USub):
                    lo = at(node.lineno, node.col_offset)
                    if source[lo : lo + 1] == b"-":
                        spans.append((lo, lo + 1, "-", ""))
                for lo, hi, old, new in spans:
                    line = source[:lo].count(b"\n") + 1
                    out.append(Mutant(rel, fn.name, line, lo - starts[line], lo, hi, old, new))
    return out


def all_mutants() -> list[Mutant]:
    """Every mutant of every compiled function of the model, file by file."""
    return [m for path in sorted(MODEL.glob("*.py")) for m in mutants_of(path)]


def sample(mutants: list[Mutant], n: int, seed: int) -> list[Mutant]:
    """A seeded random sample of ``n`` mutants (all of them when ``n`` is not smaller)."""
    if n >= len(mutants):
        return list(mutants)
    return sorted(random.Random(seed).sample(mutants, n), key=lambda m: (m.file, m.start))


def copy_repo(into: Path) -> Path:
    """A copy of what the tests need, without bytecode or numba caches."""
    for name in COPIED:
        src = REPO / name
        if src.is_dir():
            shutil.copytree(src, into / name, ignore=shutil.ignore_patterns("__pycache__"))
        else:
            shutil.copy2(src, into / name)
    return into


def apply(mutant: Mutant, root: Path) -> None:
    """Write the mutant's edit into the copy at ``root``."""
    path = root / mutant.file
    source = path.read_bytes()
    assert source[mutant.start : mutant.end].decode() == mutant.old, mutant.name
    path.write_bytes(source[: mutant.start] + mutant.new.encode() + source[mutant.end :])


def run_tests(root: Path, timeout_s: float) -> tuple[str, float]:
    """The tests in the copy at ``root``, the kernel compiled into a cache of its own: 'passed',
    'failed' or 'timeout', and the seconds they took."""
    env = dict(
        os.environ,
        MOTOABS_JIT="1",
        NUMBA_CACHE_DIR=str(root / ".numba"),
        MUTANT_UNDER_TEST=MUTANT_ENV,
    )
    env.pop("NUMBA_DISABLE_JIT", None)
    cmd = [sys.executable, "-m", "pytest", "-x", "-q", "-p", "no:randomly", "-p",
           "no:cacheprovider", "--no-cov", *mutmut_tests()]  # fmt: skip
    t0 = time.monotonic()
    try:
        res = subprocess.run(
            cmd, cwd=root, env=env, capture_output=True, text=True, timeout=timeout_s
        )
    except subprocess.TimeoutExpired:
        return "timeout", time.monotonic() - t0
    return ("passed" if res.returncode == 0 else "failed"), time.monotonic() - t0


def try_mutant(mutant: Mutant, timeout_s: float) -> dict:
    """Run one mutant in a fresh copy; its record for the results file."""
    with tempfile.TemporaryDirectory(prefix="motoabs-mutant-") as tmp:
        root = copy_repo(Path(tmp))
        apply(mutant, root)
        outcome, seconds = run_tests(root, timeout_s)
    status = {"passed": "survived", "failed": "killed", "timeout": "timeout"}[outcome]
    return {**asdict(mutant), "name": mutant.name, "status": status, "seconds": round(seconds, 1)}


def section(results: dict) -> list[str]:
    """The compiled-path section of docs/mutation.md, from the results file's contents."""
    import yaml

    records = results["mutants"]
    equivalent = yaml.safe_load(EQUIVALENTS.read_text()) or {} if EQUIVALENTS.exists() else {}
    killed = sum(r["status"] in ("killed", "timeout") for r in records)
    survived = [r for r in records if r["status"] == "survived"]
    survivors = [r for r in survived if r["name"] not in equivalent]
    same = [r for r in survived if r["name"] in equivalent]
    scored = killed + len(survivors)
    lo, hi = _wilson(killed, scored)
    lines = [
        SECTION,
        "",
        "mutmut runs the kernel interpreted (the table above is that path); here",
        "`scripts/mutation_compiled.py` mutates the functions the kernel compiles",
        "(`f = kernel(f)` in `model/`) in a copy of the repository, one mutant a copy, and runs",
        "mutmut's tests against it with the kernel compiled into a fresh numba cache. A seeded",
        f"sample of {len(records)} of the {results['of']} mutants (`python "
        f"scripts/mutation_compiled.py --sample {len(records)} --seed {results['seed']}`);",
        "operators `+`/`-`, `*`/`/`, `<`/`<=`, `>`/`>=`, a number plus one, a unary minus",
        "dropped. Equivalent mutants (their reasons in",
        "`scripts/mutation_compiled_equivalents.yaml`) are left out of the score, as above.",
        "",
        "| path | mutants | killed | of them timeout | survived | equivalent | score "
        "| 95 % interval |",
        "|---|---:|---:|---:|---:|---:|---:|---|",
        f"| compiled (`model/` kernel) | {len(records)} | {killed} | "
        f"{sum(r['status'] == 'timeout' for r in records)} | {len(survivors)} | {len(same)} | "
        f"{100 * killed / scored if scored else 0:.1f} % | {100 * lo:.1f}-{100 * hi:.1f} % |",
        "",
    ]
    if survivors:
        lines += [f"Surviving compiled-path mutants ({len(survivors)}):", ""]
        lines += [f"- `{r['name']}`" for r in survivors]
        lines.append("")
    if same:
        lines += [f"Equivalent compiled-path mutants ({len(same)}):", ""]
        lines += [f"- `{r['name']}`: {equivalent[r['name']]}" for r in same]
        lines.append("")
    return lines


def _wilson(k: int, n: int, z: float = 1.96) -> tuple[float, float]:
    """The 95 % Wilson score interval of k successes in n trials."""
    if n == 0:
        return 0.0, 1.0
    p = k / n
    mid = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z / (1 + z * z / n) * ((p * (1 - p) / n + z * z / (4 * n * n)) ** 0.5)
    return max(0.0, mid - half), min(1.0, mid + half)


def write_section(page: Path = PAGE, results_file: Path = RESULTS) -> None:
    """Put the compiled-path section into the page, in place of an earlier one (the section runs
    to the next ``## `` heading or the end)."""
    if not results_file.exists():
        return
    new = section(json.loads(results_file.read_text()))
    lines = page.read_text().splitlines() if page.exists() else []
    if SECTION in lines:
        i = lines.index(SECTION)
        j = next((k for k in range(i + 1, len(lines)) if lines[k].startswith("## ")), len(lines))
        lines[i:j] = new
    else:
        lines += ["", *new]
    page.write_text("\n".join(lines).rstrip("\n") + "\n")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sample", type=int, default=40, help="mutants to run (default 40)")
    parser.add_argument("--seed", type=int, default=1, help="the sample's seed (default 1)")
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 1, help="mutants at once")
    parser.add_argument("--list", action="store_true", help="print every mutant and stop")
    parser.add_argument("--report", action="store_true", help="rewrite the page's section only")
    args = parser.parse_args(argv)
    if args.report:
        if not RESULTS.exists():
            print("mutation_compiled: no results yet; run it without --report", file=sys.stderr)
            return 2
        write_section()
        print("\n".join(section(json.loads(RESULTS.read_text()))))
        return 0
    everyone = all_mutants()
    if args.list:
        print("\n".join(m.name for m in everyone))
        print(f"{len(everyone)} mutants of the compiled functions")
        return 0
    chosen = sample(everyone, args.sample, args.seed)
    with tempfile.TemporaryDirectory(prefix="motoabs-unmutated-") as tmp:
        outcome, baseline_s = run_tests(copy_repo(Path(tmp)), timeout_s=3600)
    if outcome != "passed":
        print(
            "mutation_compiled: the unmutated copy fails its tests; fix them first",
            file=sys.stderr,
        )
        return 1
    timeout_s = 3 * baseline_s + 60
    print(f"unmutated: passed in {baseline_s:.0f} s; {len(chosen)} of {len(everyone)} mutants")
    records = []
    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, args.jobs)) as pool:
        futures = [pool.submit(try_mutant, m, timeout_s) for m in chosen]
        for done in concurrent.futures.as_completed(futures):
            rec = done.result()
            records.append(rec)
            print(f"{len(records):3d}/{len(chosen)} {rec['status']:8s} {rec['seconds']:6.1f} s  "
                  f"{rec['name']}", flush=True)  # fmt: skip
    records.sort(key=lambda r: (r["file"], r["start"]))
    results = {"seed": args.seed, "of": len(everyone), "tests": " ".join(mutmut_tests()),
               "baseline_s": round(baseline_s, 1), "mutants": records}  # fmt: skip
    RESULTS.write_text(json.dumps(results, indent=1) + "\n")
    write_section()
    print("\n".join(section(results)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
