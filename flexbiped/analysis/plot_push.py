"""Figures of the push experiment in the manner of Fig. 12 (absolute COG after a push)."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path


def plot_push(runs: Mapping[str, tuple[dict, dict]], path: str | Path,
              title: str = "Fig. 12: COG after a push (single-leg stance)") -> Path:
    """One panel of x_g + Δx_g (laser estimate, as the paper plots) and the true COG x per
    controller, in mm, with the push interval shaded; a second panel the deflection Δx_g.

    Args:
        runs: ``{controller: (columns, summary)}`` from ``sim.push.run_push``.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (a1, a2) = plt.subplots(2, 1, figsize=(8, 6), sharex=True,
                                 gridspec_kw={"height_ratios": [3, 2]})
    colors = {"robust": "tab:blue", "paper": "tab:red", "gravity-aware": "tab:green"}
    for name, (cols, summ) in runs.items():
        t = cols["t"]
        c = colors.get(name)
        est = (cols["x_g"] + cols["dx_g_est"]) * 1e3
        label = name + (f" (fell at {summ['fall_time']:.2f} s)" if summ["fell"] else "")
        a1.plot(t, est, color=c, lw=1.4, label=f"{label}: x_g + Δx_g (laser)")
        a1.plot(t, cols["x_com_true"] * 1e3, color=c, lw=0.8, ls="--", alpha=0.8,
                label=f"{name}: true COG")
        a2.plot(t, cols["dx_g_true"] * 1e3, color=c, lw=1.0, label=f"{name}: Δx_g true")
        a2.plot(t, cols["dx_g_est"] * 1e3, color=c, lw=0.8, ls=":", label=f"{name}: Δx_g eq. 4")
    first = next(iter(runs.values()))[1]
    for a in (a1, a2):
        a.axvspan(first["push_start"], first["release_time"], color="0.85", zorder=0)
        a.grid(alpha=0.4)
    a1.set_ylabel("COG x [mm]")
    a2.set_ylabel("Δx_g [mm]")
    a2.set_xlabel("time [s]")
    lim = 60.0
    a1.set_ylim(-lim, lim)
    a2.set_ylim(-40, 40)
    a1.set_title(f"{title}; push {first['push_force']:+.0f} N for {first['push_duration']} s "
                 "(grey)")
    a1.legend(fontsize=7, ncol=2, loc="upper right")
    a2.legend(fontsize=6, ncol=3, loc="lower right")
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


