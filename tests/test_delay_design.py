"""The one-axis loop model of control.delay_design: checked against the controller's own
classes run in a loop, its formulas against python-control, and its findings as numbers."""

import math

import control
import numpy as np
import pytest

from flexbiped.control.command_history import AppliedTorqueHistory
from flexbiped.control.delay_design import (
    AxisLoop,
    acceleration_source_bandwidth,
    closed_loop_matrix,
    dob_loop_gain,
    loop_delay,
    pd_margin,
    state_size,
    worst_mode,
)
from flexbiped.control.filters import PseudoDifferentiator
from flexbiped.control.observers import VelocityDisturbanceObserver


def _run_classes(loop: AxisLoop, q0: float, n: int) -> np.ndarray:
    """The same axis with the controller's classes: (n,) encoder angles."""
    dt, d = loop.dt, loop.delay
    vel = PseudoDifferentiator(loop.velocity_filter_cutoff, dt, 1)
    vel.reset(np.array([q0]))
    obs = VelocityDisturbanceObserver(
        np.array([loop.joint_dob_cutoff, loop.workspace_observer_cutoff]), dt, 2)
    hist_cmd, hist_acc = AppliedTorqueHistory(d, 1), AppliedTorqueHistory(d, 1)
    last_cmd, last_acc = np.zeros(1), np.zeros(1)
    pipe = [0.0] * d
    q, v = q0, 0.0
    out = []
    for _ in range(n):
        out.append(q)
        vh = vel(np.array([q]))[0]
        hist_cmd.exchange(last_cmd)
        hist_acc.exchange(last_acc)
        est = obs.update(np.array([last_cmd[0], last_acc[0]]), np.array([vh, vh]))
        a_task = -loop.Kp * q - loop.Kv * vh + est[1]
        c = a_task + est[0]
        last_cmd[0], last_acc[0] = c, a_task
        pipe.append(c)
        a = loop.mu * pipe.pop(0)
        q, v = q + v * dt + 0.5 * a * dt * dt, v + a * dt
    return np.array(out)


@pytest.mark.parametrize("d, mu", [(0, 1.0), (2, 0.6), (4, 1.3)])
def test_matrix_is_the_controllers_loop(d, mu):
    loop = AxisLoop(delay=d, mu=mu)
    A = closed_loop_matrix(loop)
    x = np.zeros(state_size(loop))
    x[0] = 1e-3
    x[2] = 1e-3  # the velocity filter starts at the angle (reset)
    model = []
    for _ in range(300):
        model.append(x[0])
        x = A @ x
    np.testing.assert_allclose(model, _run_classes(loop, 1e-3, 300), atol=1e-12, rtol=1e-9)


def test_pd_margin_matches_python_control_with_pade():
    for T in (0.0005, 0.0025, 0.0045):
        w_c, pm = pd_margin(2500.0, 100.0, T, 500.0)
        s = control.tf("s")
        num, den = control.pade(T, 9)
        L = (2500 + 100 * s * 500 / (s + 500)) / s ** 2 * control.tf(num, den)
        _, pm_ref, _, w_ref = control.margin(L)
        assert w_c == pytest.approx(w_ref, rel=1e-3)
        assert pm == pytest.approx(pm_ref, abs=0.1)
    # the stated numbers: crossover 105 rad/s; 45° margin lost past ≈ 3.4 ms
    w_c, _ = pd_margin(2500.0, 100.0, 0.0, 500.0)
    assert w_c == pytest.approx(105, abs=1)
    assert pd_margin(2500.0, 100.0, 0.0033, 500.0)[1] > 45 > pd_margin(2500, 100, 0.0035, 500)[1]


def test_dob_small_gain_for_mu_at_most_one_any_delay():
    w = np.logspace(-1, 4, 3000)
    for mu in (0.05, 0.5, 1.0):
        assert np.abs(dob_loop_gain(w, mu, 600.0, 500.0, 0.01)).max() < 1.0
    # and the exact discrete loop with the DOB alone (no outer PD) is stable at 4 ms
    for mu in (0.2, 1.0):
        r, zeta, _ = worst_mode(AxisLoop(delay=4, mu=mu, Kp=0, Kv=0,
                                         workspace_observer_cutoff=0.0))
        assert r <= 1.0 + 1e-9
    # μ = 3 (diagonal nominal inertias on the hip pairs) is not: |L(0)| = 2
    assert abs(dob_loop_gain(np.array([1e-6]), 3.0, 600, 500, 0.0)[0]) == pytest.approx(2.0)


def test_the_measured_instabilities_are_the_models():
    # μ ≈ 3 at 4 ms: the walk's 58.7 Hz hip roll/pitch oscillation while standing
    _, zeta, f = worst_mode(AxisLoop(delay=4, mu=3.0))
    assert zeta < 0 and 50 < f < 62
    # the support knee's μ = 0.155 at 4 ms: the 4–14 Hz ringing (walk: ≈ 10 Hz)
    _, zeta, f = worst_mode(AxisLoop(delay=4, mu=0.155))
    assert zeta < 0 and 8 < f < 14
    # at the paper's zero delay both directions of the nominal-inertia range are stable
    for mu in (0.5, 1.0, 1.5):
        assert worst_mode(AxisLoop(delay=0, mu=mu))[1] > 0.05
    # Table I's workspace observer is the least damped element at 4 ms, μ = 1
    assert worst_mode(AxisLoop(delay=4, mu=1.0))[1] < 0 < \
        worst_mode(AxisLoop(delay=4, mu=1.0, workspace_observer_cutoff=30.0))[1]


def test_acceleration_source_bandwidth_formula():
    T4 = loop_delay(4, 0.001)
    assert acceleration_source_bandwidth(0.155, 600.0, T4) == pytest.approx(25, abs=1)
    assert acceleration_source_bandwidth(0.155, 600.0, loop_delay(1, 0.001)) == \
        pytest.approx(49, abs=1)
    # raising g does not help beyond μ/T
    assert acceleration_source_bandwidth(0.155, 1e6, T4) == pytest.approx(0.155 / T4, rel=1e-3)
    assert math.isclose(loop_delay(0, 0.001), 0.0005)


def test_coupling_spectrum_of_the_nominal_inertias():
    from flexbiped.control.controller import _nominal_encoder_angles
    from flexbiped.control.nominal_inertia import (
        coupled_inertia,
        coupling_spectrum,
        effective_joint_inertia,
    )
    from flexbiped.model.biped import build_model
    from flexbiped.params import Config

    cfg = Config()
    _, model = build_model(cfg.robot.as_designed(), cfg.sensors.laser, cfg.belief.z_g)
    q = _nominal_encoder_angles(model)
    mu = coupling_spectrum(model, q, effective_joint_inertia(model, q, "right"))
    assert 0.4 < mu[0] < 0.55 and 2.8 < mu[-1] < 3.1  # today's diagonal: up to ≈ 3
    Jc = coupled_inertia(model, q)
    np.testing.assert_allclose(coupling_spectrum(model, q, Jc), 1.0, atol=1e-8)
    on_floor = coupling_spectrum(model, q, Jc, sole="right")
    assert on_floor[-1] <= 1.0 + 1e-8
    # the support leg's constrained directions: ankle roll ≈ 0.015, knee ≈ 0.155
    assert on_floor[0] < 0.03 and 0.12 < on_floor[1] < 0.2


# -- the delay design (formula 5) ------------------------------------------------------------

@pytest.fixture(scope="module")
def rigid():
    from flexbiped.control.controller import _nominal_encoder_angles
    from flexbiped.control.nominal_inertia import coupled_inertia
    from flexbiped.model.biped import build_model
    from flexbiped.params import Config

    cfg = Config()
    _, model = build_model(cfg.robot.as_designed(), cfg.sensors.laser, cfg.belief.z_g)
    q = _nominal_encoder_angles(model)
    return cfg, model, q, coupled_inertia(model, q)


def _design(rigid, d):
    from flexbiped.control.delay_design import design_for_delay
    from flexbiped.params import with_overrides

    cfg, model, q, J = rigid
    return design_for_delay(with_overrides(cfg, {"sim.sensor_delay": d * 0.001}), model, q, J)


def test_task_couplings_only_the_vertical_cog_meets_the_support_knee(rigid):
    mu = _design(rigid, 0).mu
    np.testing.assert_allclose(mu, [0.862, 0.589, 0.970, 1.0, 0.997, 0.159], atol=0.005)


@pytest.mark.parametrize("d, g_w_z, omega_z, g_w_other", [
    (0, 72.0, 50.0, 100.0), (1, 36.0, 50.0, 100.0), (2, 30.0, 27.9, 100.0),
    (3, 30.0, 20.2, 88.1), (4, 30.0, 15.6, 64.1)])
def test_the_design_table_of_the_docstring(rigid, d, g_w_z, omega_z, g_w_other):
    D = _design(rigid, d)
    assert D.delay == d and D.loop_delay == pytest.approx((d + 0.5) * 1e-3)
    assert D.workspace_observer_cutoff[5] == pytest.approx(g_w_z, abs=0.1)
    assert D.omega_n[5] == pytest.approx(omega_z, abs=0.1)
    np.testing.assert_allclose(D.workspace_observer_cutoff[:5], g_w_other, atol=0.1)
    np.testing.assert_allclose(D.omega_n[:5], 50.0)  # Table I everywhere else


@pytest.mark.parametrize("d", [1, 2, 3, 4])
def test_the_gain_bound_holds_and_is_tight_on_the_exact_discrete_loop(rigid, d):
    """At the bound every mode is damped by ≥ 0.02 for every μ in [μ_z, 1] — checked on a
    finer μ grid than the design's seven points — and 5 % above it some μ is not."""
    D = _design(rigid, d)
    mu_z, g_w, w = D.mu[5], D.workspace_observer_cutoff[5], D.omega_n[5]

    def zeta(omega, mu):
        return worst_mode(AxisLoop(delay=d, mu=float(mu), workspace_observer_cutoff=g_w,
                                   joint_dob_cutoff=D.joint_dob_cutoff, Kp=omega ** 2,
                                   Kv=2 * omega))[1]

    grid = np.linspace(mu_z, 1.0, 40)
    assert min(zeta(w, m) for m in grid) >= 0.02 - 1e-3
    if w < 50.0:  # a bound below Table I's is tight (at d = 1, formula 6 leaves Table I)
        assert min(zeta(1.05 * w, m) for m in grid) < 0.02


def _python_control_poles(loop: AxisLoop) -> np.ndarray:
    """Closed-loop poles of the axis loop from python-control's discrete transfer functions
    (written from the block equations, not from :func:`period`): the zeros of
    1 − F_d S − L, S = z^{−1−d} (the command history), F_d, F_w the observers' low-passes,
    H_v the velocity filter, P the zero-order-hold double integrator."""
    dt, d = loop.dt, loop.delay
    z = control.tf([1, 0], [1], dt)
    zinv = control.tf([1], [1, 0], dt)
    av = -math.expm1(-loop.velocity_filter_cutoff * dt)
    ag, cg = -math.expm1(-loop.joint_dob_cutoff * dt), math.expm1(loop.joint_dob_cutoff * dt) / dt
    gw = loop.workspace_observer_cutoff
    aw, cw = -math.expm1(-gw * dt), math.expm1(gw * dt) / dt
    S = zinv ** (1 + d)
    G_q = loop.mu * zinv ** d * dt ** 2 * (z + 1) / (2 * (z - 1) ** 2)
    H_v = (av / dt) * (z - 1) / (z - 1 + av)
    F_d, F_w = ag * z / (z - 1 + ag), aw * z / (z - 1 + aw)
    L = G_q * ((-loop.Kp - loop.Kv * H_v + (F_w - 1) * cw * H_v) / (1 - F_w * S)
               + (F_d - 1) * cg * H_v)
    return np.asarray(control.minreal(1 - F_d * S - L, verbose=False).zeros())


@pytest.mark.parametrize("d, mu, g_w, omega", [(4, 0.159, 30.0, 15.6), (1, 1.0, 100.0, 50.0),
                                               (2, 0.5, 30.0, 27.9)])
def test_exact_discrete_poles_match_python_control(d, mu, g_w, omega):
    loop = AxisLoop(delay=d, mu=mu, workspace_observer_cutoff=g_w, Kp=omega ** 2,
                    Kv=2 * omega)
    ev = np.linalg.eigvals(closed_loop_matrix(loop))
    ev = ev[np.abs(ev) > 1e-6]
    ref = _python_control_poles(loop)
    for e in ev:  # every mode of the matrix is a pole of the transfer-function loop
        assert np.min(np.abs(ref - e)) < 1e-4
    assert np.abs(ev).max() == pytest.approx(np.abs(ref).max(), abs=1e-5)


def test_the_controller_runs_the_design_for_the_loops_delay():
    from flexbiped.control.controller import Controller
    from flexbiped.control.gain_sets import gain_set
    from flexbiped.control.reference import StanceReference
    from flexbiped.params import Config, with_overrides

    ref = StanceReference("right", [0, -0.08, 0], [0, -0.08, 0.56], [0, 0.08, 0.02])
    for delay, design_delay, z_gains in ((0.004, None, (15.6 ** 2, 31.2)),
                                         (0.004, 0.0, (2500.0, 100.0)),
                                         (0.0, None, (2500.0, 100.0))):
        cfg = with_overrides(Config(), {"sim.sensor_delay": delay,
                                        "controller.design_delay": design_delay})
        for name in ("robust", "gravity-aware"):
            c = Controller(cfg, gain_set(name, cfg), ref, compiled=False)
            assert c.gains.K_gp[2] == pytest.approx(z_gains[0], rel=0.01)
            assert c.gains.K_gv[2] == pytest.approx(z_gains[1], rel=0.01)
            assert c.gains.K_gp[1] == 2500.0  # the lateral COG keeps Table I
            np.testing.assert_allclose(c.observer.g[12:], c.delay_design.workspace_observer_cutoff)
        if name == "gravity-aware":  # the soft x gains are kept as designed
            assert c.gains.K_gp[0] == gain_set(name, cfg).K_gp[0]


@pytest.mark.parametrize("d, dt, g", [(0, 1e-3, 600.0), (1, 1e-3, 1500.0), (2, 1e-3, 600.0),
                                      (4, 1e-3, 600.0), (1, 5e-4, 1/(1/600 - 5e-4)),
                                      (3, 5e-4, 600.0)])
def test_joint_dob_design_keeps_the_observer_lag_plus_the_delay(d, dt, g):
    """Formula 6: 1/g + d dt = 1/600 where g stays ≤ π/(2 dt); else 600 rad/s."""
    from flexbiped.control.delay_design import joint_dob_design

    got = joint_dob_design(d, dt, 600.0)
    assert got == pytest.approx(g)
    if got != 600.0:
        assert 1.0 / got + d * dt == pytest.approx(1.0 / 600.0)
        assert got <= math.pi / (2 * dt)


def test_the_controller_runs_the_joint_dob_design():
    """The 12 joint DOBs run formula 6's cut-off (1500 rad/s at the default one-period delay)
    unless ``delay_aware_dob`` is off."""
    from flexbiped.control.controller import Controller
    from flexbiped.control.gain_sets import gain_set
    from flexbiped.control.reference import StanceReference
    from flexbiped.params import Config, with_overrides

    ref = StanceReference("right", [0, -0.08, 0], [0, -0.08, 0.56], [0, 0.08, 0.02])
    for over, g in (({}, 1500.0), ({"sim.sensor_delay": 0.0}, 600.0),
                    ({"controller.delay_aware_dob": False}, 600.0),
                    ({"sim.sensor_delay": 0.002}, 600.0)):
        cfg = with_overrides(Config(), over)
        c = Controller(cfg, gain_set("gravity-aware", cfg), ref, compiled=False)
        np.testing.assert_allclose(c.observer.g[:12], g)
        assert c.options()["delay_design"]["joint_dob_cutoff"] == pytest.approx(g)
