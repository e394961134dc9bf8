"""DCM (capture-point) feedback on the LIPM: the COG reference moved so that the ZMP it asks
for brings the measured DCM of the load back to the plan, within the support polygon.

Per horizontal axis, with ω = sqrt(g/z_g) and everything a deviation from the plan (the
pattern's COG c_ref, its DCM ξ_ref = c_ref + ċ_ref/ω, its ZMP p_ref):

* measured deviation of the load e = x_l − c_ref, x_l = x_g + Δx_g (the encoder COG plus the
  laser deflection of eq. 4; the walker chooses what is measured in each phase);
* low-passed by three real poles at ω_f: ē and its derivatives ē', ē'', ē''' follow from the
  filter states and the raw e (no differentiation of a noisy signal);
* the DCM law (Englsberger et al. 2015; Caron's lipm_walking_controller stabilizer): the error
  ξ_e = ē + ē'/ω obeys ξ̇_e = ω ξ_e − ω δp on the LIPM, and the ZMP offset
  δp = (1 + k/ω) ξ_e, clamped so that p_ref + δp stays in the support box, gives ξ̇_e = −k ξ_e;
* the controller realises a ZMP only through the COG acceleration task, so the ZMP offset
  enters as the acceleration the LIPM has *at the measured state* with that ZMP,

      δc̈ = ω² (ē − δp)      (free ZMP: δc̈ = −k ω ē − (ω + k) ē'),

  integrated into a consistent reference offset (δc, δċ, δc̈) that the COG PD does not fight;
  the jerk and snap are its derivatives, ω² (ē' − δṗ) and ω² (ē'' − δp̈) (δṗ, δp̈ from the
  filter while the ZMP is free, 0 when clamped), for the pendulum-inverse feed-forward. If the
  robot follows the reference (e = δc), the DCM loop is (s + k)(s + ω): stable by itself —
  unlike integrating a free offset pendulum δc̈ = ω² (δc − δp) (the first design), whose +ω pole
  is held only by the robot's tracking and which oscillated and grew at ≈ 0.75 Hz in the walk.

The combined loop with the COG law and the flexible ankle: :mod:`.loop_model`.
"""

from __future__ import annotations

import math

import numpy as np

from flexbiped.control.balance.dcm_kernel import dcm_pair, dcm_update


class DcmStabilizer:
    """Two-axis (x, y) DCM feedback; :meth:`update` once per control period.

    Args:
        omega: LIPM ω [rad/s]. gain: k [rad/s]. cutoff: ω_f of the DCM filter [rad/s].
        dt: control period [s]. max_offset: bound of |δc| per axis [m].
        compiled: :meth:`update` by the compiled twin (``dcm_kernel``, ≈ 10× faster) or
            the Python reference (:meth:`update_reference`); the same numbers.

    Attributes (per axis, length-2 views [x, y] of one state array; world frame):
        offset, offset_vel, offset_acc, offset_jerk, offset_snap: δc and its derivatives.
        dcm_error: filtered ξ − ξ_ref [m]. zmp_offset: δp after the clamp [m].
        clamped: 1.0 where the ZMP met the support box this period, per axis.
    """

    def __init__(self, omega: float, gain: float, cutoff: float, dt: float,
                 max_offset: float, compiled: bool = True):
        self.omega, self.k, self.wf, self.dt, self.max_offset = omega, gain, cutoff, dt, \
            max_offset
        self.cp = 1.0 + gain / omega
        # exact discretisation of one first-order stage y' = ω_f (u − y) for a held input
        self._a = -math.expm1(-cutoff * dt)
        self._f = np.zeros((2, 3))
        self._s = np.zeros((8, 2))
        (self.offset, self.offset_vel, self.offset_acc, self.offset_jerk, self.offset_snap,
         self.dcm_error, self.zmp_offset, self.clamped) = self._s
        self._box = np.zeros(4)
        #: (ω, ω_f, a, dt, 1 + k/ω, k, max_offset): what the compiled twin needs
        self.constants = np.array([omega, cutoff, self._a, dt, self.cp, gain, max_offset])
        self.compiled = compiled
        self.reset()

    def reset(self, deviation: tuple[float, float] = (0.0, 0.0)) -> None:
        """Restart at rest with the filters at ``deviation`` (c − c_ref) [m] and no offset."""
        for i, d in enumerate(deviation):
            self._f[i] = d
        self._s[:] = 0.0

    def shift(self, axis: int, dpos: float, dvel: float) -> None:
        """The plan moved by (−dpos, −dvel) on ``axis`` (a re-plan): keep the commanded
        reference (plan + offset) and the measured deviation continuous."""
        self.offset[axis] += dpos
        self.offset_vel[axis] += dvel
        self.jump(axis, dpos, dvel)

    def jump(self, axis: int, dpos: float, dvel: float = 0.0) -> None:
        """The measured deviation jumps by ``dpos`` [m] and its rate by ``dvel`` [m/s] (a
        re-plan, or the measurement changes its definition, e.g. the root foot switches):
        move the filter with it — stage i of the chain lags a ramp by i/ω_f — so that ē and
        ē' jump by exactly that and no spike follows."""
        f = self._f[axis]
        for i in range(3):
            f[i] += dpos - (i + 1) * dvel / self.wf

    def update(self, deviation: tuple[float, float], p_ref: tuple[float, float],
               box: tuple[float, float, float, float], active: bool = True,
               axes: tuple[bool, bool] = (True, True)) -> None:
        """One period: ``deviation`` c − c_ref of the load [m], the plan's ZMP ``p_ref`` and
        the support ``box`` (x_lo, x_hi, y_lo, y_hi) [m]. ``active`` False: the filters
        follow, the offset relaxes to rest (no feedback); ``axes`` does so per axis (x, y)."""
        if not self.compiled:
            self.update_reference(deviation, p_ref, box, active, axes)
            return
        b = self._box
        b[0], b[1], b[2], b[3] = box
        dcm_update(self._f, self._s, deviation[0], deviation[1], p_ref[0], p_ref[1], b,
                   active and axes[0], active and axes[1], self.omega, self.wf, self._a,
                   self.dt, self.cp, self.k, self.max_offset)

    def update_with(self, estimator: DcmStabilizer, deviation: tuple[float, float],
                    load: tuple[float, float], p_ref: tuple[float, float],
                    box: tuple[float, float, float, float], active: bool,
                    axes: tuple[bool, bool]) -> None:
        """This stabilizer's :meth:`update` on ``deviation`` and ``estimator``'s on ``load``
        (never active), same ``p_ref`` and ``box``, in one compiled call (the walker's
        period; the estimator must have the same constants)."""
        if not self.compiled:
            self.update(deviation, p_ref, box, active, axes)
            estimator.update(load, p_ref, box, False)
            return
        b = self._box
        b[0], b[1], b[2], b[3] = box
        dcm_pair(self._f, self._s, estimator._f, estimator._s, deviation[0], deviation[1],
                 load[0], load[1], p_ref[0], p_ref[1], b, active and axes[0],
                 active and axes[1], self.constants)

    def update_reference(self, deviation: tuple[float, float], p_ref: tuple[float, float],
                         box: tuple[float, float, float, float], active: bool = True,
                         axes: tuple[bool, bool] = (True, True)) -> None:
        """:meth:`update` in Python: the readable reference of the compiled twin."""
        w, wf, a, dt, cp, k = self.omega, self.wf, self._a, self.dt, self.cp, self.k
        w2 = w * w
        for i in (0, 1):
            on = active and axes[i]
            e = deviation[i]
            f = self._f[i]
            f[0] += a * (e - f[0])
            f[1] += a * (f[0] - f[1])
            f[2] += a * (f[1] - f[2])
            f1, f2, f3 = f.tolist()
            # derivatives of f3 along the chain f_j' = ω_f (f_{j−1} − f_j), f_0 = e
            d1_1, d1_2, d1_3 = wf * (e - f1), wf * (f1 - f2), wf * (f2 - f3)
            d2_2, d2_3 = wf * (d1_1 - d1_2), wf * (d1_2 - d1_3)
            d3_3 = wf * (d2_2 - d2_3)
            eb, e1, e2, e3 = f3, d1_3, d2_3, d3_3
            xi = eb + e1 / w
            self.dcm_error[i] = xi
            lo, hi = box[2 * i] - p_ref[i], box[2 * i + 1] - p_ref[i]
            dp = cp * xi
            clamped = False
            if lo > hi:  # the plan's own ZMP outside the box: keep the plan's
                dp, clamped = 0.0, True
            elif dp < lo or dp > hi:
                dp, clamped = min(max(dp, lo), hi), True
            self.zmp_offset[i], self.clamped[i] = dp, 1.0 if clamped else 0.0
            c, v = float(self.offset[i]), float(self.offset_vel[i])
            if on:
                acc = w2 * (eb - dp)
                if clamped:
                    jerk, snap = w2 * e1, w2 * e2
                else:  # δc̈ = −k ω ē − (ω + k) ē' and its derivatives
                    jerk = -k * w * e1 - (w + k) * e2
                    snap = -k * w * e2 - (w + k) * e3
            else:  # no feedback: the offset relaxes (critically damped, 2 rad/s)
                acc, jerk, snap = -4.0 * c - 4.0 * v, 0.0, 0.0
            v += acc * dt
            c += v * dt
            m = self.max_offset
            if c > m or c < -m:
                c = m if c > 0 else -m
                v = 0.0
            self.offset[i], self.offset_vel[i], self.offset_acc[i] = c, v, acc
            self.offset_jerk[i], self.offset_snap[i] = jerk, snap
