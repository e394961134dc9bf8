"""Odometry and the controller's yaw rows (issue 16), on synthetic signals with known truth,
and the 100-step straight walk that keeps its heading.

Truths: a gyro signal made from a known yaw trajectory plus a known bias and white noise; the
rigid model's sole orientations from MuJoCo at chosen joint angles (the hip yaws' own angles
where the chain's other joints are zero); eq. (19) written out for the hip-yaw rows.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from flexbiped.control.estimation.odometry import Odometry
from flexbiped.control.heading import HeadingTask, yawed_support_box
from flexbiped.control.kinematics import SupportKinematics
from flexbiped.control.posture_constraints import PostureLaw
from flexbiped.model.biped import build_model
from flexbiped.params import Config

DT = 0.001


@pytest.fixture(scope="module")
def kin():
    cfg = Config()
    _, m = build_model(cfg.robot.as_designed(), cfg.sensors.laser, cfg.belief.z_g,
                       cfg.sim.timestep)
    return SupportKinematics(m)


def test_kinematic_yaws_follow_the_hip_yaws(kin):
    """Chain pelvis → hip yaw (z) → …: with the other joints at zero the support sole is
    turned by q_s against the pelvis and the swing sole by q_f, so the pelvis reads −q_s
    in the support frame and the swing sole q_f − q_s."""
    q = np.zeros(12)
    q[0], q[6] = 0.2, -0.15  # right (support) hip yaw, left
    kin.update(q, "right")
    pel, sw = kin.yaws()
    assert pel == pytest.approx(-0.2, abs=1e-12)
    assert sw == pytest.approx(-0.15 - 0.2, abs=1e-12)
    kin.update(q, "left")
    pel, sw = kin.yaws()
    assert pel == pytest.approx(0.15, abs=1e-12)
    assert sw == pytest.approx(0.2 + 0.15, abs=1e-12)


def _gyro_run(odo, yaw_of_t, bias, sigma, t_end, still_until, rng, rel=0.0):
    """Feed ``odo`` a gyro z rate = d/dt yaw + bias + noise; standing until ``still_until``."""
    n = int(round(t_end / DT))
    for k in range(n):
        t = k * DT
        rate = (yaw_of_t(t + DT) - yaw_of_t(t)) / DT
        odo.update(t, rel, rate + bias + sigma * rng.standard_normal(), True, t >= 0.3,
                   t < still_until)
    return odo


def test_gyro_bias_from_the_still_stance_and_the_heading_it_keeps():
    """Bias 1°/s, BMI088 noise (σ 7.7e-3 rad/s per 1 ms sample): standing 0.3–2.2 s gives
    σ_b = σ/√1900 = 1.8e-4 rad/s; the estimate is within 4σ_b and the integrated heading of a
    yaw that swings ±5° over 120 s ends within 4σ_b·T of the truth."""
    rng = np.random.default_rng(3)
    bias, sigma = math.radians(1.0), 7.7e-3

    def truth(t):
        return 0.0 if t < 2.2 else math.radians(5.0) * math.sin(0.3 * (t - 2.2))

    odo = _gyro_run(Odometry(DT, "imu"), truth, bias, sigma, 120.0, 2.2, rng)
    sb = sigma / math.sqrt(1900)
    assert odo.bias_samples == 1900
    assert abs(odo.gyro_bias - bias) < 4 * sb
    assert abs(odo.pelvis_yaw - truth(120.0)) < 4 * sb * 118.0
    # the support foot's yaw: the pelvis's minus its yaw in the support frame
    odo.update(120.0, 0.1, bias, True, True, False)
    assert odo.yaw == pytest.approx(odo.pelvis_yaw - 0.1)


def test_an_invalid_gyro_is_never_integrated():
    odo = Odometry(DT, "imu")
    _gyro_run(odo, lambda t: 0.0, 0.01, 0.0, 2.5, 2.2, np.random.default_rng(0))
    held = odo.yaw
    for k in range(500):  # lost for 0.5 s: NaN readings, the encoder chain holds
        odo.update(2.5 + k * DT, 0.0, math.nan, False, True, False)
    assert odo.yaw == held
    odo.update(3.0, 0.0, 0.01, True, True, False)  # back: re-anchored, bias removed
    assert odo.yaw == pytest.approx(held, abs=1e-12)


def test_reroot_chains_through_the_feet():
    """Four steps of a square walked by dead reckoning: each landed sole 0.3 m ahead and
    turned by +90° in its support's frame comes back to the start, heading 360°."""
    for mode in ("encoders", "imu"):
        odo = Odometry(DT, mode)
        odo.start(0.0, 0.0, 0.0)
        for _ in range(4):
            odo.reroot((0.3, 0.0), math.pi / 2, 0.0)
        assert (odo.x, odo.y) == pytest.approx((0.0, 0.0), abs=1e-12)
        assert odo.yaw == pytest.approx(2 * math.pi)
    plan = Odometry(DT, "plan")  # the paper's frame: the plan's yaw, the measured position
    plan.reroot((0.25, -0.16), 0.3, 0.1)
    assert (plan.x, plan.y, plan.yaw) == (0.25, -0.16, 0.1)


class _Ref:
    def __init__(self, phase, yaw):
        self.phase, self.yaw, self.t = phase, np.asarray(yaw, float), 0.0


class _Kin:
    def __init__(self, pel, sw):
        self._y = (pel, sw)
        self.p_f = np.array([0.1, 0.16, 0.0])

    def yaws(self):
        return self._y


def test_hip_yaw_rows_are_eq_19_with_feed_forward():
    """The angles handed to the posture law make its hip-yaw rows
    φ̈ = K_p e + K_v (ṙ − q̇) + r̈ (module docstring of ``control.heading``), the other rows
    untouched; in the walk's double supports only the damping acts."""
    c = Config().controller
    Kp, Kv = np.array(c.null_Kp), np.array(c.null_Kv)
    h = HeadingTask(DT, "imu", Kp, Kv)
    h.active = True
    h.odometry.yaw = 0.3  # support foot's world yaw
    perm = np.array([6, 7, 8, 9, 10, 11, 0, 1, 2, 3, 4, 5])  # left support first
    rng = np.random.default_rng(1)
    q, qd = rng.normal(0, 0.2, 12), rng.normal(0, 0.5, 12)
    pel_rel, sw_rel = -0.05, 0.12
    #  support yaw, swing yaw, rate, acc, pelvis yaw, rate, acc (world)
    ref = _Ref("single", [0.3, 0.5, 0.4, 1.5, 0.4, 0.2, 0.75])
    law = PostureLaw(Kp, Kv)
    phi = law(h.posture_angles(q, qd, perm, _Kin(pel_rel, sw_rel), ref)[perm], qd[perm],
              0.0, 0.0).copy()
    ref_phi = law(q[perm], qd[perm], 0.0, 0.0).copy()
    e_p = pel_rel - (0.4 - 0.3)
    e_f = (0.5 - 0.3) - sw_rel
    assert phi[0] == pytest.approx(Kp[0] * e_p + Kv[0] * (-0.2 - qd[perm][0]) - 0.75)
    assert phi[6] == pytest.approx(Kp[6] * e_f + Kv[6] * (0.4 - 0.2 - qd[perm][6])
                                   + 1.5 - 0.75)
    others = [i for i in range(12) if i not in (0, 6)]
    assert np.array_equal(phi[others], ref_phi[others])
    # the standing start (before the first single support): the pelvis midway, foot held
    ds = law(h.posture_angles(q, qd, perm, _Kin(pel_rel, sw_rel), _Ref("double", ref.yaw))
             [perm], qd[perm], 0.0, 0.0).copy()
    assert ds[0] == pytest.approx(Kp[0] * (pel_rel - sw_rel / 2) - Kv[0] * qd[perm][0])
    assert ds[6] == pytest.approx(-Kv[6] * qd[perm][6])
    h._walking = True  # a double support of the walk: both rows only damp
    ds = law(h.posture_angles(q, qd, perm, _Kin(pel_rel, sw_rel), _Ref("double", ref.yaw))
             [perm], qd[perm], 0.0, 0.0)
    assert ds[0] == pytest.approx(-Kv[0] * qd[perm][0])
    assert ds[6] == pytest.approx(-Kv[6] * qd[perm][6])


def test_idle_heading_hands_the_encoders_through():
    """The paper's straight gait (no yaw reference, ``auto``): the very same array, no
    rotation, the weights unchanged."""
    c = Config().controller
    h = HeadingTask(DT, "auto", np.array(c.null_Kp), np.array(c.null_Kv))

    class Straight:
        phase, t = "double", 0.0

    h.update(0.0, _Kin(0.0, 0.0), None, Straight(), True)
    q = np.arange(12.0)
    assert h.posture_angles(q, q, np.arange(12), _Kin(0.1, 0.1), Straight()) is q
    task = np.arange(18.0)
    h.rotate(task)
    assert np.array_equal(task, np.arange(18.0))
    w = np.ones(12)
    assert h.weights(w, Straight()) is w


def test_rotate_and_the_yawed_box():
    c = Config().controller
    h = HeadingTask(DT, "imu", np.array(c.null_Kp), np.array(c.null_Kv))
    h.active, h.odometry.yaw = True, math.pi / 2
    task = np.zeros(18)
    task[0:2] = (0.0, 0.3)  # a point 0.3 m to the world's left = ahead of a foot facing +y
    task[9:11] = (-1.0, 0.0)
    h.rotate(task)
    assert task[0:2] == pytest.approx((0.3, 0.0))
    assert task[9:11] == pytest.approx((0.0, 1.0))
    box = yawed_support_box(False, (1.0, 2.0), math.pi / 2, None, 0.09, 0.13, 0.06, 0.0)
    assert box == pytest.approx((1.0 - 0.06, 1.0 + 0.06, 2.0 - 0.09, 2.0 + 0.13))


@pytest.mark.parametrize("stabilizer", [True], ids=["stabilizer"])
def test_hundred_straight_steps_keep_heading_and_path(stabilizer):
    """The must-show of issue 16: 100 straight steps, gravity-aware, the gyro's heading
    (``odometry = imu``): no fall, heading within 3°, path within 0.2 m, at the end."""
    from flexbiped.params.config import with_overrides
    from flexbiped.sim.walk import run_walk

    cfg = with_overrides(Config(), {"gait.steps": 100, "sim.sensor_delay": 0.001,
                                    "controller.odometry": "imu",
                                    "dcm_feedback": stabilizer})
    _, s, _ = run_walk(cfg, "gravity-aware")
    assert not s["fell"] and s["steps_completed"] == 100
    assert abs(s["heading_error_deg"]) <= 3.0
    assert abs(s["lateral_error_m"]) <= 0.2
