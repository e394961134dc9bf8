"""The robot model: MJCF export, masses, heights, sensor geometry, ankle springs, rangefinders."""

import json

import mujoco
import numpy as np
import pytest
from scipy.optimize import curve_fit

from flexbiped.model.biped import build_model
from flexbiped.model.names import (
    ACTUATED_JOINTS,
    FLEX_JOINTS,
    FLOOR,
    FOOT_BODIES,
    LASER_SITES,
    NOMINAL_KEY,
    PELVIS,
    SOLE_SITES,
)
from flexbiped.params import Config, with_overrides
from flexbiped.sim.sensors import beam_hits


@pytest.fixture(scope="module")
def exported(tmp_path_factory):
    """``flexbiped model --out DIR --json`` run once: (plain-MuJoCo model, JSON summary)."""
    from conftest import run_cli

    out = tmp_path_factory.mktemp("model")
    res = run_cli("model", "--out", str(out), "--json")
    assert res.returncode == 0, res.stderr
    return mujoco.MjModel.from_xml_path(str(out / "biped.xml")), json.loads(res.stdout)


def _nominal(model):
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key(NOMINAL_KEY).id)
    mujoco.mj_forward(model, data)
    return data


#: MuJoCo's XML writer prints 6 significant digits: the exported file is exact to ~1 µm.
XML_TOL = 2e-6


def test_mjcf_nominal_keyframe_at_rest_on_the_floor(exported):
    model, _ = exported
    data = _nominal(model)
    assert np.all(data.qvel == 0) and np.all(data.ctrl == 0)
    assert np.allclose(data.site_xpos[[model.site(s).id for s in SOLE_SITES], 2], 0, atol=XML_TOL)
    # every bush touches the floor: lowest point of each sphere at z = 0
    bushes = [g for g in range(model.ngeom) if "bush" in (model.geom(g).name or "")]
    assert len(bushes) == 8
    assert np.allclose(data.geom_xpos[bushes, 2] - model.geom_size[bushes, 0], 0, atol=XML_TOL)
    assert data.subtree_com[model.body(PELVIS).id] == pytest.approx([0, 0, 0.56], abs=XML_TOL)
    # both flexible hinges undeflected, feet flat: sole frames level
    flex = model.jnt_qposadr[[model.joint(j).id for j in FLEX_JOINTS]]
    assert np.allclose(data.qpos[flex], 0, atol=XML_TOL)
    for s in SOLE_SITES:
        assert data.site_xmat[model.site(s).id].reshape(3, 3)[:, 2] == pytest.approx([0, 0, 1])


def test_masses_heights_sensors(exported):
    model, js = exported
    assert model.body_subtreemass[0] == pytest.approx(35.0, abs=1e-6)
    data = mujoco.MjData(model)
    data.qpos[:] = 0
    data.qpos[3] = 1.0  # all joints zero: standing upright
    mujoco.mj_kinematics(model, data)
    hip = data.xpos[model.body(PELVIS).id, 2] - data.site_xpos[model.site(SOLE_SITES[0]).id, 2]
    assert hip == pytest.approx(0.895, abs=XML_TOL)
    data = _nominal(model)
    pl, pr = (data.site_xpos[model.site(s).id] for s in LASER_SITES)
    assert pl[2] == pytest.approx(0.69, abs=XML_TOL) and pr[2] == pytest.approx(0.69, abs=XML_TOL)
    assert pl[1] - pr[1] == pytest.approx(0.41, abs=1e-12)  # left beam at +y
    assert data.sensordata[:2] == pytest.approx([0.69, 0.69], abs=XML_TOL)  # then the IMU
    # the JSON summary reports what the MJCF holds
    assert js["total_mass"] == pytest.approx(35.0)
    assert js["mass_above_hinge"] == pytest.approx(35.0 - model.body(FOOT_BODIES[0]).mass[0])
    assert js["hip_height_upright"] == pytest.approx(0.895)
    assert (js["laser_height"], js["laser_spacing"]) == pytest.approx((0.69, 0.41))
    assert js["hinge_height"] == pytest.approx(0.06) and js["joints"] == list(ACTUATED_JOINTS)
    assert js["laser_beams_see_floor_only"] and js["lever_l"] > 0.15


def test_actuators_and_passive_hinges():
    cfg = with_overrides(Config(), {"ankle_stiffness_scale": 1.5})
    _, model = build_model(cfg.robot, cfg.sensors.laser, cfg.belief.z_g)
    assert model.nu == 12
    assert [model.actuator(i).name for i in range(12)] == list(ACTUATED_JOINTS)
    driven = [model.joint(j).name for j in model.actuator_trnid[:, 0]]
    assert driven == list(ACTUATED_JOINTS)
    for j in FLEX_JOINTS:
        jj = model.joint(j)
        assert jj.id not in model.actuator_trnid[:, 0]
        assert jj.type[0] == mujoco.mjtJoint.mjJNT_HINGE and np.allclose(jj.axis, [0, 1, 0])
        assert jj.stiffness[0] == pytest.approx(1.5 * cfg.robot.ankle_stiffness)
        assert model.dof_damping[jj.dofadr[0]] == pytest.approx(cfg.robot.ankle_damping)
    # joint ranges compiled in radians (knee may bend ~150°)
    assert model.joint("right_knee").range == pytest.approx([0.0, 2.6])


def test_without_torque_the_robot_sags(exported):
    """Zero motor torque from the keyframe: nothing holds the robot up; it folds and drops."""
    model, _ = exported
    data = _nominal(model)
    pelvis = model.body(PELVIS).id
    z0, zmax = data.xpos[pelvis, 2], 0.0
    while data.time < 0.2:
        mujoco.mj_step(model, data)
        zmax = max(zmax, data.xpos[pelvis, 2])
    assert zmax < z0 + 1e-3  # no spurious lift (e.g. joints outside their limits)
    assert data.xpos[pelvis, 2] < z0 - 0.05


def test_body_rocks_on_the_ankle_springs():
    """Actuated joints made stiff, feet on the floor: the body above the two hinges is an
    inverted pendulum on two torsion springs, I θ̈ + 2c θ̇ + (2k − M g ℓ) θ = 0. A short push
    must ring at that frequency with that decay, I, M, ℓ taken from the model's bodies."""
    cfg = Config()
    _, model = build_model(cfg.robot, cfg.sensors.laser, cfg.belief.z_g)
    data = _nominal(model)
    act = [model.joint(n).id for n in ACTUATED_JOINTS]
    model.qpos_spring[:] = data.qpos
    model.jnt_stiffness[act] = 1e5
    model.dof_damping[model.jnt_dofadr[act]] = 1000.0
    flex = model.joint(FLEX_JOINTS[0])
    axis = data.xanchor[flex.id]
    feet = {model.body(b).id for b in FOOT_BODIES}
    I = M = Mz = 0.0
    for b in set(range(1, model.nbody)) - feet:
        R = data.ximat[b].reshape(3, 3)
        r = data.xipos[b] - axis
        I += (R @ np.diag(model.body_inertia[b]) @ R.T)[1, 1] + model.body_mass[b] * (
            r[0] ** 2 + r[2] ** 2)
        M, Mz = M + model.body_mass[b], Mz + model.body_mass[b] * r[2]
    k, c = flex.stiffness[0], model.dof_damping[flex.dofadr[0]]
    sigma = c / I
    omega_d = np.sqrt((2 * k - M * 9.81 * Mz / M) / I - sigma**2)

    pelvis = model.body(PELVIS).id
    while data.time < 0.3:  # let the bushes and the stiffened joints settle
        mujoco.mj_step(model, data)
    def pitch():  # pelvis pitch in the world: + leans forward (+z toward +x)
        R = data.xmat[pelvis].reshape(3, 3)
        return np.arctan2(R[0, 2], R[2, 2])

    x0, th0, p0 = data.xpos[pelvis, 0], data.qpos[flex.qposadr[0]], pitch()
    t, th = [], []
    while data.time < 3.3:
        data.xfrc_applied[pelvis, 0] = -8.0 if data.time < 0.4 else 0.0  # push backward
        mujoco.mj_step(model, data)
        if data.time > 0.5:
            t.append(data.time - 0.5)
            th.append(data.qpos[flex.qposadr[0]])
        if abs(data.time - 0.55) < 5e-4:
            # The body leans back mostly on the hinge: a positive flex angle is a backward
            # lean (bush sag and joint compliance add a few %), and the pelvis moves by ~h·lean.
            lean, bend = pitch() - p0, data.qpos[flex.qposadr[0]] - th0
            assert bend > 1e-3 and lean == pytest.approx(-bend, rel=0.1)
            height = data.xpos[pelvis, 2] - axis[2]
            assert data.xpos[pelvis, 0] - x0 == pytest.approx(height * lean, rel=0.1)

    def free(t, c0, c1, a, s, w, p):
        return c0 + c1 * t + a * np.exp(-s * t) * np.cos(w * t + p)

    t, th = np.array(t), np.array(th)
    p, _ = curve_fit(free, t, th, p0=[th[-1], 0, np.ptp(th) / 2, 1.0, omega_d, 0.0])
    assert np.sqrt(np.mean((free(t, *p) - th) ** 2)) < 0.02 * np.ptp(th)
    assert p[4] == pytest.approx(omega_d, rel=0.08)  # joints/bushes not perfectly rigid
    assert p[3] == pytest.approx(sigma, rel=0.25)


def test_rangefinder_is_the_ray_floor_distance():
    """Random pelvis poses (tilt ≤ 0.3 rad): MuJoCo's rangefinder equals −p_z / v_z, the
    distance along the site's +z axis v from its position p to the plane z = 0; the sites
    sit where the docstring says on the pelvis, pointing down."""
    cfg = Config()
    _, model = build_model(cfg.robot, cfg.sensors.laser, cfg.belief.z_g)
    data = _nominal(model)
    q0 = data.qpos.copy()
    pelvis = model.body(PELVIS).id
    floor = model.geom(FLOOR).id
    rng = np.random.default_rng(4)
    worst = 0.0
    for i in range(40):
        axis = np.array([*rng.normal(size=2), 0.0])
        axis /= np.linalg.norm(axis)
        tilt, yaw = (0.0, 0.0) if i == 0 else (rng.uniform(0, 0.3), rng.uniform(-np.pi, np.pi))
        qt, qy = np.zeros(4), np.zeros(4)
        mujoco.mju_axisAngle2Quat(qt, axis, tilt)
        mujoco.mju_axisAngle2Quat(qy, np.array([0.0, 0, 1]), yaw)
        data.qpos[:] = q0
        mujoco.mju_mulQuat(data.qpos[3:7], qt, qy)
        data.qpos[2] = q0[2] + rng.uniform(-0.05, 0.05)
        mujoco.mj_forward(model, data)
        assert beam_hits(model, data) == (floor, floor)
        R = data.xmat[pelvis].reshape(3, 3)
        for name, y in zip(LASER_SITES, (0.205, -0.205), strict=True):
            s = model.site(name).id
            p, v = data.site_xpos[s], data.site_xmat[s].reshape(3, 3)[:, 2]
            local = R.T @ (p - data.xpos[pelvis])
            assert local[:2] == pytest.approx([cfg.sensors.laser.forward_offset, y])
            assert R.T @ v == pytest.approx([0, 0, -1])
            err = abs(data.sensor(name).data[0] - (-p[2] / v[2]))
            worst = max(worst, err)
    assert worst < 1e-9


def test_beam_that_misses_returns_minus_one():
    cfg = Config()
    _, model = build_model(cfg.robot, cfg.sensors.laser, cfg.belief.z_g)
    data = _nominal(model)
    data.qpos[3:7] = [0.0, 1.0, 0.0, 0.0]  # upside down: the beams point at the sky
    mujoco.mj_forward(model, data)
    assert list(data.sensordata[:2]) == [-1.0, -1.0]  # the lasers (then the IMU)
    assert beam_hits(model, data) == (-1, -1)
