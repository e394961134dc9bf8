"""One look for every report figure: readable type and one meaning for each shading.

The report's column is 1060 px wide less padding (≈ 1010 px); a figure at most ``MAX_WIDTH_IN``
wide at ``DPI`` (1045 px) is shown at ≥ 97 % of its size there, so a font of ``LEGEND_PT``
points in the figure stays ≥ 9.5 pt on a desktop screen (issue 13: legends were 6–7 px).

Shading, everywhere: light grey = double support (both feet on the floor; the paper's Fig. 8
phases), light orange = a push. Each shaded figure has a legend entry saying so.
"""

from __future__ import annotations

from typing import Any

import numpy as np

DPI = 110
MAX_WIDTH_IN = 9.5
LEGEND_PT = 10
DOUBLE_SUPPORT = {"color": "0.90", "lw": 0, "zorder": 0}
PUSH = {"color": "#fbe3c4", "lw": 0, "zorder": 0}
DOUBLE_LABEL = "double support"
PUSH_LABEL = "push"
COLORS = {"robust": "tab:blue", "paper": "tab:red", "gravity-aware": "tab:green"}


def pyplot():
    """matplotlib.pyplot on the Agg backend, with the report's font sizes."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    plt.rcParams.update({"font.size": 11, "axes.titlesize": 11, "axes.labelsize": 11,
                         "legend.fontsize": LEGEND_PT, "xtick.labelsize": 10,
                         "ytick.labelsize": 10, "figure.titlesize": 12})
    return plt


def shade_double_support(ax: Any, t: np.ndarray, phase: np.ndarray, label: bool = True) -> None:
    """Shade the double-support intervals of a log (``phase == "double"``); the first span
    carries the legend label (``label``)."""
    ds = np.asarray([p == "double" for p in phase], dtype=int)
    edges = np.flatnonzero(np.diff(np.r_[0, ds, 0]))
    for k, (a, b) in enumerate(zip(edges[::2], edges[1::2], strict=True)):
        ax.axvspan(t[a], t[min(b, len(t) - 1)], **DOUBLE_SUPPORT,
                   label=DOUBLE_LABEL if label and k == 0 else None)


def save(fig: Any, path: Any) -> Any:
    """Save at the report's resolution and close."""
    from pathlib import Path

    import matplotlib.pyplot as plt

    path = Path(path)
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return path
