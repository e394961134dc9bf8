"""Margin of the centre of pressure inside the support polygon (from a walk log).

How the margin is computed (the ``cop_margin`` column of a walk or push log):

* **The support polygon** is the convex hull, in the floor plane, of the contact points of every
  foot that touches the floor (summed normal force > ``CONTACT_FORCE`` N). The feet stand on
  four sphere bushes each (Sec. II), so a foot's contact points are the floor projections of
  its four bush centres — not the corners of its sole plate, which lie
  ``bush_radius + 2 mm`` = 10 mm further out and carry no load (a margin to the plate read
  ≈ 9.4–9.8 mm for robots that were tipping over). A sphere touches the floor directly below
  its centre, so the projection is the contact point; :func:`contact_points` computes it from
  the sole's full 3-D pose, so a foot pitched or rolled onto an edge is placed right.
* **The margin** is the signed distance of the true COP (the force-weighted mean of the bush
  contact positions, ``x_cop_true``, ``y_cop_true``) to that polygon's boundary [m]:
  positive inside, 0 on an edge, negative outside. Inside it is the distance to the nearest
  edge; outside, the largest distance beyond an edge line (the exact distance to the polygon
  for points beyond one edge, a lower bound in magnitude beyond a corner).
* **What it can show.** The COP of unilateral contact forces cannot leave the hull of its
  contact points: a foot that tips about an edge has its COP *on* that edge, margin 0 (within
  ~1e-12 m), not below. Values below 0 therefore mean the COP lies outside the feet counted
  as touching (a foot loaded less than ``CONTACT_FORCE``, rounding). Tipping shows as time at
  0: :func:`on_edge` counts it.
* **No contact** (flight, or every foot below ``CONTACT_FORCE``) or a non-finite COP: NaN, and
  the metrics skip those rows.
"""

from __future__ import annotations

import numpy as np

#: A foot touches the floor when its bushes' normal forces sum above this [N].
CONTACT_FORCE = 1e-6
#: The COP counts as "on an edge" within this distance of the polygon boundary [m].
EDGE_TOLERANCE = 1e-3


def rectangle_offsets(heel: float, toe: float, half_width: float) -> np.ndarray:
    """(4, 3) contact points of a foot in its sole frame: a rectangle ``heel`` … ``toe`` along
    the foot (heel < 0 < toe), ± ``half_width`` across, in the sole plane [m]."""
    return np.array([[heel, -half_width, 0.0], [heel, half_width, 0.0],
                     [toe, -half_width, 0.0], [toe, half_width, 0.0]])


def contact_points(sole_pos: np.ndarray, sole_mat: np.ndarray, offsets: np.ndarray
                   ) -> np.ndarray:
    """Floor projections of a foot's contact points over a log.

    Args:
        sole_pos: (N, 3) sole-site position, world [m].
        sole_mat: (N, 9) or (N, 3, 3) sole-site orientation (row-major rotation matrix).
        offsets: (K, 3) contact points in the sole frame [m] (e.g. the bush centres).

    Returns:
        (N, K, 2) x, y of each point, world [m].
    """
    R = np.asarray(sole_mat, float).reshape(-1, 3, 3)
    p = np.asarray(sole_pos, float)[:, None, :] + np.einsum("nij,kj->nki", R, offsets)
    return p[..., :2]


def planar_points(feet: np.ndarray, offsets: np.ndarray) -> np.ndarray:
    """Contact points of level feet given as (N, 2, 3) rows (x, y, yaw) [m, rad]:
    (N, 2, K, 2)."""
    x, y, yaw = feet[..., 0:1], feet[..., 1:2], feet[..., 2:3]
    c, s = np.cos(yaw), np.sin(yaw)
    fx, fy = offsets[:, 0], offsets[:, 1]
    return np.stack((x + c * fx - s * fy, y + s * fx + c * fy), axis=-1)


def cop_margin_points(cop: np.ndarray, points: np.ndarray, contact: np.ndarray) -> np.ndarray:
    """Per row: the signed distance of the COP to the hull of the contact points of the feet
    in contact (+ inside, 0 on an edge, − outside); NaN without contact or COP [m].

    Args:
        cop: (N, 2) COP x, y [m].
        points: (N, 2, K, 2) floor contact points of the right, left foot [m]
            (:func:`contact_points`).
        contact: (N, 2) bool, the foot touches the floor.
    """
    cop = np.asarray(cop, float)
    contact = np.asarray(contact, bool)
    n = len(cop)
    out = np.full(n, np.nan)
    ok = np.all(np.isfinite(cop), axis=1) & np.all(np.isfinite(points), axis=(2, 3)).all(1)
    for i in range(2):
        one = np.flatnonzero(ok & contact[:, i] & ~contact[:, 1 - i])
        if len(one):
            out[one] = _hull_margins(points[one, i], cop[one])
    both = np.flatnonzero(ok & contact[:, 0] & contact[:, 1])
    if len(both):
        pts = np.concatenate([points[both, 0], points[both, 1]], axis=1)
        out[both] = _hull_margins(pts, cop[both])
    return out


def cop_margin(cop: np.ndarray, feet: np.ndarray, contact: np.ndarray, heel: float,
               toe: float, half_width: float) -> np.ndarray:
    """:func:`cop_margin_points` for level feet whose contact points form a rectangle.

    Args:
        cop: (N, 2) COP x, y [m]. feet: (N, 2, 3) sole (x, y, yaw) of the right, left foot.
        contact: (N, 2) bool, foot touches the floor. heel, toe: extent of the contact points
            along the foot from the sole point (heel < 0 < toe) [m]. half_width: half their
            spacing across the foot [m].
    """
    pts = planar_points(np.asarray(feet, float), rectangle_offsets(heel, toe, half_width))
    return cop_margin_points(cop, pts, contact)


def on_edge(margin: np.ndarray, tolerance: float = EDGE_TOLERANCE) -> np.ndarray:
    """Rows whose COP is on (or beyond) an edge of the support polygon: margin < tolerance."""
    with np.errstate(invalid="ignore"):
        return np.asarray(margin) < tolerance


def _hull_margins(pts: np.ndarray, p: np.ndarray, eps: float = 1e-12) -> np.ndarray:
    """Signed distance of p to the boundary of the convex hull of each point set (+ inside).

    A pair of points spans a hull edge when every point lies on one side of its line; the
    margin is the smallest inside-signed distance of p to those lines (inside: the distance
    to the nearest edge; outside: the largest excess beyond an edge line). A set whose points
    all lie on one line (a foot on its edge seen from above cannot, but a degenerate input
    can) gives the distance to that line with a minus sign, or 0 on it.

    Args:
        pts: (N, K, 2) points. p: (N, 2).
    """
    k = pts.shape[1]
    pairs = np.array([(i, j) for i in range(k) for j in range(i + 1, k)])
    a, b = pts[:, pairs[:, 0]], pts[:, pairs[:, 1]]  # (N, E, 2)
    e = b - a
    length = np.hypot(e[..., 0], e[..., 1])
    good = length > 1e-9
    n = np.stack((e[..., 1], -e[..., 0]), axis=-1) / np.where(good, length, 1.0)[..., None]
    side = np.einsum("nek,nmk->nem", n, pts) - np.einsum("nek,nek->ne", n, a)[..., None]
    outer_neg = side.max(axis=2) <= eps  # all points on the negative side: inside is −n
    outer_pos = side.min(axis=2) >= -eps
    dp = np.einsum("nek,nk->ne", n, p) - np.einsum("nek,nek->ne", n, a)
    flat = outer_neg & outer_pos  # every point on this line: a degenerate (collinear) set
    dist = np.where(flat, -np.abs(dp), np.where(outer_neg, -dp, np.where(outer_pos, dp, np.inf)))
    dist = np.where(good, dist, np.inf)
    return dist.min(axis=1)
