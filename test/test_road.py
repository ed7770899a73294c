"""Roads: segments of grip by distance under the front wheel (model/road.py, the plant)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import advance_watching_substeps

from motoabs_ros.errors import ConfigError
from motoabs_ros.model.plant import Plant
from motoabs_ros.model.road import MU_SCALE_RANGE, parse_road
from motoabs_ros.model.tyre import adhesion
from motoabs_ros.sim.closedloop import run_stop

SURFACES = {"asphalt": None, "slippery": None}


def test_a_road_is_read_into_segments_and_written_back_the_same():
    road = parse_road("asphalt*0.8:8.5,slippery:3,asphalt", SURFACES)
    assert road.surfaces == ("asphalt", "slippery", "asphalt")
    assert road.starts_m == (0.0, 8.5, 11.5)
    assert [s.mu_scale for s in road.segments] == [0.8, 1.0, 1.0]
    assert road.text() == "asphalt*0.8:8.5,slippery:3,asphalt"
    assert parse_road("slippery", SURFACES, mu_scale=0.5).segments[0].mu_scale == 0.5
    # any positive length is a segment, however short (a painted line, a manhole cover)
    assert parse_road("asphalt:1,slippery:0.25,asphalt", SURFACES).starts_m == (0.0, 1.0, 1.25)


_FORM = "SURFACE[*SCALE][:LENGTH_M]"
_ACCEPTED = "accepted {} to {}".format(*MU_SCALE_RANGE)


@pytest.mark.parametrize(
    ("text", "scale", "message"),
    [
        ("ice", 1.0, "road 'ice': unknown surface 'ice'; accepted: asphalt, slippery"),
        (
            "asphalt:0,slippery",
            1.0,
            "road 'asphalt:0,slippery': segment 'asphalt:0' has length 0 m; give a positive "
            "length",
        ),
        (
            "asphalt:-3,slippery",
            1.0,
            "road 'asphalt:-3,slippery': segment 'asphalt:-3' has length -3 m; give a positive "
            "length",
        ),
        (
            "asphalt:8",
            1.0,
            "road 'asphalt:8': the last segment 'asphalt:8' has a length; it runs to the end of "
            "the road, drop ':LENGTH'",
        ),
        (
            "asphalt,slippery",
            1.0,
            "road 'asphalt,slippery': segment 'asphalt' has no length; give it one in metres "
            "(asphalt:8) or make it the last",
        ),
        (
            "asphalt:8,,slippery",
            1.0,
            f"road 'asphalt:8,,slippery': an empty segment; write {_FORM} separated by ',' "
            "(e.g. asphalt:8,slippery)",
        ),
        (
            "",
            1.0,
            f"road '': an empty segment; write {_FORM} separated by ',' (e.g. asphalt:8,slippery)",
        ),
        (
            "asphalt;3",
            1.0,
            f"road 'asphalt;3': cannot read segment 'asphalt;3'; write {_FORM} (e.g. "
            "asphalt*0.8:8)",
        ),
        (
            "asphalt*wet:3,slippery",
            1.0,
            "road 'asphalt*wet:3,slippery': scale 'wet' is not a number; write e.g. asphalt*0.8:8",
        ),
        (
            "asphalt:nan,slippery",
            1.0,
            "road 'asphalt:nan,slippery': length 'nan' is not finite; give a number",
        ),
        (
            "asphalt*0.01",
            1.0,
            f"road 'asphalt*0.01': grip scale 0.01 of 'asphalt*0.01' is out of range; {_ACCEPTED}",
        ),
        ("asphalt", 0.0, f"mu_scale: 0.0 is out of range; {_ACCEPTED}"),
        (
            "asphalt*2:3,slippery",
            2.0,
            "road 'asphalt*2:3,slippery': grip scale 4 of 'asphalt*2:3' is out of range; "
            f"{_ACCEPTED}",
        ),
    ],
)
def test_a_bad_road_is_one_line_naming_the_part_and_the_fix(text, scale, message):
    """The whole message: the road as given, the part that is wrong, the rule or an example
    that fixes it (no prefix of its own: the caller names where the road came from)."""
    with pytest.raises(ConfigError) as err:
        parse_road(text, SURFACES, scale)
    assert str(err.value) == message


def test_a_scenario_s_bad_road_names_the_scenario_parameter(plant_cfg):
    """A road given to a scenario (a file's scenario.road, a command line's --road) is named by
    its parameter, scenario.road, ahead of the parser's message."""
    with pytest.raises(ConfigError) as err:
        plant_cfg.with_scenario(road="ice")
    assert str(err.value) == (
        "scenario.road 'ice': unknown surface 'ice'; accepted: " + ", ".join(plant_cfg.surfaces)
    )


def ticks_until(plant: Plant, distance_m: float) -> list[tuple[float, object, float]]:
    """Step a plant with the motor idle; (distance, tyre, grip scale) at every tick boundary."""
    seen = []
    while not plant.ended and plant.time_s < 5.0:
        seen.append((plant.distance_m, plant.tyre, plant.mu_scale))
        plant.sample()
        plant.advance(0.0)
        if plant.distance_m > distance_m + 5.0:
            break
    return seen


def test_the_tyre_changes_where_the_front_wheel_crosses_into_the_next_segment(plant_cfg):
    cfg = plant_cfg.with_scenario(road="asphalt:5,slippery*0.7", lever="low", noise=False)
    plant = Plant(cfg)
    seen = ticks_until(plant, 5.0)
    asphalt, slippery = cfg.surfaces["asphalt"], cfg.surfaces["slippery"]
    for dist, tyre, scale in seen:
        # at every tick boundary: the segment under the front wheel, by its distance alone
        assert (tyre, scale) == ((asphalt, 1.0) if dist < 5.0 else (slippery, 0.7))
    events = [e for e in plant.events if e.name.startswith("road ")]
    assert [e.name for e in events] == ["road slippery x0.7 at 5 m"]
    # the change is stamped at the sub-step that crossed 5 m: within one sub-step of the time the
    # speed history puts the front wheel there
    before = [d for d, _, _ in seen if d < 5.0]
    assert len(before) < len(seen)
    step = cfg.params.integration.step_s
    t_cross = (len(before) - 1) * cfg.params.integration.tick_s
    assert t_cross <= events[0].stamp_s <= t_cross + cfg.params.integration.tick_s + step


def test_a_grip_scale_scales_the_adhesion_the_plant_brakes_with(plant_cfg):
    """Locked wheel from the first instant, no wind, no rear brake: the deceleration the plant
    reports is the scaled locked-wheel adhesion times g, checked with the tyre's own curve at
    the slip and speed of that tick (the load transfer is the bike's, on the road)."""
    from motoabs_ros.model.bike import GRAVITY_MPS2, loads

    for scale in (1.0, 0.6):
        cfg = plant_cfg.with_scenario(
            road="slippery", mu_scale=scale, lever="locked", noise=False, v0_kmh=40.0
        )
        plant = Plant(cfg)
        for _ in range(40):  # 0.4 s: the wheel is locked
            plant.sample()
            plant.advance(0.0)
        truth = plant.truth()
        v0 = truth.speed_mps
        plant.sample()
        plant.advance(0.0)
        v1 = plant.truth().speed_mps
        tyre = cfg.surfaces["slippery"]
        mu = scale * float(adhesion(tyre, truth.slip, v0))
        rolling = tyre.c1 + tyre.c2 * v0
        expected = loads(cfg.params.bike, v0, mu, rolling).decel_mps2
        assert truth.slip > 0.9
        assert (v0 - v1) / cfg.params.integration.tick_s == pytest.approx(expected, rel=0.01)
        assert expected > 0.5 * scale * GRAVITY_MPS2


@pytest.mark.sweep  # untraced: conftest
@pytest.mark.parametrize("controller", ["off", "smc_pwm"])
@pytest.mark.parametrize("road", ["asphalt:6,slippery", "slippery:6,asphalt"])
def test_the_integration_step_still_converges_across_a_jump(plant_cfg, ecu_cfg, road, controller):
    """Halving and quartering the 1 ms sub-step: the stop across a grip step converges. Without
    ABS each halving moves it by under 0.5 %; with SMC-PWM (the median of 11 noise seeds: which
    tick the law switches on spreads single stops by +-1 %) by under 1 % (measured at most
    0.33 %, the slippery floor's ABS stop from 65 km/h without a jump; README, "Campaigns")."""
    seeds = (1,) if controller == "off" else tuple(range(1, 12))
    # without ABS the locked-wheel row's rider (the ABS row's squeeze without ABS pitches the
    # bike over on asphalt before the jump)
    lever = "t4_asphalt_65_off_locked" if controller == "off" else "t4_asphalt_65_smc_pwm_moderate"
    by_step = {}
    for step in (1e-3, 5e-4, 2.5e-4):
        d = []
        for seed in seeds:
            cfg = plant_cfg.with_scenario(road=road, v0_kmh=65.0, lever=lever, seed=seed)
            run = run_stop(cfg.with_step(step), ecu_cfg.make(controller), record=False)
            assert run.outcome == "stopped"
            d.append(run.distance_m)
        by_step[step] = float(np.median(d))
    bound = 0.005 if controller == "off" else 0.01
    assert abs(by_step[5e-4] / by_step[1e-3] - 1) < bound
    assert abs(by_step[2.5e-4] / by_step[5e-4] - 1) < bound


def test_a_one_segment_road_is_the_surface_itself(plant_cfg, ecu_cfg):
    plain = run_stop(plant_cfg.with_scenario(surface="slippery"), ecu_cfg.make("p1r4"))
    road = run_stop(plant_cfg.with_scenario(road="slippery*1"), ecu_cfg.make("p1r4"))
    assert road.distance_m == plain.distance_m
    assert [o.command for o in road.outputs] == [o.command for o in plain.outputs]
    assert not [e for e in road.events if e.name.startswith("road ")]


def test_a_road_split_where_nothing_changes_stops_exactly_as_the_surface_itself(
    plant_cfg, ecu_cfg
):
    """The same surface in two segments (6 m, then the rest): the kernel hands back the tick at
    the sub-step that crosses 6 m, the plant enters the segment (the same tyre) and the tick goes
    on from the next sub-step, each run once; so the stop is the one-segment stop to the bit,
    with the one road event stamped at the end of the sub-step that crossed 6 m."""
    plain = run_stop(plant_cfg.with_scenario(surface="slippery"), ecu_cfg.make("p1r4"))
    split = run_stop(plant_cfg.with_scenario(road="slippery:6,slippery"), ecu_cfg.make("p1r4"))
    assert split.distance_m == plain.distance_m and split.stop_time_s == plain.stop_time_s
    assert [o.command for o in split.outputs] == [o.command for o in plain.outputs]
    road = [e for e in split.events if e.name.startswith("road ")]
    assert len(road) == 1
    step = plant_cfg.params.integration.step_s
    crossed = [t for t in plain.truths if t.distance_m >= 6.0][0]  # the first tick past 6 m
    assert crossed.stamp_s - plant_cfg.params.integration.tick_s < road[0].stamp_s
    assert road[0].stamp_s <= crossed.stamp_s + step


def test_the_road_event_is_stamped_at_the_end_of_the_sub_step_that_crossed_into_the_segment(
    plant_cfg,
):
    """Watched sub-step by sub-step (the kernel as Python): exactly one sub-step takes the front
    wheel from short of 5 m to 5 m or past, and the road event is stamped at its end (its start
    plus the sub-step)."""
    cfg = plant_cfg.with_scenario(road="asphalt:5,slippery*0.7", lever="low", noise=False)
    plant = Plant(cfg)
    starts: list[tuple[float, float, float]] = []  # (start, step, distance) of each sub-step
    advance_watching_substeps(
        plant,
        lambda x, t_s, h: starts.append((t_s, h, plant.distance_m)),
        lambda: plant.distance_m >= 6.0 or plant.ended,
    )
    # a sub-step ends where the next begins
    crossing = [(t_s, h) for (t_s, h, d0), (_, _, d1) in zip(starts, starts[1:]) if d0 < 5.0 <= d1]
    assert len(crossing) == 1
    t_s, h = crossing[0]
    road = [e.stamp_s for e in plant.events if e.name.startswith("road ")]
    assert road == [pytest.approx(t_s + h, abs=1e-12)]


def test_no_road_event_follows_the_stop_even_where_the_last_cut_crosses_a_segment(plant_cfg):
    """The stop is the last thing that happens: a road whose next segment begins inside the
    sub-step that ends the stop (found from the same stop on the surface alone) gives the same
    stop, its last event the stop, and no road event (the bike is at rest on entering it)."""

    def stop(cfg):  # type: ignore[no-untyped-def]
        plant = Plant(cfg)
        starts: list[float] = []
        advance_watching_substeps(
            plant, lambda x, t_s, h: starts.append(plant.distance_m), lambda: plant.ended
        )
        return plant, starts[-1]

    scenario = {"lever": "locked", "v0_kmh": 20.0, "noise": False, "faults": ""}
    plain, last_start_m = stop(plant_cfg.with_scenario(surface="asphalt", **scenario))
    at_m = 0.5 * (last_start_m + plain.distance_m)
    assert last_start_m < at_m < plain.distance_m
    split, _ = stop(plant_cfg.with_scenario(road=f"asphalt:{at_m!r},slippery", **scenario))
    assert split.distance_m == plain.distance_m and split.stop_time_s == plain.stop_time_s
    assert [e.name for e in split.events] == [e.name for e in plain.events]
    assert split.events[-1].name == "stopped"


def test_a_stop_from_low_to_high_grip_ends_sooner_than_on_low_grip_alone(plant_cfg, ecu_cfg):
    low = run_stop(plant_cfg.with_scenario(road="slippery", v0_kmh=65.0), ecu_cfg.make("smc_pwm"))
    jump = run_stop(
        plant_cfg.with_scenario(road="slippery:6,asphalt", v0_kmh=65.0), ecu_cfg.make("smc_pwm")
    )
    high = run_stop(plant_cfg.with_scenario(road="asphalt", v0_kmh=65.0), ecu_cfg.make("smc_pwm"))
    assert high.distance_m < jump.distance_m < low.distance_m
    assert not math.isnan(jump.distance_m)


@pytest.mark.parametrize("at_m", [3.0, 6.0, 10.0])
def test_smc_pwm_keeps_the_wheel_out_of_lock_after_a_high_to_low_step(plant_cfg, ecu_cfg, at_m):
    """In the second after the grip steps down, the front wheel is never locked longer than one
    ABS cycle (the median time between SMC-PWM's releases on the low-grip floor with the same
    rider and no step: about 75 ms; on asphalt the lift guard holds the caliper without
    cycling)."""
    from motoabs_ros.sim.metrics import longest_lock_s, release_period_s

    lever = "t4_asphalt_65_smc_pwm_moderate"
    cfg = plant_cfg.with_scenario(road=f"asphalt:{at_m},slippery", v0_kmh=65.0, lever=lever)
    run = run_stop(cfg, ecu_cfg.make("smc_pwm"))
    jump = next(e.stamp_s for e in run.events if e.name.startswith("road "))
    cycle = release_period_s(run_stop(cfg.with_scenario(road="slippery"), ecu_cfg.make("smc_pwm")))
    assert cycle is not None and 0.02 < cycle < 0.2
    assert longest_lock_s(run, jump, jump + 1.0) <= cycle
    # the same check catches a lock: without ABS the locked-wheel row's rider keeps the wheel
    # locked through that second (this squeeze without ABS pitches the bike over on asphalt)
    off = run_stop(cfg.with_scenario(lever="t4_asphalt_65_off_locked"), ecu_cfg.make("off"))
    assert off.outcome == "stopped"
    assert longest_lock_s(off, jump, jump + 1.0) > 0.9


def test_the_grip_scale_takes_its_range_ends_and_nothing_beyond(plant_cfg):
    from motoabs_ros.model.road import MU_SCALE_RANGE

    lo, hi = MU_SCALE_RANGE
    for k in (lo, hi):
        assert parse_road("asphalt", plant_cfg.surfaces, k).segments[0].mu_scale == k
    for k in (lo * 0.999, hi * 1.001):
        with pytest.raises(ConfigError, match="out of range|mu_scale"):
            parse_road("asphalt", plant_cfg.surfaces, k)
