"""The Fig. 6 loop on the walking pattern (Fig. 9), against independent solutions."""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from flexbiped.analysis.linear_model import (
    loop_matrices,
    metrics,
    pattern_command,
    ringing,
    simulate,
)
from flexbiped.control.gain_sets import gain_set
from flexbiped.control.resonance_ratio import closed_loop_poles, closed_loop_tf
from flexbiped.params import Config
from flexbiped.pattern.walking_pattern import WalkingPattern

CFG = Config()
M, K, D, ZG = (CFG.belief.mass, CFG.belief.stiffness, CFG.belief.damping,
               CFG.belief.z_g)


@pytest.fixture(scope="module")
def walk():
    wp = WalkingPattern(CFG.gait)
    return wp, pattern_command(wp)


@pytest.fixture(scope="module")
def runs(walk):
    wp, (t, x, v, a) = walk
    out = {}
    for name in ("robust", "paper", "gravity-aware"):
        r = simulate(gain_set(name, CFG).x_gains, M, K, D, ZG, t, x, v, a,
                     command_end=wp.duration)
        out[name] = (r, metrics(r))
    return out


@pytest.mark.parametrize("name", ["robust", "paper", "gravity-aware"])
@pytest.mark.parametrize("damping", [0.0, D])
def test_x_com_equals_python_control_response(walk, name, damping):
    """The exact-discretised loop against python-control's response of x_com/x_cmd (the TF)."""
    import control

    wp, (t, x, v, a) = walk
    g = gain_set(name, CFG).x_gains
    r = simulate(g, M, K, damping, ZG, t, x, v, a, command_end=wp.duration)
    tf = closed_loop_tf(g, M, K, damping)
    ref = control.forced_response(tf, T=t, U=x).outputs
    # both hold their input linearly between 1 ms samples, on different inputs (r vs x_cmd)
    assert np.max(np.abs(r.x_com - ref)) < 1e-5 * np.max(np.abs(x))


@pytest.mark.parametrize("name", ["robust", "paper"])
def test_x_com_equals_continuous_integration(walk, name):
    """Against an adaptive ODE solution driven by the pattern's analytic command (no hold)."""
    wp, (t, x, v, a) = walk
    g = gain_set(name, CFG).x_gains
    r = simulate(g, M, K, D, ZG, t, x, v, a, command_end=wp.duration)
    A, B = loop_matrices(g, M, K, D)

    def rhs(tt, s):
        p = wp.sample(tt)
        return A @ s + B * (p.com_acc[0] + g.k_gv * p.com_vel[0] + g.k_gp * p.com_pos[0])

    n = 4001  # the first 4 s: the start and the first steps
    sol = solve_ivp(rhs, (0, t[n - 1]), np.zeros(4), t_eval=t[:n], method="DOP853",
                    rtol=1e-10, atol=1e-13, max_step=0.01)
    # the only approximation: r held linearly between 1 ms samples, O(dt² r''); 1 µm on 0.4 m
    assert np.max(np.abs(sol.y[2] - r.x_com[:n])) < 1e-6
    assert np.max(np.abs(sol.y[0] - r.x_g[:n])) < 1e-6
    acc = np.array([A[3] @ s for s in sol.y.T])
    np.testing.assert_allclose(r.x_zmp[:n], sol.y[2] - ZG / 9.81 * acc, atol=1e-6)


@pytest.mark.parametrize("name", ["robust", "paper", "gravity-aware"])
@pytest.mark.parametrize("pendulum", [None, 0.5])
def test_state_matrix_poles_are_python_controls(name, pendulum):
    g = gain_set(name, CFG).x_gains
    eig = np.linalg.eigvals(loop_matrices(g, M, K, D, pendulum)[0])
    for p in closed_loop_poles(g, M, K, D, pendulum):
        assert np.min(np.abs(eig - p)) < 1e-6 * max(1.0, abs(p))


def test_outputs_are_consistent(runs):
    r, _ = runs["paper"]
    np.testing.assert_allclose(r.x_com, r.x_g + r.dx_g, atol=1e-15)
    np.testing.assert_allclose(np.diff(r.t), 1e-3, atol=1e-12)
    # ẍ_com from the state agrees with differentiating x_com twice
    fd = np.gradient(np.gradient(r.x_com, r.t), r.t)
    assert np.max(np.abs(fd[5:-5] - r.a_com[5:-5])) < 2e-3 * np.max(np.abs(r.a_com))


def test_robust_rings_at_omega_a_with_papers_damping(runs):
    _, m = runs["robust"]
    ring = m["ringing"]
    assert ring is not None and ring["peaks"] >= 4
    omega_a = math.sqrt(K / M)  # 6.32 rad/s
    zeta = D / (2 * math.sqrt(K * M))  # 0.079
    assert ring["omega_rad_s"] == pytest.approx(omega_a, rel=0.01)
    assert ring["zeta"] == pytest.approx(zeta, rel=0.02)
    assert 0.07 < ring["zeta"] < 0.09  # the "ζ ≈ 0.08"


def test_ringing_fit_on_a_known_signal():
    t = np.arange(0, 5, 1e-3)
    z, w = 0.2, 4.0
    y = 0.01 * np.exp(-z * w * t) * np.cos(w * math.sqrt(1 - z**2) * t + 0.3) + 0.002
    ring = ringing(t, y, rest=0.002)
    assert ring["zeta"] == pytest.approx(z, rel=1e-3)
    assert ring["omega_rad_s"] == pytest.approx(w, rel=1e-3)
    assert ringing(t, 0.01 * np.exp(-3 * t)) is None


def test_paper_gains_track_without_oscillation(runs):
    (rr, mr), (rp, mp) = runs["robust"], runs["paper"]
    assert mp["ringing"] is None  # no free oscillation above 1 µm once the command stops
    assert mp["residual_rms"] < mr["residual_rms"] / 3
    assert mp["dx_g_max"] < mr["dx_g_max"] / 2
    # the true COG barely steps back (robust: it swings back by several cm every step)
    back = {n: np.max(np.maximum.accumulate(r.x_com) - r.x_com) for n, r in
            (("robust", rr), ("paper", rp))}
    assert back["paper"] < back["robust"] / 3
    assert mp["tracking_rms"] < mr["tracking_rms"]


def test_zmp_becomes_step_like(walk, runs):
    """Paper gains: x_zmp plateaus in single support and never moves back far; robust: not."""
    wp, _ = walk
    step = CFG.gait.step_length

    def plateau_spread(r):
        spreads = []
        for ph in wp.phases[3:-1:2]:  # single supports 2..N
            m = (r.t >= 0.5 * (ph.t0 + ph.t1)) & (r.t < ph.t1)
            spreads.append(np.ptp(r.x_zmp[m]))
        return max(spreads)

    def retreat(r):
        return np.max(np.maximum.accumulate(r.x_zmp) - r.x_zmp)

    rp, rr = runs["paper"][0], runs["robust"][0]
    assert plateau_spread(rp) < 0.15 * step  # flat within 15 % of a step (0.021 m here)
    assert plateau_spread(rp) < 0.2 * plateau_spread(rr)
    assert retreat(rp) < 0.2 * retreat(rr)
    assert runs["paper"][1]["zmp_error_rms"] < runs["robust"][1]["zmp_error_rms"]


def test_metrics_keys(runs):
    for _, m in runs.values():
        assert {"tracking_rms", "tracking_max", "dx_g_max", "dx_g_rms", "zmp_error_rms",
                "zmp_error_max", "residual_rms", "ringing"} <= set(m)
