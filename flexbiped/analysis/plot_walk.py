"""Figures of the walk: Fig. 13 (COG while walking), Fig. 14 (ZMP), the Δx_g band RMS per step
cycle (the paper's "gradually raised up"), and the lateral COG and ZMP — per controller or
overlaid.

Time axis: **pattern time**, t − ``settle_time`` (the walk stands still for ``settle_time``
= 1 s before the pattern starts, so the log's t is 1 s ahead of Fig. 8's); the settle shows
at negative times. Grey shading: double support, as in every report figure
(``plot_style``).
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import numpy as np

from flexbiped.analysis.plot_style import COLORS, DOUBLE_LABEL, DOUBLE_SUPPORT, pyplot, save
from flexbiped.analysis.plot_style import shade_double_support as _shade


def _label(name: str, summ: dict) -> str:
    return name + (f" (fell at {summ['fall_time'] - summ.get('settle_time', 0.0):.1f} s)"
                   if summ["fell"] else "")


def _pattern_time(cols: dict, summ: dict) -> np.ndarray:
    return np.asarray(cols["t"]) - float(summ.get("settle_time", 0.0))


def _time_label(runs: Mapping[str, tuple[dict, dict]]) -> str:
    settle = next(iter(runs.values()))[1].get("settle_time", 0.0)
    return f"pattern time [s] (log t − {settle:g} s settle; 0 = Fig. 8's start)"


def _legends(ax, runs: Mapping[str, tuple[dict, dict]], styles: list[tuple[str, dict]],
             loc: str = "upper left") -> None:
    """Two legends: colour = controller; line style (and shading) = quantity."""
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    who = [Line2D([], [], color=COLORS.get(n), lw=2, label=_label(n, s))
           for n, (_, s) in runs.items()]
    what = [Line2D([], [], **kw, label=text) for text, kw in styles]
    what.append(Patch(facecolor=DOUBLE_SUPPORT["color"], label=DOUBLE_LABEL))
    first = ax.legend(handles=who, loc=loc, title="controller", framealpha=0.9)
    ax.add_artist(first)
    ax.legend(handles=what, loc="lower right", framealpha=0.9)


def _longest(runs: Mapping[str, tuple[dict, dict]]) -> tuple[dict, dict]:
    return max(runs.values(), key=lambda cs: len(cs[0]["t"]))


def plot_walk_cog(runs: Mapping[str, tuple[dict, dict]], path: str | Path) -> Path:
    """Fig. 13: (a) x_g + Δx_g (lasers, as the paper plots) with the command and the true COG;
    (b) Δx_g true and estimated [mm]. Double support shaded; pattern time."""
    plt = pyplot()
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(9.5, 7.5), sharex=True,
                                 gridspec_kw={"height_ratios": [3, 2]})
    # The longest run carries the whole command and phase timeline (others may have fallen).
    first, fsum = _longest(runs)
    tf = _pattern_time(first, fsum)
    a1.plot(tf, first["x_cmd"], "k--", lw=1.0)
    for name, (cols, summ) in runs.items():
        c, t = COLORS.get(name), _pattern_time(cols, summ)
        a1.plot(t, cols["x_g"] + cols["dx_g_est"], color=c, lw=1.4)
        a1.plot(t, cols["x_com_true"], color=c, lw=0.9, ls=":")
        a2.plot(t, cols["dx_g_true"] * 1e3, color=c, lw=1.2)
        a2.plot(t, cols["dx_g_est"] * 1e3, color=c, lw=0.8, ls="--")
    for a in (a1, a2):
        _shade(a, tf, first["phase"])
        a.grid(alpha=0.3)
    a1.set_ylabel("COG x [m]")
    a2.set_ylabel("Δx_g [mm]")
    a2.set_xlabel(_time_label(runs))
    a1.set_title(f"Fig. 13: COG while walking ({fsum.get('steps', '?')} steps of the Fig. 8 "
                 "pattern)")
    _legends(a1, runs, [("x_g + Δx_g (lasers)", {"color": "0.2", "lw": 1.4}),
                        ("true COG", {"color": "0.2", "lw": 0.9, "ls": ":"}),
                        ("command x_cmd", {"color": "k", "lw": 1.0, "ls": "--"})])
    a2.legend(handles=[plt.Line2D([], [], color="0.2", lw=1.2, label="Δx_g true"),
                       plt.Line2D([], [], color="0.2", lw=0.8, ls="--",
                                  label="Δx_g eq. (4), lasers")],
              loc="lower left", ncol=2, framealpha=0.9)
    a2.set_ylim(-60, 60)
    fig.tight_layout()
    return save(fig, path)


def plot_walk_zmp(runs: Mapping[str, tuple[dict, dict]], path: str | Path) -> Path:
    """Fig. 14: the ZMP estimated as the paper does (eq. 30 on x_g + Δx_g) beside the true
    centre of pressure of the contact forces, one panel per controller; pattern time."""
    plt = pyplot()
    n = len(runs)
    fig, axes = plt.subplots(n, 1, figsize=(9.5, 3.0 * n + 0.8), sharex=True, squeeze=False)
    for ax, (name, (cols, summ)) in zip(axes[:, 0], runs.items(), strict=True):
        t = _pattern_time(cols, summ)
        ax.plot(t, cols["x_cop_true"], color="0.35", lw=0.8, label="true COP (contact forces)")
        ax.plot(t, cols["x_zmp_est"], color=COLORS.get(name), lw=1.2,
                label="ZMP estimate: eq. (30) on x_g + Δx_g")
        m = summ.get("metrics", {})
        rms = m.get("zmp_est_vs_cop_rms_m")
        txt = f" — RMS(estimate − COP) = {rms * 1e3:.0f} mm" if rms is not None else ""
        ax.set_title(f"Fig. 14: ZMP, {_label(name, summ)}{txt}")
        ax.set_ylabel("x [m]")
        _shade(ax, t, cols["phase"])
        ax.grid(alpha=0.3)
        ax.legend(loc="upper left", framealpha=0.9)
        cop = cols["x_cop_true"]
        lo, hi = (np.nanmin(cop), np.nanmax(cop)) if np.any(np.isfinite(cop)) else (-0.2, 2.0)
        ax.set_ylim(lo - 0.15, hi + 0.15)  # a fallen robot's estimate may leave the axes
    axes[-1, 0].set_xlabel(_time_label(runs))
    fig.tight_layout()
    return save(fig, path)


def plot_walk_cycles(runs: Mapping[str, tuple[dict, dict]], path: str | Path) -> Path:
    """The Δx_g band RMS per step cycle [mm] of each controller (``walk_metrics``: the true
    deflection band-passed around the ankle resonance, RMS from one single-support start to
    the next) — the paper's "under robust control, the resonant oscillation is gradually
    raised up" as a number per cycle, against the cycle's number."""
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(8, 4.2))
    for name, (_, summ) in runs.items():
        m = summ.get("metrics", {})
        rms = m.get("dx_g_true_band_rms_per_cycle_m") or []
        if not rms:
            continue
        g = m.get("dx_g_true_growth")
        tail = f", growth ×{g:.2f}" if g is not None and np.isfinite(g) else ""
        ax.plot(np.arange(1, len(rms) + 1), np.asarray(rms) * 1e3, "o-",
                color=COLORS.get(name), lw=1.5, label=_label(name, summ) + tail)
    from matplotlib.ticker import MaxNLocator

    ax.xaxis.set_major_locator(MaxNLocator(integer=True))
    ax.set_xlabel("step cycle (1, 2: the start-up; growth compares the last two with 3–4)")
    ax.set_ylabel("Δx_g band RMS per cycle [mm]")
    ax.set_ylim(bottom=0)
    ax.set_title("Δx_g at the ankle resonance, step cycle by step cycle")
    ax.grid(alpha=0.3)
    ax.legend(loc="upper left", framealpha=0.9)
    fig.tight_layout()
    return save(fig, path)


def plot_walk_lateral(runs: Mapping[str, tuple[dict, dict]], path: str | Path) -> Path:
    """The lateral (y) motion while walking: (a) the COG — command, true; (b) the ZMP — the
    true COP of the contact forces and the eq. (30) estimate on the encoder y_g [m]."""
    plt = pyplot()
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(9.5, 7), sharex=True)
    first, fsum = _longest(runs)
    tf = _pattern_time(first, fsum)
    a1.plot(tf, first["y_cmd"], "k--", lw=1.0)
    for name, (cols, summ) in runs.items():
        c, t = COLORS.get(name), _pattern_time(cols, summ)
        a1.plot(t, cols["y_com_true"], color=c, lw=1.3)
        a2.plot(t, cols["y_cop_true"], color=c, lw=1.0)
        if "y_zmp_est" in cols:
            a2.plot(t, cols["y_zmp_est"], color=c, lw=0.8, ls="--")
    for a in (a1, a2):
        _shade(a, tf, first["phase"])
        a.grid(alpha=0.3)
    a1.set_ylabel("COG y [m]")
    a2.set_ylabel("ZMP y [m]")
    a2.set_xlabel(_time_label(runs))
    a1.set_title("Lateral COG and ZMP while walking (the paper shows the command only, Fig. 8)")
    _legends(a1, runs, [("true COG", {"color": "0.2", "lw": 1.3}),
                        ("command y_cmd", {"color": "k", "lw": 1.0, "ls": "--"})])
    a2.legend(handles=[plt.Line2D([], [], color="0.2", lw=1.0, label="true COP"),
                       plt.Line2D([], [], color="0.2", lw=0.8, ls="--",
                                  label="eq. (30) estimate on y_g")],
              loc="lower left", ncol=2, framealpha=0.9)
    cop = first["y_cop_true"]
    if np.any(np.isfinite(cop)):
        a2.set_ylim(np.nanmin(cop) - 0.05, np.nanmax(cop) + 0.05)
    fig.tight_layout()
    return save(fig, path)
