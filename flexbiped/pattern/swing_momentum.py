"""The swing leg's angular momentum in the walking pattern: the ZMP the LIPM leaves out.

**Why (issue 15, measured).** The LIPM pattern (eqs. 30–31) puts the whole robot's mass in its
COG. This robot's legs weigh 7 kg each below the hip (20 % of 35 kg), and the swing foot
moves 2L in T_s (rest to rest, peak |ẍ_f| = 5.77·2L/T_s²: 4.5 m/s² for the paper's 0.25 m at
0.8 s, 8 m/s² at 0.6 s, 18 m/s² at 0.4 s). The centroidal angular momentum L_y that swing
carries moves the real ZMP away from the COG's LIPM ZMP by

    p = c − (z_g/g) c̈ − L̇_y / (M g)

(the moment balance about the ZMP; measured on the paper's gravity-aware walk: the true COP
minus the LIPM ZMP of the true COM equals −L̇_y/(M g) of the simulator within ~2 mm through a
whole step). The swing's deceleration in the second half of single support gives L̇_y/(M g) ≈
+20…+23 mm there (the ZMP 2 cm behind the ankle the pattern asks for); that torque falls on the
support ankle's spring: Δx_g swings to −12 mm (0.25 m) … −17 mm (0.35 m) at touchdown, the
body leans back on the hinge, the front foot is lifted by ≈ L·Δx_g/ℓ (sole 7 mm above the
floor at the planned touchdown for 0.25 m, 16–23 mm for 0.35 m) and takes load only
120–250 ms into the double support; the rear foot leaves the floor still carrying 75–170 N, the
lateral ZMP has not crossed, the lateral DCM error at lift-off grows (``pattern.lateral``'s
notes), and the robot rolls over a sole's outer edge two or three steps later.

**The model.** With the trunk following the COG, the swing leg's angular momentum about the
COM is linear in the swing foot's velocity relative to the trunk (the leg's joint rates follow
from its 6×6 Jacobian with the foot's orientation held),

    L_y ≈ A_x (ẋ_f − ẋ_c) + A_z ż_f,

with A_x, A_z [kg m] the momentum per unit foot velocity at the nominal posture
(:func:`swing_momentum_coefficients` on the rigid design model: A_x = −1.78, A_z = −0.54 for
the default robot). The pattern neglects the trunk's own acceleration (≲ 1.5 m/s² against the
swing's 4.5–18 m/s²), the velocity-product terms and the change of A along the swing, so the
virtual-ZMP offset is a polynomial of the phase time,

    d(τ) = L̇_y / (M g) = (A_x ẍ_f(τ) + A_z z̈_f(τ)) / (M g).

**The correction.** The COG pattern then follows the LIPM with its ZMP at p + d instead of p
(``WalkingPattern`` with ``swing_momentum``): c − c̈/ω² = p + d, whose particular solution for
a polynomial d is c_p = Σ_k d^(2k) / ω^(2k) (finite: d has degree 6), plus the usual
c cosh ωτ + (d/ω) sinh ωτ — so that the *total* ZMP (the COG's minus the swing's) stays on
the support ankle. Only x (sagittal) is corrected; the lateral counterpart L̇_x/(M g) from the
foot's lift at ±0.08…0.16 m is ≈ 2 mm.

**Its feed-forward through the ankle** (:func:`feedforward_terms`; the walker adds them with
``gait.swing_momentum_feedforward``). The controller's pendulum inverse reads the COG's LIPM
ZMP as spring load; fed this pattern as it is, it moves the motor side back by ≈ 0.33 d and
the pattern fails (measured 2026-12-15: the 0.4 s cells fell sooner than with the
LIPM pattern). With the terms the motor side follows the pattern; the agile preset then
walks 24 of the 25 cadence cells (``examples/cadence_grid.py``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from flexbiped.model.names import LEG_JOINTS


@dataclass(frozen=True)
class SwingMomentum:
    """Coefficients of the swing leg's angular momentum about the COM (module docstring).

    Attributes:
        a_x: L_y per unit forward velocity of the swing sole relative to the trunk [kg m].
        a_z: L_y per unit upward velocity of the swing sole [kg m].
        mass: the robot's total mass M [kg].
    """

    a_x: float
    a_z: float
    mass: float

    def zmp_offset(self, foot_x_acc: np.ndarray, foot_z_acc: np.ndarray,
                   gravity: float) -> np.ndarray:
        """d = (A_x ẍ_f + A_z z̈_f) / (M g) [m] (polynomial coefficients or values alike)."""
        return (self.a_x * np.asarray(foot_x_acc) + self.a_z * np.asarray(foot_z_acc)) / (
            self.mass * gravity)


def feedforward_terms(row, g_over_ell: float, zg_over_g: float, k_over_m: float
                      ) -> tuple[float, float, float]:
    """What the pendulum inverse must be fed on top of the COG's x acceleration, jerk and
    snap so that it reads the swing-momentum pattern's ZMP shift as the swing's, not the
    spring's.

    The controller's inverse of the flexible ankle (``control.feedforward``),
    x_m = (M ẍ + K_g x)/(K_g + M g/ℓ) and its derivatives, holds when the spring carries the
    COG's whole LIPM ZMP x − (z_g/g) ẍ (the paper's pattern: the ankle). This pattern puts
    that ZMP d off the ankle so that the spring carries nothing (the module docstring): the
    spring's load is M ẍ_l = K_g (x_m − x_l) + (M g/ℓ)(x_m − d), whose inverse is the
    controller's plus (M g/ℓ)(d, ḋ, d̈)/(K_g + M g/ℓ) on (x_m, ẋ_m, ẍ_m). Fed d as spring
    load, the inverse moves the motor side back by (M g/ℓ) d/(K_g + M g/ℓ) (≈ 0.33 d with
    eq. (5)'s belief; 20–30 mm at 0.4 s × 0.25 m). The inputs that give exactly that
    (position and velocity unchanged): δẍ = (g/ℓ) d, δx⁽³⁾ = (g/ℓ) ḋ and
    δx⁽⁴⁾ = (g/ℓ) d̈ − (K_g/M) δẍ (ẍ_m = (M x⁽⁴⁾ + K_g ẍ)/(…) takes δẍ through K_g too).

    Args:
        row: a single-support row of ``WalkingPattern.sample_many`` (COG x 3, ẋ 9, ẍ 15,
            ZMP 21, jerk 23, snap 25; world frame, the plan's own: no stabilizer offsets).
        g_over_ell: g/ℓ [1/s²], k_over_m: K_g/M [1/s²] of the belief; zg_over_g: z_g/g of
            the pattern [s²].
    Returns:
        (δẍ, δx⁽³⁾, δx⁽⁴⁾) [m/s², m/s³, m/s⁴], with d = x − (z_g/g) ẍ − p,
        ḋ = ẋ − (z_g/g) x⁽³⁾, d̈ = ẍ − (z_g/g) x⁽⁴⁾ (the total ZMP p is the fixed ankle in
        single support). Zero for the paper's pattern.
    """
    k = zg_over_g
    da = g_over_ell * (row[3] - k * row[15] - row[21])
    return (da, g_over_ell * (row[9] - k * row[23]),
            g_over_ell * (row[15] - k * row[25]) - k_over_m * da)


def swing_momentum_coefficients(model, side: str = "left") -> SwingMomentum:
    """A_x, A_z and M from a rigid MuJoCo model of the robot at its nominal keyframe.

    The ``side`` leg's six joint rates that move its sole at unit velocity (x, then z) with
    its orientation held (the leg's 6×6 site Jacobian), the rest of the robot still; L_y is
    the whole tree's angular momentum about its COM (``mj_subtreeVel``). A common velocity of
    the whole robot adds none, so the trunk's motion with the COG does not enter.

    Args:
        model: ``mujoco.MjModel`` with the nominal keyframe 0 (``model.biped.build_model``).
        side: "left" or "right" (the same by symmetry).
    """
    import mujoco

    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, 0)
    mujoco.mj_forward(model, data)
    site = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, f"{side}_sole")
    jp, jr = np.zeros((3, model.nv)), np.zeros((3, model.nv))
    mujoco.mj_jacSite(model, data, jp, jr, site)
    dofs = [model.jnt_dofadr[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT,
                                               f"{side}_{j}")] for j in LEG_JOINTS]
    J = np.vstack([jp[:, dofs], jr[:, dofs]])
    out = []
    for axis in (0, 2):
        v = np.zeros(6)
        v[axis] = 1.0
        data.qvel[:] = 0.0
        data.qvel[dofs] = np.linalg.solve(J, v)
        mujoco.mj_forward(model, data)
        mujoco.mj_subtreeVel(model, data)
        out.append(float(data.subtree_angmom[1][1]))
    return SwingMomentum(out[0], out[1], float(mujoco.mj_getTotalmass(model)))


def particular_solution(d: tuple[float, ...], omega: float) -> np.ndarray:
    """Ascending coefficients of c_p with c_p − c̈_p/ω² = d for the polynomial d (ascending):
    c_p = Σ_k d^(2k) / ω^(2k)."""
    P = np.polynomial.polynomial
    d = np.asarray(d, dtype=float)
    out = d.copy()
    term, scale = d, 1.0
    while True:
        term = P.polyder(term, 2) if len(term) > 2 else np.zeros(1)
        scale /= omega * omega
        if not np.any(term):
            return out
        out[:len(term)] += scale * term
