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

from flexbiped.model.names import ACTUATED_JOINTS, LASER_SITES, PELVIS, SOLE_SITES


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
        vectors: (9, 3) the buffer behind p_f, p_g, laser_pos, laser_dir and R_swing_shankᵀ
            (rows 0–1, 2–3, 4–5, 6–8), for readers that want them all as floats at once.

    The attributes are views of buffers that :meth:`update` overwrites in place: copy what
    must outlive the next update.
    """

    def __init__(self, model: mujoco.MjModel):
        self.model = model
        self.data = d = mujoco.MjData(model)
        m = model
        jid = [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, n) for n in ACTUATED_JOINTS]
        self._qadr = np.array([m.jnt_qposadr[j] for j in jid])
        dadr = [int(m.jnt_dofadr[j]) for j in jid]
        assert dadr[0:6] == list(range(dadr[0], dadr[0] + 6)) and \
            dadr[6:12] == list(range(dadr[6], dadr[6] + 6))  # each leg's dofs contiguous
        legs = {"right": slice(dadr[0], dadr[0] + 6), "left": slice(dadr[6], dadr[6] + 6)}
        sole = {s.split("_")[0]: mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, s)
                for s in SOLE_SITES}
        laser = [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, s) for s in LASER_SITES]
        self._pelvis = pelvis = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, PELVIS)
        # Each leg's six actuated joints are contiguous in qpos (the model builds them so).
        assert np.all(np.diff(self._qadr[:6]) == 1) and np.all(np.diff(self._qadr[6:]) == 1)
        self._qr = slice(int(self._qadr[0]), int(self._qadr[0]) + 6)
        self._ql = slice(int(self._qadr[6]), int(self._qadr[6]) + 6)
        d.qpos[:] = 0.0
        d.qpos[3] = 1.0  # base at the identity, passive hinges at zero
        mujoco.mj_kinematics(m, d)
        nv = m.nv
        self._jac = jac = np.zeros((6, nv))  # rows: swing sole, COG (world frame)
        self._jac_s = jac_s = np.zeros((6, nv))  # the two points fixed to the support foot
        self._jac12 = j12 = np.zeros((6, 12))  # their difference, support-first columns
        self._j12_3 = j12.reshape(2, 3, 12)
        # Persistent views into MjData (its buffers never move) and the buffers: per support
        # side, everything the update reads, so the 1 kHz path does no lookups or allocation.
        self._com = d.subtree_com[pelvis]
        self._qpos_r, self._qpos_l = d.qpos[self._qr], d.qpos[self._ql]
        self._side = {}
        for s, f in (("right", "left"), ("left", "right")):
            shank = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, f"{f}_shank")
            R_s = d.site_xmat[sole[s]].reshape(3, 3)
            sub = tuple((jac[:, cols], jac_s[:, cols], j12[:, k:k + 6])
                        for cols, k in ((legs[s], 0), (legs[f], 6)))
            self._side[s] = (
                sole[f], int(m.site_bodyid[sole[s]]), d.site_xpos[sole[s]], R_s, R_s.T,
                d.site_xpos[sole[f]], d.xmat[shank].reshape(3, 3).T,
                jac[0:3], jac[3:6], jac_s[0:3], jac_s[3:6], sub)
        # World-frame vectors, rotated into the support frame by one product per update:
        # rows 0-1 swing sole and COG, 2-3 beam sources (relative to the support sole after
        # the subtraction), 4-5 beam directions, 6-8 the swing shank's axes (Mᵀ).
        self._points = np.zeros((4, 3))
        # with the pelvis at the identity the laser sites are fixed in the root frame
        self._points[2:4] = d.site_xpos[laser]
        self._world = np.zeros((9, 3))
        self._world[4:6] = d.site_xmat[laser][:, 2::3]
        self._world4, self._world_shank = self._world[0:4], self._world[6:9]
        #: (9, 3) the rows of ``_world`` in the support frame; the attributes are views of it.
        self.vectors = np.zeros((9, 3))
        v = self.vectors
        self.p6 = v[0:2].reshape(6)  # [p_f; p_g], matching the rows of J
        self.p_f, self.p_g = self.p6[0:3], self.p6[3:6]
        self.laser_pos, self.laser_dir = v[2:4], v[4:6]
        self.R_swing_shank = v[6:9].T
        self.J = np.zeros((6, 12))
        self._J3 = self.J.reshape(2, 3, 12)  # [J_f; J_g] as two 3×12 blocks (a view)
        self.J_f, self.J_g = self.J[0:3], self.J[3:6]
        self.support = ""

    def update(self, q: np.ndarray, support: str) -> None:
        """Recompute everything for encoder angles ``q`` (12,) in actuator order."""
        m, d = self.model, self.data
        self._qpos_r[:] = q[0:6]
        self._qpos_l[:] = q[6:12]
        mujoco.mj_kinematics(m, d)
        mujoco.mj_comPos(m, d)
        self.support = support
        (f, s_body, p_s, R_s, R_sT, p_f, MT, jac_f, jac_g, jac_sf, jac_sg,
         sub) = self._side[support]
        com = self._com
        mujoco.mj_jacSite(m, d, jac_f, None, f)
        mujoco.mj_jacSubtreeCom(m, d, jac_g, self._pelvis)
        # J_s + [ω_s]×(p − p_s) is the Jacobian of p as if p were fixed to the support foot.
        mujoco.mj_jac(m, d, jac_sf, None, p_f, s_body)
        mujoco.mj_jac(m, d, jac_sg, None, com, s_body)
        for a, b, out in sub:  # the 12 actuated columns, support leg first
            np.subtract(a, b, out=out)
        np.matmul(R_sT, self._j12_3, out=self._J3)
        pts = self._points
        pts[0] = p_f
        pts[1] = com
        np.subtract(pts, p_s, out=self._world4)
        self._world_shank[:] = MT
        np.matmul(self._world, R_s, out=self.vectors)
