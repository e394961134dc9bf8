"""The compiled dense step (``control.compiled_step``, numba) against the NumPy classes it
replaces: the same controller run with ``compiled=False`` is the oracle.

A real walk's measurements are replayed through both controllers (each with its own model
copy); their torques must agree to rounding, and the two must stay together over the whole
walk (double and single support, support switches, the laser blend). The singular branch of
eq. (18) and the saturation branch are forced explicitly.
"""

import numpy as np
import pytest

from flexbiped.control.compiled_step import (
    SATURATED,
    SINGULAR,
    WORK_SIZE,
    dense_step,
    finish_step,
    singular_system,
)
from flexbiped.control.controller import Controller
from flexbiped.control.gain_sets import gain_set
from flexbiped.model.biped import build_model
from flexbiped.params import Config
from flexbiped.pattern.walking_pattern import WalkingPattern
from flexbiped.sim.walk import SETTLE, run_walk, walk_reference


@pytest.fixture(scope="module")
def walk_measurements():
    """The measurements of a 2-step walk of the gravity-aware controller (the compiled one)."""
    cfg = Config()
    cfg = cfg.model_copy(update={"gait": cfg.gait.model_copy(update={"steps": 2})})
    got = []
    run_walk(cfg, "gravity-aware", observer=lambda rig, k: got.append(rig.loop.measurement))
    return cfg, got


def _controller(cfg, n, compiled):
    _, model = build_model(cfg.robot, cfg.sensors.laser, cfg.belief.z_g, cfg.sim.timestep)
    ref = walk_reference(WalkingPattern(cfg.gait, cfg.belief.gravity),
                         cfg.sim.control_period, n)
    return Controller(cfg, gain_set("gravity-aware", cfg), ref, model=model,
                      calibrate=(0.3, SETTLE - 0.1), compiled=compiled)


def test_compiled_and_numpy_steps_give_the_same_torques_over_a_walk(walk_measurements):
    cfg, meas = walk_measurements
    fast, ref = _controller(cfg, len(meas), True), _controller(cfg, len(meas), False)
    worst, switches, last = 0.0, 0, None
    for m in meas:
        a, b = fast.step(m).tau, ref.step(m).tau
        worst = max(worst, float(np.max(np.abs(a - b))))
        switches += fast.support != last
        last = fast.support
        np.testing.assert_allclose(fast.observer.estimate, ref.observer.estimate,
                                   rtol=1e-9, atol=1e-9)
    print(f"\ncompiled vs NumPy step: worst |Δτ| = {worst:.2e} N m over {len(meas)} periods")
    assert len(meas) > 5000 and switches >= 2  # rooted on the right, then on the left
    assert worst < 1e-8
    assert fast.saturated == ref.saturated
    assert fast.beta == ref.beta == 1.0


def _spd(rng):
    """A random coupled nominal inertia (12, 12), symmetric positive definite [kg m²]."""
    B = rng.normal(size=(12, 12)) * 0.1
    return B @ B.T + np.diag(rng.uniform(0.1, 1, 12))


def _random_args(rng, J, tau_max=100.0):
    perm = np.r_[np.arange(6, 12), np.arange(6)]
    J_n = _spd(rng)
    return dict(
        J=J, p6=rng.normal(size=6), q_act=rng.normal(size=12) * 0.3,
        qd_act=rng.normal(size=12), perm=perm, task=rng.normal(size=18),
        K12=rng.uniform(1, 50, 12), reaction=0.3, obs_y=rng.normal(size=18),
        obs_alpha=np.full(18, 0.3), obs_c=np.full(18, 200.0), u18=rng.normal(size=18),
        v18=np.zeros(18), est=np.zeros(18), G=rng.normal(size=(12, 12)),
        Kv=rng.uniform(0, 5, 12), kp_pitch=10.0, kp_roll=10.0, q_pitch=0.01, q_roll=-0.02,
        w_inv=rng.uniform(0.5, 2, 12), damping=0.0, J_n=J_n, J_inv=np.linalg.inv(J_n), ankle=10,
        ff=1.5, tau_max=np.full(12, tau_max), tau_in=rng.normal(size=12), tau=np.zeros(12),
        work=np.zeros(WORK_SIZE))


def _expected_torques(args, solve):
    """The torques of one dense step, written out from the inputs with NumPy (eqs. 18-23 and
    the observer's closed form), q̈ from ``solve(J, a6, φ̈)``."""
    a = {k: (v.copy() if isinstance(v, np.ndarray) else v) for k, v in args.items()}
    perm, J = a["perm"], a["J"]
    q, qd = a["q_act"][perm], a["qd_act"][perm]
    v6 = J @ qd
    v18 = np.r_[a["qd_act"], v6]
    u18 = np.r_[np.linalg.solve(a["J_n"], a["tau_in"]), a["u18"][12:]]
    cv = a["obs_c"] * v18
    est = a["obs_y"] + a["obs_alpha"] * (u18 + cv - a["obs_y"]) - cv
    task, K = a["task"], a["K12"]
    a6 = task[12:] + K[:6] * (task[:6] - a["p6"]) + K[6:] * (task[6:12] - v6) + est[12:]
    a6[3] += a["reaction"]
    phi = a["G"] @ q - a["Kv"] * qd
    phi[10] += a["kp_pitch"] * a["q_pitch"]
    phi[11] += a["kp_roll"] * a["q_roll"]
    qdd = np.empty(12)
    qdd[perm] = solve(J, a6, phi)
    tau = a["J_n"] @ (qdd + est[:12])
    tau[a["ankle"]] += a["ff"]
    return tau


def test_dense_step_equals_the_equations_written_out():
    from flexbiped.control.whole_body import joint_accelerations

    rng = np.random.default_rng(4)
    args = _random_args(rng, rng.normal(size=(6, 12)), tau_max=1e9)
    args["damping"] = 1e-4
    expected = _expected_torques(
        args, lambda J, a6, phi: joint_accelerations(J, a6, phi, args["w_inv"], 1e-4))
    assert dense_step(**args) == 0
    np.testing.assert_allclose(args["tau"], expected, rtol=1e-9, atol=1e-9)


def test_singular_branch_hands_over_to_least_squares():
    """Two equal task rows make JW⁻¹Jᵀ exactly singular: dense_step must stop with SINGULAR
    and leave A, b for a least-squares y that finish_step turns into the torques written out
    independently (joint_accelerations' least-squares branch)."""
    from flexbiped.control.whole_body import joint_accelerations, least_squares_or_nan

    rng = np.random.default_rng(5)
    J = rng.normal(size=(6, 12))
    J[4] = J[1]
    args = _random_args(rng, J, tau_max=1e9)
    expected = _expected_torques(
        args, lambda J, a6, phi: joint_accelerations(J, a6, phi, args["w_inv"], 0.0))
    status = dense_step(**args)
    assert status == SINGULAR
    y = least_squares_or_nan(*singular_system(args["work"]))
    status = finish_step(y, args["perm"], args["J_n"], args["ankle"], args["ff"],
                         args["tau_max"], args["tau_in"], args["tau"], args["work"])
    assert status == 0
    np.testing.assert_allclose(args["tau"], expected, rtol=1e-9, atol=1e-9)


def test_saturation_clips_and_flags_and_a_nan_becomes_zero():
    rng = np.random.default_rng(6)
    args = _random_args(rng, rng.normal(size=(6, 12)), tau_max=1e-3)
    assert dense_step(**args) & SATURATED
    assert np.all(np.abs(args["tau"]) <= 1e-3)
    args = _random_args(rng, rng.normal(size=(6, 12)))
    args["reaction"] = np.nan  # a NaN reaches every joint through eq. (18)
    assert dense_step(**args) & SATURATED
    assert np.all(args["tau"] == 0.0)


def test_controller_singular_handoff_reproduces_the_regular_solve(walk_measurements,
                                                                 monkeypatch):
    """Through the Controller: pretend every period is singular. The least-squares y of the
    (regular) system equals Cholesky's, so the torques must not change — this exercises the
    Controller's SINGULAR → least squares → finish_step plumbing."""
    import flexbiped.control.controller as controller_module

    cfg, meas = walk_measurements
    meas = meas[:1500]
    regular = _controller(cfg, len(meas), True)
    expected = [regular.step(m).tau for m in meas]
    real = controller_module.dense_step

    def always_singular(*args):
        real(*args)
        return SINGULAR

    monkeypatch.setattr(controller_module, "dense_step", always_singular)
    handed = _controller(cfg, len(meas), True)
    worst = max(float(np.max(np.abs(handed.step(m).tau - e))) for m, e in zip(meas, expected,
                                                                             strict=True))
    assert worst < 1e-8


def test_saturation_is_counted_alike_in_both_paths(walk_measurements):
    """Low torque limits: the compiled and NumPy paths clip and count the same periods."""
    cfg, meas = walk_measurements
    robot = cfg.robot.model_copy(update={f"torque_limit_{j}": 8.0 for j in (
        "hip_yaw", "hip_roll", "hip_pitch", "knee", "ankle_pitch", "ankle_roll")})
    cfg = cfg.model_copy(update={"robot": robot})
    meas = meas[:2000]
    fast, ref = _controller(cfg, len(meas), True), _controller(cfg, len(meas), False)
    worst = max(float(np.max(np.abs(fast.step(m).tau - ref.step(m).tau))) for m in meas)
    assert fast.saturated == ref.saturated > 100
    assert worst < 1e-8
    assert np.all(np.abs(fast.tau) <= 8.0)


@pytest.mark.parametrize("compiled", [True, False])
def test_a_lost_encoder_is_held_then_its_joint_goes_limp(walk_measurements, compiled):
    """A NaN encoder angle holds that joint's last good value (the step goes on with finite
    torques on all 12 joints, counted); past ``encoder_hold_time`` only that joint's motor
    goes limp; when the reading returns the joint is driven again."""
    from flexbiped.control.measurement import Measurement

    cfg, meas = walk_measurements
    hold = cfg.controller.encoder_hold_time
    ctrl = _controller(cfg, len(meas), compiled)
    twin = _controller(cfg, len(meas), compiled)  # sees the held value itself
    for m in meas[:50]:
        ctrl.step(m)
        twin.step(m)
    held = meas[49].q[3]
    dt = cfg.sim.control_period
    n_hold = int(round(hold / dt))
    for k in range(50, 50 + n_hold + 5):
        m = meas[k]
        q = m.q.copy()
        q[3] = np.nan
        tau = ctrl.step(Measurement(t=m.t, q=q, laser=m.laser, laser_valid=m.laser_valid)).tau
        q[3] = held
        tau_twin = twin.step(Measurement(t=m.t, q=q, laser=m.laser,
                                         laser_valid=m.laser_valid)).tau
        if k - 49 <= n_hold:  # within the hold time: exactly as if the value were still read
            np.testing.assert_array_equal(tau, tau_twin)
            assert np.all(np.isfinite(tau)) and np.count_nonzero(tau) == 12
        else:
            assert tau[3] == 0.0 and np.count_nonzero(tau) == 11
    assert ctrl.encoder_holds == n_hold + 5 and ctrl.limp_joints == {3}
    m = meas[50 + n_hold + 5]
    assert ctrl.step(m).tau[3] != 0.0  # the reading is back: driven again


def test_a_non_contiguous_encoder_array_is_accepted(walk_measurements):
    """A strided q (a column of a log, say) gives the same torques as a contiguous one."""
    from flexbiped.control.measurement import Measurement

    cfg, meas = walk_measurements
    a, b = _controller(cfg, len(meas), True), _controller(cfg, len(meas), True)
    log = np.zeros((12, 2))
    for m in meas[:200]:
        log[:, 1] = m.q
        strided = Measurement(t=m.t, q=log[:, 1], laser=m.laser, laser_valid=m.laser_valid)
        np.testing.assert_array_equal(a.step(m).tau, b.step(strided).tau)
