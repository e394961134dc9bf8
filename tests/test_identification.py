"""Identification of the two-mass model from a free response: known K, D are recovered."""

import math

import numpy as np
import pytest
from scipy.signal import lsim

from flexbiped.analysis.identification import fit_free_response, fit_from_csv
from flexbiped.errors import ConfigError, FlexbipedError
from flexbiped.log.csv_log import write_csv

M = 30.0
Q = 50e-6  # the lasers' quantization [m]


def free_response(K, D, x0=-4e-3, v0=0.0, T=6.0, dt=1e-3):
    """Analytic solution of M ẍ + D ẋ + K x = 0 (underdamped), x(0) = x0, ẋ(0) = v0."""
    t = np.arange(0.0, T, dt)
    s = D / (2 * M)
    wd = math.sqrt(K / M - s**2)
    return t, np.exp(-s * t) * (x0 * np.cos(wd * t) + (v0 + s * x0) / wd * np.sin(wd * t))


def measured(x, rng, noise=20e-6, offset=0.3e-3, drift=0.0, t=None):
    """What the lasers would report: offset, drift, noise, 50 µm quantization."""
    y = x + offset + (drift * t if t is not None else 0) + noise * rng.standard_normal(x.size)
    return np.round(y / Q) * Q


@pytest.mark.parametrize("K, D", [(1200, 30), (800, 60), (2500, 15), (1200, 100), (400, 8)])
def test_recovers_known_K_D(K, D):
    rng = np.random.default_rng(int(K + D))
    t, x = free_response(K, D)
    fit = fit_free_response(t, measured(x, rng, drift=0.1e-3, t=t), M, t_start=0.0)
    assert fit.K_g == pytest.approx(K, rel=0.01)
    assert fit.D_g == pytest.approx(D, rel=0.05)
    assert fit.omega_n == pytest.approx(math.sqrt(K / M), rel=0.005)
    assert fit.zeta == pytest.approx(D / (2 * math.sqrt(K * M)), rel=0.05)
    assert fit.offset == pytest.approx(0.3e-3, abs=30e-6)
    assert fit.trend == pytest.approx(0.1e-3, abs=30e-6)
    assert fit.r_squared > 0.99 and fit.rms_residual < 40e-6  # noise ⊕ quantization ≈ 25 µm
    assert fit.t_start == 0.0 and fit.n_samples == t.size


def test_push_release_record_finds_the_release():
    """A Fig. 3 record: rest, a 15 N backward push held 0.5 s, release, free ringing.
    The window is found automatically and lies in the free part."""
    K, D, F = 1200.0, 30.0, -15.0
    t = np.arange(0.0, 8.0, 1e-3)
    force = np.where((t >= 1.0) & (t < 1.5), F, 0.0)
    _, x, _ = lsim(([1.0], [M, D, K]), force, t)
    y = measured(x, np.random.default_rng(1), t=t)
    fit = fit_free_response(t, y, M)
    assert 1.5 <= fit.t_start < 2.5  # after the release, within a cycle
    assert fit.K_g == pytest.approx(K, rel=0.01) and fit.D_g == pytest.approx(D, rel=0.1)
    assert fit.curve(np.array([fit.t_start]))[0] == pytest.approx(y[t >= fit.t_start][0],
                                                                  abs=3 * Q)


def test_long_push_release_found_too():
    """Held for 3 s, the push's first overshoot is the largest excursion; the push, its
    overshoot and the hold stay on one side of the final value, so the automatic window still
    starts after the release, and agrees with the fit from the true release time."""
    K, D, F = 1200.0, 30.0, -15.0
    t = np.arange(0.0, 10.0, 1e-3)
    _, x, _ = lsim(([1.0], [M, D, K]), np.where((t >= 1) & (t < 4), F, 0.0), t)
    assert np.argmax(np.abs(x)) < 2000  # the overshoot, during the push
    given = fit_free_response(t, x, M, t_start=4.0)
    auto = fit_free_response(t, x, M)
    assert 4.0 < auto.t_start < 5.0
    for fit in (given, auto):
        assert fit.K_g == pytest.approx(K, rel=0.005) and fit.D_g == pytest.approx(D, rel=0.02)
    # a window starting inside the push is not a free response: the fit is visibly worse
    inside = fit_free_response(t, x, M, t_start=2.0, trend=False)
    assert inside.rms_residual > 100 * given.rms_residual


def test_csv_round_trip(tmp_path):
    t, x = free_response(1200, 30)
    y = measured(x, np.random.default_rng(2))
    write_csv(tmp_path / "free.csv", {"t": t, "dx_g_est": y, "other": np.zeros_like(t)})
    a = fit_from_csv(tmp_path / "free.csv", "dx_g_est", 30.0, t_start=0.0)
    b = fit_free_response(t, y, 30.0, t_start=0.0)
    assert a == b
    assert fit_from_csv(tmp_path / "free.csv", mass=15.0, t_start=0.0).K_g == pytest.approx(
        b.K_g / 2)
    with pytest.raises(ConfigError, match="no column 'dx_g_true'"):
        fit_from_csv(tmp_path / "free.csv", "dx_g_true")
    with pytest.raises(ConfigError, match="not found"):
        fit_from_csv(tmp_path / "missing.csv")


def test_refuses_no_oscillation():
    t = np.arange(0.0, 5.0, 1e-3)
    K, D = 1200.0, 600.0  # ζ = 1.6: overdamped, never swings back
    s1, s2 = [(-D + sgn * math.sqrt(D**2 - 4 * M * K)) / (2 * M) for sgn in (1, -1)]
    x = 4e-3 * (s2 * np.exp(s1 * t) - s1 * np.exp(s2 * t)) / (s2 - s1)
    with pytest.raises(FlexbipedError, match="no oscillation"):
        fit_free_response(t, x, M)
    with pytest.raises(FlexbipedError, match="no oscillation"):
        fit_free_response(t, x, M, t_start=0.0)
    flat = measured(np.zeros_like(t), np.random.default_rng(0), noise=1e-6)  # all one count
    with pytest.raises(FlexbipedError, match="no oscillation"):
        fit_free_response(t, flat, M, t_start=0.0)
    noisy = measured(np.zeros_like(t), np.random.default_rng(0), noise=100e-6)  # only noise
    with pytest.raises(FlexbipedError, match="no oscillation"):
        fit_free_response(t, noisy, M, t_start=0.0)


def test_refuses_too_few_samples():
    t, x = free_response(1200, 30)
    with pytest.raises(FlexbipedError, match="too few samples"):
        fit_free_response(t[:10], x[:10], M)
    with pytest.raises(FlexbipedError, match="too few samples in the fit window"):
        fit_free_response(t, x, M, t_start=5.99)
    with pytest.raises(FlexbipedError, match="differ in length"):
        fit_free_response(t, x[:-1], M)
    with pytest.raises(FlexbipedError, match="mass"):
        fit_free_response(t, x, -1.0)
