"""The suite's own machinery (test/conftest.py): parallel workers and their ROS domain ids."""

from __future__ import annotations

import conftest
import pytest


def test_auto_workers_are_one_a_core_up_to_the_cap(monkeypatch):
    for cores, workers in [(1, 1), (2, 2), (16, 16), (64, conftest.MAX_AUTO_WORKERS)]:
        monkeypatch.setattr("os.cpu_count", lambda c=cores: c)
        assert conftest.pytest_xdist_auto_num_workers(None) == workers  # type: ignore[arg-type]


@pytest.mark.parametrize("count", [1, 2, 3, conftest.MAX_AUTO_WORKERS, 50])
def test_each_worker_s_domain_ids_are_its_own_and_in_the_safe_range(monkeypatch, count):
    blocks = []
    for index in range(count):
        if count > 1:
            monkeypatch.setenv("PYTEST_XDIST_WORKER", f"gw{index}")
            monkeypatch.setenv("PYTEST_XDIST_WORKER_COUNT", str(count))
        else:
            monkeypatch.delenv("PYTEST_XDIST_WORKER", raising=False)
        blocks.append(set(conftest._domain_block()))
    assert all(len(b) >= 2 for b in blocks)  # a default and one for next_domain_id at least
    assert set().union(*blocks) <= set(range(2, 102))  # 0 and 1 left to users
    assert sum(map(len, blocks)) == len(set().union(*blocks))  # no id in two blocks


def test_more_workers_than_the_ids_allow_is_refused_in_one_line(monkeypatch):
    monkeypatch.setenv("PYTEST_XDIST_WORKER", "gw0")
    monkeypatch.setenv("PYTEST_XDIST_WORKER_COUNT", "51")
    with pytest.raises(pytest.UsageError, match="51 xdist workers: .* run with -n 50 or fewer"):
        conftest._domain_block()
