"""Number formatting for the report: SI values shown in the units a reader expects.

Every function takes ``None`` or NaN (a value the run did not produce, e.g. metrics of a robot that
fell) and shows it as an em dash rather than failing.
"""

from __future__ import annotations

import math
from typing import Any

DASH = "—"


def finite(x: Any) -> bool:
    """A real number that is not NaN or infinite (``None``: no)."""
    return isinstance(x, int | float) and not isinstance(x, bool) and math.isfinite(x)


def get(d: Any, *keys: Any) -> Any:
    """``d[k1][k2]...`` or ``None`` when any level is missing."""
    for k in keys:
        if isinstance(d, dict):
            d = d.get(k)
        elif isinstance(d, list | tuple) and isinstance(k, int) and -len(d) <= k < len(d):
            d = d[k]
        else:
            return None
    return d


def num(x: float | None, digits: int = 3) -> str:
    """``x`` to ``digits`` significant digits (no exponent for everyday magnitudes)."""
    if not finite(x):
        return DASH
    return f"{x:.{digits}g}" if abs(x) >= 1e-3 or x == 0 else f"{x:.2e}"


def fixed(x: float | None, decimals: int = 2, unit: str = "") -> str:
    """``x`` with ``decimals`` decimals and a unit."""
    if not finite(x):
        return DASH
    return f"{x:.{decimals}f}" + (f" {unit}" if unit else "")


def mm(x: float | None, decimals: int = 1, min_digits: int = 2) -> str:
    """A length [m] in millimetres with ``decimals`` decimals — more for a small value, so that
    at least ``min_digits`` significant digits show (0.0309 mm is "0.031 mm", not "0.0 mm");
    exactly 0 stays "0.0 mm"."""
    if not finite(x):
        return DASH
    v = x * 1e3
    if v != 0:
        lead = math.floor(math.log10(abs(v)))  # position of the first significant digit
        decimals = max(decimals, min_digits - 1 - lead)
    return f"{v:.{decimals}f} mm"


def seconds(x: float | None, decimals: int = 2) -> str:
    """A time [s]."""
    return fixed(x, decimals, "s")


def pole(p: list[float]) -> str:
    """A pole ``[re, im]`` [rad/s] as ``a ± bj`` (imaginary parts below 1e-3 dropped)."""
    re, im = p
    return f"{re:.3f}" if abs(im) < 1e-3 else f"{re:.3f} {'+' if im >= 0 else '−'} {abs(im):.3f}j"


def poles(ps: list[list[float]] | None) -> str:
    """A pole list; conjugate pairs shown once as ``a ± bj``."""
    if not ps:
        return DASH
    out, seen = [], set()
    for re, im in ps:
        key = (round(re, 3), round(abs(im), 3))
        if key in seen and abs(im) >= 1e-3:
            continue
        seen.add(key)
        out.append(f"{re:.3f} ± {abs(im):.3f}j" if abs(im) >= 1e-3 else f"{re:.3f}")
    return ", ".join(out)


def margin_mm(x: float | None) -> str:
    """A COP margin [m] in mm; within 1 µm of 0 it is "0.0 mm (on an edge)" (the true COP
    cannot leave the support polygon: on an edge the computed margin is 0 up to rounding)."""
    if not finite(x):
        return DASH
    return "0.0 mm (on an edge)" if abs(x) < 1e-6 else mm(x)


def percent(x: float | None, decimals: int = 0) -> str:
    """A fraction in [0, 1] as a percentage."""
    return fixed(None if not finite(x) else 100 * x, decimals) + ("" if not finite(x) else " %")
