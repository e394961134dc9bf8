"""A support switch: the new root is not yet flat, so the beams' reading jumps against the
gyro for ≈ 0.1 s; the fused estimator's bias-step monitor (``fusion_kernel.INNOV``) must not
take that for a step in the gyro bias (synthetic signals with a known bias). The rest
(``monitor_hold``) is off by default (it made the −5° ramp fall in the hand-written driver,
``fusion_kernel``); these tests check it as an option."""

from __future__ import annotations

import math

import numpy as np
import pytest
from synthetic_fusion import CFG, DT, SRC_X, SRC_Z, design_vectors, new_fusion


def _run(jump: float, step_bias: float = 0.0, n: int = 4500, bias: float = 0.004,
         hold: float = 0.3):
    """A body pitching ±10 mrad at 1.3 Hz on two beams and a gyro with a pitch ``bias``
    [rad/s] (+ ``step_bias`` from 3.6 s); the root switches right → left at 3 s and the
    beams then read ``jump`` [rad] of extra tilt, decaying with τ = 30 ms (the new root
    rocking flat). Returns (fusion, the bias estimate per period)."""
    f = new_fusion(hold)
    V = design_vectors()
    rng = np.random.default_rng(7)
    sg = CFG.sensors.imu.gyro_noise_density / math.sqrt(DT)
    t = np.arange(n) * DT
    alpha = 0.01 * np.sin(2 * math.pi * 1.3 * np.clip(t - 1.0, 0.0, None))
    rate = np.gradient(alpha, DT)
    seen = np.zeros(n)
    for k in range(n):
        extra = jump * math.exp(-(t[k] - 3.0) / 0.03) if t[k] >= 3.0 else 0.0
        d = SRC_Z - SRC_X * (alpha[k] + extra)
        d = np.round(np.array([d, d]) / 50e-6) * 50e-6
        b = bias + (step_bias if t[k] >= 3.6 else 0.0)
        gyro = np.array([0.0, rate[k] + b, 0.0]) + sg * rng.standard_normal(3)
        f.update(t[k], V, "right" if t[k] < 3.0 else "left", d, np.ones(2, dtype=bool),
                 gyro, True, np.array([0.0, 0.0, 9.81]), False, (0.0, 0.0),
                 0.3 <= t[k] < 1.0, False)
        seen[k] = f.gyro_bias
    return f, seen


def test_a_laser_jump_at_a_switch_is_no_bias_step():
    """A 6 mrad jump of the beams at the switch (as the walk's): the bias estimate stays
    within 3 mrad/s of the truth throughout (measured 1.7: the ordinary update's share of
    the jump; the monitor rests 0.3 s after a switch). Without the rest (the default) the
    monitor re-opens the bias covariance and the estimate swings by ≈ 1.4 rad/s."""
    _, seen = _run(0.006)
    assert np.max(np.abs(seen[2000:] - 0.004)) < 3e-3
    _, free = _run(0.006, hold=0.0)
    assert np.max(np.abs(free[2000:] - 0.004)) > 0.1


def test_a_bias_step_after_the_rest_is_still_learnt():
    """The ``imu-bias`` fault (+1 °/s) 0.6 s after a switch is learnt again within 0.9 s."""
    f, seen = _run(0.006, step_bias=0.0175)
    assert seen[3599] == pytest.approx(0.004, abs=1e-3)
    assert f.gyro_bias == pytest.approx(0.0215, abs=1e-3)
