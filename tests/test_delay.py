"""Sensing-to-actuation delay: the loop's pipe, the controller's applied-torque history, and
why the history matters (a joint DOB fed the latest command goes unstable with the delay)."""

import mujoco
import numpy as np
import pytest

from flexbiped.control.command_history import AppliedTorqueHistory
from flexbiped.control.filters import PseudoDifferentiator
from flexbiped.control.measurement import Command
from flexbiped.control.observers import VelocityDisturbanceObserver
from flexbiped.errors import ConfigError
from flexbiped.model.biped import build_model
from flexbiped.params import Config, with_overrides
from flexbiped.sim.loop import ClosedLoop
from flexbiped.sim.sensors import SensorSuite


class _Counter:
    """A controller whose torque is the number of the period it was computed in."""

    def __init__(self):
        self.k = 0

    def step(self, m):
        tau = np.full(12, float(self.k))
        self.k += 1
        return Command(tau=tau)


@pytest.mark.parametrize("d", [0, 1, 3])
def test_loop_applies_the_command_d_periods_late(d):
    cfg = Config()
    _, model = build_model(cfg.robot, cfg.sensors.laser, cfg.belief.z_g)
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, 0)
    loop = ClosedLoop(model, data, _Counter(), SensorSuite(model, cfg.sensors), 1, d)
    applied = []
    for _ in range(6):
        loop.step()
        applied.append(data.ctrl[0])
    assert applied == [0.0] * d + [float(k) for k in range(6 - d)]


def test_sensor_delay_parameter():
    cfg = with_overrides(Config(), {"sim.sensor_delay": 0.004})
    assert cfg.sim.delay_periods == 4
    with pytest.raises(ConfigError, match="sensor_delay"):
        with_overrides(Config(), {"sim.sensor_delay": 0.0015})


def test_history_returns_the_command_of_d_periods_before():
    h = AppliedTorqueHistory(2, 1)
    out = []
    for k in range(1, 7):  # the buffer holds the command of the last period, k − 1
        buf = np.array([float(k - 1)])
        h.exchange(buf)
        out.append(buf[0])
    # over the period before k the motors applied the command of k − 1 − d (0 before start)
    assert out == [0.0, 0.0, 0.0, 1.0, 2.0, 3.0]
    h0 = AppliedTorqueHistory(0, 1)
    buf = np.array([5.0])
    h0.exchange(buf)
    assert buf[0] == 5.0


def _joint(d: int, aligned: bool, g: float = 600.0, n: int = 3000) -> float:
    """One joint (inertia 1 kg m², nominal exact) under PD 2500/100 on the filtered encoder
    velocity (500 rad/s) and a velocity-based DOB (g), torques d periods late; returns the
    largest |q| over the last 0.5 s after a 1 mrad start (a constant load of 5 N m)."""
    dt, sub = 1e-3, 10
    x, v = 1e-3, 0.0
    vel = PseudoDifferentiator(500.0, dt)
    vel.reset(x)
    obs = VelocityDisturbanceObserver(g, dt, 1)
    hist = AppliedTorqueHistory(d, 1)
    tau_in = np.zeros(1)
    pipe = [0.0] * d
    amp = []
    for _ in range(n):
        vf = vel(x)
        if aligned:
            hist.exchange(tau_in)
        est = obs.update(tau_in.copy(), np.array([vf]))[0]
        tau = float(np.clip(2500.0 * -x + 100.0 * -vf + est, -1e3, 1e3))
        tau_in[0] = tau
        pipe.append(tau)
        applied = pipe.pop(0)
        for _ in range(sub):
            v += (applied - 5.0) * dt / sub
            x += v * dt / sub
        amp.append(abs(x))
    return max(amp[-500:])


def test_dob_fed_its_latest_command_goes_unstable_with_delay():
    # g T = 0.6 at 1 ms: still stable; 1.8 at 3 ms: the observer's own loop Q (1 − e^{−sT})
    # is unstable (command_history docstring).
    assert _joint(0, aligned=False) < 1e-8
    assert _joint(3, aligned=False) > 1e-3
    # fed the torque really applied (its own command d periods earlier), it stays stable
    for d in (1, 2, 3, 4, 5):
        assert _joint(d, aligned=True) < 1e-6, d


@pytest.mark.parametrize("d", [0, 1, 3])
def test_exchange_pair_is_two_exchanges(d):
    """The compiled pair exchange (the controller's per-period call) returns, period by
    period, what two ``AppliedTorqueHistory.exchange`` calls return."""
    from flexbiped.control.command_history import exchange_pair

    rng = np.random.default_rng(d)
    a1, b1 = AppliedTorqueHistory(d), AppliedTorqueHistory(d, 6)
    a2, b2 = AppliedTorqueHistory(d), AppliedTorqueHistory(d, 6)
    for k in range(20):
        x, y = rng.normal(size=12), rng.normal(size=6)
        x1, y1, x2, y2 = x.copy(), y.copy(), x.copy(), y.copy()
        a1.exchange(x1)
        b1.exchange(y1)
        exchange_pair(a2, x2, b2, y2)
        np.testing.assert_array_equal(x1, x2)
        np.testing.assert_array_equal(y1, y2)
        if k == 7:  # a cleared channel group (the swing task's at a support switch)
            b1.clear(slice(0, 3), y1)
            b2.clear(slice(0, 3), y2)
