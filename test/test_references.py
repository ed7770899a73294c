"""Checks against references the code did not compute: a separate integration of eq. 4, the
literal slip band on a constructed run, the type hashes of the installed type supports."""

from __future__ import annotations

import math
import time

import numpy as np
import pytest
from conftest import next_domain_id
from scipy.integrate import solve_ivp

from motoabs_ros.model.bike import GRAVITY_MPS2
from motoabs_ros.model.tyre import adhesion
from motoabs_ros.signals import EcuOutput, Truth
from motoabs_ros.sim.closedloop import Run, run_stop
from motoabs_ros.sim.metrics import summarise


def eq4_decel(v: float, mu_f: float, mu_r: float, b) -> float:  # noqa: ANN001 - BikeParams
    """Eq. 4 written out here: moments about the rear contact give Nf = (M g Lb + M a HG -
    Fw Hw) / L, the horizontal balance M a = Fw + mu_f Nf + mu_r (M g - Nf); solved for a."""
    m, g, big_l = b.mass_kg, GRAVITY_MPS2, b.wheelbase_m
    fw = b.wind_coeff_n_per_m2s2 * v * v
    # M a = Fw + mu_r M g + (mu_f - mu_r) (M g Lb - Fw Hw + M a HG) / L
    num = (
        fw + mu_r * m * g + (mu_f - mu_r) * (m * g * b.cg_to_rear_m - fw * b.wind_height_m) / big_l
    )
    return num / (m - (mu_f - mu_r) * m * b.cg_height_m / big_l)


def test_a_locked_wheel_stop_matches_a_separate_integration_of_eq4(plant_cfg, ecu_cfg):
    """The slippery floor, no ABS, a step far above lock: from the first tick the wheel is
    locked, the rest of the stop is eq. 4 with mu(S=1, V) on the front and the rolling
    resistance on the rear. scipy's adaptive RK45 (rtol 1e-10) from the plant's state at that
    tick to rest gives the same remaining distance and time within 0.5 %."""
    cfg = plant_cfg.with_scenario(
        surface="slippery", v0_kmh=45.0, lever="locked", noise=False, faults=""
    )
    run = run_stop(cfg, ecu_cfg.make("none"))
    tyre, bike = cfg.surfaces["slippery"], cfg.params.bike
    truths = run.truths
    i = next(k for k, t in enumerate(truths) if t.slip >= 1.0 - 1e-9)
    assert truths[i].stamp_s < 0.1  # locked within the first ticks
    floor = cfg.params.integration.slip_speed_floor_mps  # below it slip is taken against it
    assert all(t.slip >= 1.0 - 1e-9 for t in truths[i:] if t.speed_mps > floor)  # to the end
    assert not any(t.lifted for t in truths)  # eq. 4 holds: the rear stays on the road

    def rhs(_t: float, y: list[float]) -> list[float]:
        v = max(y[0], 0.0)
        mu_f = float(adhesion(tyre, 1.0, v))
        mu_r = tyre.c1 + tyre.c2 * v
        return [-eq4_decel(v, mu_f, mu_r, bike), v]

    def at_rest(_t: float, y: list[float]) -> float:
        return y[0]

    at_rest.terminal, at_rest.direction = True, -1  # type: ignore[attr-defined]
    ref = solve_ivp(
        rhs,
        (0.0, 30.0),
        [truths[i].speed_mps, 0.0],
        events=at_rest,
        rtol=1e-10,
        atol=1e-12,
        max_step=0.01,
    )
    ref_time = float(ref.t_events[0][0])
    ref_distance = float(ref.y_events[0][0][1])
    assert run.distance_m - truths[i].distance_m == pytest.approx(ref_distance, rel=0.005)
    assert run.stop_time_s - truths[i].stamp_s == pytest.approx(ref_time, rel=0.005)
    # the check can fail: the same integration with the locked-wheel adhesion 5 % higher
    assert (
        abs(ref_distance / 1.05 - (run.distance_m - truths[i].distance_m)) > 0.005 * ref_distance
    )


def _truth(k: int, slip: float) -> Truth:
    return Truth(
        0.01 * k, 0.1 * k, 10.0, 5.0, 40.0, slip, 1000.0, 500.0, False, 1e6, 1e6, 0.0, False, 0.0
    )


def _output(k: int, active: bool) -> EcuOutput:
    return EcuOutput(0.01 * k, 0.0, 10.0, 0.0, math.nan, active, "smc_pwm")


def test_the_slip_band_share_is_the_literal_band_over_the_abs_phase():
    """Eight samples with ABS acting, their true slips chosen on and around the band's edges,
    two more without ABS: the share is counted here from the literal band 0.08 <= S <= 0.30."""
    slips = [0.05, 0.08, 0.1, 0.3, 0.31, 0.2, 0.9, 0.29, 0.15, 0.15]
    active = [True] * 8 + [False] * 2
    run = Run(
        outputs=[_output(k, a) for k, a in enumerate(active)],
        truths=[_truth(k, s) for k, s in enumerate(slips)] + [_truth(len(slips), 0.0)],
        stop_time_s=0.1,
        distance_m=1.0,
        v0_mps=10.0,
    )
    run.samples = [None] * len(slips)  # type: ignore[list-item]
    in_band = [0.08 <= s <= 0.30 for s, a in zip(slips, active) if a]
    s = summarise(run)
    assert s.slip_in_band_share == sum(in_band) / len(in_band) == 5 / 8
    assert s.abs_active_share == 0.8
    assert s.lock_share == pytest.approx(1 / 10) and s.lock_longest_s == pytest.approx(0.01)


def test_the_bag_records_the_type_hashes_of_the_installed_type_supports():
    """What the bag writer records per topic equals the hash the middleware reports for a live
    publisher of that type (computed by the installed type support, not read by this package)."""
    import rclpy

    from motoabs_ros.bag.msgdefs import type_hash
    from motoabs_ros.nodes import topics as T

    types = sorted({t.msgtype for t in T.BY_NAME.values()})
    ctx = rclpy.Context()
    rclpy.init(context=ctx, domain_id=next_domain_id())
    try:
        node = rclpy.create_node("hash_probe", context=ctx)
        for i, msgtype in enumerate(types):
            node.create_publisher(T.message_class(msgtype), f"probe_{i}", 1)
        live: dict[str, str] = {}
        deadline = time.monotonic() + 10.0
        while len(live) < len(types) and time.monotonic() < deadline:
            for i, msgtype in enumerate(types):
                infos = node.get_publishers_info_by_topic(f"/probe_{i}")
                if infos:
                    live[msgtype] = str(infos[0].topic_type_hash)
            time.sleep(0.05)
        node.destroy_node()
    finally:
        rclpy.shutdown(context=ctx)
    assert set(live) == set(types)
    for msgtype in types:
        assert type_hash(msgtype) == live[msgtype], msgtype
    assert len(set(live.values())) == len(types)  # and they tell the types apart
    assert np.all([h.startswith("RIHS01_") and len(h) == 71 for h in live.values()])


def test_the_ecu_answers_identical_samples_identically_whatever_the_truth(plant_cfg, ecu_cfg):
    """The ECU reads sensors only: fed the samples of one stop while a different bike (another
    surface and speed) runs beside it in the same process, it gives the same outputs, bit for
    bit, as when it was fed them the first time."""
    from motoabs_ros.model.plant import Plant

    first = run_stop(plant_cfg, ecu_cfg.make("smc_pwm"))
    other = Plant(plant_cfg.with_scenario(surface="slippery", v0_kmh=45.0))
    ecu = ecu_cfg.make("smc_pwm")
    again = []
    for sample in first.samples:
        again.append(ecu.step(sample))
        if not other.ended:
            other.sample()
            other.advance(-1.0)
    assert other.truth().speed_mps != first.truths[len(again) - 1].speed_mps
    assert again == first.outputs
