"""The ground under the laser beams, relative to the support sole: what eqs. (1)–(4) assume.

**The assumption.** Eqs. (1)–(4) compare each beam's reading d_i with the length d_i^des the
rigid model predicts to the plane of the support sole (``deflection.predicted_beams``: the
plane z = 0 of the support-foot frame). Both see the same floor only if the floor under the
beams *is* the support sole's plane: flat and level between the foot and the beams' spots,
≈ 0.4–0.6 m ahead of the support hinge. Let the floor under beam i lie h_i above that plane
(measured along the sole's normal). A beam near the vertical (direction u, u_z ≈ −1) then
reads d_i = d_i^des − l Δq − h_i/|u_z| (the lean Δq lowers a source at lever l by l Δq), so

    r_i := d_i^des − d_i = l Δq + h_i,

and eq. (3) returns Δq̂ = atan((r − c)/l) ≈ Δq + h/l with h = (h_l + h_r)/2 (c the zero
reference), eq. (4) Δx̂_g = ℓ tan Δq̂ ≈ Δx_g + ℓ h / l. The floor offset reads as a
deflection amplified by ℓ/l (≈ 0.50/0.45 ≈ 1.1 on this robot): the 2 cm step at the beams reads
as Δx_g ≈ 22 mm — four times the walk's whole Δx_g band RMS — and the reaction-force term
K_r K_g Δx_g of eq. (22) turns it into ≈ 2.4 m/s² of COG acceleration command. Cases:

* *Feet and beams on one plane* (a uniform ramp, the feet already on it): h = 0, eqs. (1)–(4)
  hold in the tilted support frame; nothing to correct.
* *Beams on a ramp of slope σ [rad] starting at X, the sole still level*: h = tan σ (x_b − X),
  growing with the beams' travel x_b past X, until the support foot stands on the ramp
  (≈ 2 steps later: the beams lead the support hinge by ≈ 0.45 m). At 5°, 0.45 m of lead:
  h ≈ 39 mm, Δx̂_g error ≈ 44 mm. The reverse at the ramp's end (sole tilted, beams level).
* *A beam crossing a step edge of height H*: r jumps by H within a millisecond — a jump no
  lean can make (the hip plate moves ≲ 0.2 mm per ms; ``LaserGate`` refuses it and then, its
  allowance grown, accepts the new level, which then reads as Δx_g ≈ 1.1 H). When the support
  foot then lands on the step, the *prediction* shifts by H at the re-rooting (the new sole is
  H higher) and the error vanishes — or, for the beam that crossed while the foot stays
  behind, lasts a whole step.
* *Rough ground*: h varies along the beams' path at the rate the robot walks (3 cm bumps at
  0.2 m/s: ≈ 1 Hz), in the band of the ankle resonance itself: no filter of r alone can tell a
  bump from a lean.

**The fix (this estimator).** Keep, per beam, an estimate ĥ_i of h_i and hand eqs. (1)–(4) the
readings d_i + ĥ_i |u_z| (the floor moved back onto the sole's plane):

1. *Step edges re-reference.* e_i := r_i − l Δq_ref is the part of r_i the lean does not
   explain. A change of e_i between accepted samples larger than ``jump`` + ``v_max`` · (time
   since the last accepted sample) is ground, not lean (the same bound ``LaserGate`` uses):
   ĥ_i jumps by the same amount, so e_i − ĥ_i stays continuous. This also absorbs the
   re-rooting shift when the support foot lands on the step (the kinematics then predict a
   jump the measurement does not show).
2. *Slopes and slow ground* need a deflection reference Δq_ref that the ground does not
   affect: the support ankle's load torque τ_load from its joint DOB (force-sensorless, as the
   paper's observers: between the actuated ankle and the passive hinge there is almost no mass,
   so the motor carries the spring, τ_load ≈ k_θ Δq + c_θ Δq̇; DESIGN.md's findings) divided
   by the belief's k_θ — or the IMU tilt filter (``estimation.tilt_filter``) where there is
   one. ĥ_i low-passes e_i at ``cutoff``: below it the lean comes from the torque, above it
   from the lasers (a complementary filter). A ramp's h grows at tan σ · ẋ_b (≈ 17 mm/s at 5°
   and 0.2 m/s); the first-order filter lags it by (17 mm/s)/ω_c ≈ 1.7 mm at 10 rad/s.
   Errors of the reference enter below ω_c one to one: friction (0.3 N m / 650 N m/rad ≈
   0.5 mrad), the moment arm between the actuated ankle and the hinge (3.5 cm × ≈ 35 N of
   shear at 1 m/s² ≈ 2 mrad), the belief's k_θ error (a few % of the static lean).
   Without a reference (``dq_ref`` None or NaN) only the jumps are tracked: steps are fixed,
   slopes are not.

What the fix cannot do: a beam over rough ground whose bumps pass faster than ω_c still reads
them as lean (bounded by the bump height · ℓ/l); a beam that meets the robot's own foot looks
like a step up and back (``LaserGate`` and ``beam_hit_other`` deal with that).

Tested in ``tests/test_ground_estimator.py`` on synthetic beams over known ramps, steps and
bumps with a known lean.
"""

from __future__ import annotations

import math


class GroundEstimator:
    """ĥ_l, ĥ_r [m]: the floor under each beam above the support sole's plane.

    Args:
        dt: period [s]. cutoff: ω_c of the slow part [rad/s] (used only with a reference).
        jump: smallest change of e_i taken as a ground edge [m]. v_max: largest plausible
            rate of e_i from lean alone [m/s] (the hip plate's, as ``LaserGate``).
        blank: after a re-rooting no edge is detected for this long [s] (the lean jumps
            there: another hinge carries the body; the new ankle's DOB settles).
    """

    def __init__(self, dt: float, cutoff: float = 10.0, jump: float = 0.004,
                 v_max: float = 0.2, blank: float = 0.03):
        self.dt = dt
        self.blank = blank
        self._blank_until = -math.inf
        self.alpha = -math.expm1(-cutoff * dt)
        self.jump = jump
        self.v_max = v_max
        self.h = [0.0, 0.0]
        self._e = [math.nan, math.nan]
        self._t = [-math.inf, -math.inf]
        self._seeded = False
        #: Ground edges detected so far (telemetry).
        self.edges = 0

    def reroot(self, t: float, z_landed: float) -> None:
        """The support switches at t [s] to the foot that landed, whose sole the rigid
        kinematics put ``z_landed`` [m] above the old support sole just before the switch
        (``SupportKinematics.p_f[2]``; ±0.3 mm on the level floor, +H on a step of H): the
        ground under the beams is that much lower relative to the new sole. The lean jumps
        too (another hinge carries the body): no edge is read for ``blank``."""
        self.h[0] -= z_landed
        self.h[1] -= z_landed
        self._blank_until = t + self.blank

    def update(self, t: float, r: tuple[float, float], lever: float,
               dq_ref: float | None = None) -> tuple[float, float]:
        """One accepted pair of beams: r_i = d_i^des − d_i − c [m] (c: the zero reference of
        eq. 3; NaN: that beam invalid), the lever l [m] and the reference lean Δq_ref [rad]
        (None/NaN: none). Returns (ĥ_l, ĥ_r).

        With a reference the first sample seeds ĥ_i = e_i (what stands under the beams at
        start is ground); without one ĥ starts at 0 and the zero reference (calibration)
        keeps its role."""
        ref = dq_ref is not None and math.isfinite(dq_ref)
        lean = lever * dq_ref if ref else 0.0
        blank = t < self._blank_until
        for i in (0, 1):
            ri = r[i]
            if not math.isfinite(ri):
                continue
            e = ri - lean
            last = self._e[i]
            if ref and not self._seeded:
                self.h[i] = e
            elif blank:
                if ref:
                    self.h[i] += self.alpha * (e - self.h[i])
            elif last == last and abs(e - last) > self.jump + self.v_max * (t - self._t[i]):
                self.h[i] += e - last  # a ground edge: re-reference, read no lean
                self.edges += 1
            elif ref:
                self.h[i] += self.alpha * (e - self.h[i])
            self._e[i], self._t[i] = e, t
        if ref:
            self._seeded = True
        return self.h[0], self.h[1]

    def corrected(self, d: tuple[float, float], u_z: tuple[float, float]) -> tuple[float, float]:
        """The readings as if the floor were the sole's plane: d_i + ĥ_i / |u_z,i| [m]."""
        return (d[0] + self.h[0] / abs(u_z[0]), d[1] + self.h[1] / abs(u_z[1]))
