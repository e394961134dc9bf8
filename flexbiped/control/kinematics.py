"""Support-foot kinematics of the rigid belief model, eqs. (6)–(15), on MuJoCo.

The controller owns a copy of the robot model (built from the same parameters as the
simulated robot, never the simulation's MjData). The pelvis free joint is held at the
identity and the passive ankle hinges at zero, so MuJoCo's forward kinematics give the rigid
robot the paper assumes (Sec. II: "all links are assumed to be rigid"). Everything is then
expressed in the support-foot frame: origin at the support sole point (on the floor below the
ankle axes), axes along the foot. For a point p moving with the chain,

    ṗ_S = R_sᵀ (J_p − J_s + [p − p_s]× J_ω,s) q̇,

where p_s, R_s, J_s, J_ω,s are the support sole point, orientation and its linear/angular
Jacobians in the root frame. This is eq. (8)/(9) with the chain re-rooted at the support
foot; it equals the paper's column formulas (10)–(13) (j_i = −e_i × (p − r_i) with the chain
running from the support foot), and the tests check it against finite differences.
Columns are in the controller's joint order (support leg first, ``joint_order``).
"""

from __future__ import annotations

import mujoco
import numpy as np

from flexbiped.control.joint_order import SUPPORT_FIRST
from flexbiped.model.names import ACTUATED_JOINTS, LASER_SITES, PELVIS, SOLE_SITES, other


class SupportKinematics:
    """COG, swing sole and laser geometry of the rigid model in the support-foot frame.

    Call :meth:`update` with the encoder angles and the support leg; then read the attributes
    (all in the support-foot frame, metres, controller joint order):

    Attributes:
        p_g: (3,) COG (eq. 7). J_g: (3, 12) COG Jacobian (eqs. 11–13).
        p_f: (3,) swing sole point (eq. 6). J_f: (3, 12) its Jacobian (eq. 10).
        J: (6, 12) the stacked [J_f; J_g] of eq. (18).
        R_swing_shank: (3, 3) orientation of the swing shank (for eq. 20's foot angles).
        laser_pos: (2, 3) beam sources [left, right]; laser_dir: (2, 3) unit beam directions.
    """

    def __init__(self, model: mujoco.MjModel):
        self.model = model
        self.data = mujoco.MjData(model)
        m = model
        jid = [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, n) for n in ACTUATED_JOINTS]
        self._qadr = np.array([m.jnt_qposadr[j] for j in jid])
        self._dadr = np.array([m.jnt_dofadr[j] for j in jid])
        self._sole = {s.split("_")[0]: mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, s)
                      for s in SOLE_SITES}
        self._laser = np.array([mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, s)
                                for s in LASER_SITES])
        self._pelvis = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, PELVIS)
        self._shank = {s: mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, f"{s}_shank")
                       for s in ("right", "left")}
        # Each leg's six actuated joints are contiguous in qpos (the model builds them so).
        assert np.all(np.diff(self._qadr[:6]) == 1) and np.all(np.diff(self._qadr[6:]) == 1)
        self._qr = slice(int(self._qadr[0]), int(self._qadr[0]) + 6)
        self._ql = slice(int(self._qadr[6]), int(self._qadr[6]) + 6)
        self._qpos0 = np.zeros(m.nq)
        self._qpos0[3] = 1.0
        self._jbuf = np.zeros((12, m.nv))
        self._r = np.zeros((2, 3))
        self._skew = np.zeros((6, 3))
        self._Rt2 = np.zeros((6, 6))
        self.J = np.zeros((6, 12))
        self.p6 = np.zeros(6)
        self.support = ""
        self._qpos0[self._qadr] = 0.0
        self.data.qpos[:] = self._qpos0
        mujoco.mj_kinematics(model, self.data)  # the laser sites ride on the (fixed) pelvis
        self._laser_p = self.data.site_xpos[self._laser].copy()
        self._laser_z = self.data.site_xmat[self._laser][:, 2::3].copy()
        self.p_g = np.zeros(3)
        self.p_f = np.zeros(3)
        self.J_g = np.zeros((3, 12))
        self.J_f = np.zeros((3, 12))
        self.R_swing_shank = np.eye(3)
        self.laser_pos = np.zeros((2, 3))
        self.laser_dir = np.zeros((2, 3))

    def update(self, q: np.ndarray, support: str) -> None:
        """Recompute everything for encoder angles ``q`` (12,) in actuator order."""
        m, d = self.model, self.data
        # Base stays at the identity, passive hinges at zero; one slice per leg.
        d.qpos[self._qr] = q[0:6]
        d.qpos[self._ql] = q[6:12]
        mujoco.mj_kinematics(m, d)
        mujoco.mj_comPos(m, d)
        if support != self.support:
            self.support = support
            self._cols = self._dadr[SUPPORT_FIRST[support]]
            self._s = self._sole[support]
            self._f = self._sole[other(support)]
            self._swing_shank = self._shank[other(support)]
        s, f, jb = self._s, self._f, self._jbuf
        # Rows: 0-2 swing sole, 3-5 COG, 6-8 support sole (linear), 9-11 support (angular).
        mujoco.mj_jacSite(m, d, jb[0:3], None, f)
        mujoco.mj_jacSubtreeCom(m, d, jb[3:6], self._pelvis)
        mujoco.mj_jacSite(m, d, jb[6:9], jb[9:12], s)
        Jc = jb[:, self._cols]
        p_s = d.site_xpos[s]
        Rt = d.site_xmat[s].reshape(3, 3).T
        r = self._r
        r[0] = d.site_xpos[f] - p_s
        r[1] = d.subtree_com[self._pelvis] - p_s
        # ṗ = R_sᵀ (J_p − J_s + [r]× J_ω,s) q̇ for both points at once.
        sk = self._skew
        sk[0, 1], sk[0, 2], sk[1, 2] = -r[0, 2], r[0, 1], -r[0, 0]
        sk[1, 0], sk[2, 0], sk[2, 1] = r[0, 2], -r[0, 1], r[0, 0]
        sk[3, 1], sk[3, 2], sk[4, 2] = -r[1, 2], r[1, 1], -r[1, 0]
        sk[4, 0], sk[5, 0], sk[5, 1] = r[1, 2], -r[1, 1], r[1, 0]
        self._Rt2[0:3, 0:3] = Rt
        self._Rt2[3:6, 3:6] = Rt
        J6 = sk @ Jc[9:12]
        J6 += Jc[0:6]
        J6[0:3] -= Jc[6:9]
        J6[3:6] -= Jc[6:9]
        self.J = self._Rt2 @ J6
        self.J_f = self.J[0:3]
        self.J_g = self.J[3:6]
        pr = r @ Rt.T
        self.p6 = pr.ravel()  # [p_f; p_g], matching the rows of J
        self.p_f = self.p6[0:3]
        self.p_g = self.p6[3:6]
        self.R_swing_shank = Rt @ d.xmat[self._swing_shank].reshape(3, 3)
        # Beam sources and directions (the sites' +z) of both lasers: with the pelvis at the
        # identity they are constant in the root frame (precomputed), only re-expressed.
        self.laser_pos = (self._laser_p - p_s) @ Rt.T
        self.laser_dir = self._laser_z @ Rt.T
