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
    both = np.flatnonzero(ok & contact[:, 0] & contact[:, 1])
    if len(both):
        pts = np.concatenate([_corners(feet[both, i], heel, toe, half_width) for i in (0, 1)],
                             axis=1)
        out[both] = _hull_margins(pts, cop[both])
    return out


def _corners(feet: np.ndarray, heel: float, toe: float, half_w: float) -> np.ndarray:
    """(N, 4, 2) sole corners of N feet given as rows (x, y, yaw)."""
    x, y, yaw = feet[:, 0:1], feet[:, 1:2], feet[:, 2:3]
    fx = np.array([heel, heel, toe, toe])
    fy = np.array([-half_w, half_w, -half_w, half_w])
    c, s = np.cos(yaw), np.sin(yaw)
    return np.stack((x + c * fx - s * fy, y + s * fx + c * fy), axis=2)


_PAIRS = np.array([(i, j) for i in range(8) for j in range(i + 1, 8)])


def _hull_margins(pts: np.ndarray, p: np.ndarray, eps: float = 1e-12) -> np.ndarray:
    """Vectorised :func:`_hull_margin` for N point sets of 8 points: a pair of points spans a
    hull edge when all points lie on one side of its line; the margin is the smallest
    inside-signed distance of p to those lines. pts: (N, 8, 2); p: (N, 2)."""
    a, b = pts[:, _PAIRS[:, 0]], pts[:, _PAIRS[:, 1]]  # (N, 28, 2)
    e = b - a
    length = np.hypot(e[..., 0], e[..., 1])
    good = length > 1e-9
    n = np.stack((e[..., 1], -e[..., 0]), axis=-1) / np.where(good, length, 1.0)[..., None]
    side = np.einsum("nek,nmk->nem", n, pts) - np.einsum("nek,nek->ne", n, a)[..., None]
    outer_neg = side.max(axis=2) <= eps  # all points on the negative side: inside is −n
    outer_pos = side.min(axis=2) >= -eps
    dp = np.einsum("nek,nk->ne", n, p) - np.einsum("nek,nek->ne", n, a)
    dist = np.where(outer_neg, -dp, np.where(outer_pos, dp, np.inf))
    dist = np.where(good, dist, np.inf)
    return dist.min(axis=1)
