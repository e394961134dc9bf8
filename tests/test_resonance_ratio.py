"""Resonance-ratio design (eqs. 24-29) and the gravity-aware design, checked independently.

The characteristic polynomial is derived here from the loop equations with sympy; the poles the
library reports come from python-control's transfer functions.
"""

import math

import numpy as np
import pytest
import sympy as sp

from flexbiped.control.resonance_ratio import (
    CogGains,
    characteristic_polynomial,
    closed_loop_poles,
    closed_loop_tf,
    gravity_aware_design,
    paper_design,
)

M0, K0, D0, ELL, G = 30.0, 1200.0, 30.0, 0.5, 9.81
RNG = np.random.default_rng(20240602)
RANDOM_PLANTS = [(float(m), float(k)) for m, k in zip(RNG.uniform(5, 80, 6),
                                                      RNG.uniform(200, 5000, 6), strict=True)]


def sympy_char_poly(gains, mass, stiffness, damping, pendulum):
    """Monic denominator of x_l/x_cmd, solved from the Fig. 6 loop equations by sympy."""
    s, Xc, Xm, Xl = sp.symbols("s X_c X_m X_l")
    kgp, kgv, Kr = (sp.nsimplify(v) for v in (gains.k_gp, gains.k_gv, gains.K_r))
    M, K, D = (sp.nsimplify(v) for v in (mass, stiffness, damping))
    grav = 0 if pendulum is None else M * sp.nsimplify(G) / sp.nsimplify(pendulum)
    # (22) with (21): F_reac = -K (X_l - X_m); (22) subtracts K_r F_reac.
    motor = sp.Eq(s**2 * Xm, s**2 * Xc + kgp * (Xc - Xm) + kgv * s * (Xc - Xm)
                  + Kr * K * (Xl - Xm))
    load = sp.Eq(M * s**2 * Xl, K * (Xm - Xl) + D * s * (Xm - Xl) + grav * Xm)
    sol = sp.solve([motor, load], [Xm, Xl], dict=True)[0]
    _, den = sp.fraction(sp.together(sol[Xl] / Xc))
    p = sp.Poly(sp.expand(den), s)
    c = [float(x) for x in p.all_coeffs()]
    return np.array(c) / c[0]


def test_eq29_numbers():
    d = paper_design(M0, K0)
    assert d.omega_a == pytest.approx(math.sqrt(40.0), rel=1e-12)
    assert d.gains.k_gp == pytest.approx(40.0, rel=1e-12)
    assert d.gains.k_gv == pytest.approx(25.2982, abs=1e-4)
    assert d.gains.K_r == pytest.approx(0.133333, abs=1e-6)
    assert d.resonance_ratio == pytest.approx(math.sqrt(5.0), rel=1e-12)
    assert d.omega_m == pytest.approx(math.sqrt(200.0), rel=1e-12)
    # Table I shows them rounded: 40, 25, 0.13.
    assert (round(d.gains.k_gp), round(d.gains.k_gv), round(d.gains.K_r, 2)) == (40, 25, 0.13)


def test_gravity_aware_numbers():
    g = gravity_aware_design(M0, K0, ELL, G)
    assert g.k_gv == pytest.approx(25.298, abs=1e-3)
    assert g.K_r * K0 == pytest.approx(4 * 40.0**2 / (40.0 + G / ELL), rel=1e-12)
    assert g.k_gp == pytest.approx(92.65, abs=0.01)
    assert g.K_r == pytest.approx(0.0895, abs=1e-4)


@pytest.mark.parametrize("pendulum", [None, ELL])
@pytest.mark.parametrize("damping", [0.0, D0])
def test_char_poly_matches_sympy_derivation(pendulum, damping):
    for gains in (CogGains(40.0, 25.0, 0.13), CogGains(92.6, 25.3, 0.0895), CogGains(7, 3, 0.01)):
        ours = characteristic_polynomial(gains, M0, K0, damping, pendulum, G)
        np.testing.assert_allclose(ours, sympy_char_poly(gains, M0, K0, damping, pendulum),
                                   rtol=1e-12, atol=1e-9)


def test_brief_formula_symbolically():
    """D_g = 0, pendulum plant: the polynomial of the module docstring, symbolically."""
    s, Xc, Xm, Xl = sp.symbols("s X_c X_m X_l")
    kgp, kgv, Kr, M, K, g, ell = sp.symbols("k_gp k_gv K_r M K g ell", positive=True)
    wa2 = K / M
    sol = sp.solve([
        sp.Eq(s**2 * Xm, (s**2 + kgv * s + kgp) * Xc - (kgv * s + kgp) * Xm + Kr * K * (Xl - Xm)),
        sp.Eq(M * s**2 * Xl, K * (Xm - Xl) + M * g / ell * Xm),
    ], [Xm, Xl], dict=True)[0]
    num, den = sp.fraction(sp.together(sol[Xl] / Xc))
    expected = (s**4 + kgv * s**3 + (kgp + Kr * K + wa2) * s**2 + kgv * wa2 * s
                + kgp * wa2 - Kr * K * g / ell)
    lead = sp.Poly(den, s).LC()
    assert sp.simplify(sp.expand(den / lead) - sp.expand(expected)) == 0
    # two-mass plant: eq. (24) itself (numerator and denominator)
    sol2 = sp.solve([
        sp.Eq(s**2 * Xm, (s**2 + kgv * s + kgp) * Xc - (kgv * s + kgp) * Xm + Kr * K * (Xl - Xm)),
        sp.Eq(M * s**2 * Xl, K * (Xm - Xl)),
    ], [Xm, Xl], dict=True)[0]
    wm2 = wa2 * (1 + Kr * M)
    eq24 = wa2 * (s**2 + kgv * s + kgp) / (s**4 + kgv * s**3 + (kgp + wm2) * s**2
                                          + kgv * wa2 * s + kgp * wa2)
    assert sp.simplify(sol2[Xl] / Xc - eq24) == 0


def _assert_all_at(poles, target):
    # A 4-fold root is found to ~eps^(1/4) relative; their mean is exact (Vieta).
    assert len(poles) == 4
    assert np.max(np.abs(poles - target)) < 2e-3 * abs(target)
    assert abs(np.mean(poles) - target) < 1e-9 * abs(target)


@pytest.mark.parametrize("mass, stiffness", [(M0, K0), *RANDOM_PLANTS])
def test_paper_poles_at_minus_omega_a(mass, stiffness):
    d = paper_design(mass, stiffness)
    _assert_all_at(closed_loop_poles(d.gains, mass, stiffness, 0.0), -d.omega_a)


@pytest.mark.parametrize("mass, stiffness", [(M0, K0), *RANDOM_PLANTS])
def test_gravity_aware_poles_at_minus_omega_a(mass, stiffness):
    gains = gravity_aware_design(mass, stiffness, ELL, G)
    wa = math.sqrt(stiffness / mass)
    _assert_all_at(closed_loop_poles(gains, mass, stiffness, 0.0, ELL, G), -wa)


def test_paper_gains_unstable_on_pendulum_plant():
    d = paper_design(M0, K0)
    poles = closed_loop_poles(d.gains, M0, K0, 0.0, ELL, G)
    rhp = poles[poles.real > 0]
    assert len(rhp) == 1 and abs(rhp[0].imag) < 1e-9
    assert 0.5 < rhp[0].real < 2.0  # "≈ +1 rad/s"; we get +1.16 rad/s
    # independent: the constant term k_gp ω_a² - K_r K_g g/ℓ is negative, so a positive real
    # root exists between 0 and +inf; python-control's pole is a root of the sympy polynomial.
    assert 40.0 * 40.0 - d.gains.K_r * K0 * G / ELL < 0
    poly = sympy_char_poly(d.gains, M0, K0, 0.0, ELL)
    assert abs(np.polyval(poly, rhp[0].real)) < 1e-8 * np.polyval(np.abs(poly), rhp[0].real)
    # with D_g the real pole stays in the right half plane
    assert closed_loop_poles(d.gains, M0, K0, D0, ELL, G).real.max() > 0.5


@pytest.mark.parametrize("pendulum", [None, ELL])
@pytest.mark.parametrize("design", ["paper", "gravity"])
def test_damping_moves_poles_as_the_tf_says(design, pendulum):
    gains = (paper_design(M0, K0).gains if design == "paper"
             else gravity_aware_design(M0, K0, ELL, G))
    for damping in (5.0, D0, 120.0):
        poles = closed_loop_poles(gains, M0, K0, damping, pendulum, G)
        expected = np.roots(sympy_char_poly(gains, M0, K0, damping, pendulum))
        for p in poles:
            assert np.min(np.abs(expected - p)) < 1e-6 * abs(p)
        # Vieta: the poles' sum is -(k_gv + D_g/M_g)
        assert poles.sum().real == pytest.approx(-(gains.k_gv + damping / M0), rel=1e-9)
        assert np.max(np.abs(poles + math.sqrt(K0 / M0))) > 0.1  # they did move off -ω_a


def test_robust_gains_leave_the_load_resonance():
    """K_r = 0: the motor loop decouples; the load keeps M s² + D s + K (ζ = D/(2 sqrt(K M)))."""
    poles = closed_loop_poles(CogGains(2500.0, 100.0, 0.0), M0, K0, D0)
    load = np.roots([M0, D0, K0])
    for p in load:
        assert np.min(np.abs(poles - p)) < 1e-8
    assert np.min(np.abs(poles + 50.0)) < 1e-3  # the (s + 50)² motor loop (k_gp=2500, k_gv=100)


def test_closed_loop_tf_is_eq24_for_two_mass():
    import control

    d = paper_design(M0, K0)
    T = closed_loop_tf(d.gains, M0, K0, 0.0)
    for s in (0.3j, 1 + 2j, 7.0, -2 + 10j):
        wa2 = 40.0
        eq24 = wa2 * (s**2 + d.gains.k_gv * s + d.gains.k_gp) / (s + d.omega_a) ** 4
        assert complex(control.evalfr(T, s)) == pytest.approx(eq24, rel=1e-9)


@pytest.mark.parametrize("bad", [0.0, -1.0, math.nan, math.inf])
def test_bad_values_refused(bad):
    with pytest.raises(ValueError):
        paper_design(bad, K0)
    with pytest.raises(ValueError):
        gravity_aware_design(M0, K0, bad)
