"""The LIPM walking pattern: eq. (30) at the ankle, C² junctions, the gait's timings and lengths."""

import math
import time

import numpy as np
import pytest

from flexbiped.params import GaitParams
from flexbiped.pattern.lipm import lipm_omega, lipm_state, zmp
from flexbiped.pattern.walking_pattern import WalkingPattern

G = 9.81
GAITS = [
    GaitParams(),
    GaitParams(steps=1),
    GaitParams(steps=3, step_length=0.2, first_step_length=0.2, single_support=0.7,
               double_support=0.3, first_double_support=0.9, final_double_support=0.8,
               z_g=0.6, first_support="left", lateral_amplitude=0.05, foot_height=0.03),
]


@pytest.fixture(scope="module")
def wp():
    return WalkingPattern(GaitParams())


def junctions(p):
    return [ph.t0 for ph in p.phases[1:]]


def test_lipm_eq31_solves_the_pendulum():
    w = lipm_omega(0.56)
    x0, v0, p, t, h = 0.03, -0.2, 0.01, 0.37, 1e-5
    x, v, a = lipm_state(x0, v0, w, t, p)
    xp, xm = lipm_state(x0, v0, w, t + h, p)[0], lipm_state(x0, v0, w, t - h, p)[0]
    assert (xp - xm) / (2 * h) == pytest.approx(v, rel=1e-8)
    assert (xp - 2 * x + xm) / h**2 == pytest.approx(a, rel=1e-5)
    assert zmp(x, a, 0.56, 9.81) == pytest.approx(p, abs=1e-15)
    assert lipm_state(x0, v0, w, 0.0, p)[:2] == pytest.approx((x0, v0))


def test_timings(wp):
    kinds = [(ph.kind, round(ph.t1 - ph.t0, 12)) for ph in wp.phases]
    assert kinds[0] == ("double", 1.2)
    assert kinds[1:-1] == [("single", 0.8), ("double", 0.4)] * 7 + [("single", 0.8)]
    assert kinds[-1] == ("double", 1.2)
    assert wp.duration == pytest.approx(1.2 + 8 * 0.8 + 7 * 0.4 + 1.2)
    # first step 2.0 s (1.2 double + 0.8 single), then 1.2 s per step
    assert wp.phases[2].t0 == pytest.approx(2.0)
    assert [round(wp.phases[2 * k].t0 - wp.phases[2 * k - 2].t0, 12) for k in range(2, 9)] == \
        [1.2] * 7
    assert wp.sample(0.5).phase == "double" and wp.sample(1.6).phase == "single"


def test_footprints_and_lengths(wp):
    fp = wp.footprints
    assert fp[:2] == [("right", 0.0, -0.08), ("left", 0.0, 0.08)]
    assert len(fp) == 2 + 8
    xs = [x for _, x, _ in fp[2:]]
    np.testing.assert_allclose(np.diff([0.0, *xs]), [0.125] + [0.25] * 7, atol=1e-15)
    sides = [s for s, _, _ in fp[2:]]
    assert sides == ["left", "right"] * 4
    for side, _, y in fp:
        assert y == (0.08 if side == "left" else -0.08)
    assert wp.planned_distance == pytest.approx((1.625 + 1.875) / 2)


def test_rest_at_both_ends(wp):
    s0, s1 = wp.sample(0.0), wp.sample(wp.duration)
    np.testing.assert_allclose(s0.com_pos, [0, 0, 0.56], atol=1e-15)
    np.testing.assert_allclose(s1.com_pos, [wp.planned_distance, 0, 0.56], atol=1e-12)
    for s in (s0, s1):
        np.testing.assert_allclose(s.com_vel, 0, atol=1e-12)
        np.testing.assert_allclose(s.com_acc, 0, atol=1e-10)
    for t, ref in ((-3.0, s0), (wp.duration + 4.0, s1)):
        s = wp.sample(t)
        np.testing.assert_array_equal(s.com_pos, ref.com_pos)
        np.testing.assert_array_equal(s.swing_pos, ref.swing_pos)
        assert s.support == ref.support


@pytest.mark.parametrize("gait", GAITS)
def test_eq30_gives_the_support_ankle_in_single_support(gait):
    p = WalkingPattern(gait)
    k, h = gait.z_g / G, 1e-4
    lateral = p.lateral_amplitude > 0
    for ph in (ph for ph in p.phases if ph.kind == "single"):
        for t in np.linspace(ph.t0 + 2 * h, ph.t1 - 2 * h, 9):
            s = p.sample(t)
            ankle = s.support_pos[:2]
            assert s.phase == "single"
            np.testing.assert_allclose(ankle, ph.support_xy, atol=0)
            analytic = zmp(s.com_pos[:2], s.com_acc[:2], gait.z_g, G)
            assert abs(analytic[0] - ankle[0]) < 1e-12
            # independent of the analytic acceleration: central second difference of the COG
            fd = (p.sample(t + h).com_pos - 2 * s.com_pos + p.sample(t - h).com_pos) / h**2
            assert abs(s.com_pos[0] - k * fd[0] - ankle[0]) < 1e-6
            if lateral:
                assert abs(analytic[1] - ankle[1]) < 1e-12
                assert abs(s.com_pos[1] - k * fd[1] - ankle[1]) < 1e-6
            np.testing.assert_allclose(s.zmp, analytic, atol=1e-15)


def one_sided_acc(p, t, sign, h=1e-3):
    """Second derivative of the COG at t from one side only (second-order accurate)."""
    f = [p.sample(t + sign * i * h).com_pos for i in range(4)]
    return (2 * f[0] - 5 * f[1] + 4 * f[2] - f[3]) / h**2


@pytest.mark.parametrize("gait", GAITS)
def test_cog_is_c2_at_every_junction(gait):
    p = WalkingPattern(gait)
    eps = 1e-7
    for tj in junctions(p):
        a, b = p.sample(tj - eps), p.sample(tj + eps)
        assert a.phase != b.phase
        # a C² function changes by O(eps) across the junction; a jump would be O(1)
        np.testing.assert_allclose(a.com_pos, b.com_pos, atol=1e-6)
        np.testing.assert_allclose(a.com_vel, b.com_vel, atol=1e-5)
        np.testing.assert_allclose(a.com_acc, b.com_acc, atol=1e-4)
        # the one-sided second differences (second-order accurate) of the position alone, from
        # each side, agree on the acceleration: no kink in the velocity, no jump in acceleration
        left, right = one_sided_acc(p, tj, -1), one_sided_acc(p, tj, +1)
        np.testing.assert_allclose(left, right, atol=1e-3)
        np.testing.assert_allclose(right, b.com_acc, atol=1e-3)


@pytest.mark.parametrize("gait", GAITS)
def test_analytic_derivatives_match_finite_differences(gait):
    p = WalkingPattern(gait)
    h = 1e-5
    for t in np.random.default_rng(1).uniform(0, p.duration, 60):
        s, sp, sm = p.sample(t), p.sample(t + h), p.sample(t - h)
        if sp.phase != sm.phase or sp.support != sm.support:
            continue
        for pos, vel, acc in (("com_pos", "com_vel", "com_acc"),
                              ("swing_pos", "swing_vel", "swing_acc")):
            fd_v = (getattr(sp, pos) - getattr(sm, pos)) / (2 * h)
            fd_a = (getattr(sp, vel) - getattr(sm, vel)) / (2 * h)
            np.testing.assert_allclose(fd_v, getattr(s, vel), atol=1e-7)
            np.testing.assert_allclose(fd_a, getattr(s, acc), atol=1e-5)


def test_regular_steps_are_symmetric(wp):
    gait = GaitParams()
    w, A = 0.5 * gait.step_width, wp.lateral_amplitude
    for ph in wp.phases[5:-3:2]:  # single supports 3..7 (2 follows the half first step)
        assert ph.kind == "single"
        s = wp.sample(0.5 * (ph.t0 + ph.t1))
        # the COG passes over the ankle at mid single support (the least-squares outcome)
        assert abs(s.com_pos[0] - ph.support_xy[0]) < 1e-3
    for ph in wp.phases[3:-3:2]:  # single supports 2..7
        s = wp.sample(0.5 * (ph.t0 + ph.t1))
        # lateral: peak distance from the midline toward the support foot = lateral_amplitude
        assert s.com_pos[1] == pytest.approx(math.copysign(A, ph.support_xy[1]), abs=1e-12)
        assert abs(s.com_vel[1]) < 1e-12
        assert abs(ph.support_xy[1]) == w
    t = np.arange(0, wp.duration, 0.001)
    vx = np.array([wp.sample(x).com_vel[0] for x in t])
    assert vx.min() > -1e-9  # never walks backward


def test_swing_foot(wp):
    h = 0.045
    for ph in (ph for ph in wp.phases if ph.kind == "single"):
        mid = wp.sample(0.5 * (ph.t0 + ph.t1))
        assert mid.swing_pos[2] == pytest.approx(h, abs=1e-12)
        zs = [wp.sample(t).swing_pos[2] for t in np.linspace(ph.t0, ph.t1, 81)]
        assert max(zs) == pytest.approx(h, abs=1e-12) and min(zs) > -1e-12
        lo, land = wp.sample(ph.t0 + 1e-9), wp.sample(ph.t1 - 1e-9)
        np.testing.assert_allclose(lo.swing_pos, [*ph.swing_from, 0], atol=1e-9)
        np.testing.assert_allclose(land.swing_pos, [*ph.swing_to, 0], atol=1e-9)
        np.testing.assert_allclose(land.swing_vel, 0, atol=1e-6)
        after = wp.sample(ph.t1 + 1e-9)  # the double support after it holds the landed foot
        assert after.phase == "double" and after.support == ph.support
        np.testing.assert_array_equal(after.swing_pos, [*ph.swing_to, 0])
        np.testing.assert_array_equal(after.swing_vel, 0)


def test_kinematic_root_switches_at_lift_off(wp):
    s = wp.sample(0.6)  # initial double support: root right, left foot at rest
    assert (s.support, s.phase) == ("right", "double")
    np.testing.assert_array_equal(s.swing_pos, [0, 0.08, 0])
    np.testing.assert_array_equal(s.support_pos, [0, -0.08, 0])
    for ph in wp.phases[2:-1:2]:  # double supports between steps
        s = wp.sample(0.5 * (ph.t0 + ph.t1))
        assert s.support == ph.support  # still the rear foot
        assert s.swing_pos[0] > s.support_pos[0]  # the front foot
        nxt = wp.sample(ph.t1 + 1e-9)  # lift-off: the root is the foot that was in front
        assert nxt.phase == "single" and nxt.support != ph.support
        np.testing.assert_array_equal(nxt.support_pos[:2], s.swing_pos[:2])


def test_zero_lateral_amplitude_stays_sagittal():
    p = WalkingPattern(GaitParams(lateral_amplitude=0.0, steps=3))
    for t in np.linspace(0, p.duration, 200):
        s = p.sample(t)
        assert s.com_pos[1] == 0.0 and s.zmp[1] == 0.0


def test_table_columns_and_rows(wp):
    tab = wp.table()
    for c in ("t", "x_g", "y_g", "z_g", "x_f", "y_f", "z_f", "x_zmp", "y_zmp", "support",
              "phase"):
        assert c in tab
    assert len(tab["t"]) == round(wp.duration / 0.001) + 1
    np.testing.assert_allclose(np.diff(tab["t"]), 0.001, atol=1e-12)
    assert set(tab["phase"]) == {"single", "double"} and set(tab["support"]) == {"right", "left"}
    assert np.all(tab["z_g"] == 0.56)


def test_sample_is_cheap(wp):
    n = 5000
    t0 = time.perf_counter()
    for k in range(n):
        wp.sample(k * 0.002)
    per_call = (time.perf_counter() - t0) / n
    assert per_call < 50e-6  # about 8 µs here; generous for loaded CI machines


def test_jerk_and_snap_are_the_derivatives_of_the_acceleration():
    """The closed-form jerk and snap (LIPM: ω² ẋ, ω² ẍ; quintic: its 3rd and 4th derivative)
    against central differences of the pattern's own acceleration and jerk, inside every
    phase (away from its ends, where the C² pattern's jerk jumps)."""
    pat = WalkingPattern(GaitParams(steps=3))
    h = 1e-5
    checked = 0
    for ph in pat.phases:
        for u in np.linspace(0.05, 0.95, 7):
            t = ph.t0 + u * (ph.t1 - ph.t0)
            s = pat.sample(t)
            a_p, a_m = pat.sample(t + h).com_acc[:2], pat.sample(t - h).com_acc[:2]
            j_p, j_m = pat.sample(t + h).com_jerk, pat.sample(t - h).com_jerk
            np.testing.assert_allclose(s.com_jerk, (a_p - a_m) / (2 * h), atol=1e-6, rtol=1e-6)
            np.testing.assert_allclose(s.com_snap, (j_p - j_m) / (2 * h), atol=1e-5, rtol=1e-5)
            checked += 1
    assert checked == 7 * len(pat.phases)
    assert max(abs(pat.sample(t).com_snap[0]) for t in np.linspace(0, pat.duration, 500)) > 0.1
    # at rest outside the walk
    assert not pat.sample(-1.0).com_jerk.any() and not pat.sample(pat.duration + 1).com_snap.any()
