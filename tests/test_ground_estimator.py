"""GroundEstimator on synthetic beams: a known lean Δq(t) plus known ground h(x_b) under the
beams (ramps, steps, a re-rooting onto a step, bumps); the truth is the lean, l Δq."""

import math

import numpy as np
import pytest

from flexbiped.control.estimation.ground import GroundEstimator

DT = 0.001
LEVER = 0.45
T = np.arange(0.0, 6.0, DT)
X_B = 0.45 + 0.2 * T  # beam spots ahead of the support sole, walking at 0.2 m/s [m]
LEAN = 0.002 + 0.004 * np.sin(2 * math.pi * 1.0 * T)  # static + 1 Hz ringing [rad]


def _run(h, dq_ref=None, shift=None, noise=25e-6, seed=0):
    """Feed r_i = l Δq + h_i (+ noise, − a re-rooting shift); returns r − ĥ − l Δq per beam
    (the error left in eqs. 3–4's numerator) and the raw error h."""
    rng = np.random.default_rng(seed)
    est = GroundEstimator(DT)
    h = np.broadcast_to(h, (2, len(T)))
    s = np.zeros(len(T)) if shift is None else shift
    out = np.empty((2, len(T)))
    for k, t in enumerate(T):
        r = LEVER * LEAN[k] + h[:, k] - s[k] + noise * rng.standard_normal(2)
        ref = None if dq_ref is None else dq_ref[k]
        hl, hr = est.update(t, (r[0], r[1]), LEVER, ref)
        out[:, k] = r - (hl, hr) - LEVER * LEAN[k]
    return out, h - s, est


def test_flat_floor_without_reference_changes_nothing():
    err, _, est = _run(np.zeros(len(T)))
    assert est.edges == 0 and np.max(np.abs(err)) < 1.5e-4  # the noise only


@pytest.mark.parametrize("height", [0.02, -0.02, 0.01])
def test_step_edge_is_re_referenced_not_read_as_lean(height):
    """A step at x = 1.0 under the beams: uncorrected it reads as a lean of h/l for the rest of
    the run; the estimator's error stays at the noise (one edge per beam)."""
    h = np.where(X_B >= 1.0, height, 0.0)
    err, raw, est = _run(h)
    assert est.edges == 2
    assert np.max(np.abs(raw)) == pytest.approx(abs(height))
    assert np.max(np.abs(err)) < 3e-4


def test_re_rooting_onto_the_step_is_absorbed():
    """The beams cross the edge at t ≈ 2.75 s; at t = 4 s the support foot lands on the step:
    the prediction drops by H (the new sole is H higher), the ground under the beams relative
    to the sole is 0 again. Both shifts are re-referenced; the error stays at the noise."""
    H = 0.02
    h = np.where(X_B >= 1.0, H, 0.0)
    shift = np.where(T >= 4.0, H, 0.0)
    err, raw, est = _run(h, shift=shift)
    assert est.edges == 4
    assert np.max(np.abs(raw[:, T > 4.1])) < 1e-12
    assert np.max(np.abs(err)) < 3e-4


def test_ramp_needs_the_torque_reference():
    """A 5° ramp from x = 0.8 under the beams, the sole level: without a reference the error
    grows as the ramp (no edge); with the ankle-torque lean (0.5 mrad bias, 20 % of the 1 Hz
    ringing lost, as a lagging DOB might) it stays within a few mm."""
    sigma = math.tan(math.radians(5.0))
    h = sigma * np.clip(X_B - 0.8, 0.0, None)
    err0, raw, _ = _run(h)
    assert np.max(np.abs(err0)) == pytest.approx(np.max(raw), rel=1e-2)  # ≈ 0.1 m: untouched
    ref = 0.0005 + 0.002 + 0.8 * 0.004 * np.sin(2 * math.pi * T)
    err, _, est = _run(h, dq_ref=ref)
    assert est.edges == 0
    rms = float(np.sqrt(np.mean(err[:, T > 0.5] ** 2)))
    assert rms < 2.5e-3 and np.max(np.abs(err[:, T > 0.5])) < 4e-3
    assert rms < 0.05 * float(np.sqrt(np.mean(raw ** 2)))


def test_the_lean_passes_above_the_cutoff():
    """No ground, a reference that knows only the static lean: the 1 Hz ringing still reaches
    eqs. (3)–(4) through the lasers (attenuated by the complementary split at 10 rad/s:
    |s/(s + ω_c)| at 2π rad/s ≈ 0.53), the static part comes from the reference."""
    ref = np.full(len(T), 0.002)
    err, _, _ = _run(np.zeros(len(T)), dq_ref=ref)
    passed = LEVER * 0.004 * np.sin(2 * math.pi * T) + err[0]  # what the lasers hand on
    amp = float(np.sqrt(2 * np.mean(passed[T > 1.0] ** 2))) / (LEVER * 0.004)
    w = 2 * math.pi
    assert amp == pytest.approx(w / math.hypot(w, 10.0), rel=0.05)


def test_bumps_reach_the_estimate_bounded():
    """3 cm bumps of ±1 cm at 0.2 m/s (≈ 1 Hz at the beams): the jump detector stays quiet
    and the error stays within the bump height (the documented limit)."""
    h = 0.01 * np.sin(2 * math.pi * X_B / 0.15)
    err, _, est = _run(np.vstack([h, -h]), dq_ref=LEAN)
    assert est.edges == 0 and np.max(np.abs(err)) <= 0.0101


def test_corrected_readings_move_the_floor_back():
    est = GroundEstimator(DT)
    est.h = [0.02, -0.01]
    assert est.corrected((0.67, 0.70), (-1.0, -0.5)) == pytest.approx((0.69, 0.68))
