"""``NAME@T`` fault specs and their effect on the simulated sensors."""

import mujoco
import numpy as np
import pytest

from flexbiped.errors import ConfigError
from flexbiped.model.biped import build_model
from flexbiped.params import Config, with_overrides
from flexbiped.params.faults import FAULT_NAMES, Fault, parse_fault, parse_faults
from flexbiped.sim.sensors import SensorSuite


def test_parse():
    assert parse_fault("laser-left@5") == Fault("laser-left", 5.0)
    assert parse_faults(["lasers@5", "imu@7.5"]) == [Fault("lasers", 5.0), Fault("imu", 7.5)]
    assert {"laser-left", "laser-right", "lasers", "imu", "laser-stuck-left",
            "imu-bias"} <= set(FAULT_NAMES)


@pytest.mark.parametrize("spec", ["laser@5", "lasers", "lasers@", "@5", "lasers@x",
                                  "lasers@-1", "lasers@nan", "imu@inf"])
def test_bad_specs_are_one_line_config_errors(spec):
    with pytest.raises(ConfigError) as err:
        parse_faults([spec])
    assert "\n" not in str(err.value)
    with pytest.raises(ConfigError):
        with_overrides(Config(), {"sensors.faults": [spec]})


def test_faults_switch_on_at_their_time():
    cfg = with_overrides(Config(), {"sensors.faults": ["laser-left@0.01", "lasers@0.02"]})
    _, model = build_model(cfg.robot, cfg.sensors.laser, cfg.belief.z_g)
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, 0)
    mujoco.mj_forward(model, data)
    suite = SensorSuite(model, cfg.sensors)
    valid = []
    for t in (0.0, 0.01, 0.015, 0.02, 0.5):
        data.time = t
        valid.append(suite.measure(data).laser_valid.tolist())
    assert valid == [[True, True], [False, True], [False, True], [False, False],
                     [False, False]]


def test_stuck_laser_reads_a_constant():
    cfg = with_overrides(Config(), {"sensors.faults": ["laser-stuck-left@0.001"],
                                    "sensors.laser.noise": 1e-3})
    _, model = build_model(cfg.robot, cfg.sensors.laser, cfg.belief.z_g)
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, 0)
    mujoco.mj_forward(model, data)
    suite = SensorSuite(model, cfg.sensors)
    left = []
    for k in range(5):
        data.time = 0.001 * k
        left.append(suite.measure(data).laser[0])
    assert len(set(left[1:])) == 1 and np.isfinite(left[1])
