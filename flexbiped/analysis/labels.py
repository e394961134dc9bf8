"""Axis labels with units for swept parameters and metrics.

A parameter's unit is read from its section's docstring (``name: what it is [unit] …`` in the
Google-style ``Attributes:`` block of :mod:`flexbiped.params`), so every parameter has a label
without a second table to keep in step. A metric's unit follows from its name's suffix
(``_m``, ``_s``, ``_rad_s`` …, DESIGN.md conventions); lengths are shown in millimetres.
"""

from __future__ import annotations

import re

from flexbiped.params import Config, resolve_name

_UNIT = re.compile(r"\[([^\]]+)\]")

#: Metric name suffix → (display unit, factor from SI to display).
_SUFFIXES: tuple[tuple[str, str, float], ...] = (
    ("_rad_s", "rad/s", 1.0),
    ("_hz", "Hz", 1.0),
    ("_m_per_cycle", "mm/cycle", 1e3),
    ("_mm", "mm", 1.0),
    ("_m", "mm", 1e3),
    ("_s", "s", 1.0),
    ("_deg", "deg", 1.0),
)
#: Metrics whose name does not carry a unit suffix.
_NAMED: dict[str, tuple[str, float]] = {
    "travelled_distance": ("mm", 1e3),
    "planned_distance": ("mm", 1e3),
    "fall_time": ("s", 1.0),
}


def param_unit(cfg: Config, name: str) -> str | None:
    """The unit of a parameter from its section's docstring (``None`` if it states none)."""
    path = resolve_name(cfg, name).split(".")
    node: object = cfg
    for key in path[:-1]:
        node = getattr(node, key)
    doc = type(node).__doc__ or ""
    lines = doc.splitlines()
    leaf = path[-1]
    for i, line in enumerate(lines):
        m = re.match(r"^(\s*)" + re.escape(leaf) + r":\s*(.*)$", line)
        if not m:
            continue
        indent = len(m.group(1))
        text = m.group(2)
        for more in lines[i + 1:]:
            if not more.strip() or len(more) - len(more.lstrip()) <= indent:
                break
            text += " " + more.strip()
        u = _UNIT.search(text)
        return u.group(1) if u else None
    return None


def param_label(cfg: Config, name: str) -> str:
    """``name [unit]``; ``name [–]`` for a parameter whose docstring states no unit
    (dimensionless: a scale, a count, a seed)."""
    unit = param_unit(cfg, name)
    return f"{name} [{unit or '–'}]"


def metric_scale(metric: str) -> tuple[str | None, float]:
    """(display unit, factor SI → display) of a metric column."""
    if metric in _NAMED:
        return _NAMED[metric]
    for suffix, unit, factor in _SUFFIXES:
        if metric.endswith(suffix):
            return unit, factor
    return None, 1.0


#: Words for the metrics a figure shows most; others are shown by their column name.
_WORDS = {
    "residual_rms_m": "residual RMS of the true COG",
    "settling_time_s": "settling time",
    "peak_x_com_true_m": "peak true COG",
    "dx_g_true_band_rms_m": "Δx_g band RMS",
}


def metric_label(metric: str) -> str:
    """``words [display unit]`` (``residual RMS of the true COG [mm]``), else the column name."""
    unit, _ = metric_scale(metric)
    name = _WORDS.get(metric, metric)
    return f"{name} [{unit}]" if unit else name
