"""A beam that freezes (``laser-stuck-left``): the fused estimator finds it and undoes its
pull on the filters — on synthetic signals with a known truth — and the gravity-aware walk
with the fault stands for beliefs around the identified one (issue 14: never a fall by
choice; the reproduce report's row fell at 11.78 s on K_g 1192.97 N/m and stood on 1193.25).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from synthetic_fusion import CFG, DT, HALF, SRC_X, SRC_Z, design_vectors, new_fusion

from flexbiped.control.estimation import fusion_kernel as fk
from flexbiped.params import with_overrides
from flexbiped.report import sensing_runs


def _beams(alpha: float, phi: float) -> np.ndarray:
    """Beam lengths (linearised about the design) for a body pitch α and roll φ [rad]."""
    return np.array([SRC_Z - SRC_X * alpha + HALF * phi, SRC_Z - SRC_X * alpha - HALF * phi])


def _walk_like(freeze: float, n: int = 5000, bias=(0.004, -0.006), pitch_hz: float = 4.0):
    """Two beams and a biased gyro on a body pitching ±10 mrad at ``pitch_hz`` and rolling
    ±30 mrad at 0.4 Hz (the walk's sway; its pitch rate reaches 0.25 rad/s); the left beam
    holds its reading from ``freeze`` [s] on. Returns (fusion, t, true roll, est roll, the
    biases before the freeze)."""
    f = new_fusion()
    V = design_vectors()
    rng = np.random.default_rng(5)
    sg = CFG.sensors.imu.gyro_noise_density / math.sqrt(DT)
    t = np.arange(n) * DT
    on = np.clip(t - 1.0, 0.0, None)
    alpha = 0.01 * np.sin(2 * math.pi * pitch_hz * on)
    phi = 0.03 * np.sin(2 * math.pi * 0.4 * on)
    rate_a, rate_r = np.gradient(alpha, DT), np.gradient(phi, DT)
    est = np.zeros(n)
    before = None
    held = None
    for k in range(n):
        d = np.round(_beams(alpha[k], phi[k]) / 50e-6) * 50e-6
        if t[k] >= freeze:
            held = d[0] if held is None else held
            d[0] = held
        gyro = np.array([rate_r[k] + bias[1], rate_a[k] + bias[0], 0.0]) + \
            sg * rng.standard_normal(3)
        f.update(t[k], V, "right", d, np.ones(2, dtype=bool), gyro, True,
                 np.array([0.0, 0.0, 9.81]), False, (0.0, 0.0), 0.3 <= t[k] < 1.0, False)
        est[k] = f.S[fk.R_TH]
        if before is None and t[k] >= freeze - DT:
            before = (f.gyro_bias, f.roll_bias)
    return f, t, phi, est, before


@pytest.mark.parametrize("freeze", [3.0, 3.1])
def test_a_frozen_beam_leaves_neither_roll_nor_bias_behind(freeze):
    """The left beam freezes while the body pitches at up to 0.25 rad/s: it is found and
    dropped; afterwards the roll (the gyro's alone on one beam) stays within 0.6 mrad of the
    truth (the gyro's angle random walk over 2 s: 0.35 mrad) and both biases within
    0.1 mrad/s of what two beams had learnt before the freeze. Rewinding to the gyro's
    bias-corrected increments (before this test) left 3.3 and 4.1 mrad of roll and 0.17,
    0.25 mrad/s of pitch bias: the frozen beam had moved the bias through the bias-step
    monitor before it was found."""
    f, t, phi, est, (b_p, b_r) = _walk_like(freeze)
    assert f.lasers_now == 1 and f.S[fk.GATE + 5] == 1.0  # the left beam: stuck
    after = t >= freeze + 0.1
    assert np.max(np.abs(est[after] - phi[after])) < 6e-4
    assert f.gyro_bias == pytest.approx(b_p, abs=1e-4)
    assert f.roll_bias == pytest.approx(b_r, abs=1e-4)


@pytest.mark.parametrize("K_g", [1185.0, 1192.97, 1200.0])
def test_walk_with_a_stuck_beam_stands_for_beliefs_near_the_identified(K_g):
    """``--fault laser-stuck-left@5`` on the gravity-aware 8-step walk (fusion, 1 ms delay),
    on beliefs K_g 1185–1200 N/m (the identified 1192.97, D_g 29.5 N s/m): no fall, all
    steps, ≥ 90 % of the plan, the ladder stays on ``laser-imu``."""
    cfg = with_overrides(CFG, {"belief.stiffness": K_g, "belief.damping": 29.525})
    r, _ = sensing_runs.sensing_walk(cfg, "stuck_left", None, None)
    assert not r["fell"], r
    assert r["steps_completed"] == r["steps"] == 8
    assert r["travelled_distance"] >= 0.9 * r["planned_distance"]
    assert r["final_mode"] == "laser-imu" and r["safe_stop_time"] is None
    assert r["estimate_error_rms_m"] < 1.5e-3


def _one_beam_roll(seconds: float, bias_error: float) -> np.ndarray:
    """Two beams until 2 s, then the left one lost; the body sways in roll ±30 mrad at
    0.4 Hz and the roll gyro's bias moves by ``bias_error`` [rad/s] at the loss (what the
    two beams had learnt is then that far off). An accelerometer reads the true tilt plus
    white noise of 0.2 m/s² (walking accelerations the command does not predict). Returns
    the roll error (estimate − truth) [rad] per period."""
    f = new_fusion()
    V = design_vectors()
    rng = np.random.default_rng(11)
    sg = CFG.sensors.imu.gyro_noise_density / math.sqrt(DT)
    n = int(seconds / DT)
    t = np.arange(n) * DT
    phi = 0.03 * np.sin(2 * math.pi * 0.4 * np.clip(t - 1.0, 0.0, None))
    rate = np.gradient(phi, DT)
    err = np.zeros(n)
    for k in range(n):
        d = np.round(_beams(0.0, phi[k]) / 50e-6) * 50e-6
        ok = np.array([t[k] < 2.0, True])
        b = -0.006 + (bias_error if t[k] >= 2.0 else 0.0)
        gyro = np.array([rate[k] + b, 0.0, 0.0]) + sg * rng.standard_normal(3)
        acc = 9.81 * np.array([0.0, math.sin(phi[k]), math.cos(phi[k])]) + \
            0.2 * rng.standard_normal(3)
        f.update(t[k], V, "right", np.where(ok, d, np.nan), ok, gyro, True, acc, True,
                 (0.0, 0.0), 0.3 <= t[k] < 1.0, False)
        err[k] = f.S[fk.R_TH] - phi[k]
    return err


def test_one_beam_roll_is_bounded_by_the_accelerometer():
    """On one beam (``laser-imu``) the roll is the gyro's: here its bias is ≈ 0.6 mrad/s off
    after the loss (1 s of two-beam learning leaves 0.3, the bias then moves by 0.3; the
    walk's roll bias was 0.3 mrad/s off when ``laser-stuck-left@5`` hit). The gyro alone
    drifts to 18 mrad by 30 s; the accelerometer's tilt (a consider update, R = (0.05 rad)²,
    its roll offset learnt only on two beams) holds the roll within 5 mrad (measured 3.2)."""
    err = _one_beam_roll(30.0, -3e-4)
    late = slice(int(20.0 / DT), None)
    assert np.max(np.abs(err[late])) < 5e-3
