"""Rear lift-off mitigation: the ECU limits front pressure while the rear wheel is in the air.

A hard front stop on good grip can pitch the bike over its front wheel (docs/model.md s. 3):
the deceleration at which the rear unloads is g La / HG, about 11.8 m/s^2 for this bike, below
what the front tyre can give on dry asphalt. Production motorcycle ABS watches for it from its
sensors alone, as this guard does:

- **near the limit** (measured deceleration above ``hold_decel_mps2``, or once above
  ``lift_decel_mps2`` judged ahead along its rise by ``lead_s``) the pressure is not raised,
  and is released in proportion to the excess (``excess_gain_per_mps2``): the lever alone can
  ask for more deceleration than the bike can take without pitching over, and the caliper
  answers faster than the bike pitches;
- **lifted** (deceleration above ``lift_decel_mps2`` and the rear wheel running faster than the
  speed estimate by ``rear_margin_mps``: a rear wheel in the air only spins down on its bearings
  while the bike slows) the pressure is released at ``release_duty`` while the deceleration is
  above ``lift_decel_mps2``, and held below it, so the rear comes down under gravity without the
  brake being dumped; the guard stays so until the rear has read the estimate again for
  ``clear_samples`` samples (it lands at road speed).
"""

from __future__ import annotations

from dataclasses import dataclass

from ..config import param


@dataclass(frozen=True)
class LiftParams:
    """When the guard acts and how hard it releases."""

    enabled: bool = param("limit front pressure when the rear wheel lifts (false: never)")
    hold_decel_mps2: float = param(
        "measured deceleration above which the front pressure is not raised", 0.0, 100.0
    )
    lift_decel_mps2: float = param(
        "deceleration above which a rear wheel faster than the estimate counts as lifted",
        0.0,
        100.0,
    )
    rear_margin_mps: float = param(
        "rear wheel faster than the speed estimate by this: the rear is in the air", 0.01, 10.0
    )
    lead_s: float = param(
        "above lift_decel_mps2 the deceleration is judged this far ahead along its last rise "
        "(0: as measured)",
        0.0,
        0.2,
    )
    excess_gain_per_mps2: float = param(
        "release duty per m/s^2 of measured deceleration above hold_decel_mps2", 0.0, 10.0
    )
    release_duty: float = param("PWM duty of the release while lifted (U0 = -duty)", 0.0, 1.0)
    clear_samples: int = param(
        "samples the rear must read the estimate again before the rear counts as down", 1, 100
    )


class LiftGuard:
    """Sees the rear lift from the sensors and caps the control law's command."""

    def __init__(self, p: LiftParams) -> None:
        self.p = p
        self.lifted = False
        self.acted = False  # the guard changed this sample's command
        self._down = 0
        self._last_decel: float | None = None
        self.ahead_mps2 = 0.0  # the deceleration judged ahead by lead_s

    def reset(self) -> None:
        """Forget the lift state (ABS became active)."""
        self.lifted, self.acted, self._down = False, False, 0
        self._last_decel = None

    def update(
        self, decel_mps2: float, rear_mps: float | None, speed_mps: float, dt_s: float
    ) -> None:
        """Take one sample: measured deceleration, rear wheel speed (None: not trusted), estimate,
        time since the last sample."""
        p = self.p
        rise = 0.0
        if self._last_decel is not None and dt_s > 0.0:
            rise = max(0.0, (decel_mps2 - self._last_decel) / dt_s)
        self._last_decel = decel_mps2
        self.ahead_mps2 = decel_mps2 + (p.lead_s * rise if decel_mps2 > p.lift_decel_mps2 else 0.0)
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
        """The law's command, capped: released while lifted, never raised near the limit."""
        p = self.p
        out = command
        if p.enabled:
            if self.lifted:
                out = min(command, -p.release_duty if decel_mps2 > p.lift_decel_mps2 else 0.0)
            elif self.ahead_mps2 > p.hold_decel_mps2:
                excess = self.ahead_mps2 - p.hold_decel_mps2
                out = min(command, max(-1.0, -p.excess_gain_per_mps2 * excess))
        self.acted = out != command
        return out
