"""The COP margin (``analysis.support_polygon``) on polygons whose answer is known by hand.

The planar rectangle and two-foot hull cases are in ``test_metrics.py``; here: the contact
points of a tilted foot from its 3-D pose, the sign on and beyond an edge, flight, and the bush
layout of the model against its MJCF.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from flexbiped.analysis.support_polygon import (
    contact_points,
    cop_margin_points,
    on_edge,
    rectangle_offsets,
)

HEEL, TOE, HALF_W = -0.08, 0.12, 0.05


def _pitch(theta: float) -> np.ndarray:
    """Rotation about +y by theta (toe down for theta > 0), row-major (9,)."""
    c, s = math.cos(theta), math.sin(theta)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]]).ravel()


def _one_foot(cop, pos, mat, offsets=None):
    offsets = rectangle_offsets(HEEL, TOE, HALF_W) if offsets is None else offsets
    pts = contact_points(np.array([pos], float), np.array([mat], float), offsets)
    far = pts + 9.0
    points = np.stack([pts, far], 1)
    return float(cop_margin_points(np.array([cop], float), points,
                                   np.array([[True, False]]))[0])


def test_level_foot_inside_on_edge_and_outside():
    eye = np.eye(3).ravel()
    assert _one_foot((0.0, 0.0), (0, 0, 0), eye) == pytest.approx(0.05)  # side edges nearest
    assert _one_foot((0.11, 0.0), (0, 0, 0), eye) == pytest.approx(0.01)  # 1 cm behind the toe
    assert _one_foot((0.12, 0.0), (0, 0, 0), eye) == pytest.approx(0.0, abs=1e-15)  # on it
    assert _one_foot((0.15, 0.0), (0, 0, 0), eye) == pytest.approx(-0.03)  # 3 cm beyond
    assert _one_foot((0.0, -0.07), (0, 0, 0), eye) == pytest.approx(-0.02)  # beyond the side


def test_pitched_foot_uses_the_projected_contact_points():
    # Bushes 8 mm above the sole plane; the foot pitched 0.3 rad toe-down about its sole point:
    # the toe bush projects to x = 0.12 cos θ + 0.008 sin θ (not 0.12).
    theta, r = 0.3, 0.008
    offsets = rectangle_offsets(HEEL, TOE, HALF_W) + [0.0, 0.0, r]
    toe_x = TOE * math.cos(theta) + r * math.sin(theta)
    heel_x = HEEL * math.cos(theta) + r * math.sin(theta)
    assert toe_x == pytest.approx(0.11700, abs=1e-4)  # 3 mm short of the level foot's toe
    m = _one_foot((toe_x, 0.0), (0.0, 0.0, 0.0), _pitch(theta), offsets)
    assert m == pytest.approx(0.0, abs=1e-12)  # the COP on the toe line: exactly on the edge
    assert _one_foot((toe_x + 0.002, 0.0), (0, 0, 0), _pitch(theta), offsets) == \
        pytest.approx(-0.002, abs=1e-12)
    mid = 0.5 * (toe_x + heel_x)
    assert _one_foot((mid, 0.0), (0, 0, 0), _pitch(theta), offsets) == pytest.approx(
        min(0.5 * (toe_x - heel_x), HALF_W), abs=1e-12)


def test_rolled_and_yawed_foot():
    # yaw 90°: the foot's x axis is world +y; toe points at y = pos_y + 0.12
    c = np.array([[0, -1, 0], [1, 0, 0], [0, 0, 1]], float).ravel()
    assert _one_foot((0.3, 0.1 + 0.12 - 0.004), (0.3, 0.1, 0.0), c) == pytest.approx(0.004)
    assert _one_foot((0.3 + 0.06, 0.1), (0.3, 0.1, 0.0), c) == pytest.approx(-0.01)


def test_two_feet_staggered_hull_and_flight():
    eye = np.eye(3).ravel()
    offsets = rectangle_offsets(HEEL, TOE, HALF_W)
    pos = np.array([[0.0, -0.08, 0.0], [0.25, 0.08, 0.0]])
    pts = np.stack([contact_points(pos[i:i + 1], eye[None], offsets) for i in (0, 1)], 1)
    pts = np.repeat(pts, 3, axis=0)
    cop = np.array([[0.125, 0.0], [0.125, 0.0], [0.125, 0.0]])
    contact = np.array([[True, True], [True, False], [False, False]])
    m = cop_margin_points(cop, pts, contact)
    # both feet: the hull's diagonal edges run from (0.12, −0.13) to (0.37, 0.03) and from
    # (−0.08, −0.03) to (0.17, 0.13): direction (0.25, 0.16); (0.125, 0) lies between them
    d = lambda p, a: abs((p[0] - a[0]) * 0.16 - (p[1] - a[1]) * 0.25) / math.hypot(0.25, 0.16)  # noqa: E731
    expected = min(d((0.125, 0.0), (0.12, -0.13)), d((0.125, 0.0), (-0.08, -0.03)))
    assert m[0] == pytest.approx(expected, abs=1e-12)
    # the right foot alone: (0.125, 0) is 5 mm beyond its toe line and 3 cm beyond its side
    assert m[1] == pytest.approx(-0.03, abs=1e-12)
    assert math.isnan(m[2])  # flight: no support polygon, NaN
    assert list(on_edge(m)) == [False, True, False]


def test_bush_layout_matches_the_model():
    """The contact points the margin uses are the MJCF's bush centres (sole frame)."""
    from flexbiped.model.biped import build_model, bush_offsets
    from flexbiped.params import Config

    cfg = Config()
    _, m = build_model(cfg.robot, cfg.sensors.laser, cfg.belief.z_g, cfg.sim.timestep)
    import mujoco

    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    site = m.site("right_sole").id
    R = d.site_xmat[site].reshape(3, 3)
    for k, name in enumerate(("right_bush_00", "right_bush_01", "right_bush_10",
                              "right_bush_11")):
        local = R.T @ (d.geom_xpos[m.geom(name).id] - d.site_xpos[site])
        np.testing.assert_allclose(local, bush_offsets(cfg.robot)[k], atol=1e-9)
    # and they lie 10 mm inside the 0.22 m × 0.12 m sole: the old plate margin's 9.4–9.8 mm
    r = cfg.robot
    np.testing.assert_allclose(bush_offsets(r)[3, :2],
                               [r.foot_length - r.heel_length - 0.010, r.foot_width / 2 - 0.010])
