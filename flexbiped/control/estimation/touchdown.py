"""Touchdown of the swing foot from its joints' disturbance observers (no force sensor).

The paper's controller has no force sensor; its joint DOBs (``control.observers``) estimate
each joint's load torque τ̂_load = J_n d̂ (what the motor supplies beyond its nominal inertia
times its acceleration). A force F on the swing sole (support-foot frame) loads the swing
leg's six joints with −J_fᵀ F (J_f: the sole's Jacobian over those joints, columns 6–11 of
``SupportKinematics.J_f``), so

    F̂ = −(J_fᵀ)⁺ (τ̂_load − τ̂_free)

where τ̂_free is the free swing's own load (the leg's weight, ≈ −50 N in F̂_z on this robot,
and its inertia), tracked by a low-pass of cut-off ``baseline_cutoff`` while the foot is
believed free and frozen once a contact is suspected (for ``arm`` after lift-off the foot is
still unloading: only the baseline moves). Touchdown is declared when F̂_z rises
``threshold`` above the baseline for ``hold`` seconds (a 1 ms spike of the 600 rad/s DOB is
no contact). Early / late: against the pattern's planned touchdown time T (the end of single
support), a touchdown before T − ``early_margin`` is early; a foot still free at
T + ``late_margin`` is late (counted once per swing). The early margin is wide because on the
level floor the swing polynomial's last millimetres take long: the bushes meet the floor
80–180 ms before T (measured below).

Measured on the walk logs of ``sim.estimation_log`` (``analysis.terrain_metrics``; gravity-
aware gains, 8 steps; the truth: the swing foot's bush forces > 20 N for 5 ms after it had left
the floor): on the level floor the swing foot meets the floor 80–180 ms before T, lightly
(20–90 N, bouncing). Over six logs (2026-12-15; level, −3°, +5°, a 2 cm step up and down
at 0.765 m, rough ±1 cm; 25 true touchdowns) the detector found 24 within 1–4 ms after the
truth and counted the late one on the down slope (+241 ms after T) as late; the 25th — the
toe scuffing the step's riser 0.1 s into the swing, before the detector is armed — it found
only at the landing 475 ms later. Other detections came while the robot was already falling.
``tests/test_touchdown.py`` checks this on a level walk and on synthetic
torques.

How the walker uses it: ``control.swing.TerrainSwing`` (``balance.terrain_swing``) owns one
detector; at each lift-off ``start_swing(t)``, then every period until ``contact`` — on into
the double support if the foot is late — ``update(t, c.swing_load_torques(),
c.kin.J_f[:, 6:12], T)`` with T the planned touchdown (log time: ``ph.t1 + walker.start``).
The swing then ends where the foot touched (see ``control.swing``); the JSON's
``touchdowns`` counts the walker's detections (source "walker (in the loop)"), else this
detector replayed on the log (``sim.estimation_log``).
"""

from __future__ import annotations

import math

import numpy as np


class TouchdownDetector:
    """Swing-foot touchdown from the swing leg's DOB load torques.

    Args:
        dt: period [s]. threshold: rise of F̂_z over the baseline that means contact [N].
        hold: how long the rise must last [s]. baseline_cutoff: [rad/s].
        early_margin, late_margin: the on-time band [T − early, T + late] [s].
        arm: after lift-off the foot unloads; only the baseline is tracked for this long [s].
    """

    def __init__(self, dt: float, threshold: float = 20.0, hold: float = 0.005,
                 baseline_cutoff: float = 10.0, early_margin: float = 0.25,
                 late_margin: float = 0.03, arm: float = 0.15):
        self.dt = dt
        self.threshold = threshold
        self.hold = hold
        self.alpha = -math.expm1(-baseline_cutoff * dt)
        self.early_margin, self.late_margin = early_margin, late_margin
        self.arm = arm
        self.early = 0
        self.late = 0
        self.on_time = 0
        self.touchdowns: list[float] = []
        self.start_swing(math.nan)

    def start_swing(self, t: float) -> None:
        """A new swing begins (lift-off) at t [s]: forget the last contact (NaN: armed at
        once)."""
        self._base: np.ndarray | None = None
        self._above_since = math.inf
        self.contact = False
        self.t_contact = math.nan
        self._late_counted = False
        self.force = np.zeros(3)
        self.t_liftoff = t if math.isfinite(t) else -math.inf
        self._blank_until = -math.inf

    def force_estimate(self, tau_swing: np.ndarray, J_swing: np.ndarray) -> np.ndarray:
        """F̂ (3,) [N] on the swing sole, support frame, from τ̂_load (6,) [N m] of the swing
        joints and J_f over them (3, 6), before the baseline is removed."""
        return -np.linalg.lstsq(J_swing.T, tau_swing, rcond=None)[0]

    def update(self, t: float, tau_swing: np.ndarray, J_swing: np.ndarray,
               t_planned: float) -> bool:
        """One period of single support; True from the period the touchdown is declared."""
        f = self.force_estimate(tau_swing, J_swing)
        if self._base is None:
            self._base = f.copy()
        self.force = f - self._base
        if t < self._blank_until:  # re-armed after a scrape: not yet
            return False
        if t < self.t_liftoff + self.arm:  # the foot is still unloading: not armed yet
            self._base += self.alpha * (f - self._base)
            return False
        if not self.contact:
            if self.force[2] > self.threshold:
                self._above_since = min(self._above_since, t)
                if t - self._above_since >= self.hold - 1e-9:
                    self._declare(self._above_since, t_planned)
            else:
                self._above_since = math.inf
                if self.force[2] < 0.5 * self.threshold:  # free: track the swing's own load
                    self._base += self.alpha * (f - self._base)
            if not self.contact and not self._late_counted and t > t_planned + self.late_margin:
                self.late += 1
                self._late_counted = True
        return self.contact

    def rearm(self, t: float, blank: float = 0.05) -> None:
        """The contact declared last was not the landing (a heel or toe scraping the ground
        on the way, :class:`~flexbiped.control.swing.TerrainSwing`): search again from
        t + ``blank`` [s] (the baseline held: the load is the ground's); its count is kept."""
        self.contact = False
        self.t_contact = math.nan
        self._above_since = math.inf
        self._blank_until = t + blank

    def _declare(self, t_contact: float, t_planned: float) -> None:
        self.contact = True
        self.t_contact = t_contact
        self.touchdowns.append(t_contact)
        if self._late_counted:
            return  # already counted as late
        if t_contact < t_planned - self.early_margin:
            self.early += 1
        else:
            self.on_time += 1

    def counts(self) -> dict[str, int]:
        """``{"early", "late", "on_time"}`` touchdowns so far (for the JSON summary)."""
        return {"early": self.early, "late": self.late, "on_time": self.on_time}
