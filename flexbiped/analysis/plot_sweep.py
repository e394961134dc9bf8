"""Heat maps of a two-parameter sweep: colour = a metric, × = the robot fell.

One panel per group of rows (e.g. per controller), side by side with one shared colour scale,
so the panels compare at a glance. Cells whose metric is missing (a fall, a too-short run) are
light grey; a fall is marked ×, a failed run (no result) "!". Small grids also print each
cell's value. A logarithmic scale is used when the values span more than a factor of 20.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from flexbiped.analysis.labels import metric_label, metric_scale, param_label
from flexbiped.params import Config

Row = Mapping[str, Any]
#: Largest cell count for which each cell's value is printed.
ANNOTATE_MAX_CELLS = 49


def _edges(values: np.ndarray) -> np.ndarray:
    """Cell edges around sorted centre values (midpoints; half a step beyond the ends)."""
    if len(values) == 1:
        v = values[0]
        h = 0.5 * (abs(v) if v != 0 else 1.0)
        return np.array([v - h, v + h])
    mid = 0.5 * (values[1:] + values[:-1])
    return np.concatenate(([values[0] - (mid[0] - values[0])], mid,
                           [values[-1] + (values[-1] - mid[-1])]))


def _as_float(v: Any) -> float:
    try:
        f = float(v)
    except (TypeError, ValueError):
        return math.nan
    return f


def grid_of(rows: Sequence[Row], x: str, y: str, metric: str
            ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(x values, y values, metric[y, x] in SI, fell[y, x], failed[y, x]) from sweep rows."""
    xs = np.array(sorted({_as_float(r[x]) for r in rows}))
    ys = np.array(sorted({_as_float(r[y]) for r in rows}))
    z = np.full((len(ys), len(xs)), np.nan)
    fell = np.zeros(z.shape, bool)
    failed = np.zeros(z.shape, bool)
    for r in rows:
        i = int(np.searchsorted(ys, _as_float(r[y])))
        j = int(np.searchsorted(xs, _as_float(r[x])))
        if r.get("status", "ok") != "ok":
            failed[i, j] = True
            continue
        fell[i, j] = bool(r.get("fell"))
        z[i, j] = _as_float(r.get(metric))
    return xs, ys, z, fell, failed


def plot_heatmaps(panels: Mapping[str, Sequence[Row]], x: str, y: str, metric: str,
                  path: str | Path, cfg: Config | None = None, title: str | None = None) -> Path:
    """Draw one heat-map panel per ``{panel title: rows}`` and save a PNG.

    Args:
        panels: rows of each panel (e.g. ``{"robust": rows_r, "gravity-aware": rows_p}``).
        x, y: the two swept parameter names (columns of the rows).
        metric: the metric column coloured (SI; lengths drawn in mm).
        path: the PNG to write.
        cfg: the configuration, for the parameters' units (default: the defaults).
        title: the figure's title.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.colors import LogNorm, Normalize
    from matplotlib.lines import Line2D

    cfg = cfg or Config()
    unit, factor = metric_scale(metric)
    grids = {name: grid_of(rows, x, y, metric) for name, rows in panels.items()}
    vals = np.concatenate([g[2].ravel() * factor for g in grids.values()])
    vals = vals[np.isfinite(vals)]
    if len(vals) and vals.min() > 0 and vals.max() / vals.min() > 20:
        norm: Normalize = LogNorm(vals.min(), vals.max())
    elif len(vals):
        lo, hi = float(vals.min()), float(vals.max())
        norm = Normalize(lo, hi if hi > lo else lo + 1.0)
    else:
        norm = Normalize(0.0, 1.0)
    cmap = plt.get_cmap("viridis").with_extremes(bad="0.85")

    n = len(grids)
    fig, axes = plt.subplots(1, n, figsize=(4.6 * n + 1.2, 4.2), squeeze=False,
                             constrained_layout=True)
    mesh = None
    any_fell = any_failed = False
    for ax, (name, (xs, ys, z, fell, failed)) in zip(axes[0], grids.items(), strict=True):
        zz = np.ma.masked_invalid(z * factor)
        mesh = ax.pcolormesh(_edges(xs), _edges(ys), zz, cmap=cmap, norm=norm,
                             edgecolors="white", linewidth=0.5)
        X, Y = np.meshgrid(xs, ys)
        if fell.any():
            any_fell = True
            ax.plot(X[fell], Y[fell], "x", color="crimson", ms=14, mew=2.5)
        if failed.any():
            any_failed = True
            for xi, yi in zip(X[failed], Y[failed], strict=True):
                ax.text(xi, yi, "!", ha="center", va="center", color="crimson",
                        fontsize=16, fontweight="bold")
        if z.size <= ANNOTATE_MAX_CELLS:
            for (i, j), v in np.ndenumerate(z * factor):
                if np.isfinite(v) and not fell[i, j]:
                    shade = norm(v)
                    ax.text(xs[j], ys[i], f"{v:.3g}", ha="center", va="center", fontsize=9,
                            color="white" if np.ma.getdata(shade) < 0.55 else "black")
        ax.set_xticks(xs)
        ax.set_yticks(ys)
        ax.tick_params(axis="x", labelrotation=45 if len(xs) > 6 else 0)
        ax.set_xlabel(param_label(cfg, x))
        ax.set_ylabel(param_label(cfg, y))
        ax.set_title(name)
    if mesh is not None:
        fig.colorbar(mesh, ax=axes[0].tolist(), label=metric_label(metric), shrink=0.9)
    handles = []
    if any_fell:
        handles.append(Line2D([], [], ls="", marker="x", color="crimson", ms=9, mew=2,
                              label="fell"))
    if any_failed:
        handles.append(Line2D([], [], ls="", marker="$!$", color="crimson", ms=9,
                              label="run failed"))
    if handles:
        fig.legend(handles=handles, loc="lower right", fontsize=10, frameon=True)
    fig.suptitle(title or f"{metric_label(metric)} over {x} × {y}")
    path = Path(path)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
