"""A walk from above (issue 16): planned and measured footsteps, and the COG path.

Planned footsteps: outlines of the soles at the plan's landings (the two initial ones dashed);
measured: the true soles where each step stood at the end of the double support after it
(``analysis.plan_metrics``), filled, the right foot blue and the left red; each planned sole
carries its step number. COG: the pattern's command (orange) and the simulator's true COG
(black). World frame, equal axes [m].
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from flexbiped.analysis.plot_style import pyplot, save

#: The sole as drawn [m]: the robot's design data (``params.robot``: 0.22 m long, 0.09 m of
#: it behind the sole point, 0.12 m wide).
FOOT = (0.09, 0.13, 0.06)
SIDE_COLOR = {"right": "tab:blue", "left": "tab:red"}


def _sole(x: float, y: float, yaw: float) -> np.ndarray:
    """(5, 2) corners of a sole at sole point (x, y) with yaw [rad], closed."""
    heel, toe, half = FOOT
    c, s = math.cos(yaw), math.sin(yaw)
    pts = [(-heel, -half), (toe, -half), (toe, half), (-heel, half), (-heel, -half)]
    return np.array([(x + c * u - s * v, y + s * u + c * v) for u, v in pts])


def plot_plan(cols: dict, summary: dict, pattern, path: str | Path) -> Path:
    """Draw the walk from above into ``path`` (PNG); returns the path."""
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(9.5, 6.5))
    yaws = getattr(pattern, "footprint_yaws", None) or [0.0] * len(pattern.footprints)
    for i, ((side, x, y), a) in enumerate(zip(pattern.footprints, yaws, strict=True)):
        p = _sole(x, y, a)
        ax.plot(p[:, 0], p[:, 1], color=SIDE_COLOR[side], lw=1.0,
                ls="--" if i < 2 else "-", zorder=2)
        if i >= 2:  # the step's number at its planned sole point
            ax.text(x, y, str(i - 1), color=SIDE_COLOR[side], fontsize=8, ha="center",
                    va="center", zorder=5)
    sides = [ph.swing for ph in pattern.phases if ph.kind == "single"]
    for (x, y, a_deg), side in zip(summary.get("footsteps_measured", []), sides,
                                   strict=False):
        p = _sole(x, y, math.radians(a_deg))
        ax.fill(p[:, 0], p[:, 1], color=SIDE_COLOR[side], alpha=0.15, lw=0, zorder=1)
    settle = float(summary.get("settle_time", 0.0))
    t = np.arange(0.0, pattern.duration, 0.01)
    rows, _ = pattern.sample_many(t)
    ax.plot(rows[:, 3], rows[:, 4], color="tab:orange", lw=1.5, label="COG, plan", zorder=3)
    ax.plot(cols["x_com_true"], cols["y_com_true"], color="k", lw=1.0,
            label="COG, true (simulator)", zorder=4)
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    handles = [Line2D([], [], color="0.3", lw=1.0, label="planned sole, step number\n"
                      "(initial stance dashed)"),
               Patch(color="0.3", alpha=0.25, label="measured sole (true, at the end\n"
                     "of the double support after it)"),
               Line2D([], [], color=SIDE_COLOR["right"], lw=3, label="right foot"),
               Line2D([], [], color=SIDE_COLOR["left"], lw=3, label="left foot"),
               *ax.get_legend_handles_labels()[0]]
    ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=9)
    fig.subplots_adjust(left=0.09, right=0.68)
    err = summary.get("final_pose_error", {})
    title = f"{summary.get('plan', '')}: {summary.get('controller', '')}"
    if err:
        title += (f"\nfinal pose error x {err['x'] * 1e3:+.0f} mm, y {err['y'] * 1e3:+.0f} mm, "
                  f"yaw {err['yaw_deg']:+.1f}°")
    if summary.get("fell"):
        title += f" — fell at {summary['fall_time'] - settle:.1f} s"
    ax.set_title(title, fontsize=10)
    ax.set_xlabel("x (world) [m]")
    ax.set_ylabel("y (world) [m]")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(True, lw=0.3)
    return save(fig, path)
