"""The walker (issue 15): the one object a driver builds; with the stabilizer off it is the
paper's controller on the fixed pattern, bit for bit; a re-plan keeps the reference
continuous."""

import numpy as np
import pytest

from flexbiped.control.controller import Controller
from flexbiped.control.gain_sets import gain_set
from flexbiped.control.walker import Walker
from flexbiped.params import Config, with_overrides
from flexbiped.pattern.walking_pattern import WalkingPattern
from flexbiped.sim.setup import build_rig
from flexbiped.sim.walk import SETTLE, walk_reference


def _torques(cfg, walker: bool, n: int) -> np.ndarray:
    if walker:
        rig = build_rig(cfg, "gravity-aware", None, None,
                        walker=lambda c, g, m: Walker(c, g, c.gait, start=SETTLE, model=m))
    else:
        pattern = WalkingPattern(cfg.gait, cfg.belief.gravity)
        ref = walk_reference(pattern, cfg.sim.control_period, n + 10)
        rig = build_rig(cfg, "gravity-aware", ref, None, calibrate=(0.3, SETTLE - 0.1))
    out = np.zeros((n, 12))
    for k in range(n):
        rig.loop.step()
        out[k] = rig.data.ctrl
    return out


def test_walker_without_stabilizer_is_the_paper_path():
    """2.8 s: standing, the initial double support and the first single support."""
    cfg = with_overrides(Config(), {"dcm_feedback": False})
    a, b = _torques(cfg, True, 2800), _torques(cfg, False, 2800)
    np.testing.assert_array_equal(a, b)


def test_replan_keeps_the_reference_continuous():
    cfg = with_overrides(Config(), {"dcm_feedback": True})
    w = Walker(cfg, gain_set("gravity-aware", cfg), start=SETTLE, compiled=False)
    ph = next(p for p in w.pattern.phases if p.kind == "single" and p.step == 2)
    t = SETTLE + ph.t0 + 0.3
    k = round(t / w.dt)
    w._fill(t, k, ph)
    before = w.sample._buf.copy()
    old_next = w._rows[k + 1].copy()
    lx, ly = w.landings[1]
    w._replan(t, k, 2, (lx + 0.05, ly + 0.03), SETTLE + ph.t1)
    w._fill(t, k, w.pattern.phases[w._idx[k]])
    after = w.sample._buf.copy()
    # COG (plan + offset) and swing foot: position, velocity, acceleration unchanged at t
    for rows in ((0, 1, 3, 4), (6, 7, 9, 10), (12, 13)):
        np.testing.assert_allclose(after[list(rows)], before[list(rows)], atol=1e-9)
    assert w.landings[1] == pytest.approx((lx + 0.05, ly + 0.03))
    assert w.landings[-1][0] == pytest.approx(w.original_landings[-1][0] + 0.05)
    # the plan itself moved (the new pattern goes further)
    assert w._rows[k + 1][3] != pytest.approx(old_next[3], abs=1e-6)
    # the swing foot lands on the adapted target
    t1 = SETTLE + ph.t1
    k1 = round(t1 / w.dt) - 1
    w._fill(t1 - w.dt, k1, w.pattern.phases[w._idx[k1]])
    assert w.sample._buf[0] == pytest.approx(lx + 0.05, abs=1e-4)
    assert w.sample._buf[1] == pytest.approx(ly + 0.03, abs=1e-4)


def test_controller_api_unchanged():
    cfg = Config()
    w = Walker(cfg, gain_set("robust", cfg), start=SETTLE, compiled=False)
    assert isinstance(w.controller, Controller)
    assert w.options()["dcm_feedback"] is False  # the default: the paper's path
    assert w.options()["step_adaptation"] is False


def _walk(over: dict):
    from flexbiped.sim.walk import run_walk

    return run_walk(with_overrides(Config(), over), "gravity-aware")


def test_stabilizer_keeps_the_paper_gaits_vibration():
    """Issue 15's criterion: the nominal 8-step gravity-aware walk with the stabilizer on walks
    with the Δx_g band RMS within 10 % of off (measured 4.68 vs 5.45 mm; main before the
    front foot followed the lean and the reaction force acted in double support: 5.85),
    no adaptation, and
    every result states the options in force."""
    _, off, _ = _walk({"dcm_feedback": False})
    _, on, _ = _walk({"dcm_feedback": True})
    assert not off["fell"] and not on["fell"]
    band_off = off["metrics"]["dx_g_true_band_rms_m"]
    band_on = on["metrics"]["dx_g_true_band_rms_m"]
    assert band_on < 1.10 * band_off
    assert on["travelled_distance"] > 0.95 * on["planned_distance"]
    assert on["adaptations"] == []
    o = on["options"]
    assert o["dcm_feedback"] and o["dcm_phases"] == "double"
    assert off["options"]["dcm_feedback"] is False


def test_a_sideways_push_is_caught_with_the_stabilizer():
    """6 N s sideways (30 N × 0.2 s to the left) early in single support on the left foot:
    without the stabilizer the robot falls; with it (double-support DCM feedback, continuity
    at the root switch, swing height from the measured tilt) it walks on. At zero delay:
    at the default one-period delay the catch is marginal (measured with the stabilizer at
    20, 25, 27.5, 30, 32.5, 35 N: 20, 25, 27.5 and 35 N stand, 30 and 32.5 N fall; with a
    600 rad/s joint DOB instead of ``delay_design`` formula 6's 1500: only 20 and 30 N)."""
    push = {"gait.steps": 4, "push_at": 3.5, "walk_push_duration": 0.2,
            "walk_push_force": 30.0, "walk_push_direction": "y", "sim.sensor_delay": 0.0}
    _, off, _ = _walk({**push, "dcm_feedback": False})
    _, on, _ = _walk({**push, "dcm_feedback": True})
    assert off["fell"]
    assert not on["fell"]
    assert on["travelled_distance"] > 0.95 * on["planned_distance"]


def test_step_adaptation_moves_the_steps_of_a_pushed_walk():
    """With adaptation on, a 10 N s forward push early in single support moves the next
    landing forward (capture-point stepping), within the limits, and the swing foot is
    re-targeted; the landings after it translate with it."""
    push = {"gait.steps": 4, "push_at": 3.5, "walk_push_duration": 0.2,
            "walk_push_force": 50.0, "walk_push_direction": "x", "dcm_feedback": True,
            "step_adaptation": True}
    _, on, _ = _walk(push)
    assert on["adaptations"]
    first = on["adaptations"][0]
    j = first["step"]
    planned = on["landings_planned"][j - 1]
    assert first["landing"][0] > planned[0] + 0.02  # forward
    p = Config().balance
    for a in on["adaptations"]:
        dx = a["landing"][0] - on["landings_planned"][a["step"] - 1][0]
        assert abs(dx) <= p.max_adaptation + 1e-9
    assert on["options"]["step_adaptation"] is True


def _front_foot_contact(cols: dict, pattern, start: float) -> list[tuple[float, float]]:
    """For each double support between two steps, from the true bush forces of the front
    foot (the one that just landed): (time from the phase's start until it carries 20 N [s],
    its mean load over the first 0.2 s [N])."""
    t = cols["t"]
    out = []
    for ph in pattern.phases[2:-1]:
        if ph.kind != "double":
            continue
        t0, t1 = ph.t0 + start, ph.t1 + start
        fz = cols[f"{ph.swing}_fz"]
        m = (t >= t0) & (t < t1)
        hit = m & (fz > 20.0)
        first = float(t[hit][0] - t0) if hit.any() else t1 - t0
        out.append((first, float(fz[m & (t < t0 + 0.2)].mean())))
    return out


def test_front_foot_meets_the_floor_sooner_in_double_support():
    """The cause behind the lost backward pushes (``params.balance``): the robot leans back on
    the rear hinge at touchdown and the front foot, held at its landing in the rear foot's
    rigid frame, hovers. Following the measured lean down, it meets the floor sooner and
    carries more of the first half of every double support of the nominal 8-step walk
    (measured: first 20 N after 0.03–0.23 s → 0.02–0.12 s; mean load over the first 0.2 s
    0–37 N, zero in three of seven → 40–50 N), and the vibration is no worse (5.85 →
    5.41 mm) — measured with the reaction force faded out in double support (the
    default); with it acting there the nominal walk needs the front foot down (it fell
    without: the walker applies it only with the front foot following the lean)."""
    runs = {}
    for on in (False, True):
        cols, s, pattern = _walk({"dcm_feedback": True, "front_foot_follows_lean": on,
                                  "double_support_reaction": False})
        assert not s["fell"]
        runs[on] = (np.array(_front_foot_contact(cols, pattern, SETTLE)),
                    s["metrics"]["dx_g_true_band_rms_m"])
    (off, band_off), (on, band_on) = runs[False], runs[True]
    print(f"\nfront foot (first 20 N [s], mean N over 0.2 s): off {np.round(off, 3).tolist()}"
          f"\non {np.round(on, 3).tolist()}; band RMS {band_off * 1e3:.2f} → "
          f"{band_on * 1e3:.2f} mm")
    assert len(on) == 7
    assert off[:, 0].max() > 0.2 and (off[:, 1] < 5.0).sum() >= 2  # the hover, without
    assert on[:, 0].max() < 0.15
    assert on[:, 1].min() > 30.0
    assert band_on < 1.02 * band_off


#: A representative subset of ``examples/push_table.py`` (gravity-aware, stabilizer on, 4
#: steps, 0.2 s pushes at the table's phase times): cells the final code survives.
SURVIVED = {
    "early_ss_fwd_10": (3.5, 50.0, "x"), "late_ss_fwd_10": (3.95, 50.0, "x"),
    "late_ds_back_10": (4.45, -50.0, "x"), "early_ds_fwd_10": (4.25, 50.0, "x"),
    "early_ss_side_6": (3.5, 30.0, "y"), "late_ss_side_6": (3.95, 30.0, "y"),
    "early_ds_side_6": (4.25, 30.0, "y"), "late_ds_side_6": (4.45, 30.0, "y"),
}
#: ... and cells still lost (issue 15's target not met there): strict xfail, so that a fix
#: shows up.
LOST = {"late_ss_back_10": (3.95, -50.0, "x"), "early_ds_back_10": (4.25, -50.0, "x")}


def _pushed(at: float, force: float, axis: str, over: dict | None = None) -> dict:
    push = {"gait.steps": 4, "push_at": at, "walk_push_duration": 0.2,
            "walk_push_force": force, "walk_push_direction": axis, "dcm_feedback": True}
    return _walk({**push, **(over or {})})[1]


@pytest.mark.slow
@pytest.mark.parametrize("case", sorted(SURVIVED))
def test_push_table_subset_survived(case):
    s = _pushed(*SURVIVED[case])
    assert not s["fell"], s["fall_reason"]
    assert s["travelled_distance"] > 0.9 * s["planned_distance"]


@pytest.mark.slow
@pytest.mark.parametrize("case", sorted(LOST))
@pytest.mark.xfail(strict=True, reason="backward pushes late in single / early in double "
                   "support: with the lift-off held the robot still rolls laterally "
                   "(params.balance)")
def test_push_table_subset_still_lost(case):
    assert not _pushed(*LOST[case])["fell"]


@pytest.mark.slow
def test_backward_push_late_in_double_support_needs_the_front_foot_down():
    """10 N s backward late in double support: lost with the front foot held at its landing
    height (the table had 4.5 N s there), caught with it following the lean (12.5 N s)."""
    assert _pushed(4.45, -50.0, "x", {"front_foot_follows_lean": False})["fell"]
    assert not _pushed(4.45, -50.0, "x")["fell"]


@pytest.mark.slow
def test_lift_off_hold_catches_a_backward_push_late_in_single_support():
    """8 N s backward late in single support (the table had 7.5 N s there): lost with the
    lift-off on time — the front foot carries nothing through the double support and the
    robot rolls over the new sole's outer edge — caught with the double support extended by
    the robot's lag behind the schedule (``control.balance.lift_off_hold``). The nominal
    walk holds no lift-off: its DCM is 6–19 mm behind the front ankle there."""
    late = (3.95, -40.0, "x")
    assert _pushed(*late, {"lift_off_hold": False})["fell"]
    s = _pushed(*late)
    assert not s["fell"]
    assert s["lift_off_holds"][0]["step"] == 2
    assert all(0.0 < h["extension_s"] <= 0.4 for h in s["lift_off_holds"])
    nominal = _walk({"gait.steps": 4, "dcm_feedback": True})[1]
    assert not nominal["fell"] and nominal["lift_off_holds"] == []


@pytest.mark.slow
def test_ten_newton_seconds_late_in_single_support_need_the_sole_roll_too():
    """10 N s there: caught only with the lift-off held *and* the front foot following the
    rear sole's roll onto its heel (``balance.front_foot_sole_roll`` 0.12 rad; off by
    default, as it loses 10 N s backward early in single support: ``params.balance``)."""
    late = (3.95, -50.0, "x")
    roll = {"front_foot_sole_roll": 0.12}
    assert _pushed(*late)["fell"]
    assert _pushed(*late, {**roll, "lift_off_hold": False})["fell"]
    assert not _pushed(*late, roll)["fell"]
