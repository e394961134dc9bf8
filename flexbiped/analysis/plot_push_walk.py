"""A push while walking, from above: the COG, the measured DCM of the load, the ZMP the
stabilizer asks for and the true centre of pressure, over the footsteps as planned and as
adapted (issue 15).

Input: a walk's columns and summary (``sim.walk.run_walk``) with the walker's columns
(``xi_x``, ``xi_y``, ``zmp_cmd_x``, ``zmp_cmd_y``) and the summary's ``landings_planned``,
``landings`` and ``adaptations``. World frame, metres; the soles are drawn as the rectangles
the stabilizer's support box uses (the robot's design data: heel, toe, width).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from flexbiped.analysis.plot_style import COLORS, pyplot, save


def _sole(ax, x: float, y: float, heel: float, toe: float, half_w: float, **kw) -> None:
    from matplotlib.patches import Rectangle

    ax.add_patch(Rectangle((x - heel, y - half_w), heel + toe, 2 * half_w, fill=False, **kw))


def push_walk_figure(cols: dict, summary: dict, path: str | Path, heel: float, toe: float,
                     half_width: float, title: str | None = None) -> Path:
    """Draw the top view; returns the file written.

    Args:
        cols, summary: a walk's log (with the walker's columns).
        path: output file (.png or .pdf).
        heel, toe: sole point → heel / toe [m]; half_width: half the sole width [m].
        title: figure title (default: gain set, push, options).
    """
    plt = pyplot()
    t = np.asarray(cols["t"])
    walking = t >= float(summary.get("settle_time", 0.0))
    fig, ax = plt.subplots(figsize=(9.5, 5.0))
    first = summary.get("landings_planned", [])
    adapted = summary.get("landings", [])
    start = [(0.0, 0.08), (0.0, -0.08)]  # the initial stance (pattern's first footprints)
    for x, y in start:
        _sole(ax, x, y, heel, toe, half_width, ec="0.5", lw=1.0)
    for i, (x, y) in enumerate(first):
        _sole(ax, x, y, heel, toe, half_width, ec="0.55", lw=1.0, ls="--",
              label="footstep planned" if i == 0 else None)
    for i, ((x, y), (px, py)) in enumerate(zip(adapted, first, strict=False)):
        if abs(x - px) > 1e-6 or abs(y - py) > 1e-6:
            _sole(ax, x, y, heel, toe, half_width, ec="tab:purple", lw=1.6,
                  label="footstep adapted" if i == next(
                      j for j, (a, b) in enumerate(zip(adapted, first, strict=False))
                      if abs(a[0] - b[0]) > 1e-6 or abs(a[1] - b[1]) > 1e-6) else None)
            ax.annotate("", xy=(x, y), xytext=(px, py),
                        arrowprops={"arrowstyle": "->", "color": "tab:purple", "lw": 1.0})
    g = COLORS.get(summary.get("controller"), "tab:green")
    w = walking
    ax.plot(cols["x_com_true"][w], cols["y_com_true"][w], color=g, lw=2.0, label="COG (true)")
    if "xi_x" in cols:
        ax.plot(cols["xi_x"][w], cols["xi_y"][w], color="tab:orange", lw=1.2,
                label="DCM of the load (measured)")
        ax.plot(cols["zmp_cmd_x"][w], cols["zmp_cmd_y"][w], color="k", lw=0.8, ls=":",
                label="ZMP asked (plan + stabilizer)")
    ax.plot(cols["x_cop_true"][w], cols["y_cop_true"][w], color="tab:red", lw=0.4,
            alpha=0.35, label="centre of pressure (true)")
    push = summary.get("push", {})
    if push.get("impulse"):
        k = int(np.searchsorted(t, push["at"]))
        k = min(k, len(t) - 1)
        d = (1.0, 0.0) if push.get("direction", "x") == "x" else (0.0, 1.0)
        s = 1.0 if push.get("force", 0.0) >= 0 else -1.0
        x0, y0 = cols["x_com_true"][k], cols["y_com_true"][k]
        ax.annotate(f"push {push['impulse']:.0f} N s", xy=(x0, y0),
                    xytext=(x0 - s * 0.12 * d[0], y0 - s * 0.12 * d[1] + 0.03 * d[0]),
                    arrowprops={"arrowstyle": "->", "color": "tab:orange", "lw": 2.0},
                    fontsize=9)
    for a in summary.get("adaptations", []):
        k = min(int(np.searchsorted(t, a["t"])), len(t) - 1)
        ax.plot(cols["x_com_true"][k], cols["y_com_true"][k], "x", color="tab:purple", ms=5)
    ax.set_aspect("equal")
    ax.set_xlabel("x (forward) [m]")
    ax.set_ylabel("y (left) [m]")
    if title is None:
        fell = (f", fell at {summary['fall_time']:.2f} s" if summary.get("fell") else
                ", walked on")
        title = f"{summary.get('controller')}: push while walking, from above{fell}"
    ax.set_title(title, fontsize=10)
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.28), fontsize=7, ncol=4,
              framealpha=0.9)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    return save(fig, path)
