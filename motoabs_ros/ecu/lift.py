"""Rear lift-off mitigation: the ECU holds the deceleration just below the lift limit.

A hard front stop on good grip can pitch the bike over its front wheel (docs/model.md s. 3):
the deceleration at which the rear unloads is g La / HG plus the wind's moment, about 11.8
m/s^2 at rest and 12.3 at 65 km/h for this bike, below what the front tyre can give on dry
asphalt. There the stopping distance is set by that limit, not by the tyre: the shortest stop
rides just below it. Production motorcycle ABS watches for it from its sensors alone, as this
guard does:

- **engaged** once the measured deceleration passes ``lift_decel_mps2`` (while ABS is active),
  the guard regulates the caliper pressure (its transmitter) to a target: first the pressure
  that gives the held deceleration at steady slip (``decel_per_pa``), then corrected by the
  integral of the deceleration error (``integral_gain_pa_per_mps2s``). The held deceleration
  is ``hold_decel_mps2`` plus ``hold_rise_per_m`` times the speed estimate squared (the
  wind's moment pitches the bike back, so the limit rises with v^2). The command is the
  pressure error times ``pressure_gain_per_pa``, the caliper judged ``lead_s`` ahead along its
  rise (the cam's first travel does not yet close the valve); it caps the law's command, never
  raises it. While the law itself asks for less, the target stays within ``windup_pa`` of the
  caliper (it does not wind up);
- **lifted** (deceleration above ``lift_decel_mps2`` and the rear wheel running faster than the
  speed estimate by ``rear_margin_mps``: a rear wheel in the air only spins down on its bearings
  while the bike slows) the held deceleration is ``lifted_drop_mps2`` lower, so the bike pitches
  back under gravity without the brake being dumped; the guard stays so until the rear has read
  the estimate again for ``clear_samples`` samples (it lands at road speed).

Without a caliper reading (``None``: the ECU confirmed a fault of its transmitter and carries on
degraded, ecu/monitor.py) the guard regulates on what it still reads:

- until the first release since ABS became active the modulator's valve is open and the caliper
  follows the lever: the master reading stands in for it, and the guard engages when the master
  judged ``lead_s`` ahead reaches the first target (or the deceleration passes
  ``lift_decel_mps2``), capping the law at the pressure error's duty. It must catch the first
  rise there: later it has no pressure to regulate on (a prototype engaged on the deceleration
  alone let many more of the quick grabs of ``scripts/quick_grabs.py`` over the bars);
- after it (or with no master reading either) it regulates the deceleration itself: the command
  is capped at ``decel_gain_per_mps2`` times the held deceleration less the measured one judged
  ``decel_lead_s`` ahead along its change (the pressure acts on the deceleration through the
  tyre's lag; without the lead the cap swings).
"""

from __future__ import annotations

from dataclasses import dataclass

from ..config import param


@dataclass(frozen=True)
class LiftParams:
    """When the guard acts, what it holds, and how hard it regulates."""

    enabled: bool = param("limit front pressure near the lift limit (false: never)")
    hold_decel_mps2: float = param(
        "deceleration held at rest, below the lift limit g La / HG", 0.0, 100.0
    )
    hold_rise_per_m: float = param(
        "rise of the held deceleration per (m/s)^2 of speed (the wind's moment k Hw / (M HG))",
        0.0,
        0.1,
    )
    lift_decel_mps2: float = param(
        "deceleration above which the guard engages, and a rear wheel faster than the estimate "
        "counts as lifted",
        0.0,
        100.0,
    )
    rear_margin_mps: float = param(
        "rear wheel faster than the speed estimate by this: the rear is in the air", 0.01, 10.0
    )
    decel_per_pa: float = param(
        "steady deceleration per pascal of caliper pressure (brake gain / (mass x wheel radius)): "
        "the first target",
        1e-9,
        1e-3,
    )
    integral_gain_pa_per_mps2s: float = param(
        "target pressure correction per second per m/s^2 of deceleration error", 0.0, 1e9
    )
    pressure_gain_per_pa: float = param(
        "command duty per pascal of caliper pressure below (+) or above (-) the target",
        0.0,
        1e-3,
    )
    lead_s: float = param(
        "the caliper pressure is judged this far ahead along its rise (0: as measured)", 0.0, 0.2
    )
    windup_pa: float = param(
        "the target stays within this above the caliper while the law asks for less", 0.0, 2e7
    )
    lifted_drop_mps2: float = param(
        "the held deceleration is this much lower while the rear is in the air", 0.0, 20.0
    )
    clear_samples: int = param(
        "samples the rear must read the estimate again before the rear counts as down", 1, 100
    )
    decel_gain_per_mps2: float = param(
        "without a caliper reading: command duty per m/s^2 of deceleration below (+) or above "
        "(-) the held one",
        0.0,
        10.0,
    )
    decel_lead_s: float = param(
        "without a caliper reading: the deceleration is judged this far ahead along its change",
        0.0,
        0.2,
    )


class LiftGuard:
    """Sees the rear lift from the sensors and caps the control law's command."""

    def __init__(self, p: LiftParams) -> None:
        self.p = p
        self.lifted = False
        self.acted = False  # the guard changed this sample's command
        self.target_pa: float | None = None  # None: not engaged
        self.hold_mps2 = p.hold_decel_mps2  # the deceleration held at this sample
        self._down = 0
        self._speed_mps = 0.0
        self._dt_s = 0.0
        self._caliper_pa: float | None = None
        self._rise_pa_per_s = 0.0
        self._master_pa: float | None = None
        self._master_rise_pa_per_s = 0.0
        self._decel_mps2: float | None = None
        self._decel_rate_mps3 = 0.0
        self._released = False  # a release since ABS became active: the valve has closed

    def reset(self) -> None:
        """Forget the lift state and the target (ABS became active)."""
        self.lifted, self.acted, self._down = False, False, 0
        self.target_pa = None
        self._caliper_pa, self._rise_pa_per_s = None, 0.0
        self._master_pa, self._master_rise_pa_per_s = None, 0.0
        self._decel_mps2, self._decel_rate_mps3 = None, 0.0
        self._released = False

    def update(
        self,
        decel_mps2: float,
        rear_mps: float | None,
        speed_mps: float,
        dt_s: float,
        caliper_pa: float | None = None,
        master_pa: float | None = None,
    ) -> None:
        """Take one sample: measured deceleration, rear wheel speed (None: not trusted), estimate,
        time since the last sample, caliper and master pressure (None: no trusted reading)."""
        p = self.p
        self._speed_mps, self._dt_s = speed_mps, dt_s
        self._rise_pa_per_s = _rate(caliper_pa, self._caliper_pa, dt_s, rising=True)
        self._caliper_pa = caliper_pa
        self._master_rise_pa_per_s = _rate(master_pa, self._master_pa, dt_s, rising=True)
        self._master_pa = master_pa
        self._decel_rate_mps3 = _rate(decel_mps2, self._decel_mps2, dt_s, rising=False)
        self._decel_mps2 = decel_mps2
        if not p.enabled or rear_mps is None:
            self.lifted, self._down = False, 0
            return
        high = rear_mps - speed_mps > p.rear_margin_mps
        if not self.lifted:
            self.lifted = high and decel_mps2 > p.lift_decel_mps2
            self._down = 0
        elif high:
            self._down = 0
        else:
            self._down += 1
            self.lifted = self._down < p.clear_samples

    def limit(self, command: float, decel_mps2: float) -> float:
        """The law's command, capped by the pressure regulator (engaged) or left alone."""
        p = self.p
        out = command
        if p.enabled:
            hold = p.hold_decel_mps2 + p.hold_rise_per_m * self._speed_mps**2
            if self.lifted:
                hold -= p.lifted_drop_mps2
            self.hold_mps2 = hold
            pc, pm = self._caliper_pa, self._master_pa
            if pc is not None:
                out = self._regulate_caliper(command, decel_mps2, hold, pc)
            elif pm is not None and not self._released:
                out = self._follow_master(command, decel_mps2, hold, pm)
            else:
                out = self._regulate_decel(command, decel_mps2, hold)
            if out < 0.0:
                self._released = True
        self.acted = out != command
        return out

    def _regulate_caliper(
        self, command: float, decel_mps2: float, hold: float, pc: float
    ) -> float:
        """The caliper pressure regulated to the target (the module docstring)."""
        p = self.p
        if self.target_pa is None and decel_mps2 > p.lift_decel_mps2:
            self.target_pa = hold / p.decel_per_pa
        if self.target_pa is None:
            return command
        err = hold - decel_mps2
        self.target_pa = max(0.0, self.target_pa + p.integral_gain_pa_per_mps2s * err * self._dt_s)
        ahead = pc + p.lead_s * self._rise_pa_per_s
        cap = _duty(p.pressure_gain_per_pa * (self.target_pa - ahead))
        if command < cap:
            self.target_pa = min(self.target_pa, pc + p.windup_pa)
        return min(command, cap)

    def _follow_master(self, command: float, decel_mps2: float, hold: float, pm: float) -> float:
        """No caliper reading, the valve still open: the master stands in for the caliper, the
        target is the first one (no integral: there is no later pressure to correct it on)."""
        p = self.p
        first = hold / p.decel_per_pa
        ahead = pm + p.lead_s * self._master_rise_pa_per_s
        if self.target_pa is None and (decel_mps2 > p.lift_decel_mps2 or ahead > first):
            self.target_pa = first
        if self.target_pa is None:
            return command
        self.target_pa = first
        return min(command, _duty(p.pressure_gain_per_pa * (first - ahead)))

    def _regulate_decel(self, command: float, decel_mps2: float, hold: float) -> float:
        """No caliper reading, the valve closed: the deceleration regulated to the held one."""
        p = self.p
        if self.target_pa is None and decel_mps2 > p.lift_decel_mps2:
            self.target_pa = hold / p.decel_per_pa
        if self.target_pa is None:
            return command
        ahead = decel_mps2 + p.decel_lead_s * self._decel_rate_mps3
        return min(command, _duty(p.decel_gain_per_mps2 * (hold - ahead)))


def _duty(x: float) -> float:
    """A motor command: ``x`` within [-1, 1]."""
    return -1.0 if x < -1.0 else 1.0 if x > 1.0 else x


def _rate(now: float | None, last: float | None, dt_s: float, rising: bool) -> float:
    """Change per second from ``last`` to ``now`` (0 without both or without time); ``rising``:
    only a rise counts (a pressure judged ahead along its rise, never along its fall)."""
    if now is None or last is None or dt_s <= 0.0:
        return 0.0
    r = (now - last) / dt_s
    return max(0.0, r) if rising else r
