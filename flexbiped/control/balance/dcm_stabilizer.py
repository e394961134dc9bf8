"""DCM (capture-point) feedback on the LIPM: the COG reference moved so that the ZMP it asks
for brings the measured DCM back to the plan, within the support polygon.

Per horizontal axis, with ω = sqrt(g/z_g) and everything a deviation from the plan (the
pattern's COG c_ref, its DCM ξ_ref = c_ref + ċ_ref/ω, its ZMP p_ref):

* measured deviation of the load (true COG as the controller believes it: x_g + Δx_g, the
  encoder COG plus the laser deflection of eq. 4): e_c = c − c_ref;
* low-passed twice at ω_f (two real poles): ē, ē' and ē'' follow from the filter states, so
  ξ_e = ē + ē'/ω and its rate ξ̇_e = ē' + ē''/ω need no differentiation of a noisy signal;
* the DCM law (Englsberger et al. 2015; mc_rtc's lipm_walking_controller):
  δp = (1 + k/ω) ξ_e, then clamped so that p_ref + δp stays in the support box;
  with the ZMP free, ξ̇_e = ω (ξ_e − δp) = −k ξ_e: the error decays at k;
* the COG reference offset δc is the LIPM driven by that ZMP offset, δc̈ = ω² (δc − δp)
  (the reference the robot tracks then *has* the ZMP p_ref + δp); δc is bounded by
  ``max_offset`` (anti-windup) and goes to the task vector with δċ, δc̈, the jerk
  ω² (δċ − δṗ) and the snap ω² δc̈ (the pendulum-inverse feed-forward uses them; δṗ from
  ξ̇_e while the ZMP is free, 0 when clamped).

The combined loop with the COG law and the flexible ankle: :mod:`.loop_model`.
"""

from __future__ import annotations

import math


class DcmStabilizer:
    """Two-axis (x, y) DCM feedback; :meth:`update` once per control period.

    Args:
        omega: LIPM ω [rad/s]. gain: k [rad/s]. cutoff: ω_f of the DCM filter [rad/s].
        dt: control period [s]. max_offset: bound of |δc| per axis [m].

    Attributes (per axis, lists [x, y]; world frame):
        offset, offset_vel, offset_acc, offset_jerk, offset_snap: δc and its derivatives.
        dcm_error: filtered ξ − ξ_ref [m]. zmp_offset: δp after the clamp [m].
        clamped: whether the ZMP met the support box this period, per axis.
    """

    def __init__(self, omega: float, gain: float, cutoff: float, dt: float,
                 max_offset: float):
        self.omega, self.k, self.wf, self.dt, self.max_offset = omega, gain, cutoff, dt, \
            max_offset
        self.cp = 1.0 + gain / omega
        # exact discretisation of one first-order stage y' = ω_f (u − y) for a held input
        self._a = -math.expm1(-cutoff * dt)
        self.reset()

    def reset(self, deviation: tuple[float, float] = (0.0, 0.0)) -> None:
        """Restart at rest with the filters at ``deviation`` (c − c_ref) [m] and no offset."""
        self._f1 = list(deviation)
        self._f2 = list(deviation)
        self.offset, self.offset_vel = [0.0, 0.0], [0.0, 0.0]
        self.offset_acc, self.offset_jerk, self.offset_snap = [0.0, 0.0], [0.0, 0.0], [0.0, 0.0]
        self.dcm_error, self.zmp_offset = [0.0, 0.0], [0.0, 0.0]
        self.clamped = [False, False]

    def shift(self, axis: int, dpos: float, dvel: float) -> None:
        """The plan moved by (−dpos, −dvel) on ``axis`` (a re-plan): keep the commanded
        reference (plan + offset) and the measured deviation continuous."""
        self.offset[axis] += dpos
        self.offset_vel[axis] += dvel
        self._f1[axis] += dpos
        self._f2[axis] += dpos

    def update(self, deviation: tuple[float, float], p_ref: tuple[float, float],
               box: tuple[float, float, float, float], active: bool = True,
               axes: tuple[bool, bool] = (True, True)) -> None:
        """One period: ``deviation`` c − c_ref of the load [m], the plan's ZMP ``p_ref`` and
        the support ``box`` (x_lo, x_hi, y_lo, y_hi) [m]. ``active`` False: the filters
        follow, the offset relaxes to rest (no feedback); ``axes`` does so per axis (x, y)."""
        w, wf, a, dt = self.omega, self.wf, self._a, self.dt
        on = (active and axes[0], active and axes[1])
        for i in (0, 1):
            active = on[i]
            e = deviation[i]
            f1, f2 = self._f1[i], self._f2[i]
            f1 += a * (e - f1)
            f2 += a * (f1 - f2)
            self._f1[i], self._f2[i] = f1, f2
            d1 = wf * (f1 - f2)  # ē'
            d2 = wf * (wf * (e - f1) - d1)  # ē'' = ω_f (ω_f (e − f1) − ē')
            xi = f2 + d1 / w
            xi_dot = d1 + d2 / w
            self.dcm_error[i] = xi
            lo, hi = box[2 * i] - p_ref[i], box[2 * i + 1] - p_ref[i]
            dp, dp_dot = (self.cp * xi, self.cp * xi_dot) if active else (0.0, 0.0)
            clamped = False
            if lo > hi:  # the plan's own ZMP outside the box: keep the plan's
                dp, dp_dot, clamped = 0.0, 0.0, True
            elif dp < lo or dp > hi:
                dp, dp_dot, clamped = min(max(dp, lo), hi), 0.0, True
            self.zmp_offset[i], self.clamped[i] = dp, clamped
            c, v = self.offset[i], self.offset_vel[i]
            # inactive: the offset relaxes (critically damped, 2 rad/s)
            acc = w * w * (c - dp) if active else -4.0 * c - 4.0 * v
            v += acc * dt
            c += v * dt
            m = self.max_offset
            if c > m or c < -m:
                c = m if c > 0 else -m
                v = 0.0
            self.offset[i], self.offset_vel[i], self.offset_acc[i] = c, v, acc
            self.offset_jerk[i] = w * w * (v - dp_dot) if active else 0.0
            self.offset_snap[i] = w * w * acc if active else 0.0
