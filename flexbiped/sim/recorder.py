"""Per-period log of a closed-loop run: controller telemetry beside the ground truth.

Columns (one row per control period, world frame unless said):
``t`` [s]; ``support``; ``phase``; ``x_cmd``, ``y_cmd`` commanded COG; ``x_g``, ``y_g`` the
encoder COG (controller, support frame + its origin); ``dx_g_est`` eq. (4) estimate;
``dx_g_true`` true COG minus x_g, in the true support-sole frame; ``x_com_true``,
``y_com_true``, ``z_com_true``; ``dq_ankle_est`` [rad]; ``flex_true`` the true passive angle of
the support hinge as a forward lean [rad]; ``x_cop_true``, ``y_cop_true`` centre of pressure of
the bush forces; ``cop_margin`` its signed distance inside the support polygon (the bushes'
hull, see ``analysis.support_polygon``); ``pelvis_z``;
``laser_valid`` 1/0; ``push_force`` [N]; ``tau_max`` largest |torque| [N m]; swing-sole
command and position (``x_swing_cmd``, ``z_swing_cmd``, ``x_swing``, ``z_swing``); the soles'
true poses and contact flags (``{right,left}_{x,y,yaw}``, ``{right,left}_contact``);
``ax_cmd`` the x COG acceleration command p̈_g^cmd of eq. (22) — the pattern's, after the
pendulum-inverse feed-forward (``x_cmd`` is its position) — and ``ax_ref`` the acceleration
p̈_g^ref that eq. (18) is handed: ``ax_cmd`` + the PD feedback + the reaction-force term of
eq. (22) + the workspace observer's estimate [m/s²].

Per period the recorder copies the controller's telemetry (one row of floats) and the raw
simulation state it needs (``qpos``, the site poses, the true COG, the rangefinder readings)
into preallocated arrays, and sums the contact forces per foot (compiled; the fall check
needs them every period). Everything derived — the
true support-frame deviation, sole poses, centre of pressure and its margin, beam and
joint-limit checks — is computed once, vectorised, by :meth:`Recorder.columns` with the
:class:`~flexbiped.sim.truth.GroundTruth` functions that also answer for a single state.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from flexbiped.analysis.support_polygon import (
    CONTACT_FORCE,
    contact_points,
    cop_margin_points,
)
from flexbiped.model.biped import bush_offsets

if TYPE_CHECKING:
    from flexbiped.sim.setup import Rig

#: Controller telemetry, one float each per period (support-foot frame plus origin = world).
TELEMETRY = (
    "t", "x_cmd", "y_cmd", "x_g", "y_g", "p_g_x", "dx_g_est", "dq_ankle_est", "push_force",
    "x_swing_cmd", "z_swing_cmd", "x_swing", "z_swing", "gain_blend", "dy_g_comp",
    "laser_valid_f", "support_left", "double", "ax_cmd", "ax_ref",
)
COLUMNS = (
    "t", "x_cmd", "y_cmd", "x_g", "y_g", "dx_g_est", "dx_g_true", "x_com_true", "y_com_true",
    "z_com_true", "dq_ankle_est", "flex_true", "x_cop_true", "y_cop_true", "pelvis_z",
    "push_force", "tau_max", "x_swing_cmd", "z_swing_cmd", "x_swing", "z_swing",
    "right_x", "right_y", "right_yaw", "left_x", "left_y", "left_yaw",
    "right_fz", "left_fz", "gain_blend", "dy_g_comp", "ax_cmd", "ax_ref",
)


class Recorder:
    """Preallocated log for ``n`` periods of one rig; :meth:`record` fills row k."""

    def __init__(self, n: int, rig: Rig):
        m, robot = rig.model, rig.cfg.robot
        self.n = n
        self.k = 0
        self.truth = rig.truth
        self.dt = rig.cfg.sim.control_period
        self.tel = np.full((n, len(TELEMETRY)), np.nan)
        self.tau = np.full((n, 12), np.nan)
        self.qpos = np.full((n, m.nq), np.nan)
        self.site_xpos = np.full((n, m.nsite, 3), np.nan)
        self.site_xmat = np.full((n, m.nsite, 9), np.nan)
        self.com = np.full((n, 3), np.nan)
        self.pelvis = np.full((n, 3), np.nan)  # its origin, from the position stage like COM
        self.sensordata = np.full((n, m.nsensordata), np.nan)
        self.foot_force = np.full((n, 2, 3), np.nan)
        self.bushes = bush_offsets(robot)  # the feet's contact points, sole frame

    def record(self, rig: Rig, push: float) -> None:
        """Log the period just run (call after ``rig.loop.step()``); also updates the ground
        truth's contact sums (``rig.truth.other_contact`` then tells of a fall)."""
        c, d, truth, k = rig.controller, rig.data, rig.truth, self.k
        truth.update_contacts(d)
        task = c.ref.task.tolist()
        (pfx, _, pfz), (pgx, pgy, _) = c.p_f.tolist(), c.p_g.tolist()
        ox, oy, oz = c.origin.tolist()
        self.tel[k] = (
            d.time - self.dt, task[3], task[4], pgx + ox, pgy + oy, pgx, c.dx_g, c.dq_ankle,
            push, task[0], task[2], pfx + ox, pfz + oz, c.beta, c.dy_g, float(c.laser_ok),
            0.0 if c.support == "right" else 1.0, 1.0 if c.ref.phase == "double" else 0.0,
            task[15], c.a6.item(3),
        )
        self.tau[k] = c.tau
        self.qpos[k] = d.qpos
        self.site_xpos[k] = d.site_xpos
        self.site_xmat[k] = d.site_xmat
        self.com[k] = truth.com(d)
        self.pelvis[k] = truth.pelvis_position(d)
        self.sensordata[k] = d.sensordata
        self.foot_force[k] = truth.foot_force
        self.k = k + 1

    def joint_limit_periods(self) -> int:
        """Periods logged with an actuated joint within 1 mrad of its range limit."""
        return int(np.sum(self.truth.at_joint_limit_many(self.qpos[: self.k])))

    def columns(self) -> dict[str, np.ndarray]:
        """The log so far, CSV-ready, with the derived columns."""
        k, truth = self.k, self.truth
        raw = {name: self.tel[:k, i] for i, name in enumerate(TELEMETRY)}
        left = raw["support_left"] > 0.5
        xpos, xmat, qpos, com = self.site_xpos[:k], self.site_xmat[:k], self.qpos[:k], \
            self.com[:k]
        ff = self.foot_force[:k]
        fz = ff[:, :, 0].sum(axis=1)
        with np.errstate(invalid="ignore", divide="ignore"):
            cop = np.where((fz > 1e-9)[:, None], ff[:, :, 1:3].sum(axis=1) / fz[:, None],
                           np.nan)
        flex = truth.flex_angles_many(qpos)
        derived = {
            "dx_g_true": truth.cog_deviations(com, xpos, xmat, left, raw["p_g_x"]),
            "x_com_true": com[:, 0], "y_com_true": com[:, 1], "z_com_true": com[:, 2],
            "flex_true": -np.where(left, flex[:, 1], flex[:, 0]),
            "x_cop_true": cop[:, 0], "y_cop_true": cop[:, 1],
            "pelvis_z": self.pelvis[:k, 2],
            "tau_max": np.abs(self.tau[:k]).max(axis=1) if k else np.zeros(0),
            "right_fz": ff[:, 0, 0], "left_fz": ff[:, 1, 0],
        }
        for side in ("right", "left"):
            derived[f"{side}_x"], derived[f"{side}_y"], derived[f"{side}_yaw"] = \
                truth.sole_poses(xpos, xmat, side)
        out = {"t": raw["t"],
               "support": np.where(left, "left", "right"),
               "phase": np.where(raw["double"] > 0.5, "double", "single")}
        for name in COLUMNS[1:]:
            out[name] = raw[name] if name in raw else derived[name]
        points = np.stack([contact_points(xpos[:, s], xmat[:, s], self.bushes)
                           for s in (truth.sole["right"], truth.sole["left"])], 1)
        contact = np.stack([out["right_fz"], out["left_fz"]], 1) > CONTACT_FORCE
        out["cop_margin"] = cop_margin_points(cop, points, contact)
        out["laser_valid"] = raw["laser_valid_f"] > 0.5
        out["beam_hit_other"] = ~truth.beams_on_floor_many(self.sensordata[:k], xpos, xmat)
        return out
