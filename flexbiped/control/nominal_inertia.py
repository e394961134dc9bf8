"""Nominal inertias J_n of the joint disturbance observers: what each motor really sees.

A joint DOB is robust when its nominal inertia J_n does not exceed the inertia the motor
really sees at the observer's bandwidth; a J_n too large turns the observer loop into a
high-gain loop that chatters against the torque limits. At 100–300 rad/s the passive ankle
hinge and the rubber bushes decouple the support foot from the body: the support ankle pitch
motor then moves only its rotor and the bracket below it (DESIGN.md findings), the ankle roll
motor mostly the foot rocking on its bushes. Hence for each actuated joint i the free
coordinates are S = {base (6), passive hinges (2), q_i} with all other actuated joints locked,

    J_n,i = 1 / (M_SS⁻¹)_ii,

a Schur complement of the mass matrix over the free degrees of freedom. With
``constrained=True`` the support sole's 6-D constraint J_c v = 0 is added (the low-frequency
inertia, Λ = M_SS⁻¹ − M_SS⁻¹ J_cSᵀ (J_cS M_SS⁻¹ J_cSᵀ)⁻¹ J_cS M_SS⁻¹): measured on this robot
it makes the support ankle-roll and knee DOBs chatter (J_n = 10 vs 0.2 kg m² for the roll).

The controller's default since issue 14 is :func:`coupled_inertia` (``controller.nominal_inertia``):
the 12×12 matrix of the free-floating robot, which never exceeds what the motors see together
(``control.delay_design``); :func:`effective_joint_inertia` remains the ``diagonal`` option.
"""

from __future__ import annotations

import mujoco
import numpy as np

from flexbiped.model.names import ACTUATED_JOINTS, FLEX_JOINTS


def effective_joint_inertia(model: mujoco.MjModel, q: np.ndarray, support: str,
                            constrained: bool = False) -> np.ndarray:
    """(12,) nominal inertias [kg m²] in actuator order for encoder angles ``q`` (actuator
    order); ``constrained``: with the ``support`` sole fixed to the floor."""
    d, M = _posed(model, q)
    Jc = np.vstack(_sole_jacobian(model, d, support))
    base = list(range(6)) + [_dof(model, n) for n in FLEX_JOINTS]
    out = np.empty(12)
    for i, name in enumerate(ACTUATED_JOINTS):
        S = base + [_dof(model, name)]
        Lam = np.linalg.inv(M[np.ix_(S, S)])
        if constrained:
            Lam = _constrained(Lam, Jc[:, S])
        out[i] = 1.0 / Lam[-1, -1]
    return out


def coupling_spectrum(model: mujoco.MjModel, q: np.ndarray, J_n: np.ndarray,
                      sole: str | None = None, rotations_held: bool = True) -> np.ndarray:
    """Sorted real eigenvalues μ of J_n (M⁻¹)_aa: the nominal inertias over what the motors
    really see together (``control.delay_design``: the joint DOB loop is stable for any delay
    iff all μ ≤ 1, and the DOB-closed joint is an acceleration source only below μ g/(1 + gT)).

    Args:
        model, q: the rigid model and encoder angles (actuator order) [rad].
        J_n: (12,) diagonal nominal inertias or a (12, 12) matrix [kg m²].
        sole: None: the robot free-floating (the high-frequency inertia, above the bushes'
            decoupling); ``"right"``/``"left"``: with that sole fixed to the floor (the
            low-frequency inertia of a stance).
        rotations_held: with ``sole``: the floor holds the sole's rotation too (True) or
            only its translation (False: the foot rocks on its bushes, as measured on the
            walk — a linearisation of the simulated stance at 100–500 rad/s matches the
            translation-held inertia in the knee direction, 2.6 vs 2.45 kg m², and is 20×
            lighter than the rotation-held one in the ankle-roll direction).
    """
    d, M = _posed(model, q)
    Minv = np.linalg.inv(M)
    if sole is not None:
        jp, jr = _sole_jacobian(model, d, sole)
        Minv = _constrained(Minv, np.vstack((jp, jr)) if rotations_held else jp)
    dof = _actuated_dofs(model)
    Lam = Minv[np.ix_(dof, dof)]
    Jm = np.diag(J_n) if np.ndim(J_n) == 1 else np.asarray(J_n)
    return np.sort(np.linalg.eigvals(Jm @ Lam).real)


def coupled_inertia(model: mujoco.MjModel, q: np.ndarray) -> np.ndarray:
    """(12, 12) ((M⁻¹)_aa)⁻¹ [kg m²], actuator order, robot free-floating: the joint-space
    inertia all 12 motors see together above the contact decoupling. As a matrix nominal
    inertia its :func:`coupling_spectrum` is exactly 1 free and ≤ 1 on the floor."""
    _, M = _posed(model, q)
    dof = _actuated_dofs(model)
    return np.linalg.inv(np.linalg.inv(M)[np.ix_(dof, dof)])


def task_coupling(model: mujoco.MjModel, q: np.ndarray, J_n: np.ndarray, w_inv: np.ndarray,
                  sole: str) -> np.ndarray:
    """(6,) μ per task direction [swing x, y, z; COG x, y, z]: the diagonal of
    J Λ J_n J⁺, the task acceleration the robot really makes per commanded task acceleration
    when eq. (18)'s q̈ = J⁺ a is turned into torques τ = J_n q̈ with ``sole`` on the floor
    (its translation held, rotations free: ``coupling_spectrum``). J, J⁺ = W⁻¹Jᵀ(JW⁻¹Jᵀ)⁻¹
    at the encoder angles ``q`` (actuator order), ``w_inv`` W⁻¹'s diagonal (support leg
    first, as Table I). On this robot with the coupled nominal inertia, rooted at the
    nominal posture: swing 0.86, 0.59, 0.97; COG 1.00, 1.00, 0.16 — only the vertical COG
    task meets the heavy support knee (``delay_design`` formula 5)."""
    from flexbiped.control.joint_order import SUPPORT_FIRST
    from flexbiped.control.kinematics import SupportKinematics

    d, M = _posed(model, q)
    jp, _ = _sole_jacobian(model, d, sole)
    Minv = _constrained(np.linalg.inv(M), jp)
    dof = _actuated_dofs(model)
    Lam = Minv[np.ix_(dof, dof)]
    kin = SupportKinematics(model)
    kin.update(np.asarray(q, dtype=float), sole)
    perm = SUPPORT_FIRST[sole]
    J = np.zeros((6, 12))
    J[:, perm] = kin.J  # columns in actuator order
    W = np.zeros(12)
    W[perm] = w_inv
    JW = J * W
    J_pinv = JW.T @ np.linalg.inv(JW @ J.T)
    Jm = np.diag(J_n) if np.ndim(J_n) == 1 else np.asarray(J_n)
    return np.diag(J @ Lam @ Jm @ J_pinv).copy()


def _posed(model: mujoco.MjModel, q: np.ndarray) -> tuple[mujoco.MjData, np.ndarray]:
    """MjData at encoder angles ``q`` (actuator order, base at the origin, upright) and the
    full mass matrix M (nv, nv) there."""
    d = mujoco.MjData(model)
    d.qpos[3] = 1.0
    d.qpos[_qpos_addresses(model)] = q
    mujoco.mj_forward(model, d)
    M = np.zeros((model.nv, model.nv))
    mujoco.mj_fullM(model, d, M)
    return d, M


def _qpos_addresses(model: mujoco.MjModel) -> list[int]:
    return [int(model.jnt_qposadr[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, n)])
            for n in ACTUATED_JOINTS]


def _dof(model: mujoco.MjModel, name: str) -> int:
    return int(model.jnt_dofadr[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, name)])


def _actuated_dofs(model: mujoco.MjModel) -> list[int]:
    return [_dof(model, n) for n in ACTUATED_JOINTS]


def _sole_jacobian(model: mujoco.MjModel, d: mujoco.MjData, sole: str
                   ) -> tuple[np.ndarray, np.ndarray]:
    """(translational, rotational) Jacobians (3, nv) of the ``sole`` site."""
    site = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, f"{sole}_sole")
    jp, jr = np.zeros((3, model.nv)), np.zeros((3, model.nv))
    mujoco.mj_jacSite(model, d, jp, jr, site)
    return jp, jr


def _constrained(Minv: np.ndarray, Jc: np.ndarray) -> np.ndarray:
    """The inverse inertia with the constraint Jc v = 0:
    Λ = M⁻¹ − M⁻¹Jcᵀ (Jc M⁻¹ Jcᵀ)⁻¹ Jc M⁻¹."""
    G = Minv @ Jc.T
    return Minv - G @ np.linalg.solve(Jc @ G, G.T)
