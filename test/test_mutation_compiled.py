"""scripts/mutation_compiled.py: the compiled path's mutants, their edits and their report."""

from __future__ import annotations

import json
from pathlib import Path

from conftest import load_script

mc = load_script("mutation_compiled")

SOURCE = '''"""A module."""
from motoabs_ros.model.jit import kernel


def f(a: float, b: float) -> float:
    """Doc, with a + b and 2 * 3 in it."""
    c = a ** 2 + b * 3.0  # a comment with - and <
    if c < -b:
        return c / a
    return c


f = kernel(f)


def g(a: float) -> float:
    return a + 1
'''


def _mutants(tmp_path: Path, monkeypatch) -> list:
    monkeypatch.setattr(mc, "REPO", tmp_path)
    path = tmp_path / "m.py"
    path.write_text(SOURCE)
    return mc.mutants_of(path)


def test_only_the_kernel_s_functions_are_mutated_each_operator_once(tmp_path, monkeypatch):
    """The body of ``f`` (handed to the kernel), not its docstring, comments or ``g``; ``**`` is
    no ``*``; each edit is the operator or number itself."""
    got = sorted((m.line, m.column, m.old, m.new) for m in _mutants(tmp_path, monkeypatch))
    got = [(line, old, new) for line, _, old, new in got]
    assert got == [
        (7, "2", "3"),
        (7, "+", "-"),
        (7, "*", "/"),
        (7, "3.0", "4.0"),
        (8, "<", "<="),
        (8, "-", ""),
        (9, "/", "*"),
    ]


def test_a_mutant_applied_to_a_copy_changes_that_spot_only(tmp_path, monkeypatch):
    mutants = _mutants(tmp_path, monkeypatch)
    copy = tmp_path / "copy"
    copy.mkdir()
    (copy / "m.py").write_text(SOURCE)
    mc.apply(next(m for m in mutants if m.old == "<"), copy)
    edited = (copy / "m.py").read_text().splitlines()
    assert edited[7] == "    if c <= -b:"
    assert [i for i, (a, b) in enumerate(zip(SOURCE.splitlines(), edited)) if a != b] == [7]
    assert len({m.name for m in mutants}) == len(mutants)  # names tell mutants of a line apart


def test_the_section_scores_killed_against_survivors_without_the_equivalents(
    tmp_path, monkeypatch
):
    results = {
        "seed": 3,
        "of": 10,
        "mutants": [
            {"name": "a", "status": "killed"},
            {"name": "b", "status": "timeout"},
            {"name": "c", "status": "survived"},
            {"name": "d", "status": "survived"},
        ],
    }
    equivalents = tmp_path / "eq.yaml"
    equivalents.write_text("d: the reason\n")
    monkeypatch.setattr(mc, "EQUIVALENTS", equivalents)
    lines = mc.section(results)
    row = next(line for line in lines if line.startswith("| compiled"))
    assert row.split(" | ")[1:7] == ["4", "2", "1", "1", "1", "66.7 %"]
    assert "- `c`" in lines and "- `d`: the reason" in lines
    page = tmp_path / "page.md"
    page.write_text("# Title\n\n## Compiled path\n\nold\n\n## Next\n\nkept\n")
    saved = tmp_path / "results.json"
    saved.write_text(json.dumps(results))
    mc.write_section(page, saved)
    text = page.read_text()
    assert "old" not in text and text.count("## Compiled path") == 1
    assert text.startswith("# Title") and text.rstrip().endswith("kept")
