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
    with the Δx_g band RMS within 10 % of off (measured 5.85 vs 5.45 mm), no adaptation, and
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
