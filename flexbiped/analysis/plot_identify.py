"""Fig. 3: the natural response Δx_g after a push, with the fitted two-mass model."""

from __future__ import annotations

from pathlib import Path

import numpy as np


def plot_identify(cols: dict, summary: dict, fits: dict, path: str | Path) -> Path:
    """Δx_g by eq. (4) and the simulator's true deviation [mm] over time, the push shaded,
    the fitted free response of the Fig. 4 model drawn over the fit window."""
    from flexbiped.analysis.plot_style import PUSH, PUSH_LABEL, pyplot

    plt = pyplot()

    t = cols["t"]
    fig, ax = plt.subplots(figsize=(8, 4))
    ax.plot(t, cols["dx_g_est"] * 1e3, color="tab:blue", lw=1.2, label="Δx_g, eq. (4) (lasers)")
    ax.plot(t, cols["dx_g_true"] * 1e3, color="0.4", lw=0.8, ls="--", label="Δx_g true")
    fit = fits.get("estimate")
    if fit is not None:
        tw = t[(t >= fit.t_start) & (t <= fit.t_end)]
        ax.plot(tw, fit.curve(tw) * 1e3, color="tab:red", lw=1.0, ls=":",
                label=f"fit: K_g = {fit.K_g:.0f} N/m, D_g = {fit.D_g:.1f} N s/m "
                      f"(M_g = {fit.mass:.0f} kg)")
    t_on = summary["release_time"] - summary["push_duration"]
    ax.axvspan(t_on, summary["release_time"], **PUSH, label=PUSH_LABEL)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("Δx_g [mm]")
    ax.set_title(f"Fig. 3: natural response under robust control, push "
                 f"{summary['push_force']:+.0f} N for {summary['push_duration']} s")
    ax.grid(alpha=0.4)
    ax.legend(loc="lower right", framealpha=0.9)
    lim = float(np.max(np.abs(cols["dx_g_true"]))) * 1.3e3
    ax.set_ylim(-lim, lim)
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
