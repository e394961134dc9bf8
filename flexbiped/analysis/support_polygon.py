"""Margin of the centre of pressure inside the support polygon (from a walk log)."""

from __future__ import annotations

import numpy as np


def _rect_corners(x, y, yaw, heel, toe, half_w) -> np.ndarray:
    c, s = np.cos(yaw), np.sin(yaw)
    pts = []
    for fx in (heel, toe):
        for fy in (-half_w, half_w):
            pts.append((x + c * fx - s * fy, y + s * fx + c * fy))
    return np.array(pts)


def _hull_margin(pts: np.ndarray, p: np.ndarray) -> float:
    """Signed distance from p to the boundary of the convex hull of pts (+ inside) [m]."""
    from scipy.spatial import ConvexHull

    hull = ConvexHull(pts)
    return float(-np.max(hull.equations[:, :2] @ p + hull.equations[:, 2]))


def cop_margin(cop: np.ndarray, feet: np.ndarray, contact: np.ndarray, heel: float,
               toe: float, half_width: float) -> np.ndarray:
    """Per row: distance of the COP to the edge of the support polygon (the convex hull of
    the soles in contact), negative outside; NaN without contact.

    Args:
        cop: (N, 2) COP x, y [m]. feet: (N, 2, 3) sole (x, y, yaw) of the right, left foot.
        contact: (N, 2) bool, foot touches the floor. heel, toe: sole extent along the foot
            from the sole point (heel < 0 < toe) [m]. half_width: half the sole width [m].
    """
    n = len(cop)
    out = np.full(n, np.nan)
    ok = np.all(np.isfinite(cop), axis=1)
    for i in range(2):  # one foot in contact: the rectangle, vectorised
        one = ok & contact[:, i] & ~contact[:, 1 - i]
        x, y, yaw = feet[one, i, 0], feet[one, i, 1], feet[one, i, 2]
        dx, dy = cop[one, 0] - x, cop[one, 1] - y
        u = np.cos(yaw) * dx + np.sin(yaw) * dy
        v = -np.sin(yaw) * dx + np.cos(yaw) * dy
        out[one] = np.minimum.reduce([toe - u, u - heel, half_width - np.abs(v)])
    for k in np.flatnonzero(ok & contact[:, 0] & contact[:, 1]):  # both: their hull
        pts = np.vstack([_rect_corners(*feet[k, i], heel, toe, half_width) for i in (0, 1)])
        out[k] = _hull_margin(pts, cop[k])
    return out
