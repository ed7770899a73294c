"""Draw a seeded random sample of mutmut's mutants, stratified by package (a developer tool).

The full run of scripts/mutation.sh takes hours on two cores; a sample of a few hundred mutants a
package estimates the score (its 95 % interval is printed by scripts/mutation_report.py) in well
under an hour. Writes the names, one a line, to mutants/sample.txt and prints them.

Usage: python scripts/mutation_sample.py N [SEED [EXCLUDE]]   (N mutants from each of model/ and
ecu/, N / 4 from sim/metrics.py; none of those named in the file EXCLUDE: a second sample,
disjoint from a first whose survivors were answered by new tests, estimates the tests as they
are now, where the first, answered one by one, no longer can)
"""

from __future__ import annotations

import random
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from mutation_report import REPO, package, results  # noqa: E402


def main() -> int:
    n = int(sys.argv[1])
    seed = int(sys.argv[2]) if len(sys.argv) > 2 else 0
    skip = set(Path(sys.argv[3]).read_text().split()) if len(sys.argv) > 3 else set()
    names = sorted(n for n in results() if n not in skip)
    rng = random.Random(seed)
    chosen: list[str] = []
    for pkg, size in (("model", n), ("ecu", n), ("sim/metrics.py", max(1, n // 4))):
        pool = [m for m in names if package(m) == pkg]
        chosen += sorted(rng.sample(pool, min(size, len(pool))))
    out = REPO / "mutants" / "sample.txt"
    out.write_text("\n".join(chosen) + "\n")
    print("\n".join(chosen))
    return 0


if __name__ == "__main__":
    sys.exit(main())
