"""Figure of the walking pattern, like the paper's Fig. 8 (a) COG motion and (b) swing foot."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from flexbiped.analysis.plot_style import pyplot, save, shade_double_support


def plot_pattern(path: str | Path, table: dict[str, np.ndarray], title: str = "") -> Path:
    """Write a PNG of a :meth:`WalkingPattern.table`: COG/ZMP in x and y, swing foot x and z;
    double support shaded grey (one meaning in every report figure).

    Args:
        path: PNG file to write.
        table: the pattern's columns (``t, x_g, y_g, x_zmp, y_zmp, x_f, z_f, phase``).
        title: extra text for the figure title.
    """
    plt = pyplot()
    t = table["t"]
    fig, (ax_x, ax_y, ax_f) = plt.subplots(3, 1, figsize=(9.5, 9.5), sharex=True)
    for ax in (ax_x, ax_y, ax_f):  # shade double support, as every report figure does
        shade_double_support(ax, t, table["phase"])
        ax.grid(alpha=0.3)

    ax_x.plot(t, table["x_g"], label="COG $x_g^{cmd}$")
    ax_x.plot(t, table["x_zmp"], "--", label="ZMP $x_{zmp}$ (eq. 30)")
    ax_x.set_ylabel("x [m]")
    ax_x.set_title("Fig. 8 (a) COG motion: sagittal")
    ax_x.legend(loc="upper left")

    ax_y.plot(t, table["y_g"], label="COG $y_g^{cmd}$")
    ax_y.plot(t, table["y_zmp"], "--", label="ZMP $y_{zmp}$")
    ax_y.set_ylabel("y [m]")
    ax_y.set_title("Fig. 8 (a) COG motion: lateral (cosh functions)")
    ax_y.legend(loc="upper left")

    ax_f.plot(t, table["x_f"], color="C2", label="swing foot $x_f$")
    ax_f.set_ylabel("$x_f$ [m]")
    ax_z = ax_f.twinx()
    ax_z.plot(t, 1000 * table["z_f"], color="C3", label="swing foot $z_f$")
    ax_z.set_ylabel("$z_f$ [mm]")
    ax_f.set_title("Fig. 8 (b) swing foot motion (x_f: the non-root foot; jumps at lift-off)")
    lines = ax_f.get_legend_handles_labels()
    lines_z = ax_z.get_legend_handles_labels()
    ax_f.legend(lines[0] + lines_z[0], lines[1] + lines_z[1], loc="upper left")
    ax_f.set_xlabel("pattern time [s]")
    fig.suptitle("LIPM walking pattern" + (f" — {title}" if title else ""))
    fig.tight_layout()
    return save(fig, path)
