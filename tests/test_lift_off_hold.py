"""Step-timing adaptation (issue 15): the lift-off held back (``control.balance.lift_off_hold``)
and the per-step double supports and split re-plan it needs in ``pattern.walking_pattern``."""

import math

import numpy as np
import pytest

from flexbiped.control.balance.lift_off_hold import LiftOffHold
from flexbiped.params import Config, GaitParams
from flexbiped.pattern.walking_pattern import WalkingPattern

HEEL = 0.09  # the robot's hinge-to-heel length [m] (params.robot)


def test_trigger_margin_is_the_ankle_share_of_the_heel():
    h = LiftOffHold(HEEL, 0.5, 0.1, 0.4)
    assert h.extension(2, 0.375 - 0.044, 0.375) == 0.0  # 44 mm behind: inside f h = 45 mm
    assert h.extension(2, 0.375 - 0.046, 0.375) == pytest.approx(0.1)
    assert h.held == {2: pytest.approx(0.1)}


def test_extensions_are_bounded_per_step():
    h = LiftOffHold(HEEL, 0.5, 0.1, 0.25)
    got = [h.extension(3, 0.0, 0.2) for _ in range(4)]
    np.testing.assert_allclose(got, [0.1, 0.1, 0.05, 0.0])
    assert h.extension(4, 0.0, 0.2) == pytest.approx(0.1)  # another step: its own bound


def test_behind_schedule_takes_the_lag_once():
    h = LiftOffHold(HEEL, 0.5, 0.1, 0.4)
    assert h.behind_schedule(2, -0.040, 0.33) == 0.0  # within the margin
    assert h.behind_schedule(2, -0.066, 0.33) == pytest.approx(0.2)  # 66 mm at 0.33 m/s
    assert h.behind_schedule(2, -0.066, 0.33) == 0.0  # once per step
    assert h.extension(2, 0.0, 0.2) == pytest.approx(0.1)  # the lift-off check: 0.1 more
    assert h.extension(2, 0.0, 0.2) == pytest.approx(0.1)
    assert h.extension(2, 0.0, 0.2) == 0.0  # 0.4 s reached


def _gait(**kw) -> GaitParams:
    return Config().gait.model_copy(update={"steps": 4, **kw})


def test_per_step_double_supports_set_the_timeline():
    g = _gait()
    p = WalkingPattern(g, double_supports=[0.4, 0.65, 0.4])
    ds = [ph.t1 - ph.t0 for ph in p.phases if ph.kind == "double"]
    np.testing.assert_allclose(ds, [g.first_double_support, 0.4, 0.65, 0.4,
                                    g.final_double_support])
    ref = WalkingPattern(g)
    assert p.duration == pytest.approx(ref.duration + 0.25)
    # the default list is the gait's
    same = WalkingPattern(g, double_supports=[g.double_support] * 3)
    t = np.linspace(0.0, ref.duration, 2001)
    np.testing.assert_array_equal(same.sample_many(t)[0], ref.sample_many(t)[0])
    with pytest.raises(ValueError, match="double-support"):
        WalkingPattern(g, double_supports=[0.4, 0.4])
    with pytest.raises(ValueError, match="double-support"):
        WalkingPattern(g, double_supports=[0.4, -0.1, 0.4])


def test_single_supports_stay_lipm_with_a_longer_double_support():
    """Eq. (30) on the single-support COG returns the support ankle, extended or not."""
    p = WalkingPattern(_gait(), double_supports=[0.4, 0.7, 0.4])
    for ph in p.phases:
        if ph.kind != "single":
            continue
        t = np.linspace(ph.t0 + 0.01, ph.t1 - 0.01, 50)
        rows, _ = p.sample_many(t)
        np.testing.assert_allclose(rows[:, 21], ph.support_xy[0], atol=1e-9)


def test_split_re_plan_starts_from_the_given_state_and_stays_c2():
    """The held lift-off's re-plan: the double support after step 2 continues at t_s from
    the old plan's state, and the new pattern is C² there (position, velocity,
    acceleration continuous across the split, checked by finite differences)."""
    g = _gait()
    old = WalkingPattern(g)
    ds2 = [ph for ph in old.phases if ph.kind == "double" and ph.step == 2][0]
    ts = ds2.t0 + 0.05
    r = old.sample(ts)
    state_x = (r.com_pos[0], r.com_vel[0], r.com_acc[0])
    state_y = (r.com_pos[1], r.com_vel[1], r.com_acc[1])
    new = WalkingPattern(g, double_supports=[0.4, 0.6, 0.4], split=(2, ts, state_x, state_y))
    kinds = [(ph.kind, ph.step) for ph in new.phases]
    assert kinds.count(("double", 2)) == 2
    s = new.sample(ts)
    np.testing.assert_allclose(s.com_pos[:2], r.com_pos[:2], atol=1e-12)
    np.testing.assert_allclose(s.com_vel[:2], r.com_vel[:2], atol=1e-12)
    np.testing.assert_allclose(s.com_acc[:2], r.com_acc[:2], atol=1e-12)
    h = 1e-6
    a, b = new.sample(ts - h), new.sample(ts + h)
    np.testing.assert_allclose(b.com_pos[:2] - a.com_pos[:2], 2 * h * s.com_vel[:2],
                               atol=1e-9)
    np.testing.assert_allclose(b.com_vel[:2] - a.com_vel[:2], 2 * h * s.com_acc[:2],
                               atol=1e-7)
    # the held double support moves the COG more slowly than the old one
    t_end = ds2.t1
    assert new.sample(t_end).com_pos[0] < old.sample(t_end).com_pos[0] - 0.005  # 6.5 mm
    assert math.isclose(new.duration, old.duration + 0.2)


def test_the_walk_has_a_budget():
    h = LiftOffHold(HEEL, 0.5, 0.1, 0.4, budget=0.25)
    got = [h.extension(j, 0.0, 0.2) for j in (1, 2, 3, 4)]
    np.testing.assert_allclose(got, [0.1, 0.1, 0.05, 0.0])
    assert h.behind_schedule(5, -0.2, 0.3) == 0.0
