"""What the core reports about stops: the stop summary's lines, a figure's marks, a campaign's
heatmap cells, and the table of a fault campaign; each checked against the run it reports."""

from __future__ import annotations

import dataclasses
import math
import struct

import numpy as np
import pytest

from motoabs_ros.sim import campaign_report as report
from motoabs_ros.sim.campaign import Campaign, execute, parse_campaign, run_chunk
from motoabs_ros.sim.closedloop import ending, run_stop
from motoabs_ros.sim.metrics import summarise, summary_lines
from motoabs_ros.sim.plots import marks, plot_run
from motoabs_ros.sim.scenario import configure

SMC = "t4_asphalt_65_smc_pwm_moderate"


def _stop(plant_cfg, ecu_cfg, **values):
    scenario = {"road": "asphalt", "v0_kmh": 65.0, "rider": SMC, "controller": "smc_pwm"}
    cfg, ecu = configure(plant_cfg, ecu_cfg, {**scenario, **values})
    return run_stop(cfg, ecu.make())


@pytest.fixture(scope="module")
def faulty(plant_cfg, ecu_cfg):
    """A stop with a wheel fault the ECU catches and a fault timed after the stop has ended (on
    the slippery floor: on asphalt the fail-safe leaves the squeeze to the lever, which pitches
    the bike over)."""
    return _stop(
        plant_cfg,
        ecu_cfg,
        road="slippery",
        v0_kmh=45.0,
        rider="t4_slippery_45_smc_pwm_moderate",
        faults="front_wheel:zero@0.3 accel:offset:2.0@5.0",
    )


@pytest.fixture(scope="module")
def tipped(plant_cfg, ecu_cfg):
    """A locked front wheel at 100 km/h on grip x 1.2: over the front wheel (as the body flips,
    its accelerometer leaves its range first: the lamp lights)."""
    return _stop(
        plant_cfg,
        ecu_cfg,
        v0_kmh=100.0,
        mu_scale=1.2,
        rider="t4_asphalt_65_off_locked",
        controller="off",
    )


def test_the_stop_summary_says_what_became_of_each_fault(faulty):
    s = summarise(faulty).as_dict()
    lines = summary_lines(s, misses=4)
    text = "\n".join(lines)
    assert f"stopping distance  {faulty.distance_m:8.3f} m" in text
    assert lines[0] == f"  braking time       {s['time_s']:8.3f} s"  # stopped: nothing more
    assert f"ABS active         {100 * s['abs_active_share']:8.1f} % of the stop" in text
    assert f"slip in 0.08-0.30  {100 * s['slip_in_band_share']:8.1f} % of the ABS phase" in text
    assert 0.0 < s["abs_active_share"] < 1.0 and 0.0 < s["slip_in_band_share"] < 1.0
    assert "missed commands           4" in text
    cut = summary_lines({**s, "stopped": False})[0]
    assert cut == f"  braking time       {s['time_s']:8.3f} s  (did not stop)"
    wheel = next(f for f in s["faults"] if f["sensor"] == "front_wheel")
    assert (
        f"fault front_wheel:zero from 0.30 s: detected at {wheel['detected_s']:.2f} s "
        f"({wheel['code']}, confirmed)"
    ) in text
    assert "fault accel:offset:2.0: never acted (the stop ended first)" in text
    assert (
        f"warning lamp       at {faulty.lamp_on_s:.2f} s, ABS off (fail-safe) at "
        f"{faulty.failsafe_s:.2f} s"
    ) in text
    # a detection not yet confirmed says so
    s["faults"] = [{**wheel, "confirmed_s": None}]
    assert "not confirmed)" in summary_lines(s)[-1]
    # a code first seen before the fault and confirmed by it: the confirmation, and why no
    # detection time
    s["faults"] = [{**wheel, "detected_s": None, "confirmed_s": 0.32}]
    assert summary_lines(s)[-1] == (
        f"  fault front_wheel:zero from 0.30 s: confirmed at 0.32 s ({wheel['code']}, "
        "first seen before the fault)"
    )


def test_a_fault_the_ecu_cannot_see_is_reported_undetected(plant_cfg, ecu_cfg):
    # the master transmitter stuck at its reading: the law never reads it, and a master held
    # at the squeeze's level disagrees with nothing
    s = summarise(_stop(plant_cfg, ecu_cfg, faults="master_pressure:stuck@0.2")).as_dict()
    assert s["faults"][0]["detected_s"] is None and s["lamp_on_s"] is None
    lines = summary_lines(s)
    assert lines[-1] == "  fault master_pressure:stuck from 0.20 s: not detected"
    assert "  warning lamp            off" in lines


def test_a_stop_over_the_front_wheel_is_reported_as_such(tipped):
    s = summarise(tipped).as_dict()
    first = summary_lines(s)[0]
    assert tipped.outcome == "tipped over"
    assert first.strip().startswith("TIPPED OVER") and f"at {tipped.tip_over_s:.3f} s" in first
    assert not any("stopping distance" in line for line in summary_lines(s))
    # no figure a stop would have: no braking time, distance or mean deceleration
    assert (s["outcome"], s["stopped"]) == ("tipped over", False)
    assert (s["time_s"], s["distance_m"], s["decel_mps2"]) == (None, None, None)
    assert s["tip_over_s"] == tipped.tip_over_s is not None


def test_a_stop_s_ending_is_its_distance_or_its_tip_over(faulty, tipped):
    assert ending(faulty.outcome, faulty.distance_m, faulty.tip_over_s) == (
        f"{faulty.distance_m:.2f} m"
    )
    assert ending(tipped.outcome, tipped.distance_m, tipped.tip_over_s) == (
        f"over the front wheel at {tipped.tip_over_s:.2f} s ({tipped.distance_m:.2f} m)"
    )
    assert ending(None, 98.765, None) == "cut off at 98.77 m"


def test_the_figure_marks_each_fault_the_lamp_and_a_tip_over(faulty, tipped):
    at = {label: t for t, _, _, label in marks(faulty)}
    assert at == {
        "fault front_wheel:zero@0.3": 0.3,
        "warning lamp": faulty.lamp_on_s,
    }  # fail-safe at the lamp's own tick: one line; the late fault never acted: none
    assert faulty.failsafe_s == faulty.lamp_on_s
    faulty_later = type(faulty)(**{**vars(faulty), "failsafe_s": faulty.lamp_on_s + 0.5})
    assert ("ABS off (fail-safe)") in {m[3] for m in marks(faulty_later)}
    assert {d.code for d in tipped.detections} == {"ACCEL_RANGE"}
    assert tipped.failsafe_s == tipped.lamp_on_s < tipped.tip_over_s
    assert [(t, label) for t, _, _, label in marks(tipped)] == [
        (tipped.lamp_on_s, "warning lamp"),
        (tipped.tip_over_s, "tipped over"),
    ]


def _png_size(path) -> tuple[int, int]:
    head = path.read_bytes()[:24]
    assert head[:8] == b"\x89PNG\r\n\x1a\n"
    return struct.unpack(">II", head[16:24])


def test_a_stop_is_drawn_at_the_figure_s_size(faulty, tmp_path):
    path = plot_run(faulty, tmp_path / "stop.png", title="wheel fault")
    assert _png_size(path) == (800, 1050)  # 8 x 10.5 in at 100 dpi


GRID = f"""
name: two_keys
cases: [{{road: asphalt}}, {{road: slippery}}]
base: {{rider: {SMC}, controller: smc_pwm, seed: 2}}
grid: {{v0_kmh: [20.0, 40.0], mu_scale: [0.5, 0.7, 0.9]}}
repeat: 2
"""


@pytest.fixture(scope="module")
def grid_run(plant_cfg, ecu_cfg) -> tuple[Campaign, list[dict]]:
    import yaml

    camp = parse_campaign(yaml.safe_load(GRID), ecu_cfg)
    return camp, execute(plant_cfg, ecu_cfg, camp.stops(plant_cfg, ecu_cfg))


def test_a_heatmap_cell_is_the_mean_of_its_stops(grid_run):
    camp, rows = grid_run
    keys = report.heatmap_axes(camp)
    assert keys == ("v0_kmh", "mu_scale")
    others, panels = report.heatmap_panels(camp, rows, "distance_m", keys)
    assert others == ["road"] and [p.panel for p in panels] == [("asphalt",), ("slippery",)]
    for p in panels:
        assert p.grid.shape == (3, 2)  # mu_scale down, v0 across
        for i, mu in enumerate((0.5, 0.7, 0.9)):
            for j, v0 in enumerate((20.0, 40.0)):
                here = [
                    r["distance_m"]
                    for r in rows
                    if (r["road"],) == p.panel and r["v0_kmh"] == v0 and r["mu_scale"] == mu
                ]
                assert len(here) == 2
                assert p.grid[i, j] == pytest.approx(sum(here) / 2, rel=1e-12)
        assert not p.tipped.any()
    # more grip, shorter stop; faster, longer
    for p in panels:
        assert (np.diff(p.grid, axis=0) < 0).all() and (np.diff(p.grid, axis=1) > 0).all()


def test_a_tipped_cell_is_flagged_and_its_missing_figure_left_out(grid_run, tmp_path):
    camp, rows = grid_run
    changed = [dict(r) for r in rows]
    changed[0].update(outcome="tipped over", distance_m=None)
    _, panels = report.heatmap_panels(camp, changed, "distance_m", ("v0_kmh", "mu_scale"))
    first = panels[0]
    i, j = (0.5, 0.7, 0.9).index(rows[0]["mu_scale"]), (20.0, 40.0).index(rows[0]["v0_kmh"])
    assert first.tipped[i, j] and first.tipped.sum() == 1
    assert first.grid[i, j] == rows[1]["distance_m"]  # the other repeat alone
    path = report.plot_heatmaps(camp, changed, "distance_m", tmp_path / "heat.png")
    assert path is not None and _png_size(path)[0] > 0


def test_the_terminal_summary_has_a_line_per_group_with_its_mean(grid_run):
    camp, rows = grid_run
    s = report.summary(camp, rows)
    lines = report.summary_lines(s)
    assert len(lines) == 1 + len(s["groups"]) == 3
    for g, line in zip(s["groups"], lines[1:], strict=True):
        assert f"{g['figures']['distance_m']['mean']:6.2f}" in line
        assert line.split()[0] == g["group"]["road"]


def test_a_table_written_and_read_back_is_the_table_that_ran(grid_run, tmp_path):
    _, rows = grid_run
    path = report.write_table(rows, tmp_path / "stops.csv")
    back = report.read_table(path)
    assert len(back) == len(rows)
    for r, b in zip(rows, back, strict=True):
        assert float(b["distance_m"]) == r["distance_m"]  # repr: to the last bit
        assert b["lamp_on_s"] == ("" if r["lamp_on_s"] is None else repr(r["lamp_on_s"]))


def test_a_dask_chunk_gives_the_serial_rows(grid_run, plant_cfg, ecu_cfg):
    camp, rows = grid_run
    stops = camp.stops(plant_cfg, ecu_cfg)[:3]
    assert repr(run_chunk(plant_cfg, ecu_cfg, stops)) == repr(rows[:3])


def test_statistics_of_a_group_skip_missing_figures():
    stats = report._stats([1.0, None, math.nan, 3.0])
    assert stats["count"] == 2 and stats["mean"] == 2.0 and stats["sd"] == pytest.approx(2**0.5)
    assert report._stats([None])["count"] == 0


def test_the_fault_row_names_the_code_that_lit_the_lamp(faulty):
    wheel = next(f for f in summarise(faulty).faults if f["sensor"] == "front_wheel")
    assert wheel["code"] == "FRONT_WHEEL_RATE" and wheel["detected_s"] == 0.3
    # two codes point to one fault: the one confirmed first names it, whatever was seen first
    from motoabs_ros.ecu.monitor import FaultRecord

    two = type(faulty)(
        **{
            **vars(faulty),
            "detections": [
                FaultRecord("FRONT_WHEEL_RANGE", "front_wheel", 0.30, 0.35, 2),
                FaultRecord("FRONT_WHEEL_RATE", "front_wheel", 0.31, 0.32, 2),
            ],
        }
    )
    row = next(f for f in summarise(two).faults if f["sensor"] == "front_wheel")
    assert (row["code"], row["detected_s"], row["confirmed_s"]) == ("FRONT_WHEEL_RATE", 0.3, 0.32)


def test_watchdog_trips_are_counted_from_the_events(faulty):
    from motoabs_ros.model.plant import Event

    assert summarise(faulty).watchdog_trips == 0
    tripped = type(faulty)(
        **{**vars(faulty), "events": [*faulty.events, Event(0.5, "watchdog_trip")]}
    )
    assert summarise(tripped).watchdog_trips == 1


def _constructed(commands, slip=None):
    """A run with the given command per 10 ms tick (and slip per truth, default rolling)."""
    from motoabs_ros.signals import EcuOutput, Truth
    from motoabs_ros.sim.closedloop import Run

    run = Run()
    n = len(commands)
    slips = slip if slip is not None else [0.0] * n
    for k in range(n):
        t = 0.01 * k
        run.outputs.append(EcuOutput(t, commands[k], 20.0, 0.1, 0.0, True, "smc_pwm"))
        run.truths.append(
            Truth(
                t,
                0.2 * k,
                20.0,
                8.0,
                60.0,
                slips[k],
                1000.0,
                500.0,
                False,
                5e6,
                4e6,
                0.0,
                False,
                0.0,
            )
        )
    return run


def test_the_release_period_is_the_median_time_between_release_starts():
    from motoabs_ros.sim.metrics import release_period_s

    cycle = [-1.0, -1.0, 1.0, 0.3, 1.0, 1.0]  # a release starts every 60 ms (0.3 holds)
    assert release_period_s(_constructed(cycle * 5)) == pytest.approx(0.06)
    assert release_period_s(_constructed(cycle * 5), to_s=0.15) is None  # three starts needed
    run = _constructed(cycle * 5)
    third = float(run.array("outputs", "stamp_s")[18])  # the third start counted, at 0.18 s
    assert release_period_s(run, to_s=third) == pytest.approx(0.06)  # up to it, inclusive
    assert release_period_s(_constructed(cycle * 2)) is None
    assert release_period_s(_constructed([0.4] * 30)) is None  # never a release
    half = [-0.5, 1.0, 1.0] * 5  # a decompress of exactly half the tick is a release
    assert release_period_s(_constructed(half)) == pytest.approx(0.03)
    assert release_period_s(_constructed([-0.49, 1.0, 1.0] * 5)) is None  # less is not


def test_the_longest_lock_of_a_stop_that_never_locks_is_zero():
    from motoabs_ros.sim.metrics import longest_lock_s

    assert longest_lock_s(_constructed([0.0] * 20)) == 0.0
    locked = [0.0] * 5 + [1.0] * 7 + [0.0] * 3 + [1.0] * 2
    assert longest_lock_s(_constructed([0.0] * 17, slip=locked)) == pytest.approx(0.07)
    assert longest_lock_s(_constructed([0.0], slip=[1.0])) == 0.0  # one sample: no duration
    # a window: only the locks inside it (the 70 ms lock from 0.05 s lies outside 0.13-0.16)
    run = _constructed([0.0] * 17, slip=locked)
    assert longest_lock_s(run, from_s=0.125, to_s=0.165) == pytest.approx(0.02)
    assert longest_lock_s(run, from_s=0.125, to_s=0.145) == 0.0
    t = run.array("truths", "stamp_s")  # the window's ends are in it, to the sample
    assert longest_lock_s(run, from_s=t[15], to_s=t[16]) == pytest.approx(0.02)
    assert longest_lock_s(run, from_s=t[5], to_s=t[5]) == pytest.approx(0.01)
    # the sample period from the stamps, wherever the stop starts (a later stop of a bag), and
    # from two samples already
    later = _constructed([0.0] * 17, slip=locked)
    later.truths = [dataclasses.replace(tr, stamp_s=tr.stamp_s + 3.0) for tr in later.truths]
    assert longest_lock_s(later) == pytest.approx(0.07)
    assert longest_lock_s(_constructed([0.0] * 2, slip=[1.0, 1.0])) == pytest.approx(0.02)


def test_a_fault_is_credited_to_the_checks_that_implicate_its_sensor():
    """A caliper reading stuck at 0 is first caught by FRONT_WHEEL_NO_RECOVERY (the released
    wheel that does not spin up implicates the caliper too): that is the row's code; a check of
    another sensor, and one before the fault acted, are not."""
    from motoabs_ros.ecu.monitor import FaultRecord
    from motoabs_ros.model.faults import parse_fault
    from motoabs_ros.model.plant import Event
    from motoabs_ros.sim.closedloop import Run
    from motoabs_ros.sim.metrics import fault_rows

    spec = parse_fault("caliper_pressure:zero@0.3")
    run = Run(faults=(spec,), events=[Event(0.3, f"fault {spec.label()}")])
    run.detections = [
        FaultRecord("REAR_WHEEL_LOW", "rear_wheel", 0.35, 0.4, 3),  # another sensor's
        FaultRecord("FRONT_WHEEL_NO_RECOVERY", "front_wheel", 0.5, 0.55, 5),
        FaultRecord("CALIPER_PRESSURE_RATE", "caliper_pressure", 0.2, None, 1),  # before it
    ]
    (row,) = fault_rows(run)
    assert (row["code"], row["detected_s"], row["confirmed_s"]) == (
        "FRONT_WHEEL_NO_RECOVERY",
        0.5,
        0.55,
    )
    assert (row["sensor"], row["kind"], row["injected_s"]) == ("caliper_pressure", "zero", 0.3)


def test_a_code_seen_before_the_fault_and_confirmed_after_it_is_credited_with_the_confirmation():
    """A realtime ECU on a loaded host saw ACCEL_TIMEOUT once at 0.3 s (a late message), then the
    accelerometer dropped out at 1.0 s and the same code confirmed at 1.01 s: the memory keeps
    the first detection, so the row has the confirmation and its code, and no detection time;
    a code confirmed before the fault is not credited."""
    from motoabs_ros.ecu.monitor import FaultRecord
    from motoabs_ros.model.faults import parse_fault
    from motoabs_ros.model.plant import Event
    from motoabs_ros.sim.closedloop import Run
    from motoabs_ros.sim.metrics import fault_rows

    spec = parse_fault("accel:dropout@1.0")
    run = Run(faults=(spec,), events=[Event(1.0, f"fault {spec.label()}")])
    run.detections = [
        FaultRecord("ACCEL_BIAS", "accel", 0.2, 0.5, 5),  # confirmed before the fault
        FaultRecord("ACCEL_TIMEOUT", "accel", 0.3, 1.01, 71),
    ]
    (row,) = fault_rows(run)
    assert (row["code"], row["detected_s"], row["confirmed_s"]) == ("ACCEL_TIMEOUT", None, 1.01)


@pytest.mark.parametrize(
    ("detected_s", "confirmed_s", "found"),
    [
        (None, None, False),
        (0.0, None, True),
        (0.31, 0.4, True),
        (None, 1.01, True),
        (None, 0.0, True),
    ],
)
def test_a_fault_counts_as_found_when_detected_or_confirmed_even_at_time_zero(
    detected_s, confirmed_s, found
):
    """The one rule both campaigns count by: a row with a detection time, or only a confirmation
    (by a code first seen before the fault), is a fault found; a time of 0.0 s is a time."""
    from motoabs_ros.sim.metrics import fault_detected

    row = {"detected_s": detected_s, "confirmed_s": confirmed_s}
    assert fault_detected(row) is found


def test_the_first_confirmation_counts_even_at_time_zero():
    """Two checks confirmed for one fault, one at 0.0 s: that one is the row's confirmation."""
    from motoabs_ros.ecu.monitor import FaultRecord
    from motoabs_ros.model.faults import parse_fault
    from motoabs_ros.model.plant import Event
    from motoabs_ros.sim.closedloop import Run
    from motoabs_ros.sim.metrics import fault_rows

    spec = parse_fault("accel:stuck@0.0")
    run = Run(faults=(spec,), events=[Event(0.0, f"fault {spec.label()}")])
    run.detections = [
        FaultRecord("ACCEL_BIAS", "accel", 0.2, 0.5, 5),
        FaultRecord("ACCEL_FROZEN", "accel", 0.0, 0.0, 1),
    ]
    (row,) = fault_rows(run)
    assert (row["code"], row["confirmed_s"]) == ("ACCEL_FROZEN", 0.0)


def test_a_stop_lasts_to_its_interpolated_rest_and_a_cut_off_one_to_its_last_tick(
    plant_cfg, ecu_cfg
):
    """The braking time of a stop is the instant the bike came to rest inside its last
    sub-step, not the tick after it; a stop cut off before rest lasts to its last sample, and
    its mean deceleration is v0 over that time."""
    done = run_stop(plant_cfg, ecu_cfg.make("smc_pwm"))
    s = summarise(done)
    assert s.stopped and s.time_s == done.stop_time_s
    assert done.truths[-1].stamp_s - 0.01 < s.time_s < done.truths[-1].stamp_s
    cut = run_stop(plant_cfg, ecu_cfg.make("smc_pwm"), max_duration_s=0.5)
    c = summarise(cut)
    assert not c.stopped and cut.stop_time_s is None
    assert c.time_s == cut.truths[-1].stamp_s == pytest.approx(0.5)
    assert c.decel_mps2 == pytest.approx(cut.v0_mps / 0.5)
    assert (s.outcome, c.outcome) == ("stopped", "cut off")


def test_a_run_with_no_samples_at_all_summarises_to_zero_time_not_an_error():
    """An empty run (nothing recorded): zero time and distance, no deceleration, not stopped,
    no slip statistics."""
    from motoabs_ros.sim.closedloop import Run

    s = summarise(Run())
    assert (s.time_s, s.distance_m, s.decel_mps2, s.stopped) == (0.0, 0.0, 0.0, False)
    assert math.isnan(s.slip_in_band_share) and math.isnan(s.slip_mean_abs)
    assert (s.abs_active_share, s.lock_share, s.lock_longest_s) == (0.0, 0.0, 0.0)
    assert (s.speed_est_err_max_mps, s.speed_est_err_rms_mps) == (0.0, 0.0)
    assert (s.lift_off_events, s.watchdog_trips, s.detections, s.faults) == (0, 0, [], [])


def test_every_figure_of_the_summary_from_a_constructed_run():
    """Each figure of a stop's summary computed here by hand from the run's literal samples:
    the ABS share, the slip band (0.08-0.30, both ends in), the mean slip, locks above 5 km/h
    only, the estimator's worst and rms error, lift-offs and watchdog trips counted from the
    events, pitch in degrees, and the fault memory sorted by detection time."""
    from motoabs_ros.ecu.monitor import FaultRecord
    from motoabs_ros.model.plant import Event
    from motoabs_ros.signals import EcuOutput, Truth
    from motoabs_ros.sim.closedloop import Run

    #          slip, true speed, estimate, ABS active
    ticks = [
        (0.00, 20.0, 20.0, False),
        (0.05, 19.0, 19.5, True),  # below the band
        (0.08, 18.0, 18.0, True),  # its lower end: in
        (0.20, 17.0, 16.0, True),
        (0.30, 16.0, 16.2, True),  # its upper end: in
        (0.31, 15.0, 15.0, True),  # above
        (0.90, 14.0, 14.0, True),  # locked (at the lock slip itself)
        (0.95, 1.0, 1.0, True),  # locked, but below 5 km/h: not counted as a lock
        (0.00, 0.5, 0.9, False),
    ]
    run = Run(v0_mps=20.0, distance_m=12.5, stop_time_s=0.085, outcome="stopped")
    run.pitch_max_rad, run.rear_lifted_s, run.lamp_on_s = 0.1, 0.03, 0.04
    for k, (slip, speed, est, active) in enumerate(ticks):
        t = 0.01 * k
        run.outputs.append(EcuOutput(t, 0.0, est, slip, 0.0, active, "smc_pwm"))
        run.truths.append(
            Truth(t, 0.0, speed, 0.0, 0.0, slip, 0.0, 0.0, False, 0.0, 0.0, 0.0, False, 0.0)
        )
    run.events = [
        Event(0.02, "rear_lift_off"),
        Event(0.03, "rear_touch_down"),
        Event(0.04, "rear_lift_off"),
        Event(0.045, "rear_touch_down"),
        Event(0.05, "watchdog_trip"),
    ]
    late = FaultRecord("ACCEL_BIAS", "accel", 0.06, None, 1)
    early = FaultRecord("FRONT_WHEEL_RATE", "front_wheel", 0.02, 0.03, 2)
    run.detections = [late, early]
    s = summarise(run)
    assert (s.time_s, s.distance_m, s.stopped, s.outcome) == (0.085, 12.5, True, "stopped")
    assert s.decel_mps2 == pytest.approx(20.0 / 0.085, rel=1e-15)
    assert s.abs_active_share == pytest.approx(7 / 9, rel=1e-15)
    assert s.slip_in_band_share == pytest.approx(3 / 7, rel=1e-15)
    assert s.slip_mean_abs == pytest.approx((0.05 + 0.08 + 0.2 + 0.3 + 0.31 + 0.9 + 0.95) / 7)
    assert s.lock_share == pytest.approx(1 / 7, rel=1e-15)  # 7 samples at 5 km/h or more
    assert s.lock_longest_s == pytest.approx(0.01)
    assert s.speed_est_err_max_mps == pytest.approx(1.0)
    errors = [0.0, 0.5, 0.0, -1.0, 0.2, 0.0, 0.0, 0.0, 0.4]
    assert s.speed_est_err_rms_mps == pytest.approx(math.sqrt(sum(e * e for e in errors) / 9))
    assert (s.lift_off_events, s.watchdog_trips) == (2, 1)
    assert s.pitch_max_deg == pytest.approx(0.1 * 180.0 / math.pi, rel=1e-15)
    assert (s.rear_lifted_s, s.lamp_on_s, s.failsafe_s, s.tip_over_s) == (0.03, 0.04, None, None)
    assert [d["code"] for d in s.detections] == ["FRONT_WHEEL_RATE", "ACCEL_BIAS"]
    assert s.detections[0] == early.as_dict() and s.faults == []


def test_a_fault_seen_but_never_confirmed_is_named_by_the_check_that_saw_it():
    from motoabs_ros.ecu.monitor import FaultRecord
    from motoabs_ros.model.faults import parse_fault
    from motoabs_ros.model.plant import Event
    from motoabs_ros.sim.closedloop import Run
    from motoabs_ros.sim.metrics import fault_rows

    spec = parse_fault("front_wheel:zero@0.3")
    run = Run(faults=(spec,), events=[Event(0.3, f"fault {spec.label()}")])
    run.detections = [FaultRecord("FRONT_WHEEL_RATE", "front_wheel", 0.3, None, 1)]
    (row,) = fault_rows(run)
    assert (row["code"], row["detected_s"], row["confirmed_s"]) == ("FRONT_WHEEL_RATE", 0.3, None)


def test_the_ground_truth_carries_the_loads_and_says_when_the_bike_is_at_rest(plant_cfg, ecu_cfg):
    """A slippery SMC-PWM stop (the rear stays down): each tick's true normal loads add up to
    the weight and the front carries more than its static share while braking; only the last
    tick's truth says the bike is at rest."""
    cfg = plant_cfg.with_scenario(
        lever="t4_slippery_45_smc_pwm_moderate", surface="slippery", v0_kmh=45.0
    )
    run = run_stop(cfg, ecu_cfg.make("smc_pwm"))
    bike = cfg.params.bike
    weight = bike.mass_kg * 9.81
    assert run.outcome == "stopped" and not any(t.lifted for t in run.truths)
    for t in run.truths:
        assert t.front_load_n + t.rear_load_n == pytest.approx(weight, rel=1e-12)
    static = weight * bike.cg_to_rear_m / bike.wheelbase_m
    assert max(t.front_load_n for t in run.truths) > 1.3 * static
    assert [t.stopped for t in run.truths] == [False] * (len(run.truths) - 1) + [True]
