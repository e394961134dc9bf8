"""Which columns each command's CSV holds, in order (DESIGN.md: column names are contracts).

``walk --out`` and the report's walk stage write the same columns, defined here once; the
unit and meaning of each are in :mod:`flexbiped.log.columns`.
"""

from __future__ import annotations

#: Columns of ``walk_<controller>.csv`` (see ``flexbiped.sim.recorder`` for each one's unit).
WALK_COLUMNS: tuple[str, ...] = (
    "t", "support", "phase", "x_cmd", "x_g", "dx_g_est", "dx_g_true", "x_com_true",
    "x_zmp_est", "x_cop_true", "y_cop_true", "pelvis_z", "y_cmd", "y_g", "y_com_true",
    "y_zmp_est", "z_com_true", "dq_ankle_est", "flex_true", "cop_margin", "laser_valid",
    "beam_hit_other", "push_force", "tau_max", "x_swing_cmd", "z_swing_cmd", "x_swing",
    "z_swing", "ax_cmd", "ax_ref",
)

#: Columns of ``identify.csv``.
IDENTIFY_COLUMNS: tuple[str, ...] = (
    "t", "dx_g_est", "dx_g_true", "x_g", "x_com_true", "push_force")
