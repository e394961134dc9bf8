"""Ground truth (``sim.truth.GroundTruth``) against statics and geometry.

Standing still. The robot starts in a posture (the ``nominal`` double-stance keyframe, and
the single-leg stance of the push experiment) and is *held*: the 12 actuated joints by a
stiff joint-space PD at their initial angles, the base free on its bushes and the two passive
ankle hinges free on their springs. Why held rather than under ``Controller``: the claims
under test are statics — at rest, the floor's normal forces carry the weight and their centre
of pressure lies under the COG — and they must not depend on the controller under test
elsewhere; a PD makes the robot a rigid body on springs whose only motion is the hinge
ringing (ζ ≈ 0.08 at ≈ 1 Hz) that decays in a few seconds. After 8 s the velocities are
checked to be ~0 (< 1e-3), which is the premise of the static balance. The COG is computed
here independently (Σ mᵢ xᵢ / Σ mᵢ over the bodies) and the weight from the model's masses.

Measured at the time of writing: double stance |COP − COG| ≈ 0.003 mm, single stance
≈ 0.26 mm; Σ f_n / (m g) − 1 ≈ 1e-7 and 2e-5.
"""

import math

import mujoco
import numpy as np
import pytest

from flexbiped.model.biped import build_model
from flexbiped.model.names import FLEX_JOINTS, LASER_SITES
from flexbiped.params import Config
from flexbiped.sim.stance import single_stance
from flexbiped.sim.truth import GroundTruth

CFG = Config()
G = 9.81


@pytest.fixture(scope="module")
def robot():
    spec, model = build_model(CFG.robot, CFG.sensors.laser, CFG.belief.z_g,
                              CFG.sim.timestep)
    return spec, model


def _held(model, q0, T=8.0, kp=3000.0, kd=30.0):
    """Hold the actuated joints at q0 by PD for T seconds; returns the data at rest."""
    d = mujoco.MjData(model)
    d.qpos[:] = q0
    d.qvel[:] = 0.0
    mujoco.mj_forward(model, d)
    jnt = model.actuator_trnid[:, 0]
    qa, va = model.jnt_qposadr[jnt], model.jnt_dofadr[jnt]
    qref = q0[qa].copy()
    for _ in range(int(round(T / model.opt.timestep))):
        d.ctrl[:] = kp * (qref - d.qpos[qa]) - kd * d.qvel[va]
        mujoco.mj_step(model, d)
    mujoco.mj_forward(model, d)
    return d


def _independent_com(model, d):
    m = model.body_mass[1:]
    return (m[:, None] * d.xipos[1:]).sum(0) / m.sum()


@pytest.fixture(scope="module")
def standing(robot):
    _, model = robot
    return {"double": _held(model, model.key_qpos[0].copy()),
            "single": _held(model, single_stance(CFG)[0])}


@pytest.mark.parametrize("posture", ["double", "single"])
def test_cop_under_cog_and_normal_force_is_weight_at_rest(robot, standing, posture):
    _, model = robot
    d = standing[posture]
    assert np.max(np.abs(d.qvel)) < 1e-3  # at rest: the statics below must hold
    truth = GroundTruth(model)
    truth.update_contacts(d)
    assert not truth.other_contact
    com = _independent_com(model, d)
    np.testing.assert_allclose(truth.com(d), com, atol=1e-12)
    cop = np.array(truth.cop())
    err = np.hypot(*(cop - com[:2]))
    weight = float(model.body_mass.sum()) * G
    fz = float(truth.foot_force[:, 0].sum())
    print(f"\n{posture}: COP {cop * 1e3} mm, COG {com[:2] * 1e3} mm, |COP − COG| "
          f"{err * 1e3:.4f} mm; Σ f_n = {fz:.3f} N vs m g = {weight:.3f} N "
          f"({(fz / weight - 1) * 100:+.4f} %)")
    assert weight == pytest.approx(35.0 * G)  # the paper's 35 kg
    assert err < 2e-3
    assert fz == pytest.approx(weight, rel=0.01)
    if posture == "single":  # all of it on the right foot, the COP under the right sole
        assert truth.foot_force[1, 0] == 0.0
        sole = truth.sole_pose(d, "right")
        assert abs(cop[1] - sole[1]) < 0.01 and abs(cop[1]) > 0.06
    else:  # symmetric posture: the load is shared equally
        assert truth.foot_force[0, 0] == pytest.approx(truth.foot_force[1, 0], rel=1e-3)


def test_cop_is_nan_in_the_air(robot):
    _, model = robot
    d = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, d, 0)
    d.qpos[2] += 0.2  # lifted 20 cm
    mujoco.mj_forward(model, d)
    truth = GroundTruth(model)
    truth.update_contacts(d)
    assert all(math.isnan(v) for v in truth.cop())
    assert not truth.other_contact


def test_other_contact_flagged_when_a_body_touches_the_floor(robot):
    _, model = robot
    d = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, d, 0)
    d.qpos[2] -= 0.5  # sunk: shanks and thighs in the floor
    mujoco.mj_forward(model, d)
    truth = GroundTruth(model)
    truth.update_contacts(d)
    assert truth.other_contact


def _laser_xy(model):
    d = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, d, 0)
    mujoco.mj_forward(model, d)
    return {n: d.site_xpos[model.site(n).id][:2].copy() for n in LASER_SITES}


@pytest.mark.parametrize("under", [None, *LASER_SITES])
def test_beams_on_floor_false_with_a_box_under_a_beam(under):
    spec, model = build_model(CFG.robot, CFG.sensors.laser, CFG.belief.z_g,
                              CFG.sim.timestep)
    if under is not None:
        x, y = _laser_xy(model)[under]
        box = spec.worldbody.add_geom(name="obstacle", type=mujoco.mjtGeom.mjGEOM_BOX,
                                      size=[0.03, 0.03, 0.04], pos=[x, y, 0.04])
        box.contype, box.conaffinity = 0, 0  # seen by the beam only
        model = spec.compile()
    d = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, d, 0)
    mujoco.mj_forward(model, d)
    readings = [d.sensordata[model.sensor_adr[model.sensor(n).id]] for n in LASER_SITES]
    truth = GroundTruth(model)
    if under is None:
        # both beams see the floor: their readings are the sources' heights (0.69 m)
        np.testing.assert_allclose(readings, CFG.sensors.laser.height, atol=1e-6)
        assert truth.beams_on_floor(d)
    else:
        i = LASER_SITES.index(under)
        assert readings[i] == pytest.approx(CFG.sensors.laser.height - 0.08, abs=1e-6)
        assert not truth.beams_on_floor(d)


def test_beams_on_floor_with_the_robot_tilted(robot):
    """A tilted beam reads the slant distance h/cos θ to the floor: still the floor."""
    _, model = robot
    d = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, d, 0)
    th = 0.1
    d.qpos[3:7] = [math.cos(th / 2), 0.0, math.sin(th / 2), 0.0]  # pitch the whole robot
    mujoco.mj_forward(model, d)
    assert GroundTruth(model).beams_on_floor(d)
    d.qpos[3:7] = [0.0, 1.0, 0.0, 0.0]  # upside down: beams point up
    mujoco.mj_forward(model, d)
    assert not GroundTruth(model).beams_on_floor(d)


def _lean_case(model, theta, yaw=0.0, shift=(0.0, 0.0, 0.0)):
    """Keyframe with the right flex hinge at theta, the base yawed/shifted (kinematics)."""
    d = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, d, 0)
    d.qpos[model.jnt_qposadr[model.joint(FLEX_JOINTS[0]).id]] = theta
    d.qpos[:3] += shift
    d.qpos[3:7] = [math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2)]
    mujoco.mj_forward(model, d)
    return d


@pytest.mark.parametrize("theta", [0.01, -0.02, 0.05])
def test_cog_deviation_equals_the_imposed_lean(robot, theta):
    """Setting the right passive hinge to θ leans everything above it by φ = −θ (model sign:
    + is backward) about the hinge axis, in the right sole's frame. The COG of that part,
    (a_x, a_z) from the hinge at θ = 0, moves by a_x (cos φ − 1) + a_z sin φ; the whole COG
    by that times m_above / m."""
    _, model = robot
    truth = GroundTruth(model)
    d0 = _lean_case(model, 0.0)
    x_rigid = truth.cog_deviation(d0, "right", 0.0)  # rigid COG x in the right sole frame
    assert abs(x_rigid) < 0.1  # it stands over its feet
    foot = model.body("right_foot").id
    hinge = d0.xanchor[model.joint(FLEX_JOINTS[0]).id]
    sole = d0.site_xpos[truth.sole["right"]]
    assert np.allclose(hinge[:2], sole[:2], atol=1e-9)  # sole point directly below the hinge
    m = model.body_mass
    above = [b for b in range(1, model.nbody) if b != foot]
    c = (m[above, None] * d0.xipos[above]).sum(0) / m[above].sum()
    a_x, a_z = c[0] - hinge[0], c[2] - hinge[2]
    phi = -theta
    share = m[above].sum() / m[1:].sum()
    expected = share * (a_x * (math.cos(phi) - 1) + a_z * math.sin(phi))
    for yaw, shift in ((0.0, (0.0, 0.0, 0.0)), (0.6, (0.3, -0.2, 0.0))):
        d = _lean_case(model, theta, yaw, shift)
        got = truth.cog_deviation(d, "right", x_rigid)
        assert got == pytest.approx(expected, rel=1e-9, abs=1e-12)
    # ≈ ℓ tan φ with ℓ the COG height above the hinge (≈ 0.50 m): within the mass share
    ell = truth.com(d0)[2] - hinge[2]
    assert got == pytest.approx(ell * math.tan(phi), rel=0.08)
    # sign (DESIGN.md): a forward lean (θ < 0) puts the true COG ahead: Δx_g > 0
    assert np.sign(got) == -np.sign(theta)


def test_joint_limit_hits_are_detected():
    """``at_joint_limit`` is false in the nominal posture and true with the right knee
    driven to the end of its range (MuJoCo's own jnt_range)."""
    import mujoco

    from flexbiped.model.biped import build_model
    from flexbiped.params import Config
    from flexbiped.sim.truth import GroundTruth

    cfg = Config()
    _, model = build_model(cfg.robot, cfg.sensors.laser)
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, 0)
    truth = GroundTruth(model)
    assert not truth.at_joint_limit(data)
    knee = model.joint("right_knee")
    data.qpos[knee.qposadr[0]] = knee.range[1]
    assert truth.at_joint_limit(data)


def test_contact_forces_from_efc_equal_mujocos_contact_force():
    """The per-foot normal-force sums read from ``efc_force`` (pyramidal cones) equal the
    same sums built with MuJoCo's own ``mj_contactForce``, contact by contact."""
    import mujoco

    from flexbiped.model.biped import build_model
    from flexbiped.params import Config
    from flexbiped.sim.truth import GroundTruth

    cfg = Config()
    _, model = build_model(cfg.robot, cfg.sensors.laser)
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, 0)
    for _ in range(300):  # unactuated: the robot sags onto its bushes
        mujoco.mj_step(model, data)
    truth = GroundTruth(model)
    assert truth._pyramidal and data.ncon >= 4
    truth.update_contacts(data)
    fast = truth.foot_force.copy()
    truth._pyramidal = False  # the contact-by-contact path
    truth.update_contacts(data)
    np.testing.assert_allclose(fast, truth.foot_force, rtol=1e-12, atol=1e-9)
    assert fast[:, 0].sum() > 0


def test_blown_up_catches_a_blow_up_that_mujoco_resets(robot, tmp_path, monkeypatch):
    """MuJoCo answers a NaN velocity by resetting the state (finite again) and warning: the
    loop's blow-up check must still report it."""
    from flexbiped.sim.loop import blown_up

    monkeypatch.chdir(tmp_path)  # MuJoCo appends its warning to ./MUJOCO_LOG.TXT
    _, model = robot
    d = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, d, 0)
    mujoco.mj_step(model, d)
    assert not blown_up(d)
    d.qvel[7] = np.nan
    mujoco.mj_step(model, d)
    assert np.all(np.isfinite(d.qpos)) and np.all(np.isfinite(d.qvel))  # reset by MuJoCo
    assert blown_up(d)


def test_closed_loop_blown_up_reads_the_live_warning_counters(robot, tmp_path, monkeypatch):
    from flexbiped.sim.loop import ClosedLoop

    monkeypatch.chdir(tmp_path)  # MuJoCo appends its warning to ./MUJOCO_LOG.TXT
    _, model = robot
    d = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, d, 0)
    loop = ClosedLoop(model, d, controller=None, sensors=None)  # only its blow-up check
    mujoco.mj_step(model, d)
    assert not loop.blown_up()
    d.qacc_warmstart[:] = 0.0
    d.qvel[8] = np.inf
    mujoco.mj_step(model, d)
    assert loop.blown_up()
