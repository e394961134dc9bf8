"""The tilt Kalman filter (control.estimation.tilt_filter) on synthetic signals with known
truth: a tilt with known deflection, a gyro bias recovered, lasers lost."""

import math

import numpy as np
import pytest

from flexbiped.control.estimation.tilt_filter import TiltFilter
from flexbiped.params.sensors import ImuParams

DT = 0.001
IMU = ImuParams()
SIG_G = IMU.gyro_noise_density / math.sqrt(DT)  # per-sample gyro noise [rad/s]
SIG_L = 50e-6 / math.sqrt(12) / 0.4  # laser quantisation over a 0.4 m lever [rad]


def _signals(n, bias=0.01, seed=0, amp=2e-3, w=6.3):
    rng = np.random.default_rng(seed)
    t = np.arange(n) * DT
    dtheta = amp * np.sin(w * t)  # the deflection (truth)
    rigid_rate = 0.3 * np.cos(1.7 * t)  # what the encoders say the pelvis does
    # the gyro sees the pelvis: rigid motion + deflection rate, plus bias and noise; the
    # rate over period k is the mean over [t_k, t_{k+1}) (what integrates exactly)
    defl_rate = np.diff(amp * np.sin(w * np.r_[t, n * DT])) / DT
    gyro = rigid_rate + defl_rate + bias + SIG_G * rng.standard_normal(n)
    laser = dtheta + SIG_L * rng.standard_normal(n)
    return t, dtheta, rigid_rate, gyro, laser


def _filter():
    return TiltFilter(DT, IMU.gyro_noise_density, IMU.gyro_bias_walk, IMU.gyro_bias_sigma)


def test_tilt_with_known_deflection_and_bias_recovered():
    n = 20000
    t, truth, rigid, gyro, laser = _signals(n, bias=0.0123)
    f = _filter()
    est, bias = np.empty(n), np.empty(n)
    for k in range(n):
        f.update(laser[k], SIG_L ** 2)
        est[k], bias[k] = f.theta, f.bias
        f.predict(gyro[k] - rigid[k])
    late = t > 5.0
    # better than the laser alone, and far below the 2 mrad signal
    assert np.sqrt(np.mean((est[late] - truth[late]) ** 2)) < 0.8 * SIG_L
    assert bias[-1] == pytest.approx(0.0123, abs=2e-4)  # the ±1 °/s offset, recovered


def test_lasers_lost_the_gyro_carries_on():
    n = 10000
    t, truth, rigid, gyro, laser = _signals(n, bias=-0.008, seed=1)
    f = _filter()
    lost = 6000  # lasers lost at 6 s, after the bias was learned
    err = []
    for k in range(n):
        if k < lost:
            f.update(laser[k], SIG_L ** 2)
        else:
            err.append(f.theta - truth[k])
        f.predict(gyro[k] - rigid[k])
    # 4 s of gyro alone: the angle random walk, σ_g √T = 2.44e-4 · 2 = 4.9e-4 rad (1σ),
    # bounds the drift (Δx_g = ℓ Δθ: ~0.25 mm at ℓ = 0.5 m); 3σ here
    arw = IMU.gyro_noise_density * math.sqrt(4.0)
    assert np.max(np.abs(err)) < 3 * arw
    # and the filter's own σ has grown, honestly, to cover it
    assert 3 * f.sigma > np.max(np.abs(err))


def test_without_gyro_the_filter_follows_the_lasers_and_its_sigma_grows():
    f = _filter()
    for _ in range(200):
        f.update(1e-3, SIG_L ** 2)
        f.predict(None)
    assert f.theta == pytest.approx(1e-3, abs=1e-5)
    s0 = f.sigma
    for _ in range(100):
        f.predict(None)
    assert f.sigma > 5 * s0
