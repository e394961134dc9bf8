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
    """The measurements of a 2-step walk of the proposed controller (the compiled one)."""
    cfg = Config()
    cfg = cfg.model_copy(update={"gait": cfg.gait.model_copy(update={"steps": 2})})
    got = []
    run_walk(cfg, "proposed", observer=lambda rig, k: got.append(rig.loop.measurement))
    return cfg, got


def _controller(cfg, n, compiled):
    _, model = build_model(cfg.robot, cfg.sensors.laser, cfg.cog_model.z_g, cfg.sim.timestep)
    ref = walk_reference(WalkingPattern(cfg.gait, cfg.cog_model.gravity),
                         cfg.sim.control_period, n)
    return Controller(cfg, gain_set("proposed", cfg), ref, model=model,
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


def _random_args(rng, J, tau_max=100.0):
    perm = np.r_[np.arange(6, 12), np.arange(6)]
    return dict(
        J=J, p6=rng.normal(size=6), q_act=rng.normal(size=12) * 0.3,
        qd_act=rng.normal(size=12), perm=perm, task=rng.normal(size=18),
        K12=rng.uniform(1, 50, 12), reaction=0.3, obs_y=rng.normal(size=18),
        obs_alpha=np.full(18, 0.3), obs_c=np.full(18, 200.0), u18=rng.normal(size=18),
        v18=np.zeros(18), est=np.zeros(18), G=rng.normal(size=(12, 12)),
        Kv=rng.uniform(0, 5, 12), kp_pitch=10.0, kp_roll=10.0, q_pitch=0.01, q_roll=-0.02,
        w_inv=rng.uniform(0.5, 2, 12), damping=0.0, J_n=rng.uniform(0.1, 1, 12), ankle=10,
        ff=1.5, tau_max=np.full(12, tau_max), tau_in=rng.normal(size=12), tau=np.zeros(12),
        work=np.zeros(WORK_SIZE))


def test_singular_branch_hands_over_to_least_squares():
    """Two equal task rows make JW⁻¹Jᵀ exactly singular: dense_step must stop with SINGULAR
    and leave A, b for a least-squares y that finish_step turns into the torques of the
    NumPy reference (joint_accelerations' least-squares branch)."""
    from flexbiped.control.whole_body import joint_accelerations

    rng = np.random.default_rng(5)
    J = rng.normal(size=(6, 12))
    J[4] = J[1]
    args = _random_args(rng, J, tau_max=1e9)
    status = dense_step(**args)
    assert status == SINGULAR
    A, b = singular_system(args["work"])
    y = np.linalg.lstsq(A, b, rcond=None)[0]
    status = finish_step(y, args["perm"], args["J_n"], args["ankle"], args["ff"],
                         args["tau_max"], args["tau_in"], args["tau"], args["work"])
    assert status == 0
    # the same q̈ from the NumPy reference, then the same torque law
    w = args["work"]
    a6, phi = w[0:6].copy(), w[6:18].copy()
    qdd_ctrl = joint_accelerations(J, a6, phi, args["w_inv"], 0.0)
    qdd = np.empty(12)
    qdd[args["perm"]] = qdd_ctrl
    tau = (qdd + args["est"][:12]) * args["J_n"]
    tau[args["ankle"]] += args["ff"]
    np.testing.assert_allclose(args["tau"], tau, rtol=1e-9, atol=1e-9)


def test_saturation_clips_and_flags_and_a_nan_becomes_zero():
    rng = np.random.default_rng(6)
    args = _random_args(rng, rng.normal(size=(6, 12)), tau_max=1e-3)
    assert dense_step(**args) & SATURATED
    assert np.all(np.abs(args["tau"]) <= 1e-3)
    args = _random_args(rng, rng.normal(size=(6, 12)))
    args["reaction"] = np.nan  # a NaN reaches every joint through eq. (18)
    assert dense_step(**args) & SATURATED
    assert np.all(args["tau"] == 0.0)
