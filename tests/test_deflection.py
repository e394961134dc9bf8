"""Laser deflection sensing, eqs. (1)–(4), against geometry: the robot is turned about its
support foot's passive hinge (the flex joint of the simulated model), MuJoCo's rangefinders
read the beams, and the estimator — given only those readings and the rigid kinematics of the
encoder angles — must return the imposed angle and the true COG shift.

Measured (defaults, unquantized beams, no calibration): Δq_ankle − lean = −h Δ²/(2 l) to
within 10 % (−0.07 µrad at 1 mrad, −27 µrad at 20 mrad; h = 0.06 m the hinge height, l =
0.441 m the lever), and Δx_g within 0.8–2.2 µm per mrad of the true shift of the whole-robot
COG (eq. 4 with ℓ = 0.50 m; the true shift is ≈ 0.5016 m × Δ).
"""

import math

import mujoco
import numpy as np
import pytest

from flexbiped.control.deflection import (
    DeflectionEstimator,
    LaserGate,
    cog_deviation,
    hip_roll_angle,
    mid_distance,
)
from flexbiped.control.kinematics import SupportKinematics
from flexbiped.model.biped import build_model
from flexbiped.model.names import ACTUATED_JOINTS, LASER_SITES, PELVIS
from flexbiped.model.posture import single_stance_qpos
from flexbiped.params import Config

CFG = Config()
L = CFG.sensors.laser.spacing
ELL = CFG.belief.pendulum_length
SOLE = np.array([0.0, -CFG.robot.hip_width / 2, 0.0])


class Robot:
    """The flexible robot standing on its right foot in the identification posture."""

    def __init__(self):
        _, self.model = build_model(CFG.robot, CFG.sensors.laser, CFG.belief.z_g)
        m = self.model
        self.data = mujoco.MjData(m)
        self.qpos0 = single_stance_qpos(m, "right", CFG.belief.z_g, CFG.push.swing_lift,
                                        SOLE, CFG.robot.hip_width)
        self.qadr = np.array([m.joint(n).qposadr[0] for n in ACTUATED_JOINTS])
        self.flex = m.joint("right_ankle_flex").qposadr[0]
        self.sole = m.site("right_sole").id
        self.sensors = [m.sensor_adr[m.sensor(n).id] for n in LASER_SITES]
        self.q = self.qpos0[self.qadr].copy()  # the encoders
        self.kin = SupportKinematics(m)  # the rigid belief (flex held at 0)
        self.kin.update(self.q, "right")

    def pose(self, flex=0.0, sink=0.0, roll=0.0):
        """Set the flex hinge, then place the robot so that the right sole sits at SOLE, level
        (lowered by ``sink``, rolled by ``roll`` about the world x axis through SOLE).
        Returns the beam lengths [d_l, d_r] MuJoCo's rangefinders read."""
        m, d = self.model, self.data
        d.qpos[:] = self.qpos0
        d.qpos[0:3] = 0.0
        d.qpos[3:7] = [1, 0, 0, 0]
        d.qpos[self.flex] = flex
        mujoco.mj_kinematics(m, d)
        p_s = d.site_xpos[self.sole].copy()
        R_s = d.site_xmat[self.sole].reshape(3, 3).copy()
        c, s = math.cos(roll), math.sin(roll)
        R_t = np.array([[1, 0, 0], [0, c, -s], [0, s, c]])  # target sole orientation
        R_b = R_t @ R_s.T
        d.qpos[0:3] = SOLE - [0, 0, sink] - R_b @ p_s
        quat = np.zeros(4)
        mujoco.mju_mat2Quat(quat, R_b.flatten())
        d.qpos[3:7] = quat
        mujoco.mj_forward(m, d)
        np.testing.assert_allclose(d.site_xpos[self.sole], SOLE - [0, 0, sink], atol=1e-12)
        return d.sensordata[self.sensors].copy()

    def com(self):
        return self.data.subtree_com[self.model.body(PELVIS).id].copy()


@pytest.fixture(scope="module")
def robot():
    return Robot()


def _estimate(robot, readings, est=None):
    est = est or DeflectionEstimator(L, ELL)
    diff = est.raw_difference(readings, robot.kin.laser_pos, robot.kin.laser_dir)
    return est.estimate(diff), est


@pytest.mark.parametrize("lean_mrad", [-20.0, -5.0, -1.0, 1.0, 5.0, 20.0])
def test_deflection_and_cog_shift_match_the_imposed_lean(robot, lean_mrad):
    """Forward lean by Δ about the hinge = flex angle −Δ (the foot is the hinge's child)."""
    lean = lean_mrad * 1e-3
    robot.pose(0.0)
    com_rigid = robot.com()
    np.testing.assert_allclose(com_rigid - SOLE, robot.kin.p_g, atol=1e-12)
    readings = robot.pose(-lean)
    (dq, dx), est = _estimate(robot, readings)
    dx_true = robot.com()[0] - com_rigid[0]
    err_q, err_x = dq - lean, dx - dx_true
    print(f"\nlean {lean_mrad:+.0f} mrad: Δq err {err_q * 1e6:+.3f} µrad, Δx_g {dx * 1e3:+.4f} mm "
          f"vs true {dx_true * 1e3:+.4f} mm ({err_x * 1e6 / abs(lean_mrad):+.2f} µm/mrad), "
          f"lever l = {est.lever:.3f} m")
    assert est.lever > 0.15  # the beams are well ahead of the support ankle
    # Eq. (3) is exact to first order; the beam sources turn about the hinge, h above the
    # sole, so the mean beam reads h Δ²/2 too long: err ≈ −h Δ²/(2 l) (−27 µrad at 20 mrad).
    second_order = CFG.robot.hinge_height * lean**2 / (2 * est.lever)
    assert abs(err_q + second_order) < 0.1 * second_order + 1e-9
    assert abs(err_x) < 3e-6 * abs(lean_mrad)  # < 3 µm per mrad (ℓ vs the true lever)
    # signs (DESIGN.md): forward lean → positive Δq, Δx_g, and the true COG moves forward
    assert np.sign(dq) == np.sign(dx) == np.sign(dx_true) == np.sign(lean)


def test_no_lean_reads_zero(robot):
    (dq, dx), _ = _estimate(robot, robot.pose(0.0))
    assert abs(dq) < 1e-12 and abs(dx) < 1e-12


def test_hip_roll_eq1_equals_an_imposed_pelvis_roll(robot):
    """Roll the whole robot about x: θ_hip = atan((d_l − d_r)/L) is exactly the roll, and
    d_mid (eq. 2) the height of the beam sources' midpoint above the floor."""
    for roll in (-0.05, -0.01, 0.0, 0.02, 0.08):
        d_l, d_r = robot.pose(0.0, roll=roll)
        assert hip_roll_angle(d_l, d_r, L) == pytest.approx(roll, abs=1e-12)
        mid = 0.5 * sum(robot.data.site_xpos[robot.model.site(n).id] for n in LASER_SITES)
        assert mid_distance(d_l, d_r, L) == pytest.approx(mid[2], abs=1e-12)
    # positive roll (+y toward +z) lifts the left sensor
    d_l, d_r = robot.pose(0.0, roll=0.03)
    assert d_l > d_r


def test_calibration_offset_absorbs_a_static_sag(robot):
    """Bush sag lowers the robot by 0.4 mm without any lean: uncalibrated it reads as a
    lean; the zero reference taken at rest removes it, and a later lean is measured right."""
    sink = 0.4e-3
    est = DeflectionEstimator(L, ELL)
    rest = robot.pose(0.0, sink=sink)
    diff = est.raw_difference(rest, robot.kin.laser_pos, robot.kin.laser_dir)
    dq_raw, _ = est.estimate(diff)
    assert dq_raw == pytest.approx(math.atan(sink / est.lever), rel=1e-6)  # a false lean
    rng = np.random.default_rng(0)
    for _ in range(50):  # noisy samples at rest: the offset is their mean
        noise = rng.normal(scale=20e-6, size=2)
        est.add_calibration_sample(
            est.raw_difference(rest + noise, robot.kin.laser_pos, robot.kin.laser_dir))
    assert est.offset == pytest.approx(diff, abs=3 * 20e-6 / math.sqrt(50))
    est.offset = diff  # the exact zero reference for the geometric check below
    lean = 0.008
    readings = robot.pose(-lean, sink=sink)
    robot_com_shift = robot.com()[0]
    robot.pose(0.0, sink=sink)
    robot_com_shift -= robot.com()[0]
    dq, dx = est.estimate(est.raw_difference(readings, robot.kin.laser_pos,
                                             robot.kin.laser_dir))
    assert dq == pytest.approx(lean, rel=1e-3)
    assert dx == pytest.approx(robot_com_shift, rel=5e-3)
    assert cog_deviation(dq, ELL) == dx


# ---------------------------------------------------------------- LaserGate
def _smooth(t):
    return np.array([0.55 + 0.02 * math.sin(6.3 * t), 0.56 + 0.02 * math.cos(6.3 * t)])


def test_gate_accepts_smooth_motion():
    gate = LaserGate(CFG.controller.laser_gate)
    t = np.arange(0, 2.0, 1e-3)
    assert all(gate.accept(tk, _smooth(tk)) for tk in t)  # 0.126 m/s peak rate


def test_gate_rejects_a_3cm_jump_and_keeps_going():
    gate = LaserGate(CFG.controller.laser_gate)
    for k in range(100):
        assert gate.accept(k * 1e-3, _smooth(k * 1e-3))
    t = 0.1
    spike = _smooth(t)
    spike[1] -= 0.03  # the right beam meets a foot
    assert not gate.accept(t, spike)
    assert not gate.accept(t + 1e-3, spike)  # still on the foot
    assert gate.accept(t + 2e-3, _smooth(t + 2e-3))  # back on the floor
    up = _smooth(t + 3e-3)
    up[0] += 0.03
    assert not gate.accept(t + 3e-3, up)  # either beam


def test_gate_reopens_after_an_outage():
    """No valid readings for a while (the controller does not call the gate then); when the
    beams come back 3 cm away they are accepted once gate + v_max·(outage) covers the jump."""
    g = CFG.controller.laser_gate
    gate = LaserGate(g)
    d0 = np.array([0.55, 0.56])
    assert gate.accept(0.0, d0)
    jump = d0 + 0.03
    reopen = (0.03 - g) / gate.v_max  # 0.125 s with the defaults
    assert not gate.accept(0.5 * reopen, jump)
    assert not gate.accept(0.9 * reopen, jump)
    assert gate.accept(1.1 * reopen, jump)
    assert gate.accept(1.1 * reopen + 1e-3, jump + 1e-5)  # and tracks from the new level
