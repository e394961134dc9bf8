"""Figures of walks on terrain (issue 16): the Δx_g estimate against the truth across a step
edge, for the ground estimator's modes (``controller.ground_estimator``).

Time axis: pattern time, t − ``settle`` (as ``plot_walk``). Grey shading: double support of
the first run. Vertical lines: events (e.g. the beams reaching the edge, the first foot on it).
The y-axes are scaled to the walk before the robot starts to fall (what follows runs off).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np

from flexbiped.analysis.plot_style import MAX_WIDTH_IN, pyplot, save, shade_double_support

_COLORS = ("tab:red", "tab:blue", "tab:green", "tab:purple")


def beam_edge_time(t: np.ndarray, laser: np.ndarray, jump: float = 0.005) -> float | None:
    """First time [s] a beam's reading jumps by more than ``jump`` [m] in one period (a ground
    edge under it; ``laser`` (n, 2) [m], NaN where invalid); None if none."""
    d = np.abs(np.diff(laser, axis=0))
    hit = np.flatnonzero(np.nanmax(np.where(np.isfinite(d), d, 0.0), axis=1) > jump)
    return float(t[hit[0] + 1]) if len(hit) else None


def plot_step_estimate(runs: Mapping[str, tuple[dict, dict]], path: str | Path,
                       events: Sequence[tuple[float, str]] = (), title: str = "",
                       scale_until: float | None = None) -> Path:
    """Δx_g estimate (solid) and truth (dashed) per run, and the estimate's error, [mm].

    Args:
        runs: label → (walk columns, walk summary) (``sim.walk.run_walk``).
        path: the PNG to write. events: (log time [s], label) vertical markers.
        title: the figure's title.
        scale_until: log time [s] up to which the data set the y-scales (default: 1 s before
            the first fall; a falling robot's Δx_g would flatten the rest).
    """
    plt = pyplot()
    fig, (ax, ax_e) = plt.subplots(2, 1, figsize=(MAX_WIDTH_IN, 6.2), sharex=True,
                                   gridspec_kw={"height_ratios": [3, 2]})
    first = True
    lim, lim_e = 5.0, 5.0  # |Δx_g|, |error| before the first fall [mm]
    t_fall = min((s["fall_time"] for _, s in runs.values() if s.get("fell")), default=None)
    if scale_until is None:
        scale_until = t_fall - 1.0 if t_fall is not None else np.inf
    for (label, (cols, summ)), color in zip(runs.items(), _COLORS, strict=False):
        settle = float(summ.get("settle_time", 0.0))
        t = np.asarray(cols["t"]) - settle
        if first:
            for a in (ax, ax_e):
                shade_double_support(a, t, cols["phase"], label=a is ax)
            first = False
        est, true = np.asarray(cols["dx_g_est"]) * 1e3, np.asarray(cols["dx_g_true"]) * 1e3
        fell = f" (fell at {summ['fall_time'] - settle:.1f} s)" if summ.get("fell") else ""
        ax.plot(t, est, color=color, lw=1.3, label=f"{label}: estimate{fell}")
        ax.plot(t, true, color=color, lw=1.0, ls="--", label=f"{label}: truth")
        ax_e.plot(t, est - true, color=color, lw=1.1, label=label)
        before = np.asarray(cols["t"]) < scale_until
        lim = max(lim, float(np.nanmax(np.abs(np.r_[est[before], true[before]]))))
        lim_e = max(lim_e, float(np.nanmax(np.abs(est[before] - true[before]))))
    settle = float(next(iter(runs.values()))[1].get("settle_time", 0.0)) if runs else 0.0
    for k, (te, name) in enumerate(events):
        for a in (ax, ax_e):
            a.axvline(te - settle, color="0.3", lw=0.9, ls=":",
                      label=name if a is ax else None)
        ax.annotate(name, (te - settle, 0.0), xycoords=("data", "axes fraction"),
                    xytext=(3, 6 + 12 * k), textcoords="offset points", fontsize=9)
    # the scale of the walk before the first fall (the fall itself runs off the axes)
    ax.set_ylim(-1.3 * lim, 1.3 * lim)
    ax_e.set_ylim(-1.3 * lim_e, 1.3 * lim_e)
    ax.set_ylabel("Δx_g [mm]")
    ax_e.set_ylabel("estimate − truth [mm]")
    ax_e.set_xlabel("pattern time [s]")
    ax.legend(loc="upper left", ncol=3, fontsize=8)
    ax_e.legend(loc="lower left", ncol=3, fontsize=8)
    for a in (ax, ax_e):
        a.grid(True, alpha=0.3)
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    return save(fig, path)
