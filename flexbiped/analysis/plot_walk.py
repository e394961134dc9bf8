"""Figures of the walk: Fig. 13 (COG while walking) and Fig. 14 (ZMP), per controller or
overlaid."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import numpy as np

COLORS = {"robust": "tab:blue", "paper": "tab:red", "gravity-aware": "tab:green"}


def _shade_double(ax, cols) -> None:
    t = cols["t"]
    ds = np.array([p == "double" for p in cols["phase"]])
    edges = np.flatnonzero(np.diff(np.r_[0, ds.astype(int), 0]))
    for a, b in zip(edges[::2], edges[1::2], strict=True):
        ax.axvspan(t[a], t[min(b, len(t) - 1)], color="0.92", zorder=0, lw=0)


def _label(name: str, summ: dict) -> str:
    return name + (f" (fell at {summ['fall_time']:.1f} s)" if summ["fell"] else "")


def plot_walk_cog(runs: Mapping[str, tuple[dict, dict]], path: str | Path) -> Path:
    """Fig. 13: (a) x_g + Δx_g (lasers, as the paper plots) with the command and the true COG;
    (b) Δx_g true and estimated [mm]. Double support shaded."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (a1, a2) = plt.subplots(2, 1, figsize=(10, 7), sharex=True,
                                 gridspec_kw={"height_ratios": [3, 2]})
    # The longest run carries the whole command and phase timeline (others may have fallen).
    first = max((c for c, _ in runs.values()), key=lambda c: len(c["t"]))
    a1.plot(first["t"], first["x_cmd"], "k--", lw=1.0, label="command x_cmd (LIPM pattern)")
    for name, (cols, summ) in runs.items():
        c = COLORS.get(name)
        a1.plot(cols["t"], cols["x_g"] + cols["dx_g_est"], color=c, lw=1.3,
                label=f"{_label(name, summ)}: x_g + Δx_g (lasers)")
        a1.plot(cols["t"], cols["x_com_true"], color=c, lw=0.7, ls=":",
                label=f"{name}: true COG")
        a2.plot(cols["t"], cols["dx_g_true"] * 1e3, color=c, lw=1.1, label=f"{name}: true")
        a2.plot(cols["t"], cols["dx_g_est"] * 1e3, color=c, lw=0.7, ls="--",
                label=f"{name}: eq. (4)")
    _shade_double(a1, first)
    _shade_double(a2, first)
    a1.set_ylabel("COG x [m]")
    a2.set_ylabel("Δx_g [mm]")
    a2.set_xlabel("time [s] (grey: double support)")
    steps = next(iter(runs.values()))[1].get("steps", "?")
    a1.set_title(f"Fig. 13: COG while walking ({steps} steps of the Fig. 8 pattern)")
    a1.legend(fontsize=7, loc="upper left")
    a2.legend(fontsize=7, ncol=3, loc="lower left")
    a2.set_ylim(-60, 60)
    for a in (a1, a2):
        a.grid(alpha=0.3)
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def plot_walk_zmp(runs: Mapping[str, tuple[dict, dict]], path: str | Path) -> Path:
    """Fig. 14: the ZMP estimated as the paper does (eq. 30 on x_g + Δx_g) beside the true
    centre of pressure of the contact forces, one panel per controller."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    n = len(runs)
    fig, axes = plt.subplots(n, 1, figsize=(10, 3.2 * n + 0.6), sharex=True, squeeze=False)
    for ax, (name, (cols, summ)) in zip(axes[:, 0], runs.items(), strict=True):
        t = cols["t"]
        ax.plot(t, cols["x_cop_true"], color="0.35", lw=0.8, label="true COP (contact forces)")
        ax.plot(t, cols["x_zmp_est"], color=COLORS.get(name), lw=1.2,
                label="ZMP estimate: eq. (30) on x_g + Δx_g")
        m = summ.get("metrics", {})
        rms = m.get("zmp_est_vs_cop_rms_m")
        txt = f"RMS(estimate − COP) = {rms * 1e3:.0f} mm" if rms is not None else ""
        ax.set_title(f"Fig. 14: ZMP — {_label(name, summ)}   {txt}", fontsize=10)
        ax.set_ylabel("x [m]")
        _shade_double(ax, cols)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="upper left")
        cop = cols["x_cop_true"]
        lo, hi = (np.nanmin(cop), np.nanmax(cop)) if np.any(np.isfinite(cop)) else (-0.2, 2.0)
        ax.set_ylim(lo - 0.15, hi + 0.15)  # a fallen robot's estimate may leave the axes
    axes[-1, 0].set_xlabel("time [s] (grey: double support)")
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
