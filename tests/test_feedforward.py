"""``control.feedforward.PendulumInverse``: the motor-side command that makes the gravity-
loaded pendulum plant M ẍ_l = K (x_m − x_l) + (M g/ℓ) x_m (D = 0) follow x_d exactly.

The plant is integrated here (scipy ``solve_ivp``, DOP853, tight tolerances) driven by the
x_m(t) the inverse returns for a smooth x_d with analytic derivatives up to the fourth; the
load must then track x_d to integration accuracy, and with x_m = x_d (no inverse) it must not.
"""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from flexbiped.control.feedforward import PendulumInverse

M, K, ELL, G = 30.0, 1200.0, 0.50, 9.81


def _xd(t):
    """A smooth COG path: two sines (0.83 Hz like the gait, and 2.3 Hz), with derivatives."""
    terms = ((0.03, 2 * math.pi / 1.2, 0.3), (0.008, 2 * math.pi * 2.3, 1.1))
    out = np.zeros(5)
    for a, w, p in terms:
        s, c = math.sin(w * t + p), math.cos(w * t + p)
        out += a * np.array([s, w * c, -w**2 * s, -w**3 * c, w**4 * s])
    return out


def _simulate(x_m_of_t, T=8.0):
    d0 = _xd(0.0)

    def rhs(t, y):
        return [y[1], (K * (x_m_of_t(t) - y[0]) + M * G / ELL * x_m_of_t(t)) / M]

    ts = np.linspace(0.0, T, 2001)
    sol = solve_ivp(rhs, (0.0, T), [d0[0], d0[1]], method="DOP853", t_eval=ts, rtol=1e-11,
                    atol=1e-13, max_step=0.01)
    assert sol.success
    return ts, sol.y[0]


def test_load_follows_the_desired_trajectory_exactly():
    inv = PendulumInverse(M, K, ELL, G)
    ts, x_l = _simulate(lambda t: inv.motor_side(*_xd(t))[0])
    x_d = np.array([_xd(t)[0] for t in ts])
    err = np.max(np.abs(x_l - x_d))
    assert err < 1e-7  # metres; x_d spans ±38 mm
    # the spring carries the expected deflection x_d − x_m, and it is not negligible
    x_m = np.array([inv.motor_side(*_xd(t))[0] for t in ts])
    assert np.max(np.abs(x_d - x_m)) > 0.01


def test_without_the_inverse_the_load_does_not_follow():
    """x_m = x_d drives the undamped plant off the path by centimetres (the test can fail)."""
    ts, x_l = _simulate(lambda t: _xd(t)[0])
    x_d = np.array([_xd(t)[0] for t in ts])
    assert np.max(np.abs(x_l - x_d)) > 0.01


def test_motor_side_derivatives_are_consistent():
    """ẋ_m, ẍ_m equal the numerical derivatives of x_m(t) (the COG law is fed all three)."""
    inv = PendulumInverse(M, K, ELL, G)
    h = 1e-4
    for t in (0.0, 0.37, 1.9, 4.2):
        xm, vm, am = inv.motor_side(*_xd(t))
        xp, xn = inv.motor_side(*_xd(t + h))[0], inv.motor_side(*_xd(t - h))[0]
        assert vm == pytest.approx((xp - xn) / (2 * h), rel=1e-6, abs=1e-9)
        assert am == pytest.approx((xp - 2 * xm + xn) / h**2, rel=1e-4, abs=1e-6)


def test_static_command_by_hand():
    """At rest the spring must hold the gravity moment: x_m = K c / (K + M g/ℓ) for x_d = c;
    with eq. (5) and ℓ = 0.5 m: 1200 / 1788.6 = 0.67092 (the true COG ≈ 1.49 x_m)."""
    inv = PendulumInverse(M, K, ELL, G)
    xm, vm, am = inv.motor_side(0.02, 0.0, 0.0, 0.0, 0.0)
    assert xm == pytest.approx(0.02 * 1200.0 / 1788.6, rel=1e-12)
    assert vm == 0.0 and am == 0.0
    assert inv.motor_side(0.0, 0.1, 0.0, 0.0, 0.0)[1] == pytest.approx(0.1 * 1200 / 1788.6)
