"""The mutation score of the last ``mutmut run`` and its surviving mutants (a developer tool).

Reads mutmut's results (``mutmut results --all true``) and each survivor's diff
(``mutmut show``), takes out the survivors that ``scripts/mutation_equivalents.yaml`` declares
equivalent (a change no test can see, with the reason), prints the score per package and writes
``docs/mutation.md``. Killed counts timeouts (the mutant hung a test) as killed; "no tests"
(a function no pure test calls) counts as survived.

With ``--sample`` the score is that of the mutants in ``mutants/sample.txt``
(scripts/mutation_sample.py), given with its 95 % Wilson interval.

Usage: python scripts/mutation_report.py [--sample [--sample-file F]] [--out PAGE]
(after bash scripts/mutation.sh); with --open-names only the names of the open survivors.
"""

from __future__ import annotations

import math
import re
import subprocess
import sys
from collections import Counter, defaultdict
from pathlib import Path

import yaml

REPO = Path(__file__).resolve().parent.parent
MUTMUT = [str(REPO / ".venv" / "bin" / "mutmut")]
EQUIVALENTS = REPO / "scripts" / "mutation_equivalents.yaml"
OUT = REPO / "docs" / "mutation.md"
KILLED = {"killed", "timeout"}
TARGET = 0.85


def results() -> dict[str, str]:
    """mutant name -> status."""
    text = subprocess.run(
        [*MUTMUT, "results", "--all", "true"], cwd=REPO, capture_output=True, text=True, check=True
    ).stdout
    out = {}
    for line in text.splitlines():
        name, sep, status = line.strip().rpartition(": ")
        if sep:
            out[name] = status
    return out


def package(name: str) -> str:
    """``model``, ``ecu`` or ``sim/metrics.py`` of a mutant name."""
    parts = name.split(".")
    return "sim/metrics.py" if parts[1] == "sim" else parts[1]


def where(name: str) -> str:
    """module:function of a mutant name (``motoabs_ros.model.road.x_parse_road__mutmut_3``)."""
    module, _, func = name.partition(".x")
    func = re.sub(r"__mutmut_\d+$", "", func).strip("_").replace("ǁ", ".").strip(".")
    return f"{module.removeprefix('motoabs_ros.')}:{func}"


def diff(name: str) -> str:
    """The changed lines of a mutant, as ``- old`` / ``+ new``."""
    text = subprocess.run([*MUTMUT, "show", name], cwd=REPO, capture_output=True, text=True).stdout
    lines = [
        ln for ln in text.splitlines() if ln[:1] in "+-" and not ln.startswith(("+++", "---"))
    ]
    return " / ".join(ln[0] + " " + ln[1:].strip() for ln in lines)[:200]


def wilson(k: int, n: int, z: float = 1.96) -> tuple[float, float]:
    """The 95 % Wilson interval of a share k / n."""
    if n == 0:
        return 0.0, 1.0
    p = k / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return centre - half, centre + half


def main() -> int:
    status = results()
    if not status:
        print("no mutmut results: run bash scripts/mutation.sh first", file=sys.stderr)
        return 2
    args = sys.argv[1:]
    sampled = "--sample" in args
    sample_file = REPO / "mutants" / "sample.txt"
    out = OUT
    if "--out" in args:  # another page than docs/mutation.md (a second sample's)
        out = Path(args[args.index("--out") + 1])
    if "--sample-file" in args:  # another sample than the last one drawn
        sample_file = Path(args[args.index("--sample-file") + 1])
    mutants = set(status)  # every mutant of the code as it is, before a sample narrows them
    if sampled:
        names = set(sample_file.read_text().split())
        status = {k: v for k, v in status.items() if k in names}
    equivalent: dict[str, str] = (
        yaml.safe_load(EQUIVALENTS.read_text()) or {} if EQUIVALENTS.exists() else {}
    )
    counts: dict[str, Counter[str]] = defaultdict(Counter)
    open_survivors: list[str] = []
    counted: dict[str, str] = {}  # the listed equivalents that survived in this selection
    # listed as equivalent, yet a test kills them or no such mutant exists: the entry is wrong
    stale = [name for name in equivalent if name not in mutants]
    for name, st in sorted(status.items()):
        pkg = package(name)
        if st in KILLED:
            counts[pkg]["killed"] += 1
            counts[pkg]["timeout"] += st == "timeout"
            if name in equivalent:
                stale.append(name)
        elif st in ("survived", "no tests"):
            if name in equivalent:
                counts[pkg]["equivalent"] += 1
                counted[name] = equivalent[name]
            else:
                counts[pkg]["survived"] += 1
                open_survivors.append(name)
        else:  # not checked, skipped, suspicious, segfault: not scored
            counts[pkg][st] += 1
    if "--open-names" in args:  # the survivors to run again (a test may have been written since)
        print("\n".join(open_survivors))
        return 0
    how = (
        f"a seeded random sample of {len(status)} mutants (`bash scripts/mutation.sh --sample`)"
        if sampled
        else "every mutant (`bash scripts/mutation.sh`)"
    )
    lines = [
        "# Mutation testing",
        "",
        "mutmut over `model/`, `ecu/` and `sim/metrics.py` against the pure tests (configuration",
        "in `setup.cfg`, `[mutmut]`; the sweeps of many stops that `test/conftest.py` names in",
        "`LEFT_OUT_UNDER_A_MUTANT` are left out of a mutant's run since the run's sixth sitting,",
        "so that a survivor costs seconds, not minutes; a kill is one either way, and a mutant",
        "only they would kill is a survivor here). Written by `scripts/mutation_report.py` from",
        f"the last run, of {how}. Score = killed / (killed + survived), killed including the",
        "mutants that made a test hang (timeout); equivalent mutants (listed with their",
        "reasons in `scripts/mutation_equivalents.yaml`) are left out of both; the interval is",
        f"the score's 95 % Wilson interval. Target: {TARGET:.0%} in `model/` and `ecu/`.",
        "'Not run': mutants the run did not reach (mutmut runs the cheapest first; `--resume` or",
        "`--sample-resume` goes on), so a score with mutants not run is not yet the whole one.",
        "",
        "| package | mutants | killed | of them timeout | survived | equivalent | not run | score "
        "| 95 % interval |",
        "|---|---:|---:|---:|---:|---:|---:|---:|---|",
    ]
    scores = {}
    for pkg in sorted(counts):
        c = counts[pkg]
        scored = c["killed"] + c["survived"]
        scores[pkg] = c["killed"] / scored if scored else 0.0
        other = sum(
            v for k, v in c.items() if k not in ("killed", "timeout", "survived", "equivalent")
        )
        lo, hi = wilson(c["killed"], scored)
        lines.append(
            f"| `{pkg}` | {sum(c.values()) - c['timeout']} | {c['killed']} | {c['timeout']} | "
            f"{c['survived']} | {c['equivalent']} | {other} | {100 * scores[pkg]:.1f} % | "
            f"{100 * lo:.1f}-{100 * hi:.1f} % |"
        )
    lines += ["", f"## Surviving mutants ({len(open_survivors)})", ""]
    by_place: dict[str, list[str]] = defaultdict(list)
    for name in open_survivors:
        by_place[where(name)].append(name)
    for place, names in sorted(by_place.items()):
        lines.append(f"- `{place}` ({len(names)})")
        for name in names:
            lines.append(f"  - `{name.rsplit('__', 1)[-1]}`: `{diff(name)}`")
    if stale:
        lines += ["", f"## Listed as equivalent, but killed or gone ({len(stale)})", ""]
        lines += [f"- `{name}`: remove the entry" for name in sorted(stale)]
    if counted:
        lines += ["", f"## Equivalent mutants ({len(counted)})", ""]
        for name, why in sorted(counted.items()):
            lines.append(f"- `{name}`: {why}")
    out.write_text("\n".join(lines) + "\n")
    if out == OUT:  # the page keeps the compiled path's section (scripts/mutation_compiled.py)
        sys.path.insert(0, str(REPO / "scripts"))
        import mutation_compiled

        mutation_compiled.write_section(out)
    for pkg, score in sorted(scores.items()):
        c = counts[pkg]
        lo, hi = wilson(c["killed"], c["killed"] + c["survived"])
        print(
            f"{pkg:16s} {100 * score:5.1f} % killed ({c['killed']} of "
            f"{c['killed'] + c['survived']}, 95 % interval {100 * lo:.1f}-{100 * hi:.1f} %; "
            f"{c['equivalent']} equivalent, {c['not checked']} not checked)"
        )
    print(f"{len(open_survivors)} surviving mutants listed in {out}")
    if stale:
        print(f"{len(stale)} listed as equivalent but killed or gone (remove them): {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
