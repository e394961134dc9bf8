"""The fused deflection estimator (control.estimation.fusion) on synthetic signals with known
truth: a body tilting about the hinge with a known deflection, seen by two beams built with
exact geometry (rotated sources and beams), a gyro with a known bias, the zero reference taken
while the spring is statically loaded, one beam lost, both lost."""

import math

import numpy as np
import pytest

from flexbiped.control.estimation import fusion_kernel as fk
from flexbiped.control.estimation.fusion import DeflectionFusion, foot_masses
from flexbiped.model.biped import build_model
from flexbiped.params import Config

DT = 0.001
CFG = Config()
B = CFG.belief
_, MODEL = build_model(CFG.robot.as_designed(), CFG.sensors.laser, B.z_g, CFG.sim.timestep)
H = foot_masses(MODEL)[3]  # hinge height above the sole [m]
SRC = np.array([[0.44, 0.205, 0.63], [0.44, -0.205, 0.63]])  # rigid beam sources [m]


def _fusion(**imu):
    return DeflectionFusion(DT, 0.41, B.pendulum_length, B, CFG.sensors.imu.model_copy(
        update=imu), CFG.sensors.laser, MODEL, CFG.controller.laser_gate, 0.05)


def _rot(alpha: float, phi: float) -> np.ndarray:
    """Pitch α about +y through the hinge, then roll φ about +x."""
    ca, sa, cp, sp = math.cos(alpha), math.sin(alpha), math.cos(phi), math.sin(phi)
    Ry = np.array([[ca, 0, sa], [0, 1, 0], [-sa, 0, ca]])
    Rx = np.array([[1, 0, 0], [0, cp, -sp], [0, sp, cp]])
    return Rx @ Ry


def _beams(alpha: float, phi: float) -> np.ndarray:
    """Exact beam lengths to the floor z = 0 of the rigid sources/beams (straight down)
    turned by the body tilt (α, φ) about the hinge point (0, 0, h)."""
    R = _rot(alpha, phi)
    hinge = np.array([0.0, 0.0, H])
    out = []
    for s in SRC:
        p = hinge + R @ (s - hinge)
        u = R @ np.array([0.0, 0.0, -1.0])
        out.append(-p[2] / u[2])
    return np.array(out)


def _geometry() -> np.ndarray:
    """The rigid model's rows (support frame): swing sole, COG, sources, beam directions."""
    V = np.zeros((9, 3))
    V[0] = (0.0, 0.2, 0.0)
    V[1] = (0.0, 0.0, 0.56)
    V[2:4] = SRC
    V[4:6] = (0.0, 0.0, -1.0)
    return V


def _run(f, n, dtheta, roll, gyro_bias=(0.0, 0.0), lasers=None, gyro_on=None, cal=(0.3, 1.0),
         seed=0, res=50e-6):
    """Drive ``f`` with the body tilt (1 + ρ) Δθ + φ_load (pitch) and roll; returns the
    estimates (dq, dx, roll) per period. ``lasers(k)`` → (valid_l, valid_r)."""
    rng = np.random.default_rng(seed)
    V = _geometry()
    rho = B.foot_rocking
    phi_load = B.foot_load_pitch * f.Pm[fk.WEIGHT]
    alpha = (1.0 + rho) * dtheta + phi_load
    sg = CFG.sensors.imu.gyro_noise_density / math.sqrt(DT)
    rate_a = np.diff(np.r_[alpha, alpha[-1]]) / DT
    rate_r = np.diff(np.r_[roll, roll[-1]]) / DT
    out = np.zeros((n, 3))
    accel = np.array([0.0, 0.0, 9.81])
    for k in range(n):
        t = k * DT
        d = _beams(alpha[k], roll[k])
        d = np.round(d / res) * res
        ok = np.array(lasers(k) if lasers else (True, True))
        g_ok = gyro_on(k) if gyro_on else True
        gyro = np.array([rate_r[k] + gyro_bias[1], rate_a[k] + gyro_bias[0], 0.0]) + \
            sg * rng.standard_normal(3)
        f.update(t, V, "right", np.where(ok, d, np.nan), ok, gyro, g_ok, accel, False,
                 (0.0, 0.0), cal[0] <= t < cal[1], False)
        out[k] = f.dq, f.dx, f.roll
    return out


def test_exact_tilt_inverts_the_beam_geometry():
    """The kernel's Newton step recovers the tilt from one beam to < 1e-9 rad at 40 mrad
    (the linear D/l is off by its second-order terms)."""
    for a in (-0.04, 0.01, 0.04):
        d = _beams(a, 0.0)[0]
        D = 0.63 / 1.0 - d  # rigid prediction − reading
        got = fk._tilt.py_func(d, SRC[0, 0], SRC[0, 2], 0.0, -1.0, D / SRC[0, 0], H)
        assert got == pytest.approx(a, abs=1e-9)


def test_static_load_during_calibration_is_not_taken_as_zero():
    """The spring holds the expected static deflection while the zero reference is taken; a
    known oscillation afterwards is then estimated without the bias the paper's zero makes
    (eq. 4's Δx_g within 3 % of the signal RMS; the bias < 20 µm)."""
    f = _fusion()
    dqs = f.expected_static(0.0, None)
    assert -3e-3 < dqs < -5e-4  # the foot's mass ahead of the hinge: a backward load
    n = 4000
    t = np.arange(n) * DT
    truth = np.where(t < 1.0, dqs, dqs + 0.01 * np.sin(6.3 * (t - 1.0)))
    est = _run(f, n, truth, np.zeros(n))
    after = t >= 1.2
    dx_true = B.pendulum_length * np.tan(truth)
    err = est[after, 1] - dx_true[after]
    assert abs(err.mean()) < 20e-6
    assert np.sqrt(np.mean(err ** 2)) < 0.03 * np.sqrt(np.mean(dx_true[after] ** 2))


def test_gyro_bias_recovered_and_imu_only_drift_bounded():
    """A 0.0123 rad/s pitch bias is learnt on two lasers; with both lost the IMU-only
    estimate drifts by less than 0.3 mrad over 2 s (0.15 mm of Δx_g), inside 3 σ of the
    filter's own claim (the unbiased gyro alone: 0.0123 · 2 = 25 mrad)."""
    f = _fusion()
    n = 6000
    t = np.arange(n) * DT
    truth = f.expected_static(0.0, None) + np.where(t < 1.0, 0.0, 0.005 * np.sin(6.3 * t))
    est = _run(f, n, truth, np.zeros(n), gyro_bias=(0.0123, 0.0),
               lasers=lambda k: (k < 4000, k < 4000))
    assert f.gyro_bias == pytest.approx(0.0123, abs=3e-4)
    lost = t >= 4.0
    err = np.max(np.abs(est[lost, 0] - truth[lost]))
    assert err < 3e-4
    assert err < 3 * f.sigma_dx / B.pendulum_length
    assert f.n_lasers == 0 and f.gyro_alive


def test_one_laser_with_the_gyro_roll():
    """With the left beam lost, the pitch comes from the right beam and the gyro's roll: a
    body rolling by 10 mrad leaks < 0.4 mrad into Δθ (the gyro's angle random walk over 2 s
    times (L/2)/l), while one beam alone would read (L/2)·φ/l ≈ 4.7 mrad."""
    f = _fusion()
    n = 5000
    t = np.arange(n) * DT
    truth = f.expected_static(0.0, None) + np.where(t < 1.0, 0.0, 0.004 * np.sin(6.3 * t))
    roll = np.where(t < 1.0, 0.0, 0.01 * np.sin(2.0 * (t - 1.0)))
    est = _run(f, n, truth, roll, lasers=lambda k: (k < 3000, True))
    one = t >= 3.2
    assert f.n_lasers == 1
    assert np.max(np.abs(est[one, 0] - truth[one])) < 4e-4
    assert np.max(np.abs(est[one, 2] - roll[one])) < 1e-3


def test_lasers_alone_without_the_imu():
    """No gyro: the filter is a random walk on the lasers and follows them (the paper's
    sensing, plus the zero-reference correction)."""
    f = _fusion()
    n = 3000
    t = np.arange(n) * DT
    truth = f.expected_static(0.0, None) + np.where(t < 1.0, 0.0, 0.008 * np.sin(6.3 * t))
    est = _run(f, n, truth, np.zeros(n), gyro_on=lambda k: False)
    after = t >= 1.2
    assert not f.gyro_alive
    assert np.sqrt(np.mean((est[after, 0] - truth[after]) ** 2)) < 1.5e-4


def test_a_gyro_bias_step_is_learnt_again():
    """The ``imu-bias`` fault: +1 °/s (0.0175 rad/s) on a learnt bias at 3 s. The lasers'
    mean innovation turns one-signed, the bias covariance re-opens, and 1.5 s later the
    estimate is within 1e-3 rad/s of the new bias (the data sheet's bias walk alone would
    take hours)."""
    f = _fusion()
    n = 4500
    t = np.arange(n) * DT
    truth = f.expected_static(0.0, None) + np.where(t < 1.0, 0.0, 0.004 * np.sin(6.3 * t))
    rng = np.random.default_rng(3)
    V = _geometry()
    alpha = (1.0 + B.foot_rocking) * truth + B.foot_load_pitch * f.Pm[fk.WEIGHT]
    rate = np.diff(np.r_[alpha, alpha[-1]]) / DT
    sg = CFG.sensors.imu.gyro_noise_density / math.sqrt(DT)
    ok = np.ones(2, dtype=bool)
    seen = []
    for k in range(n):
        bias = 0.005 + (0.0175 if t[k] >= 3.0 else 0.0)
        d = np.round(_beams(alpha[k], 0.0) / 50e-6) * 50e-6
        gyro = np.array([0.0, rate[k] + bias, 0.0]) + sg * rng.standard_normal(3)
        f.update(t[k], V, "right", d, ok, gyro, True, np.array([0.0, 0.0, 9.81]), False,
                 (0.0, 0.0), 0.3 <= t[k] < 1.0, False)
        seen.append(f.gyro_bias)
    assert seen[2999] == pytest.approx(0.005, abs=1e-3)
    assert f.gyro_bias == pytest.approx(0.0225, abs=1e-3)
