"""Per-period log of a closed-loop run: controller telemetry beside the ground truth.

Columns (one row per control period, world frame unless said):
``t`` [s]; ``support``; ``phase``; ``x_cmd``, ``y_cmd`` commanded COG; ``x_g``, ``y_g`` the
encoder COG (controller, support frame + its origin); ``dx_g_est`` eq. (4) estimate;
``dx_g_true`` true COG minus x_g, in the true support-sole frame; ``x_com_true``,
``y_com_true``, ``z_com_true``; ``dq_ankle_est`` [rad]; ``flex_true`` the true passive angle of
the support hinge as a forward lean [rad]; ``x_cop_true``, ``y_cop_true`` centre of pressure of
the bush forces; ``cop_margin`` its distance inside the support polygon; ``pelvis_z``;
``laser_valid`` 1/0; ``push_force`` [N]; ``tau_max`` largest |torque| [N m]; swing-sole
command and position (``x_swing_cmd``, ``z_swing_cmd``, ``x_swing``, ``z_swing``); the soles'
true poses and contact flags (``{right,left}_{x,y,yaw}``, ``{right,left}_contact``).

Rows are filled into one preallocated array (cheap at 1 kHz); derived columns (COP margin)
are computed once at the end.
"""

from __future__ import annotations

import numpy as np

from flexbiped.analysis.support_polygon import cop_margin

COLUMNS = (
    "t", "x_cmd", "y_cmd", "x_g", "y_g", "dx_g_est", "dx_g_true", "x_com_true", "y_com_true",
    "z_com_true", "dq_ankle_est", "flex_true", "x_cop_true", "y_cop_true", "pelvis_z",
    "push_force", "tau_max", "x_swing_cmd", "z_swing_cmd", "x_swing", "z_swing",
    "right_x", "right_y", "right_yaw", "left_x", "left_y", "left_yaw",
    "right_fz", "left_fz", "gain_blend", "dy_g_comp", "laser_valid_f", "support_left",
    "double",
)


class Recorder:
    """Preallocated log for ``n`` periods; :meth:`record` fills row k."""

    def __init__(self, n: int, robot):
        self.n = n
        self.k = 0
        self.buf = np.full((n, len(COLUMNS)), np.nan)
        self.beam_hit_other = np.zeros(n, dtype=bool)
        self.heel, self.toe = -robot.heel_length, robot.foot_length - robot.heel_length
        self.half_width = robot.foot_width / 2

    def record(self, rig, push: float, beam_ok: bool = True) -> None:
        """Log the period just run (call after ``rig.loop.step()``)."""
        c, d, truth = rig.controller, rig.data, rig.truth
        ref = c.ref
        o = c.origin
        truth.update_contacts(d)
        com = truth.com(d)
        flex = truth.flex_angles(d)
        right = c.support == "right"
        cop = truth.cop()
        ff = truth.foot_force
        self.buf[self.k] = (
            d.time - rig.cfg.sim.control_period, ref.com_pos[0], ref.com_pos[1],
            c.p_g[0] + o[0], c.p_g[1] + o[1], c.dx_g,
            truth.cog_deviation(d, c.support, c.p_g[0]), com[0], com[1], com[2],
            c.dq_ankle, -flex[0 if right else 1], cop[0], cop[1], truth.pelvis_height(d),
            push, c.tau_max_abs, ref.swing_pos[0], ref.swing_pos[2],
            c.p_f[0] + o[0], c.p_f[2] + o[2],
            *truth.sole_pose(d, "right"), *truth.sole_pose(d, "left"),
            ff[0, 0], ff[1, 0], c.beta, c.dy_g, float(c.laser_ok), 0.0 if right else 1.0,
            1.0 if ref.phase == "double" else 0.0,
        )
        self.beam_hit_other[self.k] = not beam_ok
        self.k += 1

    def columns(self) -> dict[str, np.ndarray]:
        """The log so far, CSV-ready, with the derived columns."""
        b = self.buf[: self.k]
        raw = {name: b[:, i] for i, name in enumerate(COLUMNS)}
        out = {"t": raw["t"],
               "support": np.where(raw["support_left"] > 0.5, "left", "right"),
               "phase": np.where(raw["double"] > 0.5, "double", "single")}
        for name in COLUMNS[1:]:
            if name not in ("laser_valid_f", "support_left", "double"):
                out[name] = raw[name]
        feet = np.stack([np.stack([raw["right_x"], raw["right_y"], raw["right_yaw"]], 1),
                         np.stack([raw["left_x"], raw["left_y"], raw["left_yaw"]], 1)], 1)
        contact = np.stack([raw["right_fz"] > 1e-6, raw["left_fz"] > 1e-6], 1)
        out["cop_margin"] = cop_margin(np.stack([raw["x_cop_true"], raw["y_cop_true"]], 1),
                                       feet, contact, self.heel, self.toe, self.half_width)
        out["laser_valid"] = raw["laser_valid_f"] > 0.5
        out["beam_hit_other"] = self.beam_hit_other[: self.k].copy()
        return out
