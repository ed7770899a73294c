"""The plant node's bookkeeping (nodes/plant_run.py), without a node."""

from __future__ import annotations

import math

import pytest

from motoabs_ros.model.plant import Plant
from motoabs_ros.nodes import topics as T
from motoabs_ros.nodes.plant_run import (
    DiagnosticsSchedule,
    StopCycle,
    StopLedger,
    percentiles_ms,
    plant_report,
    plant_warns,
)


def test_a_command_is_taken_once_for_its_tick_and_a_missing_one_is_a_counted_miss():
    ledger = StopLedger()
    ledger.sent(0, 10.0)
    ledger.answered(0, 0.5, 10.002)
    ledger.answered(1, -1.0, 10.013)  # never sent from this ledger: no latency for it
    ledger.answered(3, 0.25, 10.03)
    assert ledger.take(0) == 0.5 and ledger.take(0) is None  # taken once; the second is a miss
    assert ledger.take(2) is None  # none came for tick 2; tick 1's, older, is forgotten
    assert ledger.commands == {3: 0.25}
    assert ledger.misses == 2
    assert ledger.latency_s == pytest.approx([0.002])


def test_the_timing_is_the_rate_and_latency_of_the_ticks(plant_cfg):
    plant = Plant(plant_cfg)
    ledger = StopLedger()
    for k in range(11):
        ledger.ticked(1.0 + 0.01 * k + (0.002 if k == 5 else 0.0))
        ledger.sent(k, 1.0 + 0.01 * k)
        ledger.answered(k, 1.0, 1.0 + 0.01 * k + 0.001)
        plant.advance(ledger.take(k))
    t = ledger.timing(plant, lockstep=False)
    assert t["ticks"] == 11 and t["wall_s"] == pytest.approx(0.1)
    assert t["realtime_factor"] == pytest.approx(plant.time_s / 0.1)
    assert t["latency_p50_ms"] == pytest.approx(1.0) and t["jitter_max_ms"] == pytest.approx(2.0)
    assert "jitter_p50_ms" not in ledger.timing(plant, lockstep=True)
    assert math.isnan(percentiles_ms([])["p99_ms"])


def test_the_report_reads_back_exactly_and_the_full_one_names_the_stop(plant_cfg):
    plant = Plant(plant_cfg.with_scenario(road="asphalt:5,slippery"))
    for _ in range(50):
        plant.sample()
        plant.advance(1.0)
    fresh = plant_report(Plant(plant_cfg), 0, False, "lockstep", 0, 0.0)
    assert fresh["lifted"] == "False" and fresh["stopped"] == "False"  # flags read back as bools
    short = plant_report(plant, 2, False, "lockstep", 0, 0.0)
    assert float(short["distance_m"]) == plant.distance_m and short["misses"] == "2"
    assert "events" not in short
    full = plant_report(plant, 2, True, "realtime", 3, 12.5)
    assert full["road"] == "asphalt:5,slippery" and full["run_index"] == "3"
    assert float(full["t0_s"]) == 12.5 and full["clock"] == "realtime"
    assert "events" not in full  # each event is a status of its own (topics.EVENT_STATUS)
    # (full compress on asphalt lifts the rear too: its events come beside the road's)
    roads = [e for e in plant.events if e.name.startswith("road")]
    assert [e.name for e in roads] == ["road slippery x1 at 5 m"]
    name, at = T.event_from_values(T.event_values(roads[0].name, roads[0].stamp_s))
    assert (name, at) == (roads[0].name, roads[0].stamp_s)  # read back exactly


def test_a_next_stop_is_taken_only_between_stops_and_once():
    cycle = StopCycle()
    cycle.begin()
    assert cycle.running and not cycle.ask()  # braking: refused
    cycle.end()
    assert not cycle.ask()  # braked, but its report is not out yet
    cycle.report()
    assert cycle.ask() and cycle.requested
    assert not cycle.ask()  # asked for already
    cycle.begin()
    assert cycle.running and not cycle.requested and not cycle.reported


def test_a_missed_tick_is_the_watchdogs_and_its_warnings_thin_out(plant_cfg):
    plant = Plant(plant_cfg)
    ledger = StopLedger()
    ledger.answered(0, -1.0, 0.0)
    assert ledger.apply(plant, 0) is None and plant.last_command == -1.0
    said = [ledger.apply(plant, k) for k in range(1, 301)]
    trip = plant.watchdog_ticks + 1  # the miss at which the driver gives up on the command
    assert "watchdog switched the motor off" in said[trip - 1]
    assert plant.watchdog_trips == 1 and plant.last_command in (0.0, 1.0)
    plain = [i + 1 for i, w in enumerate(said) if w is not None and i + 1 != trip]
    assert plain == [m for m in range(1, 11) if m != trip] + [100, 200, 300]
    assert ledger.misses == 300


def test_diagnostics_go_out_every_period_and_at_once_with_an_event():
    sched = DiagnosticsSchedule.every(0.05, 0.01)
    due = [k for k in range(13) if sched.due(k, event=(k == 7))]
    assert due == [0, 5, 7, 12]  # the event at 7 restarts the period
    assert DiagnosticsSchedule.every(0.001, 0.01).period_ticks == 1


def test_the_status_warns_while_lifted_faulted_or_held_by_the_watchdog(plant_cfg):
    plant = Plant(plant_cfg)
    assert not plant_warns(plant)
    plant.lifted = True
    assert plant_warns(plant)
    plant.lifted = False
    plant.stale_ticks = plant.watchdog_ticks + 1
    assert plant_warns(plant)
    faulty = Plant(plant_cfg.with_scenario(faults="front_wheel:dropout@0.0"))
    faulty.sample()
    assert plant_warns(faulty)
