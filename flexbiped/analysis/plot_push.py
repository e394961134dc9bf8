"""Figures of the push experiment in the manner of Fig. 12 (absolute COG after a push)."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

from flexbiped.analysis.plot_style import COLORS, PUSH, PUSH_LABEL, pyplot, save


def plot_push(runs: Mapping[str, tuple[dict, dict]], path: str | Path,
              title: str = "Fig. 12: COG after a push (single-leg stance)") -> Path:
    """One panel of x_g + Δx_g (laser estimate, as the paper plots it) and the true COG x per
    controller, in mm, with the push interval shaded (light orange); a second panel the
    deflection Δx_g. Time: the push log's own (the stance settles first).

    Args:
        runs: ``{controller: (columns, summary)}`` from ``sim.push.run_push``.
    """
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    plt = pyplot()
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(9.5, 7), sharex=True,
                                 gridspec_kw={"height_ratios": [3, 2]})
    who = []
    for name, (cols, summ) in runs.items():
        t = cols["t"]
        c = COLORS.get(name)
        est = (cols["x_g"] + cols["dx_g_est"]) * 1e3
        a1.plot(t, est, color=c, lw=1.4)
        a1.plot(t, cols["x_com_true"] * 1e3, color=c, lw=0.9, ls="--", alpha=0.8)
        a2.plot(t, cols["dx_g_true"] * 1e3, color=c, lw=1.1)
        a2.plot(t, cols["dx_g_est"] * 1e3, color=c, lw=0.8, ls=":")
        who.append(Line2D([], [], color=c, lw=2, label=name + (
            f" (fell at {summ['fall_time']:.2f} s)" if summ["fell"] else "")))
    first = next(iter(runs.values()))[1]
    for a in (a1, a2):
        a.axvspan(first["push_start"], first["release_time"], **PUSH)
        a.grid(alpha=0.4)
    a1.set_ylabel("COG x [mm]")
    a2.set_ylabel("Δx_g [mm]")
    a2.set_xlabel("time [s] (push log; the stance settles first)")
    a1.set_ylim(-60.0, 60.0)
    a2.set_ylim(-40, 40)
    a1.set_title(f"{title}; push {first['push_force']:+.0f} N for {first['push_duration']} s")
    lead = a1.legend(handles=who, loc="upper right", title="controller", framealpha=0.9)
    a1.add_artist(lead)
    a1.legend(handles=[Line2D([], [], color="0.2", lw=1.4, label="x_g + Δx_g (lasers)"),
                       Line2D([], [], color="0.2", lw=0.9, ls="--", label="true COG"),
                       Patch(facecolor=PUSH["color"], label=PUSH_LABEL)],
              loc="lower right", framealpha=0.9)
    a2.legend(handles=[Line2D([], [], color="0.2", lw=1.1, label="Δx_g true"),
                       Line2D([], [], color="0.2", lw=0.8, ls=":", label="Δx_g eq. (4)")],
              loc="lower right", ncol=2, framealpha=0.9)
    fig.tight_layout()
    return save(fig, path)
