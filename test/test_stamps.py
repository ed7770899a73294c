"""Tick stamps (nodes/stamps.py): lockstep simulated time, realtime the clock when taken; the
awake clock of the timeouts."""

from __future__ import annotations

from motoabs_ros.nodes.stamps import AwakeClock, TickStamps

TICK = 10_000_000


def test_lockstep_stamps_are_whole_ticks_from_t0_and_back():
    s = TickStamps(5 * TICK, TICK)
    assert [s.stamp(k) for k in (0, 1, 7)] == [5 * TICK, 6 * TICK, 12 * TICK]
    assert [s.tick(s.stamp(k)) for k in range(20)] == list(range(20))


def test_realtime_stamps_are_the_clock_when_first_asked_and_stay():
    now = iter([1_000, 10_400_000, 20_100_000, 20_100_000, 45_000_000])
    s = TickStamps(0, TICK, lambda: next(now))
    assert s.stamp(0) == 1_000
    assert s.stamp(0) == 1_000  # fixed once taken: the sample, its truth and status share it
    assert s.stamp(1) == 10_400_000
    assert s.stamp(2) == 20_100_000
    assert s.stamp(3) == 20_100_001  # a clock that did not move still gives a later stamp
    assert [s.tick(s.stamp(k)) for k in range(4)] == [0, 1, 2, 3]


def test_a_stamp_the_plant_never_sent_maps_to_the_nearest_tick():
    clock = iter([0, 10_300_000, 19_800_000])
    s = TickStamps(0, TICK, lambda: next(clock))
    for k in range(3):
        s.stamp(k)
    assert s.tick(10_000_000) == 1  # the ECU's own count for tick 1, 0.3 ms off its stamp
    assert s.tick(30_000_000) == 3  # one period past the last stamp taken
    assert s.tick(60_000_000) == 6


def test_the_awake_clock_counts_a_freeze_as_one_short_step_and_steady_time_in_full():
    now = iter([10.0, 10.04, 10.08, 11.38, 11.42, 11.42, 11.40])
    c = AwakeClock(0.1, lambda: next(now))
    assert abs(c() - 0.04) < 1e-12  # read at 10.04: 40 ms counted
    assert abs(c() - 0.08) < 1e-12
    assert abs(c() - 0.18) < 1e-12  # 1.3 s frozen: counted as 0.1 s
    assert abs(c() - 0.22) < 1e-12  # and steady again
    assert abs(c() - 0.22) < 1e-12  # a clock that did not move adds nothing
    assert abs(c() - 0.22) < 1e-12  # nor one that went back
