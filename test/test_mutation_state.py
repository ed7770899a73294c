"""scripts/mutation_state.py: mutmut's verdicts saved into the repository and back."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from conftest import load_script

state = load_script("mutation_state")

_META = {
    "exit_code_by_key": {"motoabs_ros.model.bike.x_f__mutmut_2": 0, "m.x_f__mutmut_1": 1},
    "hash_by_function_name": {"x_f": "abc123"},
    "type_check_error_by_key": {},
    "durations_by_key": {"m.x_f__mutmut_1": 0.5},
    "estimated_durations_by_key": {},
}


def _work_dir(root: Path) -> Path:
    meta = root / "mutants" / "motoabs_ros" / "model" / "bike.py.meta"
    meta.parent.mkdir(parents=True)
    meta.write_text(json.dumps(_META))
    return root / "mutants"


def test_saved_verdicts_come_back_as_mutmut_meta_files_in_a_fresh_work_directory(tmp_path):
    out = tmp_path / "verdicts.json"
    assert state.save(_work_dir(tmp_path / "a"), out) == 2
    fresh = tmp_path / "b" / "mutants"
    assert state.restore(out, fresh) == 2
    meta = json.loads((fresh / "motoabs_ros" / "model" / "bike.py.meta").read_text())
    assert meta["exit_code_by_key"] == _META["exit_code_by_key"]
    assert meta["hash_by_function_name"] == {"x_f": "abc123"}
    # the keys mutmut's loader asserts on, and nothing else
    assert set(meta) == set(_META)


def test_a_meta_file_already_in_the_work_directory_is_left_as_mutmut_wrote_it(tmp_path):
    out = tmp_path / "verdicts.json"
    mutants = _work_dir(tmp_path)
    state.save(mutants, out)
    meta = mutants / "motoabs_ros" / "model" / "bike.py.meta"
    newer = dict(_META, exit_code_by_key={"m.x_f__mutmut_1": None})
    meta.write_text(json.dumps(newer))
    assert state.restore(out, mutants) == 0
    assert json.loads(meta.read_text()) == newer


def test_nothing_to_save_or_a_broken_file_is_one_error_naming_it(tmp_path):
    with pytest.raises(state.StateError, match="no mutmut meta files"):
        state.save(tmp_path / "mutants", tmp_path / "v.json")
    bad = tmp_path / "v.json"
    bad.write_text("{not json")
    with pytest.raises(state.StateError, match="v.json: not JSON"):
        state.restore(bad, tmp_path / "mutants")
    assert state.restore(tmp_path / "missing.json", tmp_path / "mutants") == 0


def test_under_a_mutant_the_tests_run_cheapest_first_and_otherwise_as_collected(
    tmp_path, monkeypatch
):
    from types import SimpleNamespace

    from conftest import pytest_collection_modifyitems

    (tmp_path / "mutmut-stats.json").write_text(
        json.dumps({"duration_by_test": {"t::slow": 9.0, "t::fast": 0.1, "t::mid": 1.0}})
    )
    config = SimpleNamespace(rootpath=tmp_path)
    names = ["t::slow", "t::untimed", "t::mid", "t::fast"]

    def order(under_test: str | None) -> list[str]:
        if under_test is None:
            monkeypatch.delenv("MUTANT_UNDER_TEST", raising=False)
        else:
            monkeypatch.setenv("MUTANT_UNDER_TEST", under_test)
        items = [SimpleNamespace(nodeid=n) for n in names]
        pytest_collection_modifyitems(config, items)  # type: ignore[arg-type]
        return [i.nodeid for i in items]

    assert order("motoabs_ros.model.bike.x_f__mutmut_3") == [
        "t::fast",
        "t::mid",
        "t::slow",
        "t::untimed",
    ]
    # mutmut's own runs (stats, the clean run) and a plain pytest keep the collected order
    assert order("stats") == names
    assert order("") == names
    assert order(None) == names
