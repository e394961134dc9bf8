"""Nominal inertias J_n of the joint disturbance observers: what each motor really sees.

With the support foot on the floor and the passive ankle hinges free (they are springs, not
locks), joint i's motor accelerates everything that is not held by the other (locked) joints.
The diagonal of the full mass matrix would count the body above the support ankle for the
ankle motor, although only the tiny bracket between the passive hinge and the actuated ankle
and the motor's own rotor are rigidly attached to it — a DOB with that nominal inertia
saturates (DESIGN.md findings). Here, for each actuated joint i the free coordinates are
S = {base (6), passive hinges (2), q_i}; with the support sole's 6-D constraint J_c v = 0 the
constrained inverse inertia is

    Λ = M_SS⁻¹ − M_SS⁻¹ J_cSᵀ (J_cS M_SS⁻¹ J_cSᵀ)⁻¹ J_cS M_SS⁻¹,   J_n,i = 1 / Λ_ii,

i.e. a Schur complement of the mass matrix over the passive degrees of freedom.
"""

from __future__ import annotations

import mujoco
import numpy as np

from flexbiped.model.names import ACTUATED_JOINTS, FLEX_JOINTS


def effective_joint_inertia(model: mujoco.MjModel, q: np.ndarray, support: str) -> np.ndarray:
    """(12,) nominal inertias [kg m²] in actuator order for encoder angles ``q`` (actuator
    order) with the ``support`` sole fixed to the floor."""
    d = mujoco.MjData(model)
    d.qpos[3] = 1.0
    adr = [model.jnt_qposadr[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, n)]
           for n in ACTUATED_JOINTS]
    d.qpos[adr] = q
    mujoco.mj_forward(model, d)
    M = np.zeros((model.nv, model.nv))
    mujoco.mj_fullM(model, d, M)
    site = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, f"{support}_sole")
    jp, jr = np.zeros((3, model.nv)), np.zeros((3, model.nv))
    mujoco.mj_jacSite(model, d, jp, jr, site)
    Jc = np.vstack((jp, jr))
    dof = lambda n: int(model.jnt_dofadr[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, n)])  # noqa: E731
    base = list(range(6)) + [dof(n) for n in FLEX_JOINTS]
    out = np.empty(12)
    for i, name in enumerate(ACTUATED_JOINTS):
        S = base + [dof(name)]
        Mi = np.linalg.inv(M[np.ix_(S, S)])
        A = Jc[:, S]
        G = Mi @ A.T
        Lam = Mi - G @ np.linalg.solve(A @ G, G.T)
        out[i] = 1.0 / Lam[-1, -1]
    return out
