"""Support-foot kinematics (eqs. 6–13): Jacobians vs finite differences, the COG vs an
independent mass sum, the paper's column formulas (10), (12) vs J_f, J_g, and the laser
geometry vs MuJoCo's own rangefinders."""

import mujoco
import numpy as np
import pytest

from flexbiped.control.deflection import predicted_beams
from flexbiped.control.joint_order import SUPPORT_FIRST
from flexbiped.control.kinematics import SupportKinematics
from flexbiped.model.biped import build_model
from flexbiped.model.names import ACTUATED_JOINTS, LASER_SITES, other
from flexbiped.model.posture import single_stance_qpos
from flexbiped.params import Config

SUPPORTS = ("right", "left")


@pytest.fixture(scope="module")
def model():
    cfg = Config()
    _, m = build_model(cfg.robot, cfg.sensors.laser, cfg.belief.z_g)
    return m


def _qadr(model):
    return np.array([model.joint(n).qposadr[0] for n in ACTUATED_JOINTS])


def _stance_q(model, support):
    """Actuated angles (actuator order) of the single-stance posture on ``support``."""
    cfg = Config()
    w = cfg.robot.hip_width
    sole = np.array([0.0, (-w if support == "right" else w) / 2, 0.0])
    qpos = single_stance_qpos(model, support, cfg.belief.z_g, 0.05, sole, w)
    return qpos[_qadr(model)].copy()


def _random_postures(model, support, n, seed, spread=0.35):
    """The stance posture plus uniform noise, clipped into the joint ranges."""
    rng = np.random.default_rng(seed)
    q0 = _stance_q(model, support)
    lo = np.array([model.joint(j).range[0] for j in ACTUATED_JOINTS]) + 0.05
    hi = np.array([model.joint(j).range[1] for j in ACTUATED_JOINTS]) - 0.05
    return [np.clip(q0 + rng.uniform(-spread, spread, 12), lo, hi) for _ in range(n)]


def _rigid_data(model, q):
    """Own MjData: pelvis free joint at the identity, flex hinges 0, actuated joints q."""
    d = mujoco.MjData(model)
    d.qpos[:] = 0.0
    d.qpos[3] = 1.0
    d.qpos[_qadr(model)] = q
    mujoco.mj_kinematics(model, d)
    return d


def _sole_frame(model, d, side):
    s = model.site(f"{side}_sole").id
    return d.site_xpos[s].copy(), d.site_xmat[s].reshape(3, 3).copy()


# ---------------------------------------------------------------- finite differences
@pytest.mark.parametrize("support", SUPPORTS)
def test_jacobians_equal_central_finite_differences(model, support):
    kin = SupportKinematics(model)
    perm = SUPPORT_FIRST[support]
    h = 1e-6
    worst = 0.0
    for q in _random_postures(model, support, 6, seed=1 if support == "right" else 2):
        kin.update(q, support)
        J_g, J_f = kin.J_g.copy(), kin.J_f.copy()
        fd_g, fd_f = np.zeros((3, 12)), np.zeros((3, 12))
        for j in range(12):  # controller column j is actuator joint perm[j]
            dq = np.zeros(12)
            dq[perm[j]] = h
            kin.update(q + dq, support)
            pg_p, pf_p = kin.p_g.copy(), kin.p_f.copy()
            kin.update(q - dq, support)
            fd_g[:, j] = (pg_p - kin.p_g) / (2 * h)
            fd_f[:, j] = (pf_p - kin.p_f) / (2 * h)
        err = max(np.max(np.abs(J_g - fd_g)), np.max(np.abs(J_f - fd_f)))
        worst = max(worst, err)
        assert err < 1e-7, (support, err)
        # Non-trivial: the support-leg columns move both points.
        assert np.linalg.norm(J_f[:, :6]) > 0.1 and np.linalg.norm(J_g[:, :6]) > 0.1
    print(f"\nworst |J - FD| for support {support}: {worst:.2e}")


# ---------------------------------------------------------------- COG, eq. (7)
@pytest.mark.parametrize("support", SUPPORTS)
def test_cog_equals_mass_weighted_body_positions_in_sole_frame(model, support):
    kin = SupportKinematics(model)
    mass = np.array(model.body_mass)
    for q in _random_postures(model, support, 5, seed=3):
        d = _rigid_data(model, q)
        com_world = (mass[:, None] * d.xipos).sum(axis=0) / mass.sum()
        p_s, R_s = _sole_frame(model, d, support)
        p_f_world = d.site_xpos[model.site(f"{other(support)}_sole").id]
        kin.update(q, support)
        np.testing.assert_allclose(kin.p_g, R_s.T @ (com_world - p_s), atol=1e-12)
        np.testing.assert_allclose(kin.p_f, R_s.T @ (p_f_world - p_s), atol=1e-12)
    # In the stance posture the COG is over the support sole point, z_g high (eq. 4's z_g).
    kin.update(_stance_q(model, support), support)
    np.testing.assert_allclose(kin.p_g, [0.0, 0.0, Config().belief.z_g], atol=1e-7)


# ---------------------------------------------------------------- column formulas (10), (12)
def _subtree(model, body):
    """Bodies in the MuJoCo subtree of ``body`` (itself included)."""
    out = [body]
    for b in range(body + 1, model.nbody):
        p = model.body_parentid[b]
        if p in out:
            out.append(b)
    return out


@pytest.mark.parametrize("support", SUPPORTS)
def test_paper_column_formula_eq10_matches_swing_foot_jacobian(model, support):
    """j_i = −e_i × (p_f − r_i) for the support-leg joints (the chain rooted at the support
    foot: a support-leg joint turning by +dq turns the support foot by +dq relative to what
    is above it — MuJoCo's tree is rooted at the pelvis — so, the foot held, everything above
    turns by −dq about the joint axis). The swing-leg joints turn their own children, the
    swing foot side, so there j_i = +e_i × (p_f − r_i) with MuJoCo's axis sign."""
    kin = SupportKinematics(model)
    perm = SUPPORT_FIRST[support]
    for q in _random_postures(model, support, 4, seed=5):
        d = _rigid_data(model, q)
        p_s, R_s = _sole_frame(model, d, support)
        kin.update(q, support)
        p_f = kin.p_f
        for j in range(12):
            jid = model.joint(ACTUATED_JOINTS[perm[j]]).id
            e = R_s.T @ d.xaxis[jid]
            r = R_s.T @ (d.xanchor[jid] - p_s)
            sign = -1.0 if j < 6 else 1.0
            np.testing.assert_allclose(kin.J_f[:, j], sign * np.cross(e, p_f - r), atol=1e-12,
                                       err_msg=f"{support} column {j}")


@pytest.mark.parametrize("support", SUPPORTS)
def test_paper_column_formula_eq12_matches_cog_jacobian(model, support):
    """j_gi = −e_i × (x_gi − r_i) Σ_{above i} m_k / M (eqs. 12–13) for the support-leg joints,
    where "the flying side" of support joint i is everything except its MuJoCo subtree."""
    kin = SupportKinematics(model)
    perm = SUPPORT_FIRST[support]
    mass = np.array(model.body_mass)
    M = mass.sum()
    for q in _random_postures(model, support, 4, seed=6):
        d = _rigid_data(model, q)
        p_s, R_s = _sole_frame(model, d, support)
        kin.update(q, support)
        for j in range(6):
            jid = model.joint(ACTUATED_JOINTS[perm[j]]).id
            below = set(_subtree(model, int(model.jnt_bodyid[jid])))
            above = [b for b in range(1, model.nbody) if b not in below]
            m_above = mass[above].sum()
            x_gi = R_s.T @ ((mass[above, None] * d.xipos[above]).sum(0) / m_above - p_s)
            e = R_s.T @ d.xaxis[jid]
            r = R_s.T @ (d.xanchor[jid] - p_s)
            np.testing.assert_allclose(kin.J_g[:, j], -np.cross(e, x_gi - r) * m_above / M,
                                       atol=1e-12, err_msg=f"{support} column {j}")


# ---------------------------------------------------------------- laser geometry
@pytest.mark.parametrize("support", SUPPORTS)
def test_predicted_beams_equal_mujoco_rangefinders_on_the_floor(model, support):
    """Place the rigid robot with its support sole frame on the world floor frame; MuJoCo's
    rangefinders (rays to the floor plane) must read what predicted_beams computes."""
    kin = SupportKinematics(model)
    sensor_adr = [model.sensor_adr[model.sensor(n).id] for n in LASER_SITES]
    for q in _random_postures(model, support, 5, seed=7, spread=0.05):
        kin.update(q, support)
        pred = predicted_beams(kin.laser_pos, kin.laser_dir)
        d = _rigid_data(model, q)
        p_s, R_s = _sole_frame(model, d, support)
        # pelvis pose so that the sole frame becomes the world frame: T_pelvis' = T_s⁻¹
        d.qpos[0:3] = -R_s.T @ p_s
        quat = np.zeros(4)
        mujoco.mju_mat2Quat(quat, R_s.T.flatten())
        d.qpos[3:7] = quat
        mujoco.mj_forward(model, d)
        ps2, Rs2 = _sole_frame(model, d, support)
        np.testing.assert_allclose(ps2, 0.0, atol=1e-12)
        np.testing.assert_allclose(Rs2, np.eye(3), atol=1e-12)
        measured = d.sensordata[sensor_adr]
        # The rays must hit the floor (geom id = floor), else the comparison means nothing.
        gid = np.zeros(1, dtype=np.int32)
        for i, name in enumerate(LASER_SITES):
            s = model.site(name).id
            dist = mujoco.mj_ray(model, d, d.site_xpos[s], d.site_xmat[s].reshape(3, 3)[:, 2],
                                 None, 1, int(model.site_bodyid[s]), gid)
            assert model.geom(int(gid[0])).name == "floor"
            assert dist == pytest.approx(measured[i], abs=1e-12)
        np.testing.assert_allclose(pred, measured, atol=1e-10)
        assert 0.5 < pred[0] < 0.9  # ≈ 0.69 m above the floor


def test_pelvis_and_laser_frames_are_consistent(model):
    """The beams point down the pelvis' −z and sit L apart, left at +y (eq. 1)."""
    cfg = Config()
    kin = SupportKinematics(model)
    q = _stance_q(model, "right")
    kin.update(q, "right")
    d = _rigid_data(model, q)
    _, R_s = _sole_frame(model, d, "right")
    pelvis_z = R_s.T @ d.xmat[model.body("pelvis").id].reshape(3, 3)[:, 2]
    np.testing.assert_allclose(kin.laser_dir, -np.tile(pelvis_z, (2, 1)), atol=1e-12)
    assert np.linalg.norm(kin.laser_pos[0] - kin.laser_pos[1]) == pytest.approx(
        cfg.sensors.laser.spacing, abs=1e-12)
    assert kin.laser_pos[0, 1] > kin.laser_pos[1, 1]
