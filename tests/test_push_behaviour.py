"""The push experiment of Fig. 12 (issue 4, "Must show"), on shortened runs: 1.2 s of stance,
the default backward push (−15 N, 0.5 s) on the pelvis, 4 s logged after the release.

Judged on the true COG (ground truth, ``x_com_true``); the damping and frequency of the robust
ringing are also fitted here independently (a damped sinusoid, scipy) and compared with eq. 5:
ω_a = √(K_g/M_g) = 6.32 rad/s, ζ = D_g / (2√(K_g M_g)) ≈ 0.079.

Measured at the time of writing: robust ζ ≈ 0.078, ω_d ≈ 6.28 rad/s, 8 crossings, residual
RMS ≈ 5.0 mm; gravity-aware 0 overshoots, settled (±1 mm) 1.55 s after the release, residual RMS
≈ 0.82 mm (6.2× smaller); paper drifts backward without return (growth ≈ 0.57 1/s; the
pendulum analysis predicts a real pole at +1.16 rad/s) and falls ≈ 2.7 s after the release.
The laser estimate tracks the true deflection (r = 0.99998) with a +0.56 mm zero-reference
bias and 0.35 mm error std.
"""

import math

import numpy as np
import pytest
from scipy.optimize import curve_fit

from flexbiped.params import Config
from flexbiped.sim.push import run_push

CFG = Config()
CFG = CFG.model_copy(update={"push": CFG.push.model_copy(update={"duration": 4.0,
                                                                  "settle_time": 1.2})})
OMEGA_A = math.sqrt(CFG.belief.stiffness / CFG.belief.mass)  # eq. (25): 6.32 rad/s


@pytest.fixture(scope="module")
def runs():
    return {name: run_push(CFG, name) for name in ("robust", "gravity-aware", "paper")}


def _after(cols, summary):
    t = cols["t"]
    m = t >= summary["release_time"]
    return t[m] - summary["release_time"], cols["x_com_true"][m]


def _fit_ringing(t, x):
    """x ≈ c + A e^{−σ t} cos(ω_d t + φ) on t ≥ 0.3 s after the release: (ζ, ω_d)."""
    m = t >= 0.3
    t, x = t[m], x[m]

    def f(t, c, A, sigma, wd, phi):
        return c + A * np.exp(-sigma * t) * np.cos(wd * t + phi)

    p0 = [float(np.mean(x[-1000:])), float(np.max(np.abs(x - np.mean(x)))), 0.5, OMEGA_A, 0.0]
    best = None
    for phi0 in np.linspace(-math.pi, math.pi, 8, endpoint=False):
        p0[4] = phi0
        try:
            p, _ = curve_fit(f, t, x, p0=p0, maxfev=5000)
        except RuntimeError:
            continue
        r = float(np.sum((f(t, *p) - x) ** 2))
        if best is None or r < best[0]:
            best = (r, p)
    _, (c, A, sigma, wd, phi) = best
    wn = math.hypot(sigma, wd)
    return sigma / wn, abs(wd)


def test_robust_rings_at_the_ankle_resonance(runs):
    cols, s = runs["robust"]
    assert not s["fell"]
    m = s["metrics_x_com_true"]
    zeta_fit, wd_fit = _fit_ringing(*_after(cols, s))
    print(f"\nrobust: ζ = {m['damping_ratio']:.3f} (fit {zeta_fit:.3f}), ω_d = "
          f"{m['damped_frequency_rad_s']:.2f} rad/s (fit {wd_fit:.2f}), crossings "
          f"{m['crossings']}, peak {m['peak_excursion_m'] * 1e3:.1f} mm, residual RMS "
          f"{m['residual_rms_m'] * 1e3:.2f} mm")
    for zeta, wd in ((m["damping_ratio"], m["damped_frequency_rad_s"]), (zeta_fit, wd_fit)):
        assert 0.04 <= zeta <= 0.15
        assert abs(wd - OMEGA_A) <= 0.15 * OMEGA_A
    assert m["crossings"] >= 4
    # the push really moved the true COG by 1–3 cm (issue 4's default)
    assert 0.01 <= s["peak_x_com_true_m"] <= 0.03


def test_robust_laser_estimate_follows_the_true_deflection(runs):
    cols, s = runs["robust"]
    m = cols["t"] >= s["push_start"]
    est, true = cols["dx_g_est"][m], cols["dx_g_true"][m]
    corr = float(np.corrcoef(est, true)[0, 1])
    err = est - true
    bias, dyn = float(np.mean(err)), float(np.std(err))
    signal = float(np.sqrt(np.mean(true**2)))
    print(f"\nrobust: Δx_g estimate vs truth: r = {corr:.5f}, bias {bias * 1e3:+.3f} mm, "
          f"error std {dyn * 1e3:.3f} mm (signal RMS {signal * 1e3:.2f} mm)")
    assert corr > 0.99
    assert abs(bias) < 1e-3  # the zero reference (taken while standing) is off by < 1 mm
    assert dyn < 0.05 * signal


def test_gravity_aware_returns_without_oscillation(runs):
    cols, s = runs["gravity-aware"]
    assert not s["fell"]
    m = s["metrics_x_com_true"]
    robust = runs["robust"][1]["metrics_x_com_true"]
    ratio = robust["residual_rms_m"] / m["residual_rms_m"]
    print(f"\ngravity-aware: overshoots {m['overshoots']}, settling (±1 mm) "
          f"{m['settling_time_s']:.2f} s, residual RMS {m['residual_rms_m'] * 1e3:.2f} mm "
          f"(robust/gravity-aware = {ratio:.1f}), peak {m['peak_excursion_m'] * 1e3:.1f} mm")
    assert m["overshoots"] <= 1
    assert m["settling_time_s"] <= 3.0
    assert ratio >= 4.0
    # independently of the metrics module: within ±1 mm of its final value for the last
    # second before the end, and never crossing it by more than 1 mm twice
    t, x = _after(cols, s)
    xf = float(np.mean(x[t >= t[-1] - 1.0]))
    assert np.max(np.abs(x[t >= 3.0] - xf)) <= 1e-3
    assert 0.01 <= np.max(np.abs(x - xf)) <= 0.05  # the push did move it


def test_paper_gains_diverge(runs):
    """Eq. (29) on the gravity-loaded plant: a real closed-loop pole (+1.16 rad/s for the
    two-mass model with the pendulum term): no return, a slow exponential drift, a fall."""
    cols, s = runs["paper"]
    t_all = cols["t"]
    t_rel = s["release_time"]
    end = s["fall_time"] if s["fell"] else t_all[-1]
    m = (t_all >= t_rel + 0.5) & (t_all <= min(t_rel + 2.0, end - 0.5))
    x = cols["x_com_true"]
    rate = float(np.polyfit(t_all[m], np.log(np.abs(x[m])), 1)[0])
    print(f"\npaper: fell = {s['fell']}, fall time {s['fall_time']} s "
          f"({(s['fall_time'] or math.nan) - t_rel:.2f} s after the release), growth rate "
          f"{rate:.2f} 1/s, |x_com_true| {abs(x[m][0]) * 1e3:.0f} → {abs(x[m][-1]) * 1e3:.0f} mm")
    after = t_all >= t_rel
    assert np.all(x[after] < 0)  # never comes back across: a drift, not a ringing
    assert 0.1 < rate < 3.0  # a slow divergence
    assert s["fell"] or abs(x[-1]) > 3 * abs(x[after][0])
