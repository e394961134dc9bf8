"""The pelvis IMU: MuJoCo gyro/accelerometer plus BMI088-class noise, bias and bias walk."""

import math

import mujoco
import numpy as np
import pytest

from flexbiped.model.biped import build_model
from flexbiped.model.imu import ACCEL, GYRO, IMU_SITE
from flexbiped.params import Config, with_overrides
from flexbiped.sim.sensors import SensorSuite


def _rig(overrides=None):
    cfg = with_overrides(Config(), overrides or {})
    _, model = build_model(cfg.robot, cfg.sensors.laser, cfg.belief.z_g)
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, 0)
    mujoco.mj_forward(model, data)
    return cfg, model, data


def test_ideal_sensors_read_gravity_and_rotation():
    _, model, data = _rig()
    assert model.site(IMU_SITE).bodyid[0] == model.body("pelvis").id
    R = data.site_xmat[model.site(IMU_SITE).id].reshape(3, 3)
    # at rest (q̈ = 0): specific force = −g expressed in the site frame (+9.81 up)
    data.qacc[:] = 0.0
    mujoco.mj_rnePostConstraint(model, data)
    mujoco.mj_sensorAcc(model, data)
    assert data.sensor(ACCEL).data == pytest.approx(R.T @ [0, 0, 9.81], abs=1e-6)
    assert data.sensor(GYRO).data == pytest.approx([0, 0, 0], abs=1e-12)
    data.qvel[3:6] = [0.1, -0.2, 0.3]  # the free joint's angular velocity (body frame)
    mujoco.mj_forward(model, data)
    assert data.sensor(GYRO).data == pytest.approx(R.T @ data.xmat[1].reshape(3, 3)
                                                   @ [0.1, -0.2, 0.3], abs=1e-9)


def test_noise_and_initial_bias_follow_the_datasheet_figures():
    cfg, model, data = _rig()
    p = cfg.sensors.imu
    suite = SensorSuite(model, cfg.sensors, seed=3, dt=0.001)
    true_g, true_a = data.sensor(GYRO).data.copy(), data.sensor(ACCEL).data.copy()
    b_g, b_a = suite.imu.gyro_bias.copy(), suite.imu.accel_bias.copy()
    n = 4000
    g = np.array([suite.measure(data).gyro for _ in range(n)])
    err_g = g - true_g - b_g
    # σ per sample = density/√dt: 0.014 °/s/√Hz → 7.7e-3 rad/s at 1 kHz
    assert np.std(err_g, axis=0) == pytest.approx(
        np.full(3, p.gyro_noise_density / math.sqrt(0.001)), rel=0.06)
    assert p.gyro_noise_density / math.sqrt(0.001) == pytest.approx(7.72e-3, rel=0.01)
    # the mean is the bias (its walk over 4 s is ~2e-6 rad/s, far below the noise/√n)
    assert np.mean(g, axis=0) - true_g == pytest.approx(b_g, abs=5 * 7.7e-3 / math.sqrt(n))
    a = suite.measure(data).accel
    assert np.all(np.abs(a - true_a - b_a) < 6 * p.accel_noise_density / math.sqrt(0.001))
    # biases drawn with the zero-rate / zero-g offsets: ±1 °/s, ±20 mg scale
    assert np.all(np.abs(b_g) < 5 * p.gyro_bias_sigma) and np.any(np.abs(b_g) > 1e-4)
    assert np.all(np.abs(b_a) < 5 * p.accel_bias_sigma)


def test_bias_random_walk_grows_as_sqrt_time():
    cfg, model, data = _rig({"sensors.imu.noise_scale": 1.0})
    walks = []
    for seed in range(40):
        suite = SensorSuite(model, cfg.sensors, seed=seed, dt=0.001)
        b0 = suite.imu.gyro_bias.copy()
        for _ in range(1000):
            suite.imu.read(data)
        walks.append(suite.imu.gyro_bias - b0)
    expected = cfg.sensors.imu.gyro_bias_walk * math.sqrt(1.0)  # after 1 s
    assert np.std(walks) == pytest.approx(expected, rel=0.25)


def test_noise_scale_zero_is_ideal_and_faults_act():
    cfg, model, data = _rig({"sensors.imu.noise_scale": 0.0,
                             "sensors.faults": ["imu-bias@0.002", "imu@0.004"]})
    suite = SensorSuite(model, cfg.sensors, seed=0, dt=0.001)
    m = suite.measure(data)
    assert m.gyro_valid and m.accel_valid
    assert m.gyro == pytest.approx(data.sensor(GYRO).data, abs=1e-12)
    data.time = 0.002
    m = suite.measure(data)
    step = cfg.sensors.imu.fault_bias_step
    assert m.gyro == pytest.approx(data.sensor(GYRO).data + step, abs=1e-12)
    data.time = 0.004
    m = suite.measure(data)
    assert not m.gyro_valid and not m.accel_valid and np.all(np.isnan(m.gyro))


def test_imu_sample_delay_hands_out_old_readings():
    cfg, model, data = _rig({"sensors.imu.noise_scale": 0.0, "sensors.imu.delay": 0.002})
    suite = SensorSuite(model, cfg.sensors, seed=0, dt=0.001)
    seen = []
    for k in range(5):
        data.qvel[4] = 0.1 * k  # pitch rate of the free joint, body frame
        mujoco.mj_forward(model, data)
        seen.append(suite.measure(data).gyro[1])
    R = data.site_xmat[model.site(IMU_SITE).id].reshape(3, 3).T @ \
        data.xmat[1].reshape(3, 3)
    truth = [R[1, 1] * 0.1 * k for k in range(5)]
    assert seen[2:] == pytest.approx(truth[:3], abs=1e-9)
