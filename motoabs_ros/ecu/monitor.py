"""The ECU's monitoring: per-signal checks, plausibility across signals, fault memory, fail-safe.

Every sample passes :meth:`Monitor.screen` before the estimator sees it: a reading that
is missing, not a number, out of its range or that moved faster than physics allows is
*rejected* (the last good value stands in for it) and counted. Then
:meth:`Monitor.cross_check` compares the signals with each other and with the ECU's own
estimate and commands. A check that fails for its debounce count in a row *confirms* a
fault: it is written to the fault memory with its first-detection time, the lamp lights
and stays lit to the end of the run (no recovery within one ignition cycle), and

- a fault of the rear wheel speed that no other signal can explain *degrades* the ECU: ABS stays
  on with the speed estimate resting on the accelerometer alone (as it already does while the
  rear wheel is lifted); the rear reading only ever corrected that estimate;
- so does a fault of the caliper transmitter that no other signal can explain: ABS stays on (no
  control law reads the caliper), the rear-lift guard regulates on the master pressure and the
  deceleration instead (ecu/lift.py); the checks of the modulator against the caliper stop
  with it, so a later modulator fault goes unseen (a second fault);
- any other confirmed fault latches *fail-safe*: ABS off, the motor driven home
  (compress) for ``failsafe_return_s`` so that the cam is at idle and the spool connects
  the lever to the caliper, then the motor off: conventional braking. A modulator fault
  switches the motor off at once (driving a faulty motor helps nothing).

Fault codes name the signal and the check (``FRONT_WHEEL_RATE``); :data:`IMPLICATED`
says which signals a code may point to when the check involves several.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..config import param
from ..signals import SensorSample

#: SensorSample field of each monitored signal, in the order of a sample.
SIGNALS = {
    "front_wheel": "front_wheel_radps",
    "rear_wheel": "rear_wheel_radps",
    "accel": "accel_x_mps2",
    "master_pressure": "master_pressure_pa",
    "caliper_pressure": "caliper_pressure_pa",
}
_NAMES = tuple(SIGNALS)
FRONT, REAR, ACCEL, MASTER, CALIPER = range(5)
#: Signals a cross-check code may point to (a single-signal code points to its own signal).
IMPLICATED = {
    "FRONT_WHEEL_NO_RECOVERY": ("front_wheel", "accel", "caliper_pressure"),
    "SPEED_ESTIMATE_LOW": ("accel", "front_wheel"),
    "SPEED_ESTIMATE_HIGH": ("accel", "rear_wheel"),
    "REAR_WHEEL_HIGH": ("rear_wheel", "accel"),
    # the front faster than the rear and the estimate cannot say which: front high, or rear low
    "FRONT_WHEEL_HIGH": ("front_wheel", "rear_wheel"),
    "ACCEL_BIAS": ("accel", "rear_wheel"),
    "ACCEL_IMPLAUSIBLE": ("accel",),
    "CALIPER_ABOVE_MASTER": ("caliper_pressure", "master_pressure"),
    "MODULATOR_NO_RESPONSE": ("modulator", "caliper_pressure"),
    "ECU_OVERRUN": ("ecu",),
}
#: Signals whose fault alone (no other signal implicated) degrades instead of failing safe.
_DEGRADING = ("rear_wheel", "caliper_pressure")
#: The checks that compare the two pressures with each other or with the ECU's cam model: they
#: judge only a sample whose pressures were both read and accepted (not held).
_PRESSURE_VERDICTS = ("CALIPER_ABOVE_MASTER", "MODULATOR_NO_RESPONSE", "CALIPER_PRESSURE_FROZEN")


@dataclass(frozen=True)
class MonitorParams:
    """Thresholds and debounce counts of the checks (config/ecu.yaml says why each value)."""

    enabled: bool = param("run the checks (false: a bare control law, no lamp, no fail-safe)")
    confirm_samples: int = param(
        "failing samples in a row that confirm a missing, invalid, out-of-range "
        "or too-fast reading",
        1,
        100,
    )
    wheel_max_radps: float = param("highest wheel speed the encoders accept", 1.0, 10000.0)
    accel_max_mps2: float = param(
        "accelerometer full scale (|reading| beyond it is out of range)", 1.0, 1000.0
    )
    pressure_max_pa: float = param("pressure transmitters' full scale", 1e5, 1e8)
    wheel_decel_per_pa_radps2: float = param(
        "front wheel deceleration per pascal of brake pressure at most "
        "(brake gain over wheel inertia)",
        0.0,
        1.0,
    )
    wheel_spinup_max_radps2: float = param(
        "fastest the front wheel can spin up (all the tyre's grip)", 1.0, 1e6
    )
    rear_drop_max_radps2: float = param(
        "fastest the rear wheel reading can fall (touch-down of a lifted rear)", 1.0, 1e6
    )
    rear_rise_max_radps2: float = param(
        "fastest the unbraked, undriven rear wheel can spin up", 1.0, 1e6
    )
    wheel_margin_radps: float = param(
        "allowance for encoder quantisation in the wheel checks", 0.0, 100.0
    )
    frozen_samples: int = param(
        "identical front readings in a row, while braking, that mean a frozen sensor", 2, 1000
    )
    accel_frozen_samples: int = param(
        "identical accelerometer readings in a row that mean a frozen sensor", 2, 1000
    )
    frozen_min_decel_mps2: float = param(
        "deceleration above which the front reading must change", 0.0, 50.0
    )
    frozen_pressure_step_pa: float = param(
        "a caliper change in one sample above which it must change too", 0.0, 1e7
    )
    mismatch_samples: int = param(
        "samples in a row with the front wheel faster than the rear", 1, 1000
    )
    mismatch_ratio: float = param(
        "front may exceed rear by this share (plus the margin)", 0.0, 1.0
    )
    accel_jerk_max_mps3: float = param("fastest the accelerometer reading can change", 1.0, 1e6)
    accel_rest_mps2: float = param(
        "with the front wheel at 0, a reading between the last one and 0 (this much beyond) is "
        "taken whatever the jump (the deceleration ends at once when the bike comes to rest)",
        0.0,
        10.0,
    )
    accel_drop_max_mps2: float = param(
        "largest fall of the deceleration in one sample with the front wheel neither spinning up "
        "nor running into lock",
        0.1,
        1000.0,
    )
    accel_spinup_radps: float = param(
        "front wheel change over two samples, up or down, that lets the deceleration fall",
        0.0,
        100.0,
    )
    recovery_slip: float = param("slip above which a released wheel must be spinning up", 0.0, 1.0)
    recovery_pressure_pa: float = param(
        "caliper pressure below which the wheel counts as released", 0.0, 1e7
    )
    recovery_rise_radps: float = param(
        "front wheel rise per sample below which a released wheel is not spinning up (grip to "
        "spare: at most this is asked)",
        0.0,
        100.0,
    )
    recovery_rise_min_radps: float = param(
        "the rise asked of a released wheel with no deceleration measured", 0.0, 100.0
    )
    recovery_rise_per_decel_radps: float = param(
        "rise asked per m/s^2 of measured deceleration, up to recovery_rise_radps (a slipping "
        "tyre's force both slows the bike and spins the wheel up)",
        0.0,
        10.0,
    )
    recovery_samples: int = param("samples in a row of a released wheel that stays slow", 1, 1000)
    estimate_margin_mps: float = param(
        "front wheel may exceed the speed estimate by this much", 0.0, 50.0
    )
    estimate_samples: int = param(
        "samples in a row with the front wheel faster than the estimate", 1, 1000
    )
    lift_decel_mps2: float = param(
        "deceleration below which the rear wheel cannot be lifted (g La / HG, less a margin)",
        0.0,
        100.0,
    )
    lift_hold_s: float = param(
        "after the deceleration was last above lift_decel_mps2 the rear may still be in the "
        "air this long (the bike pitches back under gravity)",
        0.0,
        10.0,
    )
    reference_margin_mps: float = param(
        "a grounded rear wheel may differ from the speed estimate by this much", 0.0, 50.0
    )
    reference_samples: int = param(
        "samples in a row with a grounded rear wheel away from the estimate", 1, 1000
    )
    accel_bias_window_s: float = param(
        "time constant over which the rear wheel's pull on the estimate is "
        "averaged into an accelerometer error",
        0.01,
        10.0,
    )
    accel_bias_max_mps2: float = param(
        "largest accelerometer error that average may show", 0.01, 50.0
    )
    accel_bias_samples: int = param("samples in a row beyond it", 1, 1000)
    accel_bias_settle_samples: int = param(
        "samples the rear wheel must have been taken before it counts", 0, 1000
    )
    caliper_over_master_pa: float = param("caliper may read this much above master", 0.0, 1e7)
    caliper_over_samples: int = param("samples in a row with the caliper above master", 1, 1000)
    cam_speed_radps: float = param("the ECU's model of the cam speed at full duty", 0.1, 1000.0)
    cam_travel_rad: float = param(
        "the ECU's model of the cam travel from idle to full lift", 0.1, 10.0
    )
    modulator_travel_rad: float = param(
        "commanded cam travel after which the caliper must have moved", 0.01, 10.0
    )
    modulator_response_pa: float = param(
        "the check applies when the caliper can move at least this much", 0.0, 1e7
    )
    modulator_response_share: float = param(
        "share of that room the caliper must cover to count as a response "
        "(the check valve's orifice alone refills a little)",
        0.0,
        1.0,
    )
    modulator_samples: int = param(
        "samples in a row without a response that confirm a modulator fault", 1, 1000
    )
    caliper_frozen_samples: int = param(
        "identical caliper readings in a row, the cam released and the caliper held below the "
        "master, that mean a frozen transmitter",
        2,
        1000,
    )
    modulator_min_duty: float = param(
        "a release commanded at a lower duty starts the judged travel afresh (the orifice "
        "refills the caliper as fast as a slow bleed lets it down)",
        0.0,
        1.0,
    )
    caliper_rate_per_duty_pa_per_s: float = param(
        "the fastest the cam moves the caliper per unit of duty (the largest of the last three "
        "commands): a reading that changes faster is noise",
        0.0,
        1e10,
    )
    caliper_noise_margin_pa: float = param(
        "a caliper reading may change this much beyond that rate (the transmitter's own noise)",
        0.0,
        1e7,
    )
    caliper_valve_rad: float = param(
        "the rate is not judged while an apply has the cam model this near home (the spool may "
        "reconnect the master: the loaded cam lags the model)",
        0.0,
        10.0,
    )
    caliper_noise_hits: float = param(
        "changes beyond the rate, less caliper_noise_leak for each judged change within it, "
        "that confirm a noisy transmitter",
        1.0,
        1000.0,
    )
    caliper_noise_leak: float = param(
        "what each judged change within the rate takes off that count", 0.0, 1.0
    )
    failsafe_return_s: float = param(
        "time the motor is driven home on fail-safe before it is switched off", 0.0, 10.0
    )


@dataclass
class FaultRecord:
    """One entry of the fault memory."""

    code: str
    signal: str  # the signal the check points to first
    detected_s: float  # first failing sample
    confirmed_s: float | None = (
        None  # when the debounce confirmed it (None: seen, never confirmed)
    )
    count: int = 0  # failing samples in all

    def as_dict(self) -> dict[str, object]:
        """Plain dict for JSON and diagnostics."""
        return {
            "code": self.code,
            "signal": self.signal,
            "detected_s": self.detected_s,
            "confirmed_s": self.confirmed_s,
            "count": self.count,
        }


class Monitor:
    """Checks, fault memory, lamp and the fail-safe latch of one ECU.

    Written for the healthy path to cost little (it runs every 10 ms beside the control law):
    each reading is first tested against its range and rate in one comparison each, and the
    bookkeeping of a check happens only when it fails."""

    __slots__ = (
        "memory",
        "lamp_on_s",
        "failsafe_s",
        "degraded_s",
        "modulator_fault",
        "_cmd_hist",
        "_cam_hist",
        "_pc_fresh",
        "_noisy",
        "_bad",
        "_any_bad",
        "_held",
        "_streak",
        "_failed_now",
        "_frozen",
        "_raw_front",
        "_raw_accel",
        "_prev",
        "_prev_rise",
        "_hard_braking_s",
        "_bias",
        "_taken",
        "_cam_est",
        "_ref_open",
        "_home",
        "_open_checks",
        "_last_pressures",
        "_fresh_pressures",
        "_last_stamp",
        "_p",
        "_limits",
        "_k",
        "_kc",
        "_codes",
        "_saturated_pa",
    )

    def __init__(self, p: MonitorParams) -> None:
        self.memory: dict[str, FaultRecord] = {}
        self.lamp_on_s: float | None = None
        self.failsafe_s: float | None = None
        self.degraded_s: float | None = None
        self.modulator_fault = False
        self._bad = [False] * 5
        self._any_bad = False
        self._held: list[float | None] = [None] * 5  # last accepted reading of each signal
        self._streak: dict[str, int] = {}  # failing samples in a row, for the checks failing now
        self._failed_now: set[str] = set()
        self._frozen = [0, 0]  # identical readings in a row: front wheel, accelerometer
        self._raw_front: float | None = None
        self._raw_accel: float | None = None
        self._prev: SensorSample | None = None  # the previous screened sample
        self._prev_rise: float | None = None
        self._hard_braking_s: float | None = None  # last sample braking hard enough to lift
        self._bias = 0.0  # the accelerometer's error as the rear wheel sees it, m/s^2 (low-passed)
        self._taken = 0  # samples in a row the estimator took the rear wheel
        self._cam_est = 0.0
        self._ref_open = (0.0, math.nan)  # (cam estimate, caliper) where the last decompress began
        self._home = 0  # samples the cam model has been home
        self._open_checks = 0  # samples judged since the cam model opened enough
        # the caliper's rate check: the commands and cam model of the two samples before, the
        # fresh caliper reading before (None: none), and the count of changes beyond the rate
        self._cmd_hist = (0.0, 0.0)
        self._cam_hist = (0.0, 0.0)
        self._pc_fresh: float | None = None
        self._noisy = 0.0
        self._last_pressures: tuple[float, float] | None = None
        # both pressures of the last screened sample were read and accepted then (not held):
        # the checks that compare them with each other and with the cam judge only such samples
        # (a cross-check of a sample the screen did not see takes its pressures as read)
        self._fresh_pressures = True
        self._last_stamp: float | None = None
        self.p = p

    @property
    def p(self) -> MonitorParams:
        """The thresholds (settable: a retune keeps the fault memory)."""
        return self._p

    @p.setter
    def p(self, p: MonitorParams) -> None:
        self._p = p
        top = p.pressure_max_pa * 1.001
        self._limits = (
            (0.0, p.wheel_max_radps),
            (0.0, p.wheel_max_radps),
            (-p.accel_max_mps2, p.accel_max_mps2),
            (0.0, top),
            (0.0, top),
        )
        #: a transmitter at or above this reads its full scale: the true pressure may be higher
        self._saturated_pa = p.pressure_max_pa * 0.99
        self._k = (
            p.wheel_max_radps,
            p.accel_max_mps2,
            top,
            p.wheel_margin_radps,
            p.wheel_decel_per_pa_radps2,
            p.wheel_spinup_max_radps2,
            p.rear_drop_max_radps2,
            p.rear_rise_max_radps2,
            p.accel_jerk_max_mps3,
            p.accel_rest_mps2,
        )
        self._kc = (
            p.mismatch_ratio,
            p.wheel_margin_radps,
            p.lift_decel_mps2,
            p.reference_margin_mps,
            p.estimate_margin_mps,
            p.recovery_slip,
            p.recovery_pressure_pa,
            p.recovery_rise_radps,
            p.recovery_rise_min_radps,
            p.recovery_rise_per_decel_radps,
            p.accel_drop_max_mps2,
            p.accel_spinup_radps,
            p.caliper_over_master_pa,
            p.accel_bias_settle_samples,
            p.accel_bias_window_s,
            p.accel_bias_max_mps2,
            p.cam_speed_radps,
            p.cam_travel_rad,
            p.modulator_travel_rad,
            p.modulator_min_duty,
        )
        self._codes = tuple(
            (
                f"{n.upper()}_TIMEOUT",
                f"{n.upper()}_INVALID",
                f"{n.upper()}_RANGE",
                f"{n.upper()}_RATE",
            )
            for n in _NAMES
        )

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
    def bad_signals(self) -> set[str]:
        """The signals confirmed faulty: no longer read at all."""
        return {name for name, bad in zip(_NAMES, self._bad) if bad}

    @property
    def rear_trusted(self) -> bool:
        """False once a rear-wheel fault is confirmed (the estimator then ignores it)."""
        return not self._bad[REAR]

    def active_codes(self) -> list[str]:
        """Confirmed codes, in the order they were confirmed."""
        return [
            r.code
            for r in sorted(self.memory.values(), key=lambda r: r.confirmed_s or 0.0)
            if r.confirmed_s is not None
        ]

    def suspect(self, code: str) -> bool:
        """Check ``code`` failed on the last sample cross-checked (confirmed or not yet): the
        reading it judges is doubtful there."""
        return code in self._streak

    # --- bookkeeping -----------------------------------------------------------------------
    def _fail(self, code: str, signal: str, stamp_s: float, confirm: float) -> None:
        """One failing sample of check ``code``; confirms it after ``confirm`` in a row
        (``math.inf``: recorded, never confirmed by the streak)."""
        rec = self.memory.get(code)
        if rec is None:
            rec = self.memory[code] = FaultRecord(code, signal, stamp_s)
        rec.count += 1
        self._failed_now.add(code)
        n = self._streak[code] = self._streak.get(code, 0) + 1
        if n >= confirm and rec.confirmed_s is None:
            rec.confirmed_s = stamp_s
            self._confirm(signal, stamp_s, len(IMPLICATED.get(code, (signal,))) > 1)

    def _end_sample(self) -> None:
        """A check that did not fail this sample starts its count again."""
        for code in [c for c in self._streak if c not in self._failed_now]:
            del self._streak[code]
        self._failed_now.clear()

    def _confirm(self, signal: str, stamp_s: float, ambiguous: bool = False) -> None:
        """Light the lamp; degrade (a fault of the rear wheel or the caliper transmitter that
        only it can explain) or latch fail-safe."""
        if signal in SIGNALS:
            self._bad[_NAMES.index(signal)] = True
            self._any_bad = True
        if self.lamp_on_s is None:
            self.lamp_on_s = stamp_s
        if signal in _DEGRADING and not ambiguous:
            if self.degraded_s is None:
                self.degraded_s = stamp_s
            return
        if signal == "modulator":
            self.modulator_fault = True
        if self.failsafe_s is None:
            self.failsafe_s = stamp_s

    def report(self, code: str, signal: str, stamp_s: float) -> None:
        """A fault found outside the sample checks (the node's overrun watch): confirmed at
        once."""
        self._fail(code, signal, stamp_s, 1)

    def command(self, stamp_s: float) -> float:
        """The fail-safe motor command: home (compress) for ``failsafe_return_s`` from the
        fail-safe, then off (off at once before any fail-safe or for a modulator fault)."""
        if (
            self.failsafe_s is None
            or self.modulator_fault
            or stamp_s - self.failsafe_s >= self.p.failsafe_return_s
        ):
            return 0.0
        return 1.0

    # --- checks on each signal alone -------------------------------------------------------
    def screen(self, s: SensorSample) -> SensorSample:
        """The sample with every rejected reading replaced by the last accepted one (``None``
        for a signal confirmed faulty)."""
        p = self._p
        if not p.enabled:
            return s
        t = s.stamp_s
        f, r, a, pm, pc = (
            s.front_wheel_radps,
            s.rear_wheel_radps,
            s.accel_x_mps2,
            s.master_pressure_pa,
            s.caliper_pressure_pa,
        )
        gap = 0.0 if self._last_stamp is None else t - self._last_stamp
        self._last_stamp = t
        wmax, amax, ptop, m, k_pa, spin, rdrop, rrise, jerk, rest = self._k
        hf, hr, ha, hm, hc = held = self._held
        last = self._last_pressures
        # Healthy path: every reading present, in range (false for NaN too) and no faster than
        # physics allows in one sample period; then nothing but the held values changes. Front
        # wheel: down by what the brake pressure can do, up by what the tyre can.
        if (
            f is not None
            and r is not None
            and a is not None
            and pm is not None
            and pc is not None
            and 0.0 <= f <= wmax
            and 0.0 <= r <= wmax
            and -amax <= a <= amax
            and 0.0 <= pm <= ptop
            and 0.0 <= pc <= ptop
            and not self._any_bad
        ):
            ok = hf is None or f - hf <= spin * gap + m
            slowing = (
                ok and hf is not None and f - hf < -m
            )  # by more than the margin: how much may it?
            sat = self._saturated_pa
            if slowing and last is not None and max(pm, pc, last[0], last[1]) < sat:
                ok = f - hf >= -(k_pa * max(pm, pc, last[0], last[1]) * gap + m)  # type: ignore[operator]
            # (saturated, or no earlier pressure: any pressure may have acted)
            if (
                ok
                and (hr is None or -(rdrop * gap + m) <= r - hr <= rrise * gap + m)
                and (
                    ha is None
                    or -jerk * gap <= a - ha <= jerk * gap
                    or f == 0.0
                    and (ha if ha < 0.0 else 0.0) - rest <= a <= (ha if ha > 0.0 else 0.0) + rest
                )
            ):
                held[0], held[1], held[2], held[3], held[4] = f, r, a, pm, pc
                # frozen readings (_frozen_checks, unrolled: this runs every sample)
                if f == self._raw_front and f != 0.0:
                    self._front_repeats(a, pc, t)
                elif self._frozen[0]:
                    self._frozen[0] = 0
                if a == self._raw_accel:
                    self._accel_repeats(t)
                elif self._frozen[1]:
                    self._frozen[1] = 0
                self._raw_front, self._raw_accel = f, a
                self._last_pressures = (pm, pc)
                self._fresh_pressures = True
                return s
        return self._screen_slow(s, t, gap)

    def _screen_slow(self, s: SensorSample, t: float, gap: float) -> SensorSample:
        """The same checks one signal at a time, with the bookkeeping of what failed."""
        p = self._p
        raw = [
            s.front_wheel_radps,
            s.rear_wheel_radps,
            s.accel_x_mps2,
            s.master_pressure_pa,
            s.caliper_pressure_pa,
        ]
        m = p.wheel_margin_radps
        held, lim, bad = self._held, self._limits, self._bad
        pm, pc, last = raw[MASTER], raw[CALIPER], self._last_pressures
        top = self._saturated_pa
        if (
            pm is not None
            and pc is not None
            and last is not None
            and max(pm, pc, last[0], last[1]) < top
            and not bad[MASTER]
            and not bad[CALIPER]
        ):
            p_hi = max(pm, pc, last[0], last[1])
        else:  # missing, NaN or saturated: any pressure may have acted
            p_hi = math.inf
        bounds = (
            (p.wheel_decel_per_pa_radps2 * p_hi * gap + m, p.wheel_spinup_max_radps2 * gap + m),
            (p.rear_drop_max_radps2 * gap + m, p.rear_rise_max_radps2 * gap + m),
            (p.accel_jerk_max_mps3 * gap, p.accel_jerk_max_mps3 * gap),
        )
        at_rest = raw[FRONT] == 0.0 and not bad[FRONT]
        fresh = 0  # the signals read and accepted in this sample, as bits
        for i in range(5):
            v = raw[i]
            lo, hi = lim[i]
            h = held[i]
            if v is not None and lo <= v <= hi:
                if (
                    i > ACCEL
                    or h is None
                    or -bounds[i][0] <= v - h <= bounds[i][1]
                    or i == ACCEL
                    and at_rest
                    and min(h, 0.0) - p.accel_rest_mps2 <= v <= max(h, 0.0) + p.accel_rest_mps2
                ):
                    held[i] = v
                    fresh |= 1 << i
                    if bad[i]:
                        raw[i] = None
                    continue
                self._fail(self._codes[i][3], _NAMES[i], t, p.confirm_samples)
            else:
                code = self._codes[i][0 if v is None else 1 if not math.isfinite(v) else 2]
                self._fail(code, _NAMES[i], t, p.confirm_samples)
            raw[i] = None if bad[i] else h
        self._frozen_checks(s.front_wheel_radps, s.accel_x_mps2, s.caliper_pressure_pa, t)
        pm_ok, pc_ok = raw[MASTER], raw[CALIPER]
        self._last_pressures = None if pm_ok is None or pc_ok is None else (pm_ok, pc_ok)
        both = 1 << MASTER | 1 << CALIPER
        self._fresh_pressures = fresh & both == both
        return SensorSample(t, *raw)

    def _frozen_checks(
        self, front: float | None, accel: float | None, pc: float | None, t: float
    ) -> None:
        """Readings that should move and did not change by a single bit (both signals)."""
        if front is not None and front == self._raw_front and front != 0.0:
            self._front_repeats(accel, pc, t)
        else:
            self._frozen[0] = 0
        if accel is not None and accel == self._raw_accel:
            self._accel_repeats(t)
        else:
            self._frozen[1] = 0
        self._raw_front, self._raw_accel = front, accel

    def _front_repeats(self, accel: float | None, pc: float | None, t: float) -> None:
        """The front reading repeated. A locked wheel reads 0 for as long as it is locked (not
        counted), and below a few m/s^2 a wheel changes by under half a pulse a tick and may
        repeat, unless its brake pressure swings."""
        p = self._p
        last = self._last_pressures
        moved = (
            pc is not None and last is not None and abs(pc - last[1]) > p.frozen_pressure_step_pa
        )
        if accel is not None and (-accel > p.frozen_min_decel_mps2 or moved):
            self._frozen[0] += 1
            if self._frozen[0] + 1 >= p.frozen_samples:
                self._fail("FRONT_WHEEL_FROZEN", "front_wheel", t, 1)
        else:
            self._frozen[0] = 0

    def _accel_repeats(self, t: float) -> None:
        """The accelerometer repeated: a live one never does, to the bit, while the bike moves."""
        self._frozen[1] += 1
        if self._frozen[1] + 1 >= self._p.accel_frozen_samples:
            self._fail("ACCEL_FROZEN", "accel", t, 1)

    # --- checks across signals -------------------------------------------------------------
    def cross_check(
        self,
        s: SensorSample,
        speed_mps: float,
        slip: float,
        wheel_radius_m: float,
        abs_min_speed_mps: float,
        last_command: float,
        dt_s: float,
        correction_mps: float | None = None,
    ) -> None:
        """Plausibility of the screened sample against the other signals, the estimate and the
        commands.

        ``last_command`` is the command the ECU gave one sample ago (what moved the modulator
        since);
        ``correction_mps`` the rear wheel's pull on the speed estimate this sample (None: not
        taken).
        In steady state that pull cancels what the accelerometer gets wrong, so its mean over a
        short window is the accelerometer's error, which must stay near the sensor's bias."""
        p = self._p
        if not p.enabled:
            return
        (
            mr,
            m,
            lift,
            ref_m,
            est_m,
            rec_slip,
            rec_pa,
            rec_rise,
            rec_min,
            rec_per_decel,
            drop,
            spin,
            over,
            settle,
            window,
            bias_max,
            cam_speed,
            travel,
            mod_travel,
            min_duty,
        ) = self._kc
        t = s.stamp_s
        front, rear, accel = s.front_wheel_radps, s.rear_wheel_radps, s.accel_x_mps2
        pm, pc = s.master_pressure_pa, s.caliper_pressure_pa
        prev, self._prev = self._prev, s
        moving = speed_mps > abs_min_speed_mps
        trusted = not self._bad[REAR]
        if accel is not None and -accel >= lift:
            self._hard_braking_s = t
        grounded = accel is not None and (
            self._hard_braking_s is None or t - self._hard_braking_s > p.lift_hold_s
        )
        if rear is not None and trusted:
            if front is not None and front > rear * (1.0 + mr) + m:
                # Which one? The rear is wrong if it sits below the estimate while the front agrees
                # with it.
                est_radps = speed_mps / wheel_radius_m
                rear_low = rear < est_radps * (1.0 - mr) - m and front <= est_radps * 1.05 + m
                self._fail(
                    "REAR_WHEEL_LOW" if rear_low else "FRONT_WHEEL_HIGH",
                    "rear_wheel" if rear_low else "front_wheel",
                    t,
                    p.mismatch_samples,
                )
            if grounded and moving and -(accel or 0.0) < lift:
                # Braking gently the rear wheel is on the ground and reads the bike's speed: it and
                # the estimate must agree. Rear too fast: the rear sensor, or an accelerometer that
                # hides a lift (a too-slow estimate is caught by the front wheel below). Rear too
                # slow while the front is slower still: the estimate runs high.
                rear_mps = rear * wheel_radius_m
                if rear_mps > speed_mps + ref_m:
                    self._fail("REAR_WHEEL_HIGH", "rear_wheel", t, p.reference_samples)
                elif rear_mps < speed_mps - ref_m and (front or 0.0) <= rear:
                    self._fail("SPEED_ESTIMATE_HIGH", "accel", t, p.reference_samples)
        rise = None
        if front is not None:
            if speed_mps > 0.0 and front * wheel_radius_m > speed_mps * 1.03 + est_m:
                self._fail("SPEED_ESTIMATE_LOW", "accel", t, p.estimate_samples)
            if prev is not None and prev.front_wheel_radps is not None:
                rise = front - prev.front_wheel_radps
                if moving:
                    if slip > rec_slip and pc is not None and pc < rec_pa:
                        # the slipping tyre's force spins the wheel up as it slows the bike: on a
                        # road with little grip both are small
                        need = rec_min + rec_per_decel * (-accel if accel and accel < 0.0 else 0.0)
                        if rise < (need if need < rec_rise else rec_rise):
                            self._fail(
                                "FRONT_WHEEL_NO_RECOVERY", "front_wheel", t, p.recovery_samples
                            )
                    # the deceleration falls only when the front tyre's force falls: released,
                    # the wheel spins up; braked past the tyre's peak, it runs into lock, slowing
                    # far faster than the bike (the deceleration, a tick's average, trails the
                    # wheel by up to a tick)
                    moved = rise + (self._prev_rise or 0.0)
                    if (
                        accel is not None
                        and prev.accel_x_mps2 is not None
                        and accel - prev.accel_x_mps2 > drop
                        and -spin < moved < spin
                    ):
                        self._fail("ACCEL_IMPLAUSIBLE", "accel", t, p.confirm_samples)
        self._prev_rise = rise
        if correction_mps is None or dt_s <= 0.0 or not moving or not grounded:
            # (braking hard enough to lift, or just after: the rear may be up, its pull is no
            # measure of the accelerometer)
            self._taken = 0
        else:
            # from a window after the rear wheel is taken again: a landing pulls in what the
            # estimate gathered while the rear was in the air, which is not a sensor's error
            self._taken += 1
            if self._taken > settle:
                k = dt_s / window
                bias = self._bias = self._bias + (-correction_mps / dt_s - self._bias) * (
                    k if k < 1.0 else 1.0
                )
                if bias > bias_max or bias < -bias_max:
                    self._fail("ACCEL_BIAS", "accel", t, p.accel_bias_samples)
            else:
                self._bias = 0.0
        if pm is not None and pc is not None:
            # (a pressure held from an earlier sample, missing or rejected now, is no new
            # evidence: in realtime a tick whose messages came late, answered without them)
            fresh = self._fresh_pressures
            if not fresh:  # no verdict either way: the streaks of these checks hold
                for code in _PRESSURE_VERDICTS:
                    if code in self._streak:
                        self._failed_now.add(code)
            elif pc > pm + over:
                self._fail("CALIPER_ABOVE_MASTER", "caliper_pressure", t, p.caliper_over_samples)
            # The modulator, against the ECU's own model of its cam (see _modulator_check;
            # unrolled: this runs every sample)
            before = self._cam_est
            cam = before - last_command * cam_speed * dt_s
            cam = 0.0 if cam < 0.0 else travel if cam > travel else cam
            self._cam_est = cam
            # a live transmitter never repeats to the bit while the released cam moves the
            # caliper (short of full lift, the spool valve closed: the caliper held below the
            # master); the lift guard regulates on it
            if (
                fresh
                and last_command < 0.0
                and before < travel
                and prev is not None
                and pc == prev.caliper_pressure_pa
                and p.modulator_response_pa < pc < pm - p.modulator_response_pa
                and pm < self._saturated_pa
            ):
                self._fail(
                    "CALIPER_PRESSURE_FROZEN", "caliper_pressure", t, p.caliper_frozen_samples
                )
            self._caliper_rate_check(t, pm, pc, fresh, last_command, before, cam, dt_s)
            # A new reference where the cam model closes or holds part-way, not while it rests at
            # full lift: there the verdict needs modulator_samples in a row to confirm. A slow
            # bleed (under min_duty: the lift guard holding the caliper against the orifice's
            # refill) is no test of the motor: it starts afresh too.
            if (
                cam < before
                or cam == before
                and cam < travel
                or -last_command < min_duty
                or self._ref_open[1] != self._ref_open[1]
            ):  # not opening, or opening slowly, or no reference (NaN)
                self._ref_open = (cam, pc)
                self._open_checks = 0
            elif pc > self._ref_open[1]:
                # opening, the caliper may still rise at first (a hard squeeze outpacing the
                # release): the pressure the cam must bring down is the highest it reached (a
                # reading held from an earlier sample is never above it)
                self._ref_open = (self._ref_open[0], pc)
            self._home = self._home + 1 if cam == 0.0 else 0
            opened = cam - self._ref_open[0]
            # a whole travel, or to full lift from part-way (a cam caught mid-travel by a fault
            # cannot open a whole travel any more); judged on the first modulator_samples
            # samples only: the orifice refills a caliper held at full lift
            if not fresh:
                pass
            elif (
                opened > mod_travel or cam >= travel and opened > 0.5 * mod_travel
            ) and self._open_checks < p.modulator_samples:
                self._open_checks += 1
                self._modulator_check(t, pm, pc)
            elif self._home > p.modulator_samples:
                self._modulator_check(t, pm, pc)
        if self._streak:
            self._end_sample()

    def _caliper_rate_check(
        self,
        t: float,
        pm: float,
        pc: float,
        fresh: bool,
        command: float,
        cam_before: float,
        cam: float,
        dt_s: float,
    ) -> None:
        """A caliper reading must change no faster than the cam can move it: at most
        ``caliper_rate_per_duty_pa_per_s`` times the largest of the last three commands (the
        motor lags its command) plus the margin, judged while the cam model stays within its
        travel and the caliper 1 MPa (``modulator_response_pa``) clear of 0 and the master (the
        spool valve closed) at both samples and no apply has the cam model near home; only
        between two fresh readings (a held one is no evidence). A noisy transmitter
        breaks it at random samples, not in a row: a count with a leak confirms it."""
        p = self._p
        (c1, c2), (k1, k2) = self._cmd_hist, self._cam_hist
        last, self._pc_fresh = self._pc_fresh, pc if fresh else None
        self._cmd_hist, self._cam_hist = (command, c1), (cam_before, k1)
        d = p.modulator_response_pa
        travel = p.cam_travel_rad
        if (
            last is None
            or not fresh
            or dt_s <= 0.0
            or not (0.0 < cam_before < travel and 0.0 < cam < travel)
            or not (d < last < pm - d and d < pc < pm - d)
            or max(command, c1, c2) > 0.0
            and min(cam_before, cam, k1, k2) < p.caliper_valve_rad
        ):
            return
        duty = max(abs(command), abs(c1), abs(c2))
        if (
            abs(pc - last)
            > p.caliper_rate_per_duty_pa_per_s * duty * dt_s + p.caliper_noise_margin_pa
        ):
            self._noisy += 1.0
            confirm = 1 if self._noisy >= p.caliper_noise_hits else math.inf
            self._fail("CALIPER_PRESSURE_NOISY", "caliper_pressure", t, confirm)
        else:
            self._noisy = max(0.0, self._noisy - p.caliper_noise_leak)

    def _modulator_check(self, t: float, pm: float, pc: float) -> None:
        """The caliper must follow the cam the ECU commanded (its own model of the cam at no-load
        speed, advanced in :meth:`cross_check`; called when that model has opened a whole travel
        or has been home for a few samples).

        Opened a whole travel, or to full lift from part-way by at least half of one: the caliper
        must have lost a good part of its pressure (the loaded cam is slower than the model, so a
        modelled travel is less in fact). Home for a few
        samples: the spool connects lever and caliper, so the caliper must read near the master
        (returning, the cam is helped by the load and is home no later than the model)."""
        p = self._p
        cam0, p0 = (
            self._ref_open
        )  # where the cam last started to open (lift), and the caliper then
        d = p.modulator_response_pa
        if self._cam_est - cam0 > 0.5 * p.modulator_travel_rad:
            bad = p0 > d and pc > p0 * (1.0 - p.modulator_response_share)
        else:
            bad = pm - pc > d
        if bad and max(pm, pc, p0) < self._saturated_pa:  # a saturated transmitter shows no change
            self._fail("MODULATOR_NO_RESPONSE", "modulator", t, p.modulator_samples)
