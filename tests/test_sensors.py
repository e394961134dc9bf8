"""Sensor models: quantization, range, dropout, noise, validity, determinism, MuJoCo agreement."""

import math

import mujoco
import numpy as np
import pytest

from flexbiped.errors import FlexbipedError
from flexbiped.model.biped import build_model
from flexbiped.model.names import ACTUATED_JOINTS, FLOOR, LASER_SITES, NOMINAL_KEY
from flexbiped.params import Config, EncoderParams, LaserParams, SensorParams
from flexbiped.sim.sensors import EncoderModel, LaserModel, SensorSuite, beam_hits, quantize


@pytest.fixture(scope="module")
def robot():
    cfg = Config()
    _, model = build_model(cfg.robot, cfg.sensors.laser, cfg.belief.z_g)
    return model


def _nominal(model):
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key(NOMINAL_KEY).id)
    mujoco.mj_forward(model, data)
    return data


def _laser(model, rng_seed=0, **kw) -> LaserModel:
    return LaserModel(model, LaserParams(**kw), np.random.default_rng(rng_seed))


def _set_range(data, model, d):
    """Overwrite both rangefinder readings (the sensor models only read sensordata)."""
    for name, v in zip(LASER_SITES, d, strict=True):
        data.sensordata[model.sensor_adr[model.sensor(name).id]] = v


def test_laser_quantized_to_resolution(robot):
    data = _nominal(robot)
    lm = _laser(robot)
    for true in np.linspace(0.3, 0.7, 37) + 1.234e-6:
        _set_range(data, robot, [true, true + 0.0000251])
        d, ok = lm.read(data)
        assert ok.all()
        assert np.allclose(d / 50e-6, np.round(d / 50e-6), atol=1e-6)  # on the 50 µm grid
        assert np.all(np.abs(d - [true, true + 0.0000251]) <= 25e-6 + 1e-12)


def test_laser_range_limits_and_no_hit(robot):
    data = _nominal(robot)
    lm = _laser(robot, resolution=0.0)
    for raw, expect in [(0.2499, False), (0.25, True), (0.75, True), (0.7501, False),
                        (-1.0, False), (5.0, False)]:
        _set_range(data, robot, [raw, 0.5])
        d, ok = lm.read(data)
        assert ok[0] == expect, raw
        assert ok[1] and d[1] == 0.5
        assert (d[0] == raw) if expect else math.isnan(d[0])


def test_dropout_rate_and_nan(robot):
    data = _nominal(robot)
    p, n = 0.2, 10_000
    lm = _laser(robot, rng_seed=3, dropout=p)
    lost = np.zeros(2)
    for _ in range(n // 2):
        d, ok = lm.read(data)
        assert np.array_equal(np.isnan(d), ~ok)  # invalid is NaN, valid is a number
        lost += ~ok
    rate = lost.sum() / n
    assert abs(rate - p) < 4 * math.sqrt(p * (1 - p) / n)
    assert abs(lost[0] - lost[1]) < 8 * math.sqrt(p * (1 - p) * n / 2)  # independent per beam


def test_noise_sigma_recovered(robot):
    data = _nominal(robot)
    sigma = 0.5e-3
    lm = _laser(robot, rng_seed=5, noise=sigma)
    d = np.array([lm.read(data)[0] for _ in range(5000)])
    err = d - 0.69
    assert np.all(np.abs(err.mean(axis=0)) < 4 * sigma / math.sqrt(5000))
    # quantization adds step²/12 of variance
    assert np.allclose(err.std(axis=0), math.sqrt(sigma**2 + 50e-6**2 / 12), rtol=0.05)
    assert abs(np.corrcoef(err.T)[0, 1]) < 0.06  # the two beams' noise is independent


def test_same_seed_same_readings(robot):
    data = _nominal(robot)
    sens = SensorParams(laser=LaserParams(noise=1e-4, dropout=0.3))
    a, b, c = (SensorSuite(robot, sens, seed=s) for s in (7, 7, 8))
    ra = [a.measure(data).laser for _ in range(200)]
    rb = [b.measure(data).laser for _ in range(200)]
    rc = [c.measure(data).laser for _ in range(200)]
    assert np.array_equal(np.array(ra), np.array(rb), equal_nan=True)
    assert not np.array_equal(np.array(ra), np.array(rc), equal_nan=True)


def test_faults(robot):
    data = _nominal(robot)
    lm = _laser(robot)
    d0, _ = lm.read(data)
    lm.set_fault(0, "stuck")
    lm.set_fault(1, "out_of_range")
    _set_range(data, robot, [0.6, 0.6])
    d, ok = lm.read(data)
    assert d[0] == d0[0] == pytest.approx(0.69) and ok[0]
    assert not ok[1] and math.isnan(d[1])
    lm.set_fault(0, None)
    assert lm.read(data)[0][0] == pytest.approx(0.6)
    with pytest.raises(FlexbipedError, match="not one of"):
        lm.set_fault(0, "melted")


def test_encoder_quantization(robot):
    data = _nominal(robot)
    enc = EncoderModel(robot, EncoderParams(counts_per_rev=4096))
    step = 2 * math.pi / 4096
    qadr = [robot.jnt_qposadr[robot.joint(n).id] for n in ACTUATED_JOINTS]
    rng = np.random.default_rng(0)
    for _ in range(50):
        data.qpos[qadr] = rng.uniform(-1, 1, 12)
        q = enc.read(data)
        assert np.all(np.abs(q - data.qpos[qadr]) <= step / 2 + 1e-15)
        assert np.allclose(q / step, np.round(q / step), atol=1e-9)
    assert quantize(np.array([0.3]), 0.0)[0] == 0.3


def test_measurement_matches_mujoco(robot):
    """Every field against MuJoCo's own values: qpos by joint name, rangefinders, time."""
    cfg = Config()
    data = _nominal(robot)
    data.qvel[6:] = np.random.default_rng(1).normal(0, 0.1, robot.nv - 6)  # joints move
    suite = SensorSuite(robot, cfg.sensors, seed=0)
    for _ in range(30):
        mujoco.mj_step1(robot, data)  # position stage done: sensordata matches qpos
        m = suite.measure(data)
        q_true = [data.qpos[robot.jnt_qposadr[robot.joint(n).id]] for n in ACTUATED_JOINTS]
        assert m.t == data.time and m.q.shape == (12,)
        assert np.all(np.abs(m.q - q_true) <= math.pi / cfg.sensors.encoder.counts_per_rev)
        true_d = [data.sensor(n).data[0] for n in LASER_SITES]
        assert m.laser_valid.all()
        assert np.all(np.abs(m.laser - true_d) <= 25e-6 + 1e-12)
        mujoco.mj_step2(robot, data)
    # After a full mj_step the rangefinders are one step stale; refresh=True recomputes them.
    mujoco.mj_step(robot, data)
    fresh = suite.measure(data, refresh=True)
    mujoco.mj_forward(robot, data)
    assert np.all(np.abs(fresh.laser - data.sensordata[:2]) <= 25e-6 + 1e-12)


def test_beam_hits_floor_and_nothing(robot):
    data = _nominal(robot)
    floor = robot.geom(FLOOR).id
    assert beam_hits(robot, data) == (floor, floor)
    data.qpos[3:7] = [0, 1, 0, 0]  # upside down: the beams point at the sky
    mujoco.mj_forward(robot, data)
    assert beam_hits(robot, data) == (-1, -1)
    m = SensorSuite(robot, Config().sensors).measure(data)
    assert not m.laser_valid.any() and np.isnan(m.laser).all()
