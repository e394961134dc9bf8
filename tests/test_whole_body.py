"""Eq. (18): the weighted pseudo-inverse, its null space and damping; the posture constraints
of eqs. (19)–(20), checked against independent least-squares solutions and MuJoCo's forward
kinematics."""

import math

import mujoco
import numpy as np
import pytest
from scipy.linalg import null_space

from flexbiped.control.kinematics import SupportKinematics
from flexbiped.control.posture_constraints import (
    null_space_acceleration,
    posture_command,
    swing_foot_level_angles,
)
from flexbiped.control.whole_body import joint_accelerations, weighted_pseudo_inverse
from flexbiped.model.biped import build_model
from flexbiped.model.names import ACTUATED_JOINTS, other
from flexbiped.params import Config

CFG = Config()
W = np.array(CFG.controller.weights)
#: entries of q_cmd that eq. (20) constrains (support-first, 0-based)
CONSTRAINED = [0, 1, 2, 6, 7, 10, 11]


@pytest.fixture(scope="module")
def model():
    _, m = build_model(CFG.robot, CFG.sensors.laser, CFG.belief.z_g)
    return m


def _bent(knee=1.2):
    """A crouched two-leg posture in actuator order (both soles level, the left one up)."""
    q = np.zeros(12)
    for o, k in ((0, knee), (6, knee + 0.3)):
        q[o + 2], q[o + 3], q[o + 4] = -k / 2, k, -k / 2
    return q


def _stacked(model, q, support="right"):
    kin = SupportKinematics(model)
    kin.update(q, support)
    return np.vstack((kin.J_f, kin.J_g)), kin


def _weighted_min_norm(J, w, b):
    """argmin xᵀWx s.t. Jx = b, independently: y = W^{1/2} x is the minimum-norm solution of
    (J W^{−1/2}) y = b (lstsq)."""
    s = 1.0 / np.sqrt(w)
    y, *_ = np.linalg.lstsq(J * s, b, rcond=None)
    return s * y


# ---------------------------------------------------------------- pseudo-inverse
def test_pseudo_inverse_is_a_right_inverse_and_minimises_the_weighted_norm(model):
    rng = np.random.default_rng(0)
    J, _ = _stacked(model, _bent())
    Jp = weighted_pseudo_inverse(J, W)
    np.testing.assert_allclose(J @ Jp, np.eye(6), atol=1e-10)
    N = null_space(J)
    assert N.shape == (12, 6)
    for _ in range(5):
        b = rng.normal(size=6)
        x = Jp @ b
        np.testing.assert_allclose(x, _weighted_min_norm(J, W, b), atol=1e-9)
        # any other solution x + N z costs more in the W norm
        for _ in range(5):
            x2 = x + N @ rng.normal(scale=0.1, size=6)
            np.testing.assert_allclose(J @ x2, b, atol=1e-9)
            assert x2 @ (W * x2) > x @ (W * x)
    # the weights matter: with W = I the solution differs
    assert not np.allclose(weighted_pseudo_inverse(J, np.ones(12)), Jp, atol=1e-3)


def test_null_space_term_leaves_the_task_accelerations_unchanged(model):
    rng = np.random.default_rng(1)
    J, _ = _stacked(model, _bent())
    Jp = weighted_pseudo_inverse(J, W)
    P = np.eye(12) - Jp @ J
    for _ in range(5):
        phi = rng.normal(scale=10.0, size=12)
        a_f, a_g = rng.normal(size=3), rng.normal(size=3)
        np.testing.assert_allclose(J @ (P @ phi), 0.0, atol=1e-9)
        qdd = joint_accelerations(J, np.concatenate((a_f, a_g)), phi, 1.0 / W)
        np.testing.assert_allclose(J @ qdd, np.concatenate((a_f, a_g)), atol=1e-9)
        # and without task accelerations it is the W-closest null-space motion to φ̈:
        # argmin (x − φ)ᵀW(x − φ) s.t. Jx = 0, via an orthonormal null-space basis N.
        qdd0 = joint_accelerations(J, np.zeros(6), phi, 1.0 / W)
        N = null_space(J)
        ref = N @ np.linalg.solve(N.T @ (W[:, None] * N), N.T @ (W * phi))
        np.testing.assert_allclose(qdd0, ref, atol=1e-9)


def test_damping_bounds_the_solution_at_stretched_knees(model):
    """Both knees straight (knee = 0): J W^{−1/2} loses rank nearly (σ_min ≈ 4e-4); the
    undamped inverse amplifies by 1/σ_min, the damped one by at most 1/(2λ)."""
    lam2 = CFG.controller.singularity_damping
    J, _ = _stacked(model, np.zeros(12))
    sig = np.linalg.svd(J / np.sqrt(W), compute_uv=False)
    assert sig[-1] < 1e-3 and sig[-1] ** 2 < lam2  # the posture really is near-singular
    bound = 1.0 / (2.0 * math.sqrt(lam2))
    Jd = weighted_pseudo_inverse(J, W, lam2)
    J0 = weighted_pseudo_inverse(J, W, 0.0)
    gain_d = np.linalg.norm(np.sqrt(W)[:, None] * Jd, 2)
    gain_0 = np.linalg.norm(np.sqrt(W)[:, None] * J0, 2)
    assert gain_0 == pytest.approx(1.0 / sig[-1], rel=1e-6)
    assert gain_d <= bound * (1 + 1e-9)
    assert gain_d < 0.5 * gain_0
    print(f"\nstretched knees: σ_min = {sig[-1]:.2e}, gain undamped {gain_0:.0f}, "
          f"damped {gain_d:.0f} (bound {bound:.0f})")
    # along a path to the singularity the damped solution stays bounded
    rng = np.random.default_rng(2)
    b = rng.normal(size=6)
    for knee in (0.3, 0.1, 0.03, 0.01, 0.0):
        Jk, _ = _stacked(model, _bent(knee) * (knee > 0))
        x = weighted_pseudo_inverse(Jk, W, lam2) @ b
        # eq. (18) as the controller evaluates it gives the same damped solution
        np.testing.assert_allclose(joint_accelerations(Jk, b, np.zeros(12), 1.0 / W, lam2), x,
                                   rtol=1e-9, atol=1e-9)
        assert np.sqrt(x @ (W * x)) <= bound * np.linalg.norm(b) * (1 + 1e-9)


def test_damped_solution_tends_to_the_exact_one(model):
    J, _ = _stacked(model, _bent())
    exact = weighted_pseudo_inverse(J, W, 0.0)
    errs = [np.max(np.abs(weighted_pseudo_inverse(J, W, lam2) - exact))
            for lam2 in (1e-4, 1e-6, 1e-8, 1e-10)]
    print(f"\n|J⁺_λ − J⁺| for λ² = 1e-4 … 1e-10: {errs}")
    assert errs[-1] < 1e-6
    for a, b in zip(errs, errs[1:], strict=False):
        assert b < a / 50  # O(λ²)


# ---------------------------------------------------------------- posture constraints
def _parallel_posture(rng):
    """Random support-first q with the hip plate parallel to the support sole and the swing
    sole parallel to both (hip yaws 0, roll sums 0, pitch sums 0)."""
    q = np.zeros(12)
    for o in (0, 6):
        knee = rng.uniform(0.4, 1.6)
        ankle = rng.uniform(-0.5, 0.2)
        roll = rng.uniform(-0.15, 0.15)
        q[o + 3], q[o + 4], q[o + 2] = knee, ankle, -knee - ankle
        q[o + 5], q[o + 1] = roll, -roll
    return q


def _sole_rotations(model, q_act, support):
    """(pelvis, swing sole) orientation in the support sole frame, by MuJoCo FK."""
    d = mujoco.MjData(model)
    d.qpos[3] = 1.0
    d.qpos[[model.joint(n).qposadr[0] for n in ACTUATED_JOINTS]] = q_act
    mujoco.mj_kinematics(model, d)
    Rs = d.site_xmat[model.site(f"{support}_sole").id].reshape(3, 3)
    Rf = d.site_xmat[model.site(f"{other(support)}_sole").id].reshape(3, 3)
    Rp = d.xmat[model.body("pelvis").id].reshape(3, 3)
    return Rs.T @ Rp, Rs.T @ Rf


def _to_act(q_sf, support):
    return q_sf if support == "right" else np.r_[q_sf[6:], q_sf[:6]]


@pytest.mark.parametrize("support", ["right", "left"])
def test_posture_command_is_q_when_hip_plate_is_parallel(model, support):
    rng = np.random.default_rng(3)
    kin = SupportKinematics(model)
    for _ in range(5):
        q = _parallel_posture(rng)
        q_act = _to_act(q, support)
        Rp, Rf = _sole_rotations(model, q_act, support)
        np.testing.assert_allclose(Rp, np.eye(3), atol=1e-12)  # the premise, by FK
        np.testing.assert_allclose(Rf, np.eye(3), atol=1e-12)
        kin.update(q_act, support)
        cmd = posture_command(q, kin.R_swing_shank)
        np.testing.assert_allclose(cmd[CONSTRAINED], q[CONSTRAINED], atol=1e-12)
        phi = null_space_acceleration(q, np.zeros(12), kin.R_swing_shank,
                                      np.array(CFG.controller.null_Kp),
                                      np.array(CFG.controller.null_Kv))
        np.testing.assert_allclose(phi, 0.0, atol=1e-9)
        # tilt the hip plate (support hip pitch) and the swing foot: the command then differs
        q2 = q.copy()
        q2[2] += 0.1
        q2[10] -= 0.1  # (the pelvis pitch alone would need +0.1 here)
        Rp2, _ = _sole_rotations(model, _to_act(q2, support), support)
        assert not np.allclose(Rp2, np.eye(3), atol=1e-3)
        kin.update(_to_act(q2, support), support)
        cmd2 = posture_command(q2, kin.R_swing_shank)
        assert cmd2[2] == pytest.approx(q2[2] - 0.1, abs=1e-12)
        assert abs(cmd2[10] - q2[10]) > 0.15  # ≈ 0.2: the swing ankle is asked back


@pytest.mark.parametrize("support", ["right", "left"])
def test_swing_foot_level_angles_level_the_swing_sole(model, support):
    """Hip plate parallel to the support sole (what eq. 20's support entries hold), swing hip
    yaw 0, random swing roll/pitch/knee/ankle: the returned ankle angles make the swing sole's
    orientation equal to the support sole's (MuJoCo FK)."""
    rng = np.random.default_rng(4)
    kin = SupportKinematics(model)
    for _ in range(5):
        q = _parallel_posture(rng)
        q[7:12] += rng.uniform(-0.3, 0.3, 5)  # swing leg anywhere
        kin.update(_to_act(q, support), support)
        q[10], q[11] = swing_foot_level_angles(kin.R_swing_shank)
        _, Rf = _sole_rotations(model, _to_act(q, support), support)
        np.testing.assert_allclose(Rf, np.eye(3), atol=1e-12)


def test_swing_foot_level_angles_make_the_soles_parallel_in_any_posture(model):
    """Support leg off the eq. (20) constraints, hip yaws 0: the two ankle angles can still
    make the soles parallel (normals aligned; the yaw about the normal is not an ankle DOF)."""
    rng = np.random.default_rng(5)
    kin = SupportKinematics(model)
    for _ in range(5):
        q = _parallel_posture(rng)
        q[1:6] += rng.uniform(-0.05, 0.05, 5)
        q[7:12] += rng.uniform(-0.3, 0.3, 5)
        kin.update(q, "right")
        q[10], q[11] = swing_foot_level_angles(kin.R_swing_shank)
        _, Rf = _sole_rotations(model, q, "right")
        tilt = math.acos(min(1.0, Rf[2, 2]))
        assert tilt < 1e-6, f"swing sole tilted {math.degrees(tilt):.3f}°"
