"""The degradation ladder (control.modes), the encoders-only prediction
(control.estimation.pendulum_model) and the safe stop of a walk."""

import math

import numpy as np
import pytest

from flexbiped.control.estimation.pendulum_model import PendulumPrediction
from flexbiped.control.modes import MODES, SIGMA_MAX, Ladder, rung
from flexbiped.params import Config


@pytest.mark.parametrize(("lasers", "gyro", "sigma", "mode"), [
    (2, True, 0.0, "two-lasers"),
    (2, False, math.inf, "two-lasers"),
    (1, True, 0.0, "laser-imu"),
    (1, False, math.inf, "encoders"),  # one beam cannot tell pitch from roll
    (0, True, 1e-4, "imu"),
    (0, True, 2 * SIGMA_MAX, "encoders"),  # the IMU's drift no longer supports the law
    (0, False, 0.0, "encoders"),
])
def test_each_rung(lasers, gyro, sigma, mode):
    assert rung(lasers, gyro, sigma) == mode
    assert mode in MODES


def test_ladder_timeline_and_stop_latch():
    lad = Ladder()
    lad.update(0.0, 0, False, math.inf, armed=False)  # before the calibration: no stop
    assert lad.mode == "encoders" and not lad.stop
    lad.update(0.5, 2, True, 0.0, armed=False)
    lad.update(5.0, 1, True, 0.0, armed=True)
    lad.update(6.0, 0, True, 1e-4, armed=True)
    assert not lad.stop and lad.trusted
    lad.update(7.0, 0, False, 1e-4, armed=True)
    assert lad.stop and lad.stop_time == 7.0 and not lad.trusted
    lad.update(8.0, 2, True, 0.0, armed=True)  # a sensor returns: the stop stays latched
    assert lad.stop and lad.mode == "two-lasers"
    assert lad.timeline == [(0.0, "encoders"), (0.5, "two-lasers"), (5.0, "laser-imu"),
                            (6.0, "imu"), (7.0, "encoders"), (8.0, "two-lasers")]


def test_pendulum_prediction_rings_as_the_belief():
    """Free response from Δ0 with the motor side still: the belief's damped oscillation
    √(K_g/M), ζ = D_g/(2√(K_g M)) (closed form), to 2 % of the amplitude."""
    b = Config().belief
    p = PendulumPrediction(1e-4, b)
    p.follow(0.01, 0.0)
    wn = math.sqrt(b.stiffness / b.mass)
    z = b.damping / (2 * math.sqrt(b.stiffness * b.mass))
    wd = wn * math.sqrt(1 - z * z)
    for k in range(1, 20001):
        dx = p.predict(0.0, 0.0, False)
        if k % 2500 == 0:
            t = k * 1e-4
            ref = 0.01 * math.exp(-z * wn * t) * (math.cos(wd * t) + z * wn / wd *
                                                  math.sin(wd * t))
            assert dx == pytest.approx(ref, abs=2e-4)
    # the static deflection of a COG held ahead of the hinge: M g x / (ℓ K_g)
    p = PendulumPrediction(1e-3, b)
    for _ in range(30000):
        dx = p.predict(0.01, 0.0, False)
    assert dx == pytest.approx(b.mass * b.gravity * 0.01 / (b.pendulum_length * b.stiffness),
                               rel=1e-3)


@pytest.fixture(scope="module")
def stop_walk():
    from flexbiped.sim.walk import run_walk

    cfg = Config()
    cfg.sensors.faults = ["lasers@5", "imu@7"]
    cols, summary, _ = run_walk(cfg, "gravity-aware")
    return cols, summary


def test_safe_stop_when_nothing_can_be_trusted(stop_walk):
    """Both lasers lost at 5 s (→ imu), the IMU at 7 s (→ encoders): the walk finishes the
    step under way, comes to rest in double support and stands; no fall."""
    cols, s = stop_walk
    assert not s["fell"]
    modes = [m for _, m in s["mode_timeline"]]
    assert modes[-3:] == ["two-lasers", "imu", "encoders"][-3:]
    assert s["final_mode"] == "encoders"
    assert s["safe_stop_time"] == pytest.approx(7.0, abs=0.01)
    assert s["steps_completed"] < s["steps"]
    last = cols["t"] > cols["t"][-1] - 1.0
    assert set(cols["phase"][last].tolist()) == {"double"}
    assert np.ptp(cols["x_com_true"][last]) < 1e-3  # standing still
    assert np.min(cols["pelvis_z"][last]) > 0.6
