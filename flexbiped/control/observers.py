"""Disturbance observers: one per joint, and workspace observers for COG and swing foot.

Both use the velocity-based form, which needs no second derivative of the encoder:
for a plant a = u − d (a the measured acceleration of a velocity v),

    d̂ = g/(s + g) (u − a) = g/(s + g) (u + g v) − g v.

Discretisation: the low-pass is exact for a held input, but v ramps within a period, so the
two g·v terms use c = (e^{g dt} − 1)/dt instead of g; then a constant acceleration with no
disturbance gives d̂ = 0 exactly (with g itself the plant would accelerate at
(e^{g dt} − 1)/(g dt) times the reference: 1.37× at 600 rad/s and 1 ms).

Joint DOB [14]: u = τ/J_n (torque over the nominal inertia) per joint, so the joint behaves as
an ideal acceleration source q̈ = q̈_ref with τ = J_n q̈_ref + τ̂_dis. Workspace observer
(Fig. 5, [15], [16]): u the applied task acceleration reference, v = J q̇; its estimate is
added to the reference in eq. (18) and absorbs J̇q̇ and model error.
"""

from __future__ import annotations

import math

import numpy as np

from flexbiped.control.filters import LowPass


class VelocityDisturbanceObserver:
    """d̂ of a = u − d from (u, v) samples, vectorised over channels.

    The channels may have different cutoffs: the controller runs its 12 joint DOBs (in
    acceleration units, u = τ/J_n) and the 6 workspace channels as one 18-channel observer.

    Args:
        cutoff: g [rad/s], one for all channels or an (n,) array. dt: control period [s].
        n: number of channels.

    Attributes:
        estimate: (n,) d̂, one buffer that each :meth:`update` overwrites.
    """

    def __init__(self, cutoff: float | np.ndarray, dt: float, n: int):
        g = np.asarray(cutoff, dtype=float)
        self.g = float(g) if g.ndim == 0 else g
        # g, corrected for the ramping velocity
        self.c = np.expm1(g * dt) / dt if g.ndim else math.expm1(float(g) * dt) / dt
        self._lp = LowPass(cutoff, dt, n)
        self.estimate = np.zeros(n)
        self._cv = np.zeros(n)
        self._w = np.zeros(n)

    def reset(self, v: np.ndarray, d0: np.ndarray | float = 0.0) -> None:
        """Start from velocity ``v`` with disturbance estimate ``d0``."""
        self._lp.reset(d0 + self.c * v)
        self.estimate[...] = d0

    def reset_channels(self, channels: slice, v: np.ndarray,
                       d0: np.ndarray | float = 0.0) -> None:
        """Restart some channels from velocity ``v`` (their slice) with estimate ``d0``."""
        c = self.c if np.ndim(self.c) == 0 else self.c[channels]
        self._lp.y[channels] = d0 + c * v
        self.estimate[channels] = d0

    def update(self, u: np.ndarray, v: np.ndarray) -> np.ndarray:
        """Feed the input applied over the last period and the velocity now; returns
        :attr:`estimate` (in place, no allocation)."""
        cv, w, y = self._cv, self._w, self._lp.y
        np.multiply(self.c, v, out=cv)
        np.add(u, cv, out=w)
        w -= y  # the low-pass of u + c v, as LowPass.__call__
        w *= self._lp.alpha
        y += w
        np.subtract(y, cv, out=self.estimate)
        return self.estimate


class JointDisturbanceObserver:
    """Per-joint DOB in torque units: τ̂_dis with J_n q̈ = τ − τ_dis.

    Args:
        inertia: (12,) nominal inertias J_n [kg m²]. cutoff [rad/s]. dt [s].
    """

    def __init__(self, inertia: np.ndarray, cutoff: float, dt: float):
        self.J_n = np.asarray(inertia, dtype=float).copy()
        self._obs = VelocityDisturbanceObserver(cutoff, dt, len(self.J_n))

    @property
    def tau_dis(self) -> np.ndarray:
        return self.J_n * self._obs.estimate

    def reset(self, qd: np.ndarray, tau_dis: np.ndarray | float = 0.0) -> None:
        self._obs.reset(qd, np.asarray(tau_dis) / self.J_n)

    def update(self, tau_applied: np.ndarray, qd: np.ndarray) -> np.ndarray:
        """τ_applied: torque applied over the last period (after saturation) [N m]."""
        self._obs.update(tau_applied / self.J_n, qd)
        return self.tau_dis

    def torque(self, qdd_ref: np.ndarray) -> np.ndarray:
        """τ = J_n q̈_ref + τ̂_dis [N m]."""
        return self.J_n * qdd_ref + self.tau_dis


class WorkspaceObserver(VelocityDisturbanceObserver):
    """Workspace disturbance observers of the tasks, stacked: ``n`` = 3 per task (m/s²);
    the controller runs the swing foot and the COG as one 6-channel observer."""

    def __init__(self, cutoff: float, dt: float, n: int = 3):
        super().__init__(cutoff, dt, n)
