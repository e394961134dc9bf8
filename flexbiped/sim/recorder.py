"""Per-period log of a closed-loop run: controller telemetry beside the ground truth.

Columns (one row per control period, world frame unless said):
``t`` [s]; ``support``; ``phase``; ``x_cmd`` commanded COG x; ``x_g`` the encoder COG x
(controller, support frame + its footprint x); ``dx_g_est`` eq. (4) estimate; ``dx_g_true``
true COG minus the rigid COG of the true joints, in the true support-sole frame;
``x_com_true``, ``y_com_true``, ``z_com_true`` the simulator's COG; ``dq_ankle_est`` [rad];
``flex_true`` the true passive angle of the support hinge, as a forward lean [rad];
``x_cop_true``, ``y_cop_true`` centre of pressure of the bush forces; ``cop_margin``;
``pelvis_z``; ``laser_valid`` 1/0; ``push_force`` [N]; ``tau_max`` largest |torque| [N m].
"""

from __future__ import annotations

import numpy as np

_FLOAT_COLS = (
    "t", "x_cmd", "y_cmd", "x_g", "y_g", "dx_g_est", "dx_g_true", "x_com_true", "y_com_true",
    "z_com_true", "dq_ankle_est", "flex_true", "x_cop_true", "y_cop_true", "cop_margin",
    "pelvis_z", "push_force", "tau_max", "x_swing_cmd", "z_swing_cmd", "x_swing", "z_swing",
)


class Recorder:
    """Preallocated columns for ``n`` periods; :meth:`record` fills row k."""

    def __init__(self, n: int):
        self.n = n
        self.k = 0
        self.cols = {c: np.full(n, np.nan) for c in _FLOAT_COLS}
        self.support = np.empty(n, dtype=object)
        self.phase = np.empty(n, dtype=object)
        self.laser_valid = np.zeros(n, dtype=bool)
        self.beam_hit_other = np.zeros(n, dtype=bool)

    def record(self, rig, ref, push: float, beam_ok: bool = True) -> None:
        k = self.k
        c, d, truth = rig.controller, rig.data, rig.truth
        o = c.origin
        col = self.cols
        col["t"][k] = d.time - rig.cfg.sim.control_period
        col["x_cmd"][k], col["y_cmd"][k] = ref.com_pos[0], ref.com_pos[1]
        col["x_g"][k], col["y_g"][k] = c.p_g[0] + o[0], c.p_g[1] + o[1]
        col["dx_g_est"][k] = c.dx_g
        dx_true, _ = truth.cog_deviation(d, c.support)
        col["dx_g_true"][k] = dx_true
        com = truth.com(d)
        col["x_com_true"][k], col["y_com_true"][k], col["z_com_true"][k] = com
        col["dq_ankle_est"][k] = c.dq_ankle
        flex = truth.flex_angles(d)
        col["flex_true"][k] = -flex[0 if c.support == "right" else 1]
        cop, _, _ = truth.contacts(d)
        col["x_cop_true"][k], col["y_cop_true"][k] = cop
        col["cop_margin"][k] = truth.cop_margin(d, cop, truth.foot_contact(d))
        col["pelvis_z"][k] = truth.pelvis_height(d)
        col["push_force"][k] = push
        col["tau_max"][k] = float(np.max(np.abs(c.tau)))
        col["x_swing_cmd"][k], col["z_swing_cmd"][k] = ref.swing_pos[0], ref.swing_pos[2]
        col["x_swing"][k], col["z_swing"][k] = c.p_f[0] + o[0], c.p_f[2] + o[2]
        self.support[k] = c.support
        self.phase[k] = ref.phase
        self.laser_valid[k] = c.laser_ok
        self.beam_hit_other[k] = not beam_ok
        self.k += 1

    def columns(self) -> dict[str, np.ndarray]:
        """The log so far, CSV-ready, in a stable column order."""
        k = self.k
        out = {"t": self.cols["t"][:k], "support": self.support[:k], "phase": self.phase[:k]}
        for name in _FLOAT_COLS[1:]:
            out[name] = self.cols[name][:k]
        out["laser_valid"] = self.laser_valid[:k]
        return out
