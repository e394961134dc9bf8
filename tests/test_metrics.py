"""Analysis metrics against signals whose answers are known in closed form.

* ``analysis.oscillation`` on a damped sinusoid x = x_f + A e^{−στ} sin(ω_d τ), τ = t − t0:
  its extrema are stationary points π/ω_d apart with the exact ratio e^{−σ 2π/ω_d} between
  same-sign ones, so the logarithmic decrement returns ζ = σ/ω_n exactly (up to the 1 ms
  sampling); the lobes beyond the band, the settling time (the root of |e| = band in the
  last lobe) and the residual RMS (a quadrature) are computed here from the formula.
* ``analysis.walk_metrics``: the band-pass on sines inside/outside 0.6–1.6 Hz; per-cycle RMS
  and growth on an exponentially growing sine with a ``phase`` column.
* ``analysis.zmp_estimate``: eq. (30) on x = A sin ωt gives x_zmp = x (1 + z ω²/g).
* ``analysis.support_polygon.cop_margin``: hand-computed rectangles and a hexagonal hull.
"""

import math

import numpy as np
import pytest
from scipy.integrate import quad
from scipy.optimize import brentq

from flexbiped.analysis import oscillation as osc
from flexbiped.analysis.support_polygon import cop_margin
from flexbiped.analysis.walk_metrics import BAND_HZ, band_pass, walk_metrics
from flexbiped.analysis.zmp_estimate import estimate_zmp

DT = 1e-3


# --------------------------------------------------------------------------- oscillation

def _damped(zeta, wn, A=0.010, xf=0.003, t0=1.0, T=16.0):
    t = np.arange(0.0, T, DT)
    sigma, wd = zeta * wn, wn * math.sqrt(1 - zeta**2)
    tau = np.clip(t - t0, 0.0, None)
    x = xf + A * np.exp(-sigma * tau) * np.sin(wd * tau)
    return t, x, sigma, wd


def _analytic_lobes(A, sigma, wd, band):
    """Peak times (after t0) and |values| of the lobes of A e^{−στ} sin(ω_d τ) beyond band."""
    wn = math.hypot(sigma, wd)
    t_first = math.atan2(wd, sigma) / wd
    out = []
    for k in range(200):
        tk = t_first + k * math.pi / wd
        vk = A * (wd / wn) * math.exp(-sigma * tk)
        if vk <= band:
            break
        out.append((tk, vk))
    return out


@pytest.mark.parametrize("zeta,wn", [(0.079, 6.32), (0.03, 6.0), (0.15, 9.0)])
def test_damping_ratio_and_frequency_recovered(zeta, wn):
    t, x, sigma, wd = _damped(zeta, wn)
    z, w = osc.damping_ratio(t, x, 1.0, band=2e-4, xf=0.003)
    assert z == pytest.approx(zeta, rel=0.01)
    assert w == pytest.approx(wd, rel=0.005)
    # with the final value estimated from the last second of the record (default)
    z2, w2 = osc.damping_ratio(t, x, 1.0, band=2e-4)
    assert z2 == pytest.approx(zeta, rel=0.02) and w2 == pytest.approx(wd, rel=0.005)


def test_final_value_is_the_settled_level():
    t, x, *_ = _damped(0.079, 6.32)
    assert osc.final_value(t, x) == pytest.approx(0.003, abs=2e-6)


@pytest.mark.parametrize("band", [1e-3, 5.5e-4, 2.3e-3])
def test_crossings_overshoots_and_settling_against_the_formula(band):
    A, t0 = 0.010, 1.0
    t, x, sigma, wd = _damped(0.079, 6.32, A=A, t0=t0)
    lobes = _analytic_lobes(A, sigma, wd, band)
    n = len(lobes)
    assert n >= 3
    # no analytic peak within 2 % of the band (the count would be fragile there)
    nxt = A * (wd / math.hypot(sigma, wd)) * math.exp(-sigma * (lobes[-1][0] + math.pi / wd))
    assert nxt < 0.98 * band and lobes[-1][1] > 1.02 * band
    assert osc.crossings(t, x, t0, band, xf=0.003) == n - 1
    assert osc.overshoots(t, x, t0, band, xf=0.003) == n // 2  # the negative lobes
    # settling: |e| falls through the band for the last time after the last lobe's peak
    tk = lobes[-1][0]
    k = n - 1

    def excess(tau):
        return A * math.exp(-sigma * tau) * abs(math.sin(wd * tau)) - band

    t_settle = brentq(excess, tk, (k + 1) * math.pi / wd)
    ts = osc.settling_time(t, x, t0, band, xf=0.003)
    assert ts == pytest.approx(t_settle, abs=1.5 * DT)
    # and inside the envelope bound: A e^{−στ} = band
    t_env = math.log(A / band) / sigma
    assert t_env - math.pi / wd - 0.01 <= ts <= t_env


def test_residual_rms_against_quadrature():
    A, t0 = 0.010, 1.0
    t, x, sigma, wd = _damped(0.079, 6.32, A=A, t0=t0)
    msq, _ = quad(lambda s: (A * math.exp(-sigma * s) * math.sin(wd * s)) ** 2, 1.0, 5.0,
                  limit=200)
    expected = math.sqrt(msq / 4.0)
    assert osc.residual_rms(t, x, t0, xf=0.003) == pytest.approx(expected, rel=0.005)


def test_push_metrics_of_a_damped_sine():
    A, t0 = 0.010, 1.0
    t, x, sigma, wd = _damped(0.079, 6.32, A=A, t0=t0)
    m = osc.push_metrics(t, x, t0)
    lobes = _analytic_lobes(A, sigma, wd, 1e-3)
    assert m["band_m"] == 1e-3
    assert m["peak_excursion_m"] == pytest.approx(lobes[0][1], rel=1e-3)
    assert m["crossings"] == len(lobes) - 1
    assert m["damping_ratio"] == pytest.approx(0.079, rel=0.02)
    assert m["damped_frequency_rad_s"] == pytest.approx(wd, rel=0.005)
    assert 3.0 < m["settling_time_s"] < math.log(A / 1e-3) / sigma


def test_monotone_return_has_no_crossing_and_no_damping_estimate():
    t = np.arange(0.0, 8.0, DT)
    x = np.where(t < 1.0, 0.02, 0.02 * np.exp(-(t - 1.0) / 0.4))
    assert osc.crossings(t, x, 1.0, 1e-3) == 0
    assert osc.overshoots(t, x, 1.0, 1e-3) == 0
    z, w = osc.damping_ratio(t, x, 1.0, 1e-3)
    assert math.isnan(z) and math.isnan(w)
    # first order: settles where 0.02 e^{−τ/0.4} = 1 mm
    assert osc.settling_time(t, x, 1.0, 1e-3) == pytest.approx(0.4 * math.log(20), abs=2 * DT)


# --------------------------------------------------------------------------- walk metrics

def test_band_pass_keeps_the_band_and_rejects_outside():
    t = np.arange(0.0, 20.0, DT)
    mid = (t > 4.0) & (t < 16.0)  # away from the filtfilt ends
    for f in (0.8, 1.0, 1.3):  # inside BAND_HZ
        y = band_pass(t, 0.01 * np.sin(2 * np.pi * f * t))
        assert np.sqrt(np.mean(y[mid] ** 2)) == pytest.approx(0.01 / math.sqrt(2), rel=0.08)
    for f in (0.1, 6.0):  # well outside: > 25 dB down
        y = band_pass(t, 0.01 * np.sin(2 * np.pi * f * t))
        assert np.sqrt(np.mean(y[mid] ** 2)) < 0.05 * 0.01 / math.sqrt(2)
    # a constant offset (a static deflection) is removed
    assert np.max(np.abs(band_pass(t, np.full_like(t, 0.02))[mid])) < 1e-6
    assert BAND_HZ[0] < 1.0 < BAND_HZ[1]  # the 1 Hz ankle resonance lies in it


def _synthetic_walk(n_cycles, growth_per_cycle=1.25, cycle=1.2, single=0.8, start=1.0):
    t = np.arange(0.0, start + n_cycles * cycle + 2.0, DT)
    lam = math.log(growth_per_cycle) / cycle
    f = 1.0 / cycle  # one period per cycle: 0.83 Hz, inside the band
    dx = 0.002 * np.exp(lam * (t - start)) * np.sin(2 * np.pi * f * (t - start))
    tc = (t - start) % cycle
    phase = np.where((t >= start) & (t < start + n_cycles * cycle) & (tc < single),
                     "single", "double")
    x_cmd = 0.1 * t
    n = len(t)
    cols = {
        "t": t, "phase": phase, "dx_g_true": dx, "dx_g_est": dx + 1e-4,
        "x_cmd": x_cmd, "x_com_true": x_cmd + 0.004, "x_g": x_cmd - 0.003, "y_g": np.zeros(n),
        "x_cop_true": x_cmd, "y_cop_true": np.zeros(n),
        "cop_margin": np.where(t > 3.0, 0.02, 0.05), "laser_valid": t > 2.0,
    }
    return cols, start, start + n_cycles * cycle, lam


def test_per_cycle_rms_and_growth_of_a_growing_oscillation():
    n_cycles = 8
    cols, t_start, t_end, lam = _synthetic_walk(n_cycles)
    m = walk_metrics(cols, t_start, t_end, z_g=0.56)
    per = m["dx_g_true_band_rms_per_cycle_m"]
    # cycles run from one single-support start to the next: n_cycles starts → n_cycles − 1
    assert len(per) == n_cycles - 1
    # RMS over one full period of a slowly growing sine ≈ amplitude at mid-cycle / √2
    expected = [0.002 * math.exp(lam * (k + 0.5) * 1.2) / math.sqrt(2) for k in range(len(per))]
    np.testing.assert_allclose(per[1:-1], expected[1:-1], rtol=0.06)
    # growth = mean(last two, cycles 6-7) / mean(cycles 3-4): three cycles apart, so
    # 1.25^3 ≈ 1.95 on the analytic envelope
    g_expected = np.mean(expected[-2:]) / np.mean(expected[2:4])
    assert g_expected == pytest.approx(1.25**3, rel=0.01)
    assert m["dx_g_true_growth"] == pytest.approx(g_expected, rel=0.08)
    assert m["dx_g_true_slope_m_per_cycle"] == pytest.approx(
        np.polyfit(np.arange(len(expected)), expected, 1)[0], rel=0.1)
    # the other metrics on the same synthetic log
    assert m["tracking_rms_true_m"] == pytest.approx(0.004, rel=1e-9)
    assert m["tracking_rms_encoder_m"] == pytest.approx(0.003, rel=1e-9)
    assert m["min_cop_margin_m"] == pytest.approx(0.02)
    assert m["laser_valid_fraction"] == pytest.approx(np.mean(cols["t"] > 2.0))


def test_constant_amplitude_has_growth_one_and_few_cycles_give_nan():
    cols, t_start, t_end, _ = _synthetic_walk(8, growth_per_cycle=1.0)
    m = walk_metrics(cols, t_start, t_end, z_g=0.56)
    assert m["dx_g_true_growth"] == pytest.approx(1.0, abs=0.05)
    assert abs(m["dx_g_true_slope_m_per_cycle"]) < 2e-5
    cols, t_start, t_end, _ = _synthetic_walk(4)
    m = walk_metrics(cols, t_start, t_end, z_g=0.56)
    assert len(m["dx_g_true_band_rms_per_cycle_m"]) == 3
    assert math.isnan(m["dx_g_true_growth"])


# --------------------------------------------------------------------------- ZMP (eq. 30)

@pytest.mark.parametrize("f_hz", [0.5, 1.0, 2.0])
def test_estimate_zmp_on_a_sine(f_hz):
    z_g, g, A = 0.56, 9.81, 0.02
    t = np.arange(0.0, 10.0, DT)
    w = 2 * np.pi * f_hz
    x = A * np.sin(w * t)
    zmp = estimate_zmp(t, x, z_g, g)
    expected = x * (1 + z_g * w**2 / g)
    mid = (t > 1.0) & (t < 9.0)
    amp = A * (1 + z_g * w**2 / g)
    assert np.max(np.abs(zmp[mid] - expected[mid])) < 0.01 * amp


def test_estimate_zmp_survives_laser_quantization():
    """50 µm steps (the laser's resolution) differentiated twice: the 6 Hz low-pass keeps
    the estimate within a few mm of eq. (30)."""
    z_g, g = 0.56, 9.81
    t = np.arange(0.0, 10.0, DT)
    w = 2 * np.pi * 0.8
    x = 0.03 * np.sin(w * t)
    xq = np.round(x / 50e-6) * 50e-6
    zmp = estimate_zmp(t, xq, z_g, g)
    mid = (t > 1.0) & (t < 9.0)
    err = zmp[mid] - (x * (1 + z_g * w**2 / g))[mid]
    assert np.sqrt(np.mean(err**2)) < 2e-3
    # without the low-pass the same data would be useless (the test can tell them apart)
    raw = xq - z_g / g * np.gradient(np.gradient(xq, DT), DT)
    assert np.sqrt(np.mean((raw[mid] - (x * (1 + z_g * w**2 / g))[mid]) ** 2)) > 0.05


# --------------------------------------------------------------------------- COP margin

HEEL, TOE, HALF_W = -0.09, 0.13, 0.06


def _margin_one(cop, foot, side=0):
    feet = np.zeros((1, 2, 3))
    feet[0, side] = foot
    feet[0, 1 - side] = (9.0, 9.0, 0.0)  # far away, not in contact
    contact = np.zeros((1, 2), dtype=bool)
    contact[0, side] = True
    return float(cop_margin(np.array([cop], float), feet, contact, HEEL, TOE, HALF_W)[0])


def _margin_two(cop, right, left):
    feet = np.array([[right, left]], float)
    return float(cop_margin(np.array([cop], float), feet, np.ones((1, 2), bool), HEEL, TOE,
                            HALF_W)[0])


@pytest.mark.parametrize("cop,foot,expected", [
    ((0.0, 0.0), (0.0, 0.0, 0.0), 0.06),          # on the sole point: the side edges
    ((0.02, 0.0), (0.0, 0.0, 0.0), 0.06),
    ((0.12, 0.0), (0.0, 0.0, 0.0), 0.01),         # 1 cm behind the toe
    ((-0.08, 0.01), (0.0, 0.0, 0.0), 0.01),       # 1 cm ahead of the heel
    ((0.0, 0.055), (0.0, 0.0, 0.0), 0.005),       # 5 mm inside the left edge
    ((0.15, 0.0), (0.0, 0.0, 0.0), -0.02),        # 2 cm beyond the toe
    ((0.3, -0.08 + 0.12), (0.3, -0.08, math.pi / 2), 0.01),  # foot turned 90°: toe at +y
    ((0.3 + 0.07, -0.08), (0.3, -0.08, math.pi / 2), -0.01),  # beyond its side edge
])
def test_cop_margin_one_foot(cop, foot, expected):
    assert _margin_one(cop, foot, 0) == pytest.approx(expected, abs=1e-12)
    assert _margin_one(cop, foot, 1) == pytest.approx(expected, abs=1e-12)


def test_cop_margin_two_feet_hull():
    # side by side: the hull is x ∈ [−0.09, 0.13], y ∈ [−0.14, 0.14]
    r, l_ = (0.0, -0.08, 0.0), (0.0, 0.08, 0.0)
    assert _margin_two((0.0, 0.0), r, l_) == pytest.approx(0.09)
    assert _margin_two((0.02, 0.0), r, l_) == pytest.approx(0.11)
    assert _margin_two((0.02, 0.13), r, l_) == pytest.approx(0.01)
    # staggered (left 0.25 m ahead): a hexagon with two diagonal edges of direction
    # (0.25, 0.16); its centre (0.145, 0) is 0.0326/√0.0881 = 0.10983 m from both
    r, l_ = (0.0, -0.08, 0.0), (0.25, 0.08, 0.0)
    d = 0.0326 / math.sqrt(0.0881)
    assert _margin_two((0.145, 0.0), r, l_) == pytest.approx(d, abs=1e-9)
    # (0, 0.1) lies outside, beyond the diagonal through (−0.09, −0.02): 0.0156/√0.0881
    assert _margin_two((0.0, 0.1), r, l_) == pytest.approx(-0.0156 / math.sqrt(0.0881),
                                                           abs=1e-9)


def test_single_foot_path_equals_the_hull_path():
    """Both feet on the same spot: the hull path must give the vectorised rectangle result."""
    rng = np.random.default_rng(1)
    n = 300
    feet_one = np.column_stack([rng.uniform(-1, 1, n), rng.uniform(-1, 1, n),
                                rng.uniform(-math.pi, math.pi, n)])
    cop = feet_one[:, :2] + rng.uniform(-0.2, 0.2, (n, 2))
    feet = np.stack([feet_one, feet_one + [9.0, 9.0, 0.0]], 1)
    single = cop_margin(cop, feet, np.column_stack([np.ones(n, bool), np.zeros(n, bool)]),
                        HEEL, TOE, HALF_W)
    both = cop_margin(cop, np.stack([feet_one, feet_one], 1), np.ones((n, 2), bool),
                      HEEL, TOE, HALF_W)
    inside = single > 0
    assert 30 < inside.sum() < n - 30  # both signs are exercised
    np.testing.assert_allclose(both[inside], single[inside], atol=1e-12)
    # outside, the hull path's "largest plane distance" matches the rectangle's min too
    np.testing.assert_allclose(both[~inside], single[~inside], atol=1e-12)


def test_cop_margin_no_contact_or_no_cop_is_nan():
    feet = np.zeros((2, 2, 3))
    out = cop_margin(np.array([[0.0, 0.0], [np.nan, np.nan]]), feet,
                     np.array([[False, False], [True, False]]), HEEL, TOE, HALF_W)
    assert np.all(np.isnan(out))
