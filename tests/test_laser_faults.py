"""Closed-loop laser faults (issue 8): a stuck sensor and an out-of-range sensor during a push
are detected, the gains blend to the fallback without a step, the torques stay finite, and
the controller recovers when the data return — the paper's laser-only sensing
(``controller.estimator = "lasers"``); with the fusion (issue 14) the law stays on the
``laser-imu`` rung instead."""

import numpy as np
import pytest

from flexbiped.params import Config, with_overrides
from flexbiped.sim.push import run_push

SHORT = {"push.settle_time": 1.2, "push.duration": 3.0}
STUCK = (1.5, 2.3)   # left laser repeats its last output (during and after the push)
OUT = (2.7, 3.1)     # right laser reports nothing


def _run(estimator: str):
    cfg = with_overrides(Config(), {**SHORT, "controller.estimator": estimator})

    def inject(rig, k):
        t = (k + 1) * cfg.sim.control_period  # the fault acts on the next measurement
        laser = rig.loop.sensors.laser
        laser.set_fault(0, "stuck" if STUCK[0] <= t < STUCK[1] else None)
        laser.set_fault(1, "out_of_range" if OUT[0] <= t < OUT[1] else None)

    return run_push(cfg, "gravity-aware", observer=inject)


@pytest.fixture(scope="module")
def faulted():
    return _run("lasers")


@pytest.fixture(scope="module")
def faulted_fusion():
    return _run("fusion")


def _window(cols, a, b):
    t = cols["t"]
    return (t >= a) & (t < b)


def test_the_robot_stays_up_and_the_torques_finite(faulted):
    cols, summary = faulted
    assert not summary["fell"]
    assert np.all(np.isfinite(cols["tau_max"]))


def test_a_stuck_sensor_is_detected_while_the_robot_moves(faulted):
    cols, _ = faulted
    stuck = _window(cols, STUCK[0] + 0.2, STUCK[1])  # after the stuck-time delay
    assert np.mean(~cols["laser_valid"][stuck]) > 0.5
    # the gains left the gravity-aware set (β < 1) but moved smoothly: |Δβ| per period ≤ dt/T
    beta = cols["gain_blend"]
    assert beta[stuck].min() < 0.5
    step = Config().sim.control_period / Config().controller.laser_blend_time
    assert np.max(np.abs(np.diff(beta))) <= step + 1e-12


def test_out_of_range_is_invalid_and_the_controller_recovers(faulted):
    cols, _ = faulted
    out = _window(cols, OUT[0] + 0.01, OUT[1] - 0.01)
    assert not np.any(cols["laser_valid"][out])
    after = _window(cols, OUT[1] + 0.5, cols["t"][-1] + 1)
    assert np.all(cols["laser_valid"][after])
    assert cols["gain_blend"][after][-1] == pytest.approx(1.0)
    # the estimate tracks the true deflection again once the data are back
    err = cols["dx_g_est"][after] - cols["dx_g_true"][after]
    assert np.sqrt(np.mean(err**2)) < 1e-3


def test_with_the_fusion_one_beam_and_the_gyro_keep_the_law(faulted_fusion):
    """The same faults with the fusion: the stuck beam is refused as before, but the law
    stays gravity-aware (β = 1) on the other beam and the gyro, and the estimate stays
    within 0.5 mm RMS of the truth through both faults."""
    cols, summary = faulted_fusion
    assert not summary["fell"]
    faults = _window(cols, STUCK[0] + 0.2, OUT[1])
    assert np.mean(~cols["laser_valid"][_window(cols, STUCK[0] + 0.2, STUCK[1])]) > 0.5
    assert cols["gain_blend"][faults].min() == pytest.approx(1.0)
    err = cols["dx_g_est"][faults] - cols["dx_g_true"][faults]
    assert np.sqrt(np.mean(err**2)) < 5e-4
