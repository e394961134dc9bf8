"""Disturbance observers and first-order filters against exactly integrated plants and their
analytic (continuous-time) responses.

The plants are integrated exactly here: a single joint J q̈ = τ − τ_load with τ held over each
1 ms period (constant acceleration within a period), and a 3-D task ẍ = u − d likewise.

These tests found two discretisation errors, since fixed: the velocity-based DOB used g in
its ±g·v terms although v ramps within a period (the joint then accelerated at
(e^{g dt} − 1)/(g dt) times the reference: 1.37× at 600 rad/s), and the PseudoDifferentiator
read a ramp g dt / (1 − e^{−g dt}) times too steep (1.27× at 500 rad/s).
"""

import math

import numpy as np
import pytest

from flexbiped.control.filters import LowPass, PseudoDifferentiator
from flexbiped.control.observers import JointDisturbanceObserver, WorkspaceObserver
from flexbiped.params import Config

DT = 1e-3
CFG = Config().controller
G_JOINT = CFG.joint_dob_cutoff  # 600 rad/s
G_WS = 100.0  # rad/s, Table I (the controller's own comes from control.delay_design)
G_VEL = CFG.velocity_filter_cutoff  # 500 rad/s
J_N = 0.2  # nominal inertia [kg m²]
LOAD = 2.0  # constant load torque [N m]


def _run_joint(cutoff, J, qdd_ref, n=1000, load=LOAD):
    """Closed loop τ = J_n q̈_ref + τ̂_dis on J q̈ = τ − load, exact integration.

    Returns (t_k, τ̂_dis at t_k (after the update with the torque of [t_{k−1}, t_k]),
    acceleration over [t_k, t_{k+1}])."""
    dob = JointDisturbanceObserver(np.array([J_N]), cutoff, DT)
    dob.reset(np.zeros(1), 0.0)
    v = 0.0
    tau_prev = np.zeros(1)
    est, acc = np.empty(n), np.empty(n)
    for k in range(n):
        dob.update(tau_prev, np.array([v]))
        est[k] = dob.tau_dis[0]
        tau = dob.torque(np.array([qdd_ref]))
        a = (tau[0] - load) / J
        v += a * DT  # exact: the torque is held over the period
        tau_prev = tau
        acc[k] = a
    return np.arange(n) * DT, est, acc


@pytest.mark.parametrize("ratio", [1.0, 1.5, 0.6])
def test_joint_dob_rejects_a_constant_load(ratio):
    """q̈_ref = 0: the joint stops accelerating and the estimate equals the load, whatever
    the true inertia J = ratio · J_n."""
    t, est, acc = _run_joint(G_JOINT, ratio * J_N, 0.0)
    assert abs(acc[0]) > 1.0  # the load does act at first
    late = t > 0.2
    assert np.max(np.abs(acc[late])) < 1e-6
    assert np.max(np.abs(est[late] - LOAD)) < 1e-6 * LOAD


@pytest.mark.parametrize(("cutoff", "ratio"), [
    (100.0, 1.0),
    (100.0, 1.5),
    (G_JOINT, 1.0),
])
def test_joint_dob_estimate_converges_first_order_at_its_cutoff(cutoff, ratio):
    """τ̂_dis(t_k) vs τ_load (1 − e^{−g (J_n/J) t_k}): the velocity-based DOB's loop is first
    order at g J_n/J (= g for J = J_n). Tolerance 3 % of the load."""
    J = ratio * J_N
    t, est, _ = _run_joint(cutoff, J, 0.0)
    expected = LOAD * (1.0 - np.exp(-cutoff * (J_N / J) * t))
    err = np.max(np.abs(est - expected))
    print(f"\njoint DOB g={cutoff} J/J_n={ratio}: max |est − curve| = {err / LOAD:.2%} of load")
    assert est[-1] == pytest.approx(LOAD, rel=1e-9)
    assert err < 0.03 * LOAD


@pytest.mark.parametrize("cutoff", [100.0, G_JOINT])
@pytest.mark.parametrize("ratio", [1.0, 1.5])
def test_joint_dob_follows_an_acceleration_reference_despite_a_load(cutoff, ratio):
    """q̈_ref = 5 rad/s² with a constant load: after 10/g the joint accelerates at q̈_ref
    (within 1 %), for J = J_n and J ≠ J_n."""
    qdd_ref = 5.0
    t, _, acc = _run_joint(cutoff, ratio * J_N, qdd_ref)
    late = t > 10.0 / cutoff + 0.05
    print(f"\njoint DOB g={cutoff} J/J_n={ratio}: q̈/q̈_ref = {acc[-1] / qdd_ref:.4f}")
    assert np.max(np.abs(acc[late] - qdd_ref)) < 0.01 * qdd_ref


def test_controller_velocity_chain_follows_an_acceleration_reference():
    """As the controller runs it: encoder angle → PseudoDifferentiator → joint DOB, the
    configured cut-offs; the joint must accelerate at q̈_ref (within 1 %) under a load."""
    dob = JointDisturbanceObserver(np.array([J_N]), G_JOINT, DT)
    vel = PseudoDifferentiator(G_VEL, DT, 1)
    vel.reset(np.zeros(1))
    dob.reset(np.zeros(1), 0.0)
    q, v, qdd_ref = 0.0, 0.0, 5.0
    tau_prev = np.zeros(1)
    for _ in range(1500):
        dob.update(tau_prev, vel(np.array([q])))
        tau = dob.torque(np.array([qdd_ref]))
        a = (tau[0] - LOAD) / J_N
        q += v * DT + 0.5 * a * DT * DT
        v += a * DT
        tau_prev = tau
    print(f"\nencoder→filter→DOB: q̈/q̈_ref = {a / qdd_ref:.4f}")
    assert a == pytest.approx(qdd_ref, rel=0.01)


# ---------------------------------------------------------------- workspace observer
def _run_workspace(a_ref, d, n=1000):
    wob = WorkspaceObserver(G_WS, DT)
    wob.reset(np.zeros(3))
    v = np.zeros(3)
    u_prev = np.zeros(3)
    est, acc = np.empty((n, 3)), np.empty((n, 3))
    for k in range(n):
        est[k] = wob.update(u_prev, v)
        u = a_ref + est[k]  # as eq. (18): the reference plus the estimate
        a = u - d
        v = v + a * DT
        u_prev = u
        acc[k] = a
    return np.arange(n) * DT, est, acc


D_WS = np.array([0.8, -1.5, 3.0])  # constant task disturbance [m/s²]


def test_workspace_observer_estimate_converges_first_order():
    t, est, acc = _run_workspace(np.zeros(3), D_WS)
    expected = np.outer(1.0 - np.exp(-G_WS * t), D_WS)
    err = np.max(np.abs(est - expected) / np.abs(D_WS))
    print(f"\nworkspace observer g={G_WS}: max |est − curve| = {err:.2%} of the disturbance")
    assert err < 0.03
    np.testing.assert_allclose(est[-1], D_WS, rtol=1e-9)
    assert np.max(np.abs(acc[t > 0.2])) < 1e-6


def test_workspace_observer_follows_an_acceleration_reference():
    a_ref = np.array([1.0, -0.5, 2.0])
    t, _, acc = _run_workspace(a_ref, D_WS)
    print(f"\nworkspace observer: a/a_ref = {acc[-1] / a_ref}")
    np.testing.assert_allclose(acc[t > 0.2], np.tile(a_ref, (int(np.sum(t > 0.2)), 1)),
                               rtol=0.01)


# ---------------------------------------------------------------- filters
@pytest.mark.parametrize("g", [20.0, 100.0, 1000.0])
def test_lowpass_step_is_the_sampled_first_order_response(g):
    """Held unit step: after k + 1 periods y = 1 − e^{−g (k+1) dt} (ZOH-exact)."""
    lp = LowPass(g, DT)
    y = np.array([float(lp(1.0)) for _ in range(500)])
    t_end = (np.arange(500) + 1) * DT
    np.testing.assert_allclose(y, 1.0 - np.exp(-g * t_end), atol=1e-12)


@pytest.mark.parametrize("g", [20.0, 100.0, 1000.0])
def test_lowpass_ramp_is_the_continuous_response_to_the_held_ramp(g):
    """Input u_k = t_k held over [t_k, t_{k+1}]: the continuous filter's output at t_{k+1},
    by the closed-form convolution of the staircase; at g = 100 rad/s the steady lag is the
    continuous 1/g plus the half-period hold delay."""
    n = 800
    lp = LowPass(g, DT)
    y = np.array([float(lp(k * DT)) for k in range(n)])
    k = np.arange(n)
    # y(t_{k+1}) = Σ_j u_j [e^{−g (t_{k+1} − t_{j+1})} − e^{−g (t_{k+1} − t_j)}]
    expected = np.array([
        np.sum(np.arange(m + 1) * DT * (np.exp(-g * (m - np.arange(m + 1)) * DT)
                                         - np.exp(-g * (m + 1 - np.arange(m + 1)) * DT)))
        for m in k
    ])
    np.testing.assert_allclose(y, expected, atol=1e-12)
    if g == 100.0:
        lag = k[-1] * DT - y[-1]  # input minus output at the end
        assert lag + DT == pytest.approx(1.0 / g + DT / 2, rel=2e-3)


@pytest.mark.parametrize("g", [100.0, G_VEL])
def test_pseudo_differentiator_step_decays_at_its_cutoff(g):
    """Unit position step: the velocity estimate decays like g e^{−g t}: the ratio of
    successive samples is e^{−g dt}, and it is back to zero after 10/g."""
    d = PseudoDifferentiator(g, DT)
    d.reset(0.0)
    v = np.array([float(d(1.0)) for _ in range(200)])
    n = int(5.0 / (g * DT))  # while e^{−g t} ≥ e^{−5}: well above rounding
    np.testing.assert_allclose(v[1:n] / v[:n - 1], math.exp(-g * DT), rtol=1e-9)
    assert abs(v[int(10 / g / DT) + 1]) < 1e-4 * v[0]
    assert v[0] > 0


@pytest.mark.parametrize("g", [100.0, G_VEL])
def test_pseudo_differentiator_step_velocity_integrates_to_the_step(g):
    """∫ v dt over a unit position step is 1 (∫ g e^{−g t} dt = 1): the velocity estimate
    integrates back to the displacement (within 1 %)."""
    d = PseudoDifferentiator(g, DT)
    d.reset(0.0)
    v = np.array([float(d(1.0)) for _ in range(2000)])
    print(f"\npseudo-differentiator g={g}: ∫v dt = {np.sum(v) * DT:.4f}")
    assert np.sum(v) * DT == pytest.approx(1.0, rel=0.01)


@pytest.mark.parametrize("g", [100.0, G_VEL])
def test_pseudo_differentiator_ramp_gives_the_slope(g):
    """Unit ramp x = t: the continuous g s/(s + g) gives 1 − e^{−g t} → 1; after 10/g the
    estimate must be within 1 % of the true velocity 1."""
    d = PseudoDifferentiator(g, DT)
    d.reset(0.0)
    n = 1000
    v = np.array([float(d(k * DT)) for k in range(n)])
    t = np.arange(n) * DT
    print(f"\npseudo-differentiator g={g}: ramp reads {v[-1]:.4f}")
    late = t > 10.0 / g
    np.testing.assert_allclose(v[late], 1.0 - np.exp(-g * t[late]), rtol=0.01)


def test_joint_dob_does_not_wind_up_under_torque_saturation():
    """Fed the torque really applied (after the limit, as the controller does), the DOB's
    estimate stays the true load while the motor saturates, so once the demand is back in
    range the joint follows its reference at once (no windup to unwind)."""
    limit = 1.5 * LOAD
    dob = JointDisturbanceObserver(np.array([J_N]), G_JOINT, DT)
    dob.reset(np.zeros(1), 0.0)
    v, tau_prev = 0.0, np.zeros(1)
    est, acc, sat = [], [], []
    for k in range(1500):
        qdd_ref = 400.0 if 300 <= k < 800 else 0.0  # asks far more torque than the limit
        dob.update(tau_prev, np.array([v]))
        tau = np.clip(dob.torque(np.array([qdd_ref])), -limit, limit)
        sat.append(abs(tau[0]) >= limit)
        a = (tau[0] - LOAD) / J_N
        v += a * DT
        tau_prev = tau
        est.append(dob.tau_dis[0])
        acc.append(a)
    est, acc, sat = np.array(est), np.array(acc), np.array(sat)
    assert sat[300:800].all()  # the motor really saturated throughout
    np.testing.assert_allclose(est[320:800], LOAD, rtol=1e-3)  # no windup while saturated
    # released at k = 800 with q̈_ref = 0: back to zero acceleration within 10/g
    after = np.arange(len(acc)) > 800 + int(10 / (G_JOINT * DT))
    assert np.max(np.abs(acc[after])) < 1e-3
