"""Ground truth of the simulated robot, for logs and analysis only (never for the controller).

* the true COG (world);
* the true support sole pose, so that the true COG deviation can be measured in the support
  sole's own frame: ``dx_g_true = x_com_true − x_g`` relative to the true support sole, where
  x_g is the COG of the rigid model at the encoder angles (DESIGN.md) — contact creep of the
  bushes then does not enter it;
* the true passive hinge angles; the bush contact forces (→ the true centre of pressure, the
  force-sensor ZMP); contacts of anything else with the ground (a fall).

The ground is every geom of the world body: the floor plane and the terrain's geoms
(``model.terrain``); the beams' floor distance uses the terrain's height profile.
"""

from __future__ import annotations

import mujoco
import numpy as np

from flexbiped.model.names import (
    ACTUATED_JOINTS,
    FLEX_JOINTS,
    FLOOR,
    LASER_SITES,
    PELVIS,
    SOLE_SITES,
)
from flexbiped.model.terrain import TerrainProfile
from flexbiped.sim.contact_sums import GROUND, pyramidal_foot_sums


def _id(m, obj, name):
    return mujoco.mj_name2id(m, obj, name)


class GroundTruth:
    """Reads the simulation state into true quantities.

    Args:
        model: the simulated robot.
        terrain: its ground's height profile (``None``: the level floor z = 0).
    """

    def __init__(self, model: mujoco.MjModel, terrain: TerrainProfile | None = None):
        m = model
        self.model = m
        self._pelvis = _id(m, mujoco.mjtObj.mjOBJ_BODY, PELVIS)
        self.sole = {s.split("_")[0]: _id(m, mujoco.mjtObj.mjOBJ_SITE, s) for s in SOLE_SITES}
        self._flex = np.array([m.jnt_qposadr[_id(m, mujoco.mjtObj.mjOBJ_JOINT, n)]
                               for n in FLEX_JOINTS])
        self._floor = _id(m, mujoco.mjtObj.mjOBJ_GEOM, FLOOR)
        self.terrain = terrain
        jids = [_id(m, mujoco.mjtObj.mjOBJ_JOINT, n) for n in ACTUATED_JOINTS]
        self._act_q = np.array([m.jnt_qposadr[j] for j in jids])
        self._lo = m.jnt_range[jids, 0] + 1e-3
        self._hi = m.jnt_range[jids, 1] - 1e-3
        # geom id -> 0 (right bush), 1 (left bush), -1 (anything else)
        self._foot_of = np.full(m.ngeom, -1, dtype=int)
        for g in range(m.ngeom):
            name = mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_GEOM, g) or ""
            for i, s in enumerate(("right", "left")):
                if name.startswith(f"{s}_bush"):
                    self._foot_of[g] = i
            if m.geom_bodyid[g] == 0:  # the world's: floor and terrain
                self._foot_of[g] = GROUND
        self._f6 = np.zeros(6)
        self._laser_site = [_id(m, mujoco.mjtObj.mjOBJ_SITE, n) for n in LASER_SITES]
        self._laser_adr = [int(m.sensor_adr[_id(m, mujoco.mjtObj.mjOBJ_SENSOR, n)])
                           for n in LASER_SITES]
        self.foot_force = np.zeros((2, 3))  # per foot: Σ f_n, Σ f_n x, Σ f_n y
        self._pyramidal = m.opt.cone == mujoco.mjtCone.mjCONE_PYRAMIDAL
        self.other_contact = False

    def com(self, d: mujoco.MjData) -> np.ndarray:
        """True COG, world frame [m] (valid after the position stage)."""
        return d.subtree_com[self._pelvis]

    def flex_angles(self, d: mujoco.MjData) -> np.ndarray:
        """True passive hinge angles [right, left] [rad] (model sign: + is a backward lean)."""
        return self.flex_angles_many(d.qpos)

    def flex_angles_many(self, qpos: np.ndarray) -> np.ndarray:
        """:meth:`flex_angles` over logged ``qpos`` (..., nq): (..., 2)."""
        return qpos[..., self._flex]

    def cog_deviation(self, d: mujoco.MjData, support: str, x_g_rigid: float) -> float:
        """dx_g_true [m]: the true COG relative to the true support sole, along the sole's x,
        minus ``x_g_rigid`` (the rigid-model COG in the support frame, from the encoders)."""
        return float(self.cog_deviations(d.subtree_com[self._pelvis], d.site_xpos,
                                         d.site_xmat, np.array(support == "left"), x_g_rigid))

    def cog_deviations(self, com: np.ndarray, site_xpos: np.ndarray, site_xmat: np.ndarray,
                       support_left: np.ndarray, x_g_rigid: np.ndarray) -> np.ndarray:
        """:meth:`cog_deviation` over logged states: ``com`` (..., 3), ``site_xpos``
        (..., nsite, 3), ``site_xmat`` (..., nsite, 9), ``support_left`` (...) bool,
        ``x_g_rigid`` (...) [m]."""
        out = np.empty(np.shape(support_left))
        for side, mask in (("left", support_left), ("right", ~support_left)):
            s = self.sole[side]
            r = com - site_xpos[..., s, :]
            x_axis = site_xmat[..., s, 0::3]  # the sole's x axis in the world: R[:, 0]
            dev = np.sum(x_axis * r, axis=-1) - x_g_rigid
            out = np.where(mask, dev, out)
        return out

    def update_contacts(self, d: mujoco.MjData) -> None:
        """Sum the bush normal forces per foot; flag contacts of other geoms with the floor.

        With MuJoCo's pyramidal friction cones a contact's normal force is the sum of its
        2 (condim − 1) pyramid-edge forces in ``efc_force`` — what ``mj_contactForce``
        computes (tests/test_truth.py compares the two); elliptic cones ask MuJoCo."""
        n = d.ncon
        if n == 0:
            self.foot_force[:] = 0.0
            self.other_contact = False
            return
        con = d.contact
        if self._pyramidal:
            self.other_contact = pyramidal_foot_sums(
                con.geom, con.pos, con.efc_address, con.dim, d.efc_force, self._foot_of,
                self.foot_force)
            return
        ff = self.foot_force
        ff[:] = 0.0
        self.other_contact = False
        for i, ((g1, g2), (px, py, _)) in enumerate(zip(con.geom.tolist(), con.pos.tolist(),
                                                        strict=True)):
            f1, f2 = self._foot_of[g1], self._foot_of[g2]
            foot = f2 if f1 == GROUND else f1
            if foot < 0:
                self.other_contact = self.other_contact or GROUND in (f1, f2)
                continue
            mujoco.mj_contactForce(self.model, d, i, self._f6)
            fn = float(self._f6[0])
            ff[foot] += (fn, fn * px, fn * py)

    def cop(self) -> tuple[float, float]:
        """True centre of pressure of all bush forces (x, y) [m]; NaN without contact."""
        fz = self.foot_force[:, 0].sum()
        if fz <= 1e-9:
            return float("nan"), float("nan")
        return (float(self.foot_force[:, 1].sum() / fz), float(self.foot_force[:, 2].sum() / fz))

    def beams_on_floor(self, d: mujoco.MjData, tol: float = 1e-3) -> bool:
        """True when both rangefinders read the distance to the ground along their beam
        (within ``tol`` [m]; the floor z = 0 or the terrain's profile): a shorter reading
        means the beam met the robot. Uses the
        rangefinder values and site poses of the same position stage."""
        return bool(self.beams_on_floor_many(d.sensordata, d.site_xpos, d.site_xmat, tol))

    def beams_on_floor_many(self, sensordata: np.ndarray, site_xpos: np.ndarray,
                            site_xmat: np.ndarray, tol: float = 1e-3) -> np.ndarray:
        """:meth:`beams_on_floor` over logged states: ``sensordata`` (..., nsensordata),
        ``site_xpos`` (..., nsite, 3), ``site_xmat`` (..., nsite, 9)."""
        ok = np.ones(np.shape(sensordata)[:-1], dtype=bool)
        for s, a in zip(self._laser_site, self._laser_adr, strict=True):
            dz = site_xmat[..., s, 8]  # the beam direction's world z
            reading = sensordata[..., a]
            down = dz < 0.0
            if self.terrain is None:
                floor = site_xpos[..., s, 2] / np.where(down, -dz, 1.0)  # beam to z = 0
            else:
                floor = self.terrain.ray_length(site_xpos[..., s, :], site_xmat[..., s, 2::3])
            ok &= down & (reading >= 0.0) & (reading >= floor - tol)
        return ok

    def at_joint_limit(self, d: mujoco.MjData) -> bool:
        """Any actuated joint within 1 mrad of its range limit."""
        return bool(self.at_joint_limit_many(d.qpos))

    def at_joint_limit_many(self, qpos: np.ndarray) -> np.ndarray:
        """:meth:`at_joint_limit` over logged ``qpos`` (..., nq)."""
        q = qpos[..., self._act_q]
        return np.any((q < self._lo) | (q > self._hi), axis=-1)

    def pelvis_height(self, d: mujoco.MjData) -> float:
        """The pelvis origin's height [m] (valid after the position stage)."""
        return float(self.pelvis_position(d)[2])

    def sole_pose(self, d: mujoco.MjData, side: str) -> tuple[float, float, float]:
        """(x, y, yaw) of a sole point, world frame [m, m, rad]."""
        return tuple(float(v) for v in self.sole_poses(d.site_xpos, d.site_xmat, side))

    def sole_poses(self, site_xpos: np.ndarray, site_xmat: np.ndarray, side: str
                   ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """:meth:`sole_pose` over logged ``site_xpos`` (..., nsite, 3), ``site_xmat``
        (..., nsite, 9): arrays x, y, yaw."""
        s = self.sole[side]
        R, p = site_xmat[..., s, :], site_xpos[..., s, :]
        return p[..., 0], p[..., 1], np.arctan2(R[..., 3], R[..., 0])

    def pelvis_position(self, d: mujoco.MjData) -> np.ndarray:
        """The pelvis origin, world frame [m] (a view; valid after the position stage)."""
        return d.xpos[self._pelvis]
