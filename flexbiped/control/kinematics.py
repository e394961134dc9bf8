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

import math

import mujoco
import numpy as np
from numba import njit

from flexbiped.control.fast_call import single_entry_point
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
        # Persistent views into MjData (its buffers never move) and the buffers: per support
        # side, everything the update reads, so the 1 kHz path does no lookups or allocation.
        self._com = d.subtree_com[pelvis]
        self._qpos_r, self._qpos_l = d.qpos[self._qr], d.qpos[self._ql]
        self._side = {}
        for s, f in (("right", "left"), ("left", "right")):
            shank = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, f"{f}_shank")
            self._side[s] = (
                sole[f], int(m.site_bodyid[sole[s]]), d.site_xpos[sole[s]],
                d.site_xmat[sole[s]].reshape(3, 3), d.site_xpos[sole[f]],
                d.xmat[shank].reshape(3, 3).T, jac[0:3], jac[3:6], jac_s[0:3], jac_s[3:6],
                legs[s].start, legs[f].start)
        # World-frame vectors, rotated into the support frame by one product per update:
        # rows 0-1 swing sole and COG, 2-3 beam sources (relative to the support sole after
        # the subtraction), 4-5 beam directions, 6-8 the swing shank's axes (Mᵀ).
        # with the pelvis at the identity the laser sites are fixed in the root frame
        self._beams = d.site_xpos[laser].copy()
        # each sole's orientation in the root (pelvis) frame, views (the yaw readouts)
        self._sole_R = {side: d.site_xmat[sole[side]].reshape(3, 3) for side in sole}
        self._world = np.zeros((9, 3))
        self._world[4:6] = d.site_xmat[laser][:, 2::3]
        #: (9, 3) the rows of ``_world`` in the support frame; the attributes are views of it.
        self.vectors = np.zeros((9, 3))
        v = self.vectors
        self.p6 = v[0:2].reshape(6)  # [p_f; p_g], matching the rows of J
        self.p_f, self.p_g = self.p6[0:3], self.p6[3:6]
        self.laser_pos, self.laser_dir = v[2:4], v[4:6]
        self.R_swing_shank = v[6:9].T
        self.J = np.zeros((6, 12))
        self.J_f, self.J_g = self.J[0:3], self.J[3:6]
        self._rotate = _rotate_into_support_frame
        self.update(np.zeros(12), "right")  # loads the compiled part now, not at 1 kHz
        # its arguments are this object's buffers and MjData views: the entry point
        self._rotate = single_entry_point(_rotate_into_support_frame)
        self.support = ""

    def yaws(self) -> tuple[float, float]:
        """(ψ_rel, ψ_f) [rad] after :meth:`update`: the pelvis's yaw in the support frame,
        yaw(R_sᵀ) (the pelvis is the identity in the model), and the swing sole's,
        yaw(R_sᵀ R_f) — the odometry's encoder readouts (``estimation.odometry``). Yaw =
        atan2 of the rotated x axis's (y, x) components."""
        R_s = self._sole_R[self.support]
        R_f = self._sole_R["left" if self.support == "right" else "right"]
        pelvis = math.atan2(R_s[0, 1], R_s[0, 0])
        # (R_sᵀ R_f) e_x: the swing sole's x axis in the support frame
        fx = R_s[0, 0] * R_f[0, 0] + R_s[1, 0] * R_f[1, 0] + R_s[2, 0] * R_f[2, 0]
        fy = R_s[0, 1] * R_f[0, 0] + R_s[1, 1] * R_f[1, 0] + R_s[2, 1] * R_f[2, 0]
        return pelvis, math.atan2(fy, fx)

    def update(self, q: np.ndarray, support: str, qpos_loaded: bool = False) -> None:
        """Recompute everything for encoder angles ``q`` (12,) in actuator order
        (``qpos_loaded``: the caller has already written them into the views
        ``_qpos_r``, ``_qpos_l``, as ``compiled_step.encoder_step`` does)."""
        m, d = self.model, self.data
        if not qpos_loaded:
            self._qpos_r[:] = q[0:6]
            self._qpos_l[:] = q[6:12]
        mujoco.mj_kinematics(m, d)
        mujoco.mj_comPos(m, d)
        self.support = support
        (f, s_body, p_s, R_s, p_f, MT, jac_f, jac_g, jac_sf, jac_sg, sup,
         swg) = self._side[support]
        com = self._com
        mujoco.mj_jacSite(m, d, jac_f, None, f)
        mujoco.mj_jacSubtreeCom(m, d, jac_g, self._pelvis)
        # J_s + [ω_s]×(p − p_s) is the Jacobian of p as if p were fixed to the support foot.
        mujoco.mj_jac(m, d, jac_sf, None, p_f, s_body)
        mujoco.mj_jac(m, d, jac_sg, None, com, s_body)
        self._rotate(self._jac, self._jac_s, sup, swg, R_s, p_s, p_f, com, MT, self._beams,
                     self._world, self.J, self.vectors)


@njit(cache=True)
def _rotate_into_support_frame(jac, jac_s, sup, swg, R_s, p_s, p_f, com, MT, beams, world,
                               J, vectors):  # pragma: no cover - compiled
    """J = blockdiag(R_sᵀ, R_sᵀ) (jac − jac_s)[:, legs] and the rows of ``world`` (the
    points relative to p_s, the beam directions, the shank axes) rotated into the support
    frame — eight small array operations as one compiled loop.

    Args:
        jac, jac_s (6, nv): [swing sole; COG] Jacobians and the same points fixed to the
            support foot (world frame). sup, swg: first dof of the support / swing leg.
        R_s (3, 3): support sole orientation; p_s, p_f, com (3,): support sole, swing sole,
            COG (world). MT (3, 3): the swing shank's orientation, transposed.
        beams (2, 3): the beam sources (fixed in the root frame).
        world (9, 3): rows 4-5 hold the fixed beam directions; the others are written.
        J (6, 12), vectors (9, 3): written.
    """
    for r in range(3):  # points relative to the support sole, then the shank axes
        world[0, r] = p_f[r] - p_s[r]
        world[1, r] = com[r] - p_s[r]
        world[2, r] = beams[0, r] - p_s[r]
        world[3, r] = beams[1, r] - p_s[r]
        for c in range(3):
            world[6 + c, r] = MT[c, r]
    for i in range(9):  # v_S = R_sᵀ v, i.e. the row v R_s
        for c in range(3):
            vectors[i, c] = world[i, 0] * R_s[0, c] + world[i, 1] * R_s[1, c] \
                + world[i, 2] * R_s[2, c]
    for k in range(12):
        col = sup + k if k < 6 else swg + k - 6
        for blk in range(2):
            for c in range(3):
                s = 0.0
                for r in range(3):
                    s += R_s[r, c] * (jac[3 * blk + r, col] - jac_s[3 * blk + r, col])
                J[3 * blk + c, k] = s
