"""The ECU's monitoring: per-signal checks, plausibility across signals, fault memory, fail-safe.

Every sample passes :meth:`Monitor.screen` before the estimator sees it: a reading that
is missing, not a number, out of its range or that moved faster than physics allows is
*rejected* (the last good value stands in for it) and counted. Then
:meth:`Monitor.cross_check` compares the signals with each other and with the ECU's own
estimate and commands. A check that fails for its debounce count in a row *confirms* a
fault: it is written to the fault memory with its first-detection time, the lamp lights
and stays lit to the end of the run (no recovery within one ignition cycle), and

- a fault of the rear wheel speed that no other signal can explain *degrades* the ECU: ABS stays on with the speed
  estimate resting on the accelerometer alone (as it already does while the rear wheel
  is lifted); the rear reading only ever corrected that estimate;
- any other confirmed fault latches *fail-safe*: ABS off, the motor driven home
  (compress) for ``failsafe_return_s`` so that the cam is at idle and the spool connects
  the lever to the caliper, then the motor off: conventional braking. A modulator fault
  switches the motor off at once (driving a faulty motor helps nothing).

Fault codes name the signal and the check (``FRONT_WHEEL_RATE``); :data:`IMPLICATED`
says which signals a code may point to when the check involves several.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from ..config import param
from ..signals import SensorSample

#: SensorSample field of each monitored signal.
SIGNALS = {"front_wheel": "front_wheel_radps", "rear_wheel": "rear_wheel_radps", "accel": "accel_x_mps2",
           "master_pressure": "master_pressure_pa", "caliper_pressure": "caliper_pressure_pa"}
#: Signals a cross-check code may point to (a single-signal code points to its own signal).
IMPLICATED = {
    "FRONT_WHEEL_NO_RECOVERY": ("front_wheel", "accel", "caliper_pressure"),
    "SPEED_ESTIMATE_LOW": ("accel", "front_wheel"),
    "SPEED_ESTIMATE_HIGH": ("accel", "rear_wheel"),
    "REAR_WHEEL_HIGH": ("rear_wheel", "accel"),
    "ACCEL_IMPLAUSIBLE": ("accel",),
    "CALIPER_ABOVE_MASTER": ("caliper_pressure", "master_pressure"),
    "MODULATOR_NO_RESPONSE": ("modulator", "caliper_pressure"),
    "ECU_OVERRUN": ("ecu",),
}


@dataclass(frozen=True)
class MonitorParams:
    """Thresholds and debounce counts of the checks (config/ecu.yaml says why each value)."""

    enabled: bool = param("run the checks (false: a bare control law, no lamp, no fail-safe)")
    confirm_samples: int = param("failing samples in a row that confirm a missing, invalid, out-of-range "
                                 "or too-fast reading", 1, 100)
    wheel_max_radps: float = param("highest wheel speed the encoders accept", 1.0, 10000.0)
    accel_max_mps2: float = param("accelerometer full scale (|reading| beyond it is out of range)", 1.0, 1000.0)
    pressure_max_pa: float = param("pressure transmitters' full scale", 1e5, 1e8)
    wheel_decel_per_pa_radps2: float = param("front wheel deceleration per pascal of brake pressure at most "
                                             "(brake gain over wheel inertia)", 0.0, 1.0)
    wheel_spinup_max_radps2: float = param("fastest the front wheel can spin up (all the tyre's grip)", 1.0, 1e6)
    rear_drop_max_radps2: float = param("fastest the rear wheel reading can fall (touch-down of a lifted rear)",
                                        1.0, 1e6)
    rear_rise_max_radps2: float = param("fastest the unbraked, undriven rear wheel can spin up", 1.0, 1e6)
    wheel_margin_radps: float = param("allowance for encoder quantisation in the wheel checks", 0.0, 100.0)
    frozen_samples: int = param("identical front readings in a row, while braking, that mean a frozen sensor",
                                2, 1000)
    accel_frozen_samples: int = param("identical accelerometer readings in a row that mean a frozen sensor",
                                      2, 1000)
    frozen_min_decel_mps2: float = param("deceleration above which the front reading must change", 0.0, 50.0)
    mismatch_samples: int = param("samples in a row with the front wheel faster than the rear", 1, 1000)
    mismatch_ratio: float = param("front may exceed rear by this share (plus the margin)", 0.0, 1.0)
    accel_jerk_max_mps3: float = param("fastest the accelerometer reading can change", 1.0, 1e6)
    accel_drop_max_mps2: float = param("largest fall of the deceleration in one sample without the front wheel "
                                       "spinning up", 0.1, 1000.0)
    accel_spinup_radps: float = param("front wheel rise in one sample that lets the deceleration fall", 0.0, 100.0)
    recovery_slip: float = param("slip above which a released wheel must be spinning up", 0.0, 1.0)
    recovery_pressure_pa: float = param("caliper pressure below which the wheel counts as released", 0.0, 1e7)
    recovery_rise_radps: float = param("front wheel rise per sample below which it is not spinning up", 0.0, 100.0)
    recovery_samples: int = param("samples in a row of a released wheel that stays slow", 1, 1000)
    estimate_margin_mps: float = param("front wheel may exceed the speed estimate by this much", 0.0, 50.0)
    estimate_samples: int = param("samples in a row with the front wheel faster than the estimate", 1, 1000)
    lift_decel_mps2: float = param("deceleration below which the rear wheel cannot be lifted (g La / HG, less a "
                                   "margin)", 0.0, 100.0)
    reference_margin_mps: float = param("a grounded rear wheel may differ from the speed estimate by this much", 0.0, 50.0)
    reference_samples: int = param("samples in a row with a grounded rear wheel away from the estimate", 1, 1000)
    caliper_over_master_pa: float = param("caliper may read this much above master", 0.0, 1e7)
    caliper_over_samples: int = param("samples in a row with the caliper above master", 1, 1000)
    cam_speed_radps: float = param("the ECU's model of the cam speed at full duty", 0.1, 1000.0)
    cam_travel_rad: float = param("the ECU's model of the cam travel from idle to full lift", 0.1, 10.0)
    modulator_travel_rad: float = param("commanded cam travel after which the caliper must have moved", 0.01, 10.0)
    modulator_response_pa: float = param("caliper change that counts as a response", 0.0, 1e7)
    modulator_samples: int = param("samples in a row without a response that confirm a modulator fault", 1, 1000)
    failsafe_return_s: float = param("time the motor is driven home on fail-safe before it is switched off",
                                     0.0, 10.0)


@dataclass
class FaultRecord:
    """One entry of the fault memory."""

    code: str
    signal: str  # the signal the check points to first
    detected_s: float  # first failing sample
    confirmed_s: float | None = None  # when the debounce confirmed it (None: seen, never confirmed)
    count: int = 0  # failing samples in all

    def as_dict(self) -> dict[str, object]:
        """Plain dict for JSON and diagnostics."""
        return {"code": self.code, "signal": self.signal, "detected_s": self.detected_s,
                "confirmed_s": self.confirmed_s, "count": self.count}


@dataclass
class _Held:
    """The last accepted reading of one signal."""

    value: float | None = None
    stamp_s: float | None = None


@dataclass
class Monitor:
    """Checks, fault memory, lamp and the fail-safe latch of one ECU."""

    p: MonitorParams
    memory: dict[str, FaultRecord] = field(default_factory=dict)
    lamp_on_s: float | None = None
    failsafe_s: float | None = None
    degraded_s: float | None = None
    modulator_fault: bool = False

    def __post_init__(self) -> None:
        self._held = {name: _Held() for name in SIGNALS}
        self._streak: dict[str, int] = {}
        self._frozen = {"front_wheel": 0, "accel": 0}
        self._raw_last: dict[str, float | None] = {}
        self._cam_est = 0.0
        self._ref_open = (0.0, math.nan)  # (cam estimate, caliper) where the last decompress began
        self._ref_close = (0.0, math.nan)
        self._last_pressures: tuple[float, float] | None = None
        self._last_stamp: float | None = None
        self.bad_signals: set[str] = set()  # confirmed faulty: no longer read at all
        self._prev_rise: float | None = None

    # --- state -----------------------------------------------------------------------------
    @property
    def lamp(self) -> bool:
        """The warning lamp: lit by the first confirmed fault, to the end of the run."""
        return self.lamp_on_s is not None

    @property
    def failsafe(self) -> bool:
        """ABS switched off."""
        return self.failsafe_s is not None

    @property
    def rear_trusted(self) -> bool:
        """False once a rear-wheel fault is confirmed (the estimator then ignores it)."""
        return self.degraded_s is None

    def active_codes(self) -> list[str]:
        """Confirmed codes, in the order they were confirmed."""
        return [r.code for r in sorted(self.memory.values(), key=lambda r: r.confirmed_s or 0.0)
                if r.confirmed_s is not None]

    # --- bookkeeping -----------------------------------------------------------------------
    def _fail(self, code: str, signal: str, stamp_s: float, confirm: int) -> None:
        """One failing sample of check ``code``; confirms it after ``confirm`` in a row."""
        rec = self.memory.get(code)
        if rec is None:
            rec = self.memory[code] = FaultRecord(code, signal, stamp_s)
        rec.count += 1
        n = self._streak[code] = self._streak.get(code, 0) + 1
        if n >= confirm and rec.confirmed_s is None:
            rec.confirmed_s = stamp_s
            self._confirm(signal, stamp_s, len(IMPLICATED.get(code, (signal,))) > 1)

    def _pass(self, code: str) -> None:
        self._streak[code] = 0

    def _confirm(self, signal: str, stamp_s: float, ambiguous: bool = False) -> None:
        """Light the lamp; degrade (a rear-wheel fault only it can explain) or latch fail-safe."""
        if signal in SIGNALS:
            self.bad_signals.add(signal)
        if self.lamp_on_s is None:
            self.lamp_on_s = stamp_s
        if signal == "rear_wheel" and not ambiguous:
            if self.degraded_s is None:
                self.degraded_s = stamp_s
            return
        if signal == "modulator":
            self.modulator_fault = True
        if self.failsafe_s is None:
            self.failsafe_s = stamp_s

    def report(self, code: str, signal: str, stamp_s: float) -> None:
        """A fault found outside the sample checks (the node's overrun watch): confirmed at once."""
        self._fail(code, signal, stamp_s, 1)

    def command(self, stamp_s: float) -> float:
        """The fail-safe motor command: home (compress) for ``failsafe_return_s``, then off."""
        assert self.failsafe_s is not None
        if self.modulator_fault or stamp_s - self.failsafe_s >= self.p.failsafe_return_s:
            return 0.0
        return 1.0

    # --- checks on each signal alone -------------------------------------------------------
    def screen(self, s: SensorSample) -> SensorSample:
        """The sample with every rejected reading replaced by the last accepted one."""
        if not self.p.enabled:
            return s
        p = self.p
        t = s.stamp_s
        limits = {"front_wheel": (0.0, p.wheel_max_radps), "rear_wheel": (0.0, p.wheel_max_radps),
                  "accel": (-p.accel_max_mps2, p.accel_max_mps2),
                  "master_pressure": (0.0, p.pressure_max_pa * 1.001),
                  "caliper_pressure": (0.0, p.pressure_max_pa * 1.001)}
        values: dict[str, float | None] = {}
        for name, attr in SIGNALS.items():
            raw = getattr(s, attr)
            held = self._held[name]
            prefix = name.upper()
            ok = True
            for code, bad in ((f"{prefix}_TIMEOUT", raw is None),
                              (f"{prefix}_INVALID", raw is not None and not math.isfinite(raw))):
                if bad:
                    self._fail(code, name, t, p.confirm_samples)
                    ok = False
                else:
                    self._pass(code)
            if ok:
                assert raw is not None
                lo, hi = limits[name]
                code = f"{prefix}_RANGE"
                if not lo <= raw <= hi:
                    self._fail(code, name, t, p.confirm_samples)
                    ok = False
                else:
                    self._pass(code)
            if ok and held.value is not None and held.stamp_s is not None:
                assert raw is not None
                ok = self._rate_ok(name, raw, held, s, t)
            if ok:
                held.value, held.stamp_s = raw, t
            values[attr] = None if name in self.bad_signals else held.value
        self._frozen_checks(s, t)
        self._last_stamp = t
        return SensorSample(t, **values)  # type: ignore[arg-type]

    def _pressure_bound_pa(self, s: SensorSample) -> float:
        """Highest brake pressure that can have acted since the previous sample (saturated: any)."""
        readings = [v for v in (s.master_pressure_pa, s.caliper_pressure_pa) if v is not None and math.isfinite(v)]
        if self._last_pressures is not None:
            readings.extend(self._last_pressures)
        if not readings or max(readings) >= 0.99 * self.p.pressure_max_pa or any(
                r.confirmed_s is not None and r.signal.endswith("pressure") for r in self.memory.values()):
            return math.inf
        return max(readings)

    def _rate_ok(self, name: str, raw: float, held: _Held, s: SensorSample, t: float) -> bool:
        """Did the reading move no faster than physics allows since the last accepted one?"""
        p = self.p
        assert held.value is not None and held.stamp_s is not None
        # One sample period of allowance, however long ago the held value was taken: after a rejected
        # jump the reading must come back to where the wheel can be, not wander off with the time.
        gap = t - (self._last_stamp if self._last_stamp is not None else held.stamp_s)
        change = raw - held.value
        if name == "front_wheel":
            drop = p.wheel_decel_per_pa_radps2 * self._pressure_bound_pa(s) * gap + p.wheel_margin_radps
            bad = change < -drop or change > p.wheel_spinup_max_radps2 * gap + p.wheel_margin_radps
        elif name == "rear_wheel":
            bad = (change < -(p.rear_drop_max_radps2 * gap + p.wheel_margin_radps)
                   or change > p.rear_rise_max_radps2 * gap + p.wheel_margin_radps)
        elif name == "accel":
            bad = abs(change) > p.accel_jerk_max_mps3 * gap
        else:
            return True
        code = f"{name.upper()}_RATE"
        if bad:
            self._fail(code, name, t, p.confirm_samples)
            return False
        self._pass(code)
        return True

    def _frozen_checks(self, s: SensorSample, t: float) -> None:
        """Readings that should move and did not change by a single bit."""
        p = self.p
        for name, need in (("front_wheel", p.frozen_samples), ("accel", p.accel_frozen_samples)):
            raw = getattr(s, SIGNALS[name])
            last = self._raw_last.get(name)
            self._raw_last[name] = raw
            if name == "front_wheel":  # a locked wheel legitimately reads 0 for as long as it is locked
                decel = -(s.accel_x_mps2 or 0.0)
                moving = raw is not None and raw != 0.0 and decel > p.frozen_min_decel_mps2
            else:  # a live accelerometer never repeats a reading to the bit while the bike moves
                moving = raw is not None
            if moving and raw == last:
                self._frozen[name] += 1
            else:
                self._frozen[name] = 0
            code = f"{name.upper()}_FROZEN"
            if self._frozen[name] + 1 >= need:
                self._fail(code, name, t, 1)
            else:
                self._pass(code)

    # --- checks across signals -------------------------------------------------------------
    def cross_check(self, s: SensorSample, speed_mps: float, slip: float, wheel_radius_m: float,
                    abs_min_speed_mps: float, last_command: float, dt_s: float) -> None:
        """Plausibility of the screened sample against the other signals, the estimate and the commands.

        ``last_command`` is the command the ECU gave one sample ago (what moved the modulator since)."""
        if not self.p.enabled:
            return
        p = self.p
        t = s.stamp_s
        front, rear, accel = s.front_wheel_radps, s.rear_wheel_radps, s.accel_x_mps2
        pm, pc = s.master_pressure_pa, s.caliper_pressure_pa
        prev = getattr(self, "_prev", None)
        self._prev = s
        moving = speed_mps > abs_min_speed_mps
        if front is not None and rear is not None and self.rear_trusted:
            code = "WHEEL_SPEED_MISMATCH"
            if front > rear * (1.0 + p.mismatch_ratio) + p.wheel_margin_radps:
                # which one? The rear is wrong if it sits below the estimate while the front agrees with it
                est_radps = speed_mps / wheel_radius_m
                rear_low = rear < est_radps * (1.0 - p.mismatch_ratio) - p.wheel_margin_radps
                signal = "rear_wheel" if rear_low and front <= est_radps * 1.05 + p.wheel_margin_radps else "front_wheel"
                self._fail("REAR_WHEEL_LOW" if signal == "rear_wheel" else "FRONT_WHEEL_HIGH", signal, t,
                           p.mismatch_samples)
            else:
                self._pass("REAR_WHEEL_LOW")
                self._pass("FRONT_WHEEL_HIGH")
            del code
        if rear is not None and accel is not None and self.rear_trusted and moving:
            # Braking gently the rear wheel is on the ground and reads the bike's speed: it and the
            # estimate must agree. Rear too fast: the rear sensor (a too-slow estimate is caught by the
            # front wheel below). Rear too slow while the front is slower still: the estimate runs high.
            grounded = -accel < p.lift_decel_mps2
            rear_mps = rear * wheel_radius_m
            high = grounded and rear_mps > speed_mps + p.reference_margin_mps
            low = grounded and rear_mps < speed_mps - p.reference_margin_mps and (front or 0.0) <= rear
            for code, bad, signal in (("REAR_WHEEL_HIGH", high, "rear_wheel"), ("SPEED_ESTIMATE_HIGH", low, "accel")):
                if bad:
                    self._fail(code, signal, t, p.reference_samples)
                else:
                    self._pass(code)
        if front is not None and speed_mps > 0.0:
            code = "SPEED_ESTIMATE_LOW"
            if front * wheel_radius_m > speed_mps * 1.03 + p.estimate_margin_mps:
                self._fail(code, "accel", t, p.estimate_samples)
            else:
                self._pass(code)
        rise = None
        if prev is not None and front is not None and prev.front_wheel_radps is not None:
            rise = front - prev.front_wheel_radps
        if rise is not None and pc is not None and moving:
            code = "FRONT_WHEEL_NO_RECOVERY"
            if slip > p.recovery_slip and pc < p.recovery_pressure_pa and rise < p.recovery_rise_radps:
                self._fail(code, "front_wheel", t, p.recovery_samples)
            else:
                self._pass(code)
        if prev is not None and accel is not None and prev.accel_x_mps2 is not None and rise is not None and moving:
            code = "ACCEL_IMPLAUSIBLE"
            decel_fall = accel - prev.accel_x_mps2  # > 0: the deceleration fell
            # the deceleration (a tick's average) trails the wheel's spin-up by up to a tick
            spun = rise + (self._prev_rise or 0.0)
            if decel_fall > p.accel_drop_max_mps2 and spun < p.accel_spinup_radps:
                self._fail(code, "accel", t, p.confirm_samples)
            else:
                self._pass(code)
        self._prev_rise = rise
        if pm is not None and pc is not None:
            code = "CALIPER_ABOVE_MASTER"
            if pc > pm + p.caliper_over_master_pa:
                self._fail(code, "caliper_pressure", t, p.caliper_over_samples)
            else:
                self._pass(code)
            self._modulator_check(t, pm, pc, last_command, dt_s)
            self._last_pressures = (pm, pc)

    def _modulator_check(self, t: float, pm: float, pc: float, last_command: float, dt_s: float) -> None:
        """The caliper must follow the cam travel the ECU commanded (its own model of the cam)."""
        p = self.p
        before = self._cam_est
        self._cam_est = min(p.cam_travel_rad, max(0.0, before - last_command * p.cam_speed_radps * dt_s))
        moved = self._cam_est - before
        if moved <= 0.0 or math.isnan(self._ref_open[1]):
            self._ref_open = (self._cam_est, pc)
        if moved >= 0.0 or math.isnan(self._ref_close[1]):
            self._ref_close = (self._cam_est, pc)
        code = "MODULATOR_NO_RESPONSE"
        if max(pm, pc, self._ref_open[1], self._ref_close[1]) >= 0.99 * p.pressure_max_pa:
            self._pass(code)  # a saturated transmitter cannot show the change
            return
        cam0, p0 = self._ref_open
        opened = self._cam_est - cam0 > p.modulator_travel_rad and p0 > 2 * p.modulator_response_pa \
            and pc > p0 - p.modulator_response_pa
        cam1, p1 = self._ref_close
        closed = cam1 - self._cam_est > p.modulator_travel_rad and pm - p1 > 2 * p.modulator_response_pa \
            and pc < p1 + p.modulator_response_pa
        if opened or closed:
            self._fail(code, "modulator", t, p.modulator_samples)
        else:
            self._pass(code)
