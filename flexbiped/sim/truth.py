"""Ground truth of the simulated robot, for logs and analysis only (never for the controller).

* true COG (world), and its deviation from the rigid (encoder) COG in the support-foot frame,
  ``dx_g_true = x_com_true − x_g`` measured relative to the true support sole so that contact
  creep of the bushes does not enter it (DESIGN.md findings);
* true passive hinge angles; the true centre of pressure from the bush contact forces (the
  force-sensor ZMP) and its margin to the support polygon; falls.
"""

from __future__ import annotations

import mujoco
import numpy as np

from flexbiped.control.kinematics import SupportKinematics
from flexbiped.model.names import ACTUATED_JOINTS, FLEX_JOINTS, FLOOR, PELVIS, SOLE_SITES


def _id(m, obj, name):
    return mujoco.mj_name2id(m, obj, name)


class GroundTruth:
    """Reads the simulation state into true quantities.

    Args:
        model: the simulated robot. rigid_model: a rigid copy for the encoder COG of the
            true joint angles. foot_length, foot_width, heel_length: sole geometry [m].
        fall_height: pelvis height below which the robot has fallen [m].
    """

    def __init__(self, model: mujoco.MjModel, rigid_model: mujoco.MjModel, foot_length: float,
                 foot_width: float, heel_length: float, fall_height: float):
        m = model
        self.model = m
        self.rigid = SupportKinematics(rigid_model)
        self._pelvis = _id(m, mujoco.mjtObj.mjOBJ_BODY, PELVIS)
        self._sole = {s.split("_")[0]: _id(m, mujoco.mjtObj.mjOBJ_SITE, s) for s in SOLE_SITES}
        self._qadr = np.array([m.jnt_qposadr[_id(m, mujoco.mjtObj.mjOBJ_JOINT, n)]
                               for n in ACTUATED_JOINTS])
        self._flex = np.array([m.jnt_qposadr[_id(m, mujoco.mjtObj.mjOBJ_JOINT, n)]
                               for n in FLEX_JOINTS])
        self._floor = _id(m, mujoco.mjtObj.mjOBJ_GEOM, FLOOR)
        foot_geoms = {s: set() for s in ("right", "left")}
        for g in range(m.ngeom):
            name = mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_GEOM, g) or ""
            for s in foot_geoms:
                if name.startswith(f"{s}_bush"):
                    foot_geoms[s].add(g)
        self._bush = foot_geoms
        self._all_bush = foot_geoms["right"] | foot_geoms["left"]
        self.heel, self.toe = -heel_length, foot_length - heel_length
        self.half_width = foot_width / 2
        self.fall_height = fall_height
        self._f6 = np.zeros(6)

    def com(self, d: mujoco.MjData) -> np.ndarray:
        """True COG, world frame [m] (needs mj_comPos, done by mj_forward/mj_step)."""
        return d.subtree_com[self._pelvis].copy()

    def flex_angles(self, d: mujoco.MjData) -> np.ndarray:
        """True passive hinge angles [right, left] [rad] (model sign: foot relative to leg)."""
        return d.qpos[self._flex].copy()

    def cog_deviation(self, d: mujoco.MjData, support: str) -> tuple[float, float]:
        """(dx_g_true, x_g_rigid) [m] along the support foot's x.

        dx_g_true: true COG minus the rigid-model COG of the true joint angles, both relative
        to the true support sole in its own frame. x_g_rigid: the rigid COG in that frame.
        """
        s = self._sole[support]
        R = d.site_xmat[s].reshape(3, 3)
        true_rel = R.T @ (d.subtree_com[self._pelvis] - d.site_xpos[s])
        self.rigid.update(d.qpos[self._qadr], support)
        return float(true_rel[0] - self.rigid.p_g[0]), float(self.rigid.p_g[0])

    def contacts(self, d: mujoco.MjData) -> tuple[np.ndarray, float, bool]:
        """(COP (2,) world x, y [m] — NaN without contact —, total normal force [N],
        whether a non-foot geom touches the floor)."""
        m = self.model
        fz_sum, cx, cy = 0.0, 0.0, 0.0
        other = False
        for i in range(d.ncon):
            c = d.contact[i]
            g1, g2 = int(c.geom[0]), int(c.geom[1])
            g = g2 if g1 == self._floor else g1
            if g not in self._all_bush:
                if self._floor in (g1, g2):
                    other = True
                continue
            mujoco.mj_contactForce(m, d, i, self._f6)
            fn = self._f6[0]  # normal force in the contact frame (floor normal: +z)
            fz_sum += fn
            cx += fn * c.pos[0]
            cy += fn * c.pos[1]
        if fz_sum <= 1e-9:
            return np.array([np.nan, np.nan]), 0.0, other
        return np.array([cx / fz_sum, cy / fz_sum]), fz_sum, other

    def foot_contact(self, d: mujoco.MjData) -> dict[str, bool]:
        """Which feet touch the floor."""
        out = {"right": False, "left": False}
        for i in range(d.ncon):
            g = set(d.contact[i].geom.tolist())
            for s in out:
                if g & self._bush[s]:
                    out[s] = True
        return out

    def cop_margin(self, d: mujoco.MjData, cop: np.ndarray, feet: dict[str, bool]) -> float:
        """Distance from the COP to the edge of the support polygon [m] (negative outside).

        The polygon is the convex hull of the soles of the feet in contact (rectangles).
        """
        pts = []
        for s, on in feet.items():
            if not on:
                continue
            sid = self._sole[s]
            R = d.site_xmat[sid].reshape(3, 3)
            p = d.site_xpos[sid]
            for x in (self.heel, self.toe):
                for y in (-self.half_width, self.half_width):
                    pts.append((p + R @ np.array([x, y, 0.0]))[:2])
        if not pts or not np.all(np.isfinite(cop)):
            return float("nan")
        return _hull_margin(np.array(pts), cop)

    def pelvis_height(self, d: mujoco.MjData) -> float:
        return float(d.xpos[self._pelvis][2])


def _hull_margin(pts: np.ndarray, p: np.ndarray) -> float:
    """Signed distance from p to the boundary of the convex hull of pts (2-D; + inside)."""
    from scipy.spatial import ConvexHull

    hull = ConvexHull(pts)
    # hull.equations: n·x + b <= 0 inside, with |n| = 1.
    return float(-np.max(hull.equations[:, :2] @ p + hull.equations[:, 2]))
