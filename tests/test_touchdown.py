"""TouchdownDetector: on synthetic swing-leg torques with a known contact force, and replayed
on a logged walk (``sim.estimation_log``) against the true bush forces of the swing foot."""

import math

import numpy as np
import pytest

from flexbiped.analysis.terrain_metrics import replay_touchdowns, true_touchdowns
from flexbiped.control.estimation.touchdown import TouchdownDetector

DT = 0.001


def _synthetic(t_contact: float, T: float, t_end: float, seed: int = 0):
    """Swing-leg load torques −Jᵀ F for a leg weight (−50 N, drifting by ±10 N as the leg
    swings), DOB noise of 0.2 N m, and from ``t_contact`` a contact force rising to 200 N
    over 20 ms; J a fixed full-rank 3×6 Jacobian. Returns the detector after the swing."""
    rng = np.random.default_rng(seed)
    J = rng.normal(0.0, 0.3, (3, 6))
    det = TouchdownDetector(DT)
    det.start_swing(0.0)
    for t in np.arange(0.0, t_end, DT):
        F = np.array([0.0, 0.0, -50.0 + 10.0 * math.sin(2.0 * t)])
        if t >= t_contact:
            F[2] += 200.0 * min(1.0, (t - t_contact) / 0.02)
            F[0] -= 30.0 * min(1.0, (t - t_contact) / 0.02)
        tau = -J.T @ F + 0.2 * rng.standard_normal(6)
        det.update(float(t), tau, J, T)
    return det


@pytest.mark.parametrize(("t_contact", "kind"), [(0.75, "on_time"), (0.40, "early"),
                                                 (0.95, "late")])
def test_synthetic_contact_found_and_classified(t_contact, kind):
    det = _synthetic(t_contact, T=0.8, t_end=1.1)
    assert det.contact
    # 20 N of a 200 N/20 ms ramp is reached 2 ms after contact, plus the 5 ms hold
    assert det.t_contact == pytest.approx(t_contact + 0.002, abs=0.002)
    assert det.counts()[kind] == 1 and sum(det.counts().values()) == 1
    assert det.force[2] > 150.0


def test_no_contact_no_touchdown_but_late():
    det = _synthetic(t_contact=9.0, T=0.8, t_end=1.1)
    assert not det.contact and det.counts() == {"early": 0, "late": 1, "on_time": 0}


@pytest.fixture(scope="module")
def flat_walk():
    from flexbiped.params import Config, with_overrides
    from flexbiped.sim.estimation_log import run_walk_logged

    cfg = with_overrides(Config(), {"gait.steps": 4})
    return run_walk_logged(cfg, "gravity-aware")


def test_replayed_on_a_walk_against_the_true_contact_force(flat_walk):
    """Every true touchdown (the swing foot's bush forces > 20 N for 5 ms, after it had left
    the floor) is found within 0–8 ms, none before it, and each is counted early / late /
    on time as its true time is (measured: 1–4 ms after the truth)."""
    cols, summary, internals = flat_walk
    assert not summary["fell"]
    planned = internals["t_touchdown_planned"]
    truth = true_touchdowns(cols, planned)
    det, found = replay_touchdowns(cols, internals)
    pairs = [(a, b) for a, b in zip(truth, found, strict=True) if math.isfinite(a)]
    assert len(pairs) >= 3
    for a, b in pairs:
        assert 0.0 <= b - a <= 0.008, (a, b)
    assert all(math.isnan(b) for a, b in zip(truth, found, strict=True) if math.isnan(a))
    # the counts classify as the truth does (with the stabilizer on, the default),
    # the second touchdown of this walk comes 143 ms after the plan: late)
    expect = {"early": 0, "late": 0, "on_time": 0}
    for T, a in zip(planned, truth, strict=True):
        if math.isfinite(a):
            expect["early" if a < T - det.early_margin else
                   "late" if a > T + det.late_margin else "on_time"] += 1
    assert det.counts() == expect
    assert {k: summary["touchdowns"][k] for k in expect} == expect  # what the JSON states
    assert summary["touchdowns"]["true_found"] == len(pairs)


# -- the touchdown-ended swing (control.swing) ------------------------------------------------
from flexbiped.control.swing import CLEARANCE, RISE, X_END, TerrainSwing, blend  # noqa: E402


def test_blend_ends_and_derivatives_by_finite_differences():
    assert blend(0.0) == (0.0, 0.0, 0.0) and blend(1.0) == (1.0, 0.0, 0.0)
    assert blend(-1.0)[0] == 0.0 and blend(2.0)[0] == 1.0 and blend(0.5)[0] == 0.5
    h = 1e-6
    for s in (0.1, 0.37, 0.8):
        b, db, ddb = blend(s)
        assert db == pytest.approx((blend(s + h)[0] - blend(s - h)[0]) / (2 * h), rel=1e-6)
        assert ddb == pytest.approx((blend(s + h)[1] - blend(s - h)[1]) / (2 * h), rel=1e-5)


def _buf_at(ts, t, single=True, origin=(0.0, 0.0), move=((0.0, 0.0), (0.5, 0.0))):
    """The reshaped reference at t over a flat-floor pattern of zero height (x, y as the
    pattern's rest-to-rest move would give them)."""
    buf = np.zeros(25)
    s = min(max((t - ts.t0) / ts.T_ss, 0.0), 1.0)
    b = blend(s)[0]
    buf[0] = move[0][0] + (move[1][0] - move[0][0]) * b
    ts.shape(t, buf, single, origin)
    return buf


@pytest.mark.parametrize(("z0", "h"), [(0.0, 0.0), (-0.02, 0.0), (0.0, 0.02), (0.02, -0.01)])
def test_swing_starts_at_the_foot_and_lands_on_the_ground(z0, h):
    """z_ref = z₀ at lift-off, h at the planned touchdown, its rate the derivative of its
    position (central differences), whatever the direction."""
    ts = TerrainSwing(DT)
    ts.lift_off(0.0, 1, z0, h, T=0.8, T_ss=0.8, move=((0.0, 0.0), (0.5, 0.0)))
    assert _buf_at(ts, 0.0)[2] == pytest.approx(z0, abs=1e-12)
    assert _buf_at(ts, 0.8 - 1e-9)[2] == pytest.approx(h, abs=1e-9)
    for t in (0.1, 0.3, 0.55):
        d = 1e-5
        v = (_buf_at(ts, t + d)[2] - _buf_at(ts, t - d)[2]) / (2 * d)
        assert _buf_at(ts, t)[8] == pytest.approx(v, rel=1e-4, abs=1e-9)


def test_a_swing_up_over_an_edge_rises_before_it_moves():
    """Onto ground ≥ 1 cm higher across a mapped edge the foot reaches the landing height
    plus CLEARANCE by RISE of the swing and only then leaves its start in x (its toe clears
    the riser); it is over the landing at X_END, still CLEARANCE up, and lands at h."""
    ts = TerrainSwing(DT)
    ts.lift_off(0.0, 1, -0.02, 0.0, T=0.8, T_ss=0.8, move=((0.0, 0.0), (0.5, 0.0)))
    ts.edge = 0.02
    b = _buf_at(ts, RISE * 0.8)
    assert b[2] == pytest.approx(CLEARANCE, abs=1e-12) and b[0] == pytest.approx(0.0, abs=1e-12)
    b = _buf_at(ts, X_END * 0.8)
    assert b[0] == pytest.approx(0.5, abs=1e-12) and b[2] >= CLEARANCE - 1e-12
    assert _buf_at(ts, 0.8 - 1e-9)[2] == pytest.approx(0.0, abs=1e-9)
    for t in (0.1, 0.3, 0.55, 0.7):  # z's rate and acceleration are its derivatives
        d = 1e-5
        v = (_buf_at(ts, t + d)[2] - _buf_at(ts, t - d)[2]) / (2 * d)
        a = (_buf_at(ts, t + d)[8] - _buf_at(ts, t - d)[8]) / (2 * d)
        assert _buf_at(ts, t)[8] == pytest.approx(v, rel=1e-4, abs=1e-9)
        assert _buf_at(ts, t)[14] == pytest.approx(a, rel=1e-4, abs=1e-6)


def test_a_swing_down_over_an_edge_moves_before_it_drops():
    """Onto ground 2 cm lower across a mapped edge: forward first (over the landing by X_END,
    never below the start height until then: the heel clears the upper level), drop after."""
    ts = TerrainSwing(DT)
    ts.lift_off(0.0, 1, 0.0, -0.02, T=0.8, T_ss=0.8, move=((0.0, 0.0), (0.5, 0.0)))
    ts.edge = -0.02
    zs = [_buf_at(ts, t)[2] for t in np.arange(0.0, X_END * 0.8, 0.01)]
    assert min(zs) >= -1e-12
    assert _buf_at(ts, X_END * 0.8)[0] == pytest.approx(0.5, abs=1e-12)
    assert _buf_at(ts, 0.8 - 1e-9)[2] == pytest.approx(-0.02, abs=1e-9)


def test_without_an_edge_the_flat_profile_is_kept():
    """A ramp's 1.3 cm between start and landing (no edge on the map): no rise-first."""
    ts = TerrainSwing(DT)
    ts.lift_off(0.0, 1, -0.013, 0.0, T=0.8, T_ss=0.8, move=((0.0, 0.0), (0.5, 0.0)))
    ts.edge = 0.003
    b = _buf_at(ts, 0.4)
    assert b[0] == pytest.approx(0.25, abs=1e-12) and b[2] == pytest.approx(-0.0065, abs=1e-12)


def _contact_swing(t_contact, t_end=1.3, descend=0.1, hold_xy=False, z0=0.0):
    """A TerrainSwing fed the synthetic torques of ``_synthetic`` (contact at t_contact),
    the foot measured at the reference it is given (a perfect swing law) until it touches."""
    rng = np.random.default_rng(0)
    J = rng.normal(0.0, 0.3, (3, 6))
    ts = TerrainSwing(DT, descend_speed=descend)
    ts.hold_early_xy = hold_xy
    ts.lift_off(0.0, 1, z0, 0.0, T=0.8, T_ss=0.8)
    trace = []
    for t in np.arange(0.0, t_end, DT):
        buf = _buf_at(ts, float(t), single=t < 0.8, origin=(1.0, 0.0))
        F = np.array([0.0, 0.0, -50.0])
        if t >= t_contact:
            F[2] += 200.0 * min(1.0, (t - t_contact) / 0.02)
        ts.update(float(t), -J.T @ F, J, (buf[0] - 1.0, buf[1], buf[2]))
        trace.append((float(t), buf[0], buf[2], buf[8]))
    return ts, np.array(trace)


def test_early_touchdown_holds_the_foot_where_it_touched():
    """With ``hold_early_xy`` (off by default) all of the foot stays where it touched."""
    ts, tr = _contact_swing(0.45, hold_xy=True)
    assert ts.counts()["early"] == 1 and ts.landed and ts.hold_xy
    t_c = ts.events[0][0]
    after = tr[tr[:, 0] > t_c + 0.002]
    # held: x (world = support + origin) and z constant from the contact on, at rest
    assert np.ptp(after[:, 1]) == 0.0 and np.ptp(after[:, 2]) == 0.0
    assert after[0, 1] == pytest.approx(ts.landing[0] + 1.0)
    before = tr[tr[:, 0] < t_c]
    # where it was at the contact (the plan goes on to x = 0.5): 10 cm short
    assert after[0, 1] == pytest.approx(before[-1, 1], abs=3e-3) and after[0, 1] < 0.4


def test_early_touchdown_high_holds_the_height_and_goes_on_in_x():
    """By default an early touchdown well above the planned landing (here ≈ 3 cm, a swing
    down from 6 cm) holds the foot's height while x, y go on along the plan to the landing."""
    ts, tr = _contact_swing(0.45, z0=0.06)
    assert ts.counts()["early"] == 1 and ts.landed and not ts.hold_xy
    t_c = ts.events[0][0]
    after = tr[tr[:, 0] > t_c + 0.002]
    assert np.ptp(after[:, 2]) == 0.0 and after[0, 2] > 0.02
    assert after[-1, 1] == pytest.approx(0.5, abs=1e-9)


def test_touchdown_near_the_plan_follows_the_plans_descent():
    """A touchdown within ``hold_above`` of the planned landing (less the lean) is the
    landing: the foot follows the plan down to it (pressing onto the ground, as on the
    level floor), and the COG height and the next start use the planned landing."""
    ts, tr = _contact_swing(0.79)
    t_c = ts.events[0][0]
    assert ts.landing[2] < ts.hold_above and not ts._held_up()
    after = tr[tr[:, 0] > t_c + 0.002]
    assert after[-1, 2] == pytest.approx(0.0, abs=1e-12)
    assert ts.z_landed == 0.0


def test_scrape_re_arms_the_detector():
    """A touchdown the walker calls a scrape: the swing goes on and the next contact (after
    the detector's blank) is the landing; the scrape is counted."""
    rng = np.random.default_rng(0)
    J = rng.normal(0.0, 0.3, (3, 6))
    ts = TerrainSwing(DT)
    ts.lift_off(0.0, 1, 0.0, 0.0, T=0.8, T_ss=0.8)
    kinds = []
    for t in np.arange(0.0, 0.9, DT):
        F = np.array([0.0, 0.0, -50.0 + (200.0 if 0.5 <= t < 0.52 or t >= 0.7 else 0.0)])
        k = ts.update(float(t), -J.T @ F, J, (0.0, 0.0, 0.0))
        if k is not None:
            kinds.append((round(float(t), 3), k))
            if len(kinds) == 1:
                ts.scrape(float(t))
    assert [k for _, k in kinds] == ["early", "on_time"] and kinds[1][0] >= 0.7
    assert ts.counts()["scrape"] == 1 and ts.landed


def test_a_held_touchdown_that_loses_its_load_is_no_landing():
    """A touchdown 3 cm above the planned landing (held there) whose load vanishes within
    ``confirm`` (a 15 ms pulse: the swing's own deceleration, not the ground) is withdrawn
    as ``unloaded``; the swing goes on and the lasting contact at 0.7 s is the landing."""
    rng = np.random.default_rng(1)
    J = rng.normal(0.0, 0.3, (3, 6))
    ts = TerrainSwing(DT)
    ts.lift_off(0.0, 1, 0.0, 0.0, T=0.8, T_ss=0.8)
    kinds = []
    for t in np.arange(0.0, 0.9, DT):
        F = np.array([0.0, 0.0, -50.0 + (200.0 if 0.5 <= t < 0.515 or t >= 0.7 else 0.0)])
        k = ts.update(float(t), -J.T @ F, J, (0.0, 0.0, 0.03))
        if k is not None:
            kinds.append(k)
    assert kinds == ["early", "on_time"] and ts.landed and ts._held_up()
    assert ts.counts()["unloaded"] == 1 and ts.events[0][2] == "unloaded"
    assert ts.events[1][0] == pytest.approx(0.7 + ts.detector.hold, abs=0.0015)


def test_late_touchdown_searches_down_at_bounded_speed_until_contact():
    ts, tr = _contact_swing(0.95)
    t_c = ts.events[0][0]
    # declared 20 N up the 200 N / 20 ms ramp (2 ms) plus the detector's 5 ms hold later
    assert ts.events[0][2] == "late" and t_c == pytest.approx(0.957, abs=0.002)
    # below the planned landing by descend_speed × (t_contact − T), then held
    assert ts.landing[2] == pytest.approx(-0.1 * (t_c - 0.8), abs=2e-3)
    search = tr[(tr[:, 0] > 0.8) & (tr[:, 0] < t_c)]
    assert np.all(np.diff(search[:, 2]) <= 0.0) and np.all(search[:, 3] >= -0.1 - 1e-12)
    assert np.ptp(tr[tr[:, 0] > t_c + 0.002][:, 2]) == 0.0


def test_no_ground_within_the_limits_holds_the_foot_and_says_lost():
    ts, tr = _contact_swing(9.0, t_end=1.3, descend=0.5)
    assert ts.counts()["lost"] == 1
    assert tr[:, 2].min() == pytest.approx(-ts.max_extension, abs=1e-12)


def test_cog_height_reaches_the_landed_foot_continuously():
    ts = TerrainSwing(DT)
    assert ts.cog_height(0.5, 0.0, 0.4) == (0.0, 0.0, 0.0)  # nothing landed yet
    ts.lift_off(0.0, 1, 0.0, 0.0, T=0.8, T_ss=0.8)
    ts.landing, ts.landed = (0.25, 0.16, 0.02), True
    assert ts.cog_height(0.8, 0.8, 0.4) == (0.0, 0.0, 0.0)
    assert ts.cog_height(1.2 - 1e-12, 0.8, 0.4) == pytest.approx((0.02, 0.0, 0.0), abs=1e-9)


def test_walker_with_touchdown_ended_swings_walks_the_level_floor():
    """balance.terrain_swing on the level floor (stabilizer on, no ground estimator): 8/8
    steps, ≥ 90 % of the plan, every touchdown detected and in the JSON (measured on this
    commit: 8/8, 98.3 %, 8 on time)."""
    from flexbiped.params import Config, with_overrides
    from flexbiped.sim.walk import run_walk

    cfg = with_overrides(Config(), {"dcm_feedback": True, "balance.terrain_swing": True})
    _, s, _ = run_walk(cfg, "gravity-aware")
    assert not s["fell"] and s["steps_completed"] == 8
    assert s["travelled_distance"] / s["planned_distance"] >= 0.9
    td = s["touchdowns"]
    assert td["early"] + td["late"] + td["on_time"] == 8 and td["lost"] == 0


def _late_landing_cog(follow: bool, t_contact: float = 1.0):
    """The COG rise per period over the double support [0.8, 1.2] s of a swing that touches
    down late at ``t_contact`` (the search below the plan at 0.1 m/s)."""
    rng = np.random.default_rng(0)
    J = rng.normal(0.0, 0.3, (3, 6))
    ts = TerrainSwing(DT)
    ts.cog_follows_search = follow
    ts.lift_off(0.0, 1, 0.0, 0.0, T=0.8, T_ss=0.8)
    z = []
    for t in np.arange(0.0, 1.2, DT):
        buf = _buf_at(ts, float(t), single=t < 0.8, origin=(1.0, 0.0))
        F = np.array([0.0, 0.0, -50.0 + (200.0 if t >= t_contact else 0.0)])
        ts.update(float(t), -J.T @ F, J, (buf[0] - 1.0, buf[1], buf[2]))
        if t >= 0.8:
            z.append(ts.cog_height(float(t), 0.8, 0.4)[0])
    return ts, np.array(z)


def test_cog_follows_the_late_search_and_does_not_step_at_the_landing():
    """Without ``cog_follows_search`` the COG rise jumps at a late landing by the landed
    depth × b(σ) (here −0.02 m × b(0.5) = −10 mm in one period); with it the largest change
    per period is the search's 0.1 m/s × b ≤ 0.1 mm plus the blend's own slope."""
    ts, z_off = _late_landing_cog(False)
    assert ts.counts()["late"] == 1 and ts.landing[2] == pytest.approx(-0.02, abs=2e-3)
    assert np.max(np.abs(np.diff(z_off))) > 0.008
    ts, z_on = _late_landing_cog(True)
    assert np.max(np.abs(np.diff(z_on))) < 2e-4
    assert z_on[-1] == pytest.approx(ts.landing[2], abs=1e-4)


def test_cog_follows_search_is_a_config_switch_in_the_options():
    """``balance.terrain_cog_follows_search`` reaches the walker's TerrainSwing and its
    options (off by default, on only with ``terrain_swing``)."""
    from flexbiped.control.gain_sets import gain_set
    from flexbiped.control.walker import Walker
    from flexbiped.params import Config, with_overrides
    for on in (False, True):
        cfg = with_overrides(Config(), {"balance.terrain_swing": True, "dcm_feedback": True,
                                        "balance.terrain_cog_follows_search": on})
        w = Walker(cfg, gain_set("gravity-aware", cfg), compiled=False)
        assert w.terrain.cog_follows_search is on
        assert w.options()["terrain_cog_follows_search"] is on
    assert TerrainSwing(DT).cog_follows_search is False
