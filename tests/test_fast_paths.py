"""The preallocated 1 kHz fast paths against the simpler reference implementations kept as
oracles, over random inputs with fixed seeds, plus the semantics of their reused buffers.

What is checked against what:

- ``PostureLaw`` vs ``null_space_acceleration`` (eqs. 19–20), random rotations, q, q̇, gains.
- ``TaskSpaceSolver`` vs ``joint_accelerations`` (eq. 18), with and without damping; the
  singular (rank-deficient J) fallback vs an independent pseudo-inverse least-squares solution;
  no state carried from one call to the next.
- The 18-channel ``VelocityDisturbanceObserver`` vs a 12-channel ``JointDisturbanceObserver``
  (torque units) plus a 6-channel ``WorkspaceObserver``, across resets of some/all channels.
- ``LowPass`` with per-channel cutoffs vs one scalar ``LowPass`` per channel;
  ``PseudoDifferentiator`` on a vector vs the scalar version per channel.
- ``WalkingPattern.grid_reference`` and ``sample_many`` vs ``WalkingPattern.sample``;
  ``GridReference`` grid checks and clamping; ``GridSample`` properties vs ``PatternSample``.
- ``ReferenceSample.task`` vs the concatenation of its fields.
- ``SupportKinematics``: attributes are stable views of buffers overwritten in place, the
  layout of ``vectors``, and no state carried across support switches (vs a fresh instance).
"""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from flexbiped.control.filters import LowPass, PseudoDifferentiator
from flexbiped.control.kinematics import SupportKinematics
from flexbiped.control.observers import (
    JointDisturbanceObserver,
    VelocityDisturbanceObserver,
    WorkspaceObserver,
)
from flexbiped.control.posture_constraints import (
    PostureLaw,
    null_space_acceleration,
    swing_foot_level_angles,
)
from flexbiped.control.reference import GridReference, ReferenceSample
from flexbiped.control.whole_body import TaskSpaceSolver, joint_accelerations
from flexbiped.model.biped import build_model
from flexbiped.params import Config
from flexbiped.pattern.walking_pattern import WalkingPattern

DT = 0.001
#: entries of the null-space gains that Table I leaves at zero ('−' in eq. 20), 0-based
ZERO_GAIN = [3, 4, 5, 8, 9]
W_INV = 1.0 / np.array(Config().controller.weights, dtype=float)


# ---------------------------------------------------------------- helpers


def assert_close(actual, expected, rtol=1e-12):
    """Elementwise equality to ``rtol`` relative to the largest magnitude of ``expected``
    (so that entries near zero after a cancellation do not demand a meaningless precision)."""
    expected = np.asarray(expected, dtype=float)
    scale = max(1.0, float(np.max(np.abs(expected)))) if expected.size else 1.0
    np.testing.assert_allclose(actual, expected, rtol=rtol, atol=rtol * scale)


def random_rotation(rng) -> np.ndarray:
    """A rotation matrix from a random unit quaternion."""
    quat = rng.normal(size=4)
    return Rotation.from_quat(quat / np.linalg.norm(quat)).as_matrix()


def random_null_gains(rng, table_zeros: bool) -> tuple[np.ndarray, np.ndarray]:
    """Random (K_p, K_v) of eq. (19); with ``table_zeros`` the '−' entries of Table I are 0."""
    Kp, Kv = rng.uniform(0.0, 5000.0, 12), rng.uniform(0.0, 150.0, 12)
    if table_zeros:
        Kp[ZERO_GAIN] = Kv[ZERO_GAIN] = 0.0
    return Kp, Kv


def least_squares_qdd(J, a, phi, w_inv):
    """Independent eq. (18) for any rank: q̈ = φ̈ + W⁻¹Jᵀ (JW⁻¹Jᵀ)⁺ (a − J φ̈), the
    minimum-norm least-squares solve through the SVD pseudo-inverse."""
    JWi = J * w_inv
    return phi + JWi.T @ np.linalg.pinv(JWi @ J.T) @ (a - J @ phi)


# ---------------------------------------------------------------- PostureLaw


@pytest.mark.parametrize("table_zeros", [True, False], ids=["table_I_zeros", "all_random"])
def test_posture_law_equals_null_space_acceleration(table_zeros):
    rng = np.random.default_rng(20 + table_zeros)
    for _ in range(50):
        Kp, Kv = random_null_gains(rng, table_zeros)
        law = PostureLaw(Kp, Kv)
        for _ in range(10):
            R = random_rotation(rng)
            q, qd = rng.uniform(-1.5, 1.5, 12), rng.uniform(-5.0, 5.0, 12)
            q_pitch, q_roll = swing_foot_level_angles(R)
            assert_close(law(q, qd, q_pitch, q_roll),
                         null_space_acceleration(q, qd, R, Kp, Kv))


def test_posture_law_returns_its_own_buffer():
    rng = np.random.default_rng(3)
    law = PostureLaw(*random_null_gains(rng, True))
    first = law(rng.normal(size=12), rng.normal(size=12), 0.1, -0.2)
    kept = first.copy()
    second = law(rng.normal(size=12), rng.normal(size=12), -0.3, 0.4)
    assert first is second is law.phi
    assert not np.allclose(kept, second)


# ---------------------------------------------------------------- TaskSpaceSolver


@pytest.mark.parametrize("damping", [0.0, 1e-4])
def test_task_space_solver_equals_joint_accelerations(damping):
    rng = np.random.default_rng(40)
    solver = TaskSpaceSolver(W_INV, damping)
    for _ in range(200):
        J, a, phi = rng.normal(size=(6, 12)), rng.normal(size=6) * 5, rng.normal(size=12) * 5
        expected = joint_accelerations(J, a, phi, W_INV, damping)
        assert solver(J, a, phi) is solver.qdd
        assert_close(solver.qdd, expected, rtol=1e-10)


def test_task_space_solver_matches_least_squares_when_full_rank():
    """Both implementations against the independent pseudo-inverse, undamped, full rank."""
    rng = np.random.default_rng(41)
    solver = TaskSpaceSolver(W_INV, 0.0)
    for _ in range(50):
        J, a, phi = rng.normal(size=(6, 12)), rng.normal(size=6), rng.normal(size=12)
        expected = least_squares_qdd(J, a, phi, W_INV)
        assert_close(joint_accelerations(J, a, phi, W_INV), expected, rtol=1e-9)
        assert_close(solver(J, a, phi), expected, rtol=1e-9)


def test_task_space_solver_singular_zero_row_falls_back_to_least_squares():
    """A zero task row makes JW⁻¹Jᵀ exactly singular (Cholesky fails for certain): both
    take the least-squares fallback and agree with it."""
    rng = np.random.default_rng(42)
    solver = TaskSpaceSolver(W_INV, 0.0)
    for row in range(6):
        J, a, phi = rng.normal(size=(6, 12)), rng.normal(size=6), rng.normal(size=12)
        J[row] = 0.0
        ref = joint_accelerations(J, a, phi, W_INV, 0.0)
        fast = solver(J, a, phi)
        assert np.all(np.isfinite(ref)) and np.all(np.isfinite(fast))
        assert_close(fast, ref, rtol=1e-10)
        assert_close(ref, least_squares_qdd(J, a, phi, W_INV), rtol=1e-9)


def test_task_space_solver_singular_equal_rows_is_least_squares():
    rng = np.random.default_rng(43)
    solver = TaskSpaceSolver(W_INV, 0.0)
    for _ in range(50):
        J, a, phi = rng.normal(size=(6, 12)), rng.normal(size=6), rng.normal(size=12)
        i, j = rng.choice(6, 2, replace=False)
        J[j] = J[i]
        expected = least_squares_qdd(J, a, phi, W_INV)
        assert_close(joint_accelerations(J, a, phi, W_INV, 0.0), expected, rtol=1e-6)
        assert_close(solver(J, a, phi), expected, rtol=1e-6)


@pytest.mark.parametrize("damping", [0.0, 1e-4])
def test_task_space_solver_carries_no_state_between_calls(damping):
    rng = np.random.default_rng(44)
    used = TaskSpaceSolver(W_INV, damping)
    for _ in range(20):
        first = [rng.normal(size=(6, 12)), rng.normal(size=6), rng.normal(size=12)]
        second = [rng.normal(size=(6, 12)), rng.normal(size=6), rng.normal(size=12)]
        used(*first)
        after = used(*second).copy()
        fresh = TaskSpaceSolver(W_INV, damping)(*second)
        np.testing.assert_array_equal(after, fresh)


# ---------------------------------------------------------------- observers

G18 = np.r_[np.full(12, 600.0), np.full(6, 100.0)]


def test_stacked_observer_reproduces_joint_and_workspace_observers():
    rng = np.random.default_rng(60)
    J_n = rng.uniform(0.05, 2.0, 12)
    obs = VelocityDisturbanceObserver(G18, DT, 18)
    joint = JointDisturbanceObserver(J_n, 600.0, DT)
    ws = WorkspaceObserver(100.0, DT, 6)

    # The closed form, independent of the classes: y += α (u + c v − y), d̂ = y − c v.
    alpha, c = -np.expm1(-G18 * DT), np.expm1(G18 * DT) / DT

    qd0, v0 = rng.normal(size=12), rng.normal(size=6)
    tau0, d0 = rng.normal(size=12), rng.normal(size=6)
    obs.reset(np.r_[qd0, v0], np.r_[tau0 / J_n, d0])
    joint.reset(qd0, tau0)
    ws.reset(v0, d0)
    y = np.r_[tau0 / J_n, d0] + c * np.r_[qd0, v0]

    for k in range(400):
        if k == 100:  # restart the workspace channels only
            v, d = rng.normal(size=6), rng.normal(size=6)
            obs.reset_channels(slice(12, 18), v, d)
            ws.reset(v, d)
            y[12:] = d + c[12:] * v
        elif k == 200:  # restart the joint channels only
            qd, tau = rng.normal(size=12), rng.normal(size=12)
            obs.reset_channels(slice(0, 12), qd, tau / J_n)
            joint.reset(qd, tau)
            y[:12] = tau / J_n + c[:12] * qd
        elif k == 300:  # restart everything, scalar estimate
            qd, v = rng.normal(size=12), rng.normal(size=6)
            obs.reset(np.r_[qd, v], 0.0)
            joint.reset(qd, 0.0)
            ws.reset(v, 0.0)
            y = c * np.r_[qd, v]
        tau, qd = rng.normal(size=12) * 20, rng.normal(size=12) * 3
        a6, v6 = rng.normal(size=6) * 5, rng.normal(size=6)
        u, v = np.r_[tau / J_n, a6], np.r_[qd, v6]
        est = obs.update(u, v)
        tau_dis = joint.update(tau, qd)
        ws_est = ws.update(a6, v6)
        y = y + alpha * (u + c * v - y)
        assert_close(est, y - c * v, rtol=1e-9)  # the closed form
        assert_close(est[:12], tau_dis / J_n, rtol=1e-11)  # the single-purpose classes
        assert_close(est[12:], ws_est, rtol=1e-11)


def test_observer_update_returns_the_estimate_buffer():
    rng = np.random.default_rng(61)
    obs = VelocityDisturbanceObserver(G18, DT, 18)
    obs.reset(np.zeros(18))
    first = obs.update(rng.normal(size=18), rng.normal(size=18))
    kept = first.copy()
    assert first is obs.estimate
    second = obs.update(rng.normal(size=18), rng.normal(size=18))
    assert second is first is obs.estimate  # the earlier result has been overwritten
    assert not np.allclose(first, kept)


# ---------------------------------------------------------------- filters


def test_lowpass_array_cutoff_equals_scalar_filters_per_channel():
    rng = np.random.default_rng(80)
    cutoffs = rng.uniform(10.0, 2000.0, 7)
    vec = LowPass(cutoffs, DT, 7)
    scalars = [LowPass(g, DT) for g in cutoffs]
    y0 = rng.normal(size=7)
    vec.reset(y0)
    for f, y in zip(scalars, y0, strict=True):
        f.reset(y)
    for k in range(300):
        if k == 150:
            y0 = rng.normal(size=7)
            vec.reset(y0)
            for f, y in zip(scalars, y0, strict=True):
                f.reset(y)
        u = rng.normal(size=7)
        out = vec(u)
        assert out is vec.y
        assert_close(out, [float(f(x)) for f, x in zip(scalars, u, strict=True)])


def test_pseudo_differentiator_vector_matches_scalar_per_channel():
    rng = np.random.default_rng(81)
    vec = PseudoDifferentiator(500.0, DT, 5)
    scalars = [PseudoDifferentiator(500.0, DT) for _ in range(5)]
    x = np.cumsum(rng.normal(size=(300, 5)) * 0.01, axis=0)
    for xk in x:
        out = vec(xk)
        assert out is vec.v
        assert_close(out, [float(d(float(s))) for d, s in zip(scalars, xk, strict=True)])


def test_pseudo_differentiator_vector_matches_scalar_across_reset():
    rng = np.random.default_rng(82)
    vec = PseudoDifferentiator(500.0, DT, 3)
    scalars = [PseudoDifferentiator(500.0, DT) for _ in range(3)]
    for k in range(100):
        if k == 50:
            x0 = rng.normal(size=3)
            vec.reset(x0)
            for d, s in zip(scalars, x0, strict=True):
                d.reset(float(s))
        xk = rng.normal(size=3)
        assert_close(vec(xk), [float(d(float(s))) for d, s in zip(scalars, xk, strict=True)])


# ---------------------------------------------------------------- walking pattern

DELAY = 1.0


@pytest.fixture(scope="module")
def pattern():
    cfg = Config()
    return WalkingPattern(cfg.gait, cfg.belief.gravity)


@pytest.fixture(scope="module")
def grid(pattern):
    n = int(round((DELAY + pattern.duration + 1.0) / DT)) + 1  # both ends included
    return pattern.grid_reference(dt=DT, n=n, delay=DELAY)


def assert_same_sample(s, p):
    """A GridSample (or a PatternSample) equals a PatternSample."""
    assert (s.phase, s.support) == (p.phase, p.support)
    assert_close(s.task, p.task)
    assert_close(s.support_pos, p.support_pos)


def test_grid_reference_equals_pattern_sample_at_every_row(pattern, grid):
    n = len(grid.rows)
    assert (n - 1) * DT >= DELAY + pattern.duration + 1.0 - 1e-9
    for k in range(n):
        assert_same_sample(grid.sample(k * DT), pattern.sample(k * DT - DELAY))


def test_grid_sample_properties_equal_pattern_sample_fields(pattern, grid):
    names = ("com_pos", "com_vel", "com_acc", "swing_pos", "swing_vel", "swing_acc")
    rng = np.random.default_rng(100)
    for k in rng.integers(0, len(grid.rows), 300):
        g, p = grid.sample(k * DT), pattern.sample(k * DT - DELAY)
        assert g.t == k * DT
        for name in names:
            assert_close(getattr(g, name), getattr(p, name))


def test_grid_reference_counts_off_grid_times_instead_of_raising(pattern):
    """Inside the 1 kHz step the reference never raises: a time farther than 0.1 dt from the
    grid (a jittering clock) or a NaN gets the nearest (first) row and is counted."""
    grid = pattern.grid_reference(DT, 3000, DELAY)
    for t, k in ((0.0005, 0), (1.2345, 1234), (-0.0003, 0), (float("nan"), 0)):
        s = grid.sample(t)
        np.testing.assert_array_equal(s.task, grid.rows[k, 0:18])
    assert grid.jitter_count == 4
    grid.sample(0.001)
    assert grid.jitter_count == 4


def test_grid_reference_takes_the_nominal_row_of_a_drifted_clock(grid):
    """MuJoCo's accumulated time (2.1999999999998687 s for 2.2 s) and a jittered clock
    (within 0.1 dt) get the row of their nominal time; the rows are read-only."""
    for t, k in ((2.1999999999998687, 2200), (0.00105, 1), (0.00296, 3)):
        s = grid.sample(t)
        np.testing.assert_array_equal(s.task, grid.rows[k, 0:18])
        assert (s.phase, s.support) == grid.phases[k] and s.t == t
    with pytest.raises(ValueError):
        grid.rows[0, 0] = 1.0


def test_grid_reference_clamps_outside_its_rows(pattern, grid):
    last = len(grid.rows) - 1
    for t in (-DT, -0.5, -100 * DT):
        s = grid.sample(t)
        np.testing.assert_array_equal(s.task, grid.rows[0, 0:18])
        assert (s.phase, s.support) == grid.phases[0]
        assert_same_sample(s, pattern.sample(-DELAY))
    for t in ((last + 1) * DT, (last + 1000) * DT):
        s = grid.sample(t)
        np.testing.assert_array_equal(s.task, grid.rows[last, 0:18])
        assert (s.phase, s.support) == grid.phases[last]
        assert_same_sample(s, pattern.sample(pattern.duration + 5.0))


def test_grid_reference_rejects_malformed_rows():
    with pytest.raises(ValueError):
        GridReference(0.0, DT, np.zeros((3, 20)), [("double", "right")] * 3)
    with pytest.raises(ValueError):
        GridReference(0.0, DT, np.zeros((3, 21)), [("double", "right")] * 2)


def test_sample_many_equals_sample_including_clamping(pattern):
    rng = np.random.default_rng(101)
    boundaries = [ph.t0 for ph in pattern.phases] + [pattern.duration]
    t = np.r_[rng.uniform(-2.0, pattern.duration + 2.0, 2000), boundaries, -1e-9, -5.0,
              pattern.duration + 1e-9, pattern.duration + 5.0]
    rows, idx = pattern.sample_many(t)
    assert rows.shape == (len(t), 27)
    for tk, row, i in zip(t, rows, idx, strict=True):
        p = pattern.sample(float(tk))
        ph = pattern.phases[i]
        assert (ph.kind, ph.support) == (p.phase, p.support)
        assert_close(row[0:18], p.task)
        assert_close(row[18:21], p.support_pos)
        assert_close(row[21:23], p.zmp)
        assert_close(row[23:25], p.com_jerk)
        assert_close(row[25:27], p.com_snap)


# ---------------------------------------------------------------- ReferenceSample


def test_reference_sample_task_is_the_stacked_fields():
    rng = np.random.default_rng(120)
    names = ("swing_pos", "com_pos", "swing_vel", "com_vel", "swing_acc", "com_acc")
    for _ in range(20):
        fields = {name: rng.normal(size=3) for name in names}
        s = ReferenceSample(t=0.3, phase="single", support="left",
                            support_pos=rng.normal(size=3), **fields)
        assert s.task.shape == (18,)
        np.testing.assert_array_equal(s.task, np.concatenate([fields[n] for n in names]))
    only_com = ReferenceSample(t=0.0, phase="double", support="right",
                               com_pos=np.array([0.1, 0.2, 0.3]))
    np.testing.assert_array_equal(only_com.task, np.r_[0, 0, 0, 0.1, 0.2, 0.3, np.zeros(12)])


# ---------------------------------------------------------------- SupportKinematics

KIN_ATTRS = ("p_f", "p_g", "laser_pos", "laser_dir", "R_swing_shank", "J_f", "J_g", "J",
             "vectors")


@pytest.fixture(scope="module")
def model():
    cfg = Config()
    return build_model(cfg.robot, cfg.sensors.laser, cfg.belief.z_g)[1]


def near_stance(rng) -> np.ndarray:
    return rng.uniform(-0.1, 0.1, 12)


def snapshot(kin) -> dict[str, np.ndarray]:
    return {name: getattr(kin, name).copy() for name in KIN_ATTRS}


@pytest.mark.parametrize("support", ["right", "left"])
def test_kinematics_attributes_are_views_overwritten_in_place(model, support):
    rng = np.random.default_rng(140)
    kin = SupportKinematics(model)
    kin.update(near_stance(rng), support)
    objects = {name: getattr(kin, name) for name in KIN_ATTRS}
    before = snapshot(kin)
    kin.update(near_stance(rng), support)
    for name in KIN_ATTRS:
        assert getattr(kin, name) is objects[name], name
        assert not np.allclose(before[name], getattr(kin, name)), name
    for name in ("p_f", "p_g", "laser_pos", "laser_dir", "R_swing_shank"):
        assert np.shares_memory(getattr(kin, name), kin.vectors), name
    for name in ("J_f", "J_g"):
        assert np.shares_memory(getattr(kin, name), kin.J), name


@pytest.mark.parametrize("support", ["right", "left"])
def test_kinematics_vectors_layout(model, support):
    rng = np.random.default_rng(141)
    kin = SupportKinematics(model)
    for _ in range(5):
        kin.update(near_stance(rng), support)
        v = kin.vectors
        np.testing.assert_array_equal(v[0], kin.p_f)
        np.testing.assert_array_equal(v[1], kin.p_g)
        np.testing.assert_array_equal(v[2:4], kin.laser_pos)
        np.testing.assert_array_equal(v[4:6], kin.laser_dir)
        np.testing.assert_array_equal(v[6:9], kin.R_swing_shank.T)
        np.testing.assert_array_equal(kin.J[0:3], kin.J_f)
        np.testing.assert_array_equal(kin.J[3:6], kin.J_g)
        # R_swing_shank against MuJoCo's own frames: R_sᵀ M (support sole, swing shank)
        d, other = kin.data, "left" if support == "right" else "right"
        R_s = d.site_xmat[model.site(f"{support}_sole").id].reshape(3, 3)
        M = d.xmat[model.body(f"{other}_shank").id].reshape(3, 3)
        assert_close(kin.R_swing_shank, R_s.T @ M, rtol=1e-12)
        # the Controller reads R_swing_shank's row 2 as column 2 of rows 6-8 of vectors
        g = kin.vectors.tolist()
        assert (g[6][2], g[7][2], g[8][2]) == tuple(kin.R_swing_shank[2].tolist())
        assert_close(np.linalg.norm(kin.laser_dir, axis=1), np.ones(2), rtol=1e-9)


@pytest.mark.parametrize("order", [("right", "left", "right"), ("left", "right", "left")])
def test_kinematics_support_switch_leaves_no_state(model, order):
    rng = np.random.default_rng(142)
    kin = SupportKinematics(model)
    for _ in range(3):
        q_first, q_other, q = near_stance(rng), near_stance(rng), near_stance(rng)
        kin.update(q_first, order[0])
        kin.update(q_other, order[1])
        kin.update(q, order[2])
        fresh = SupportKinematics(model)
        fresh.update(q, order[2])
        assert kin.support == fresh.support == order[2]
        for name in KIN_ATTRS:
            assert_close(getattr(kin, name), getattr(fresh, name))
