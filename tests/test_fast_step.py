"""The fast calls of the 1 kHz step against the plain calls they replace, bit for bit, on a
recorded walk: ``compiled_step.encoder_step`` (the encoders' finite check, last good angles,
filtered derivative and the rigid model's qpos in one call) against the NumPy path a held
reading still takes, and the entry point of ``control.fast_call`` for the support-frame
rotation against numba's dispatcher. For the paper's ``Controller``, for the
``Walker`` a driver builds (stabilizer on), and for a driver whose arrays are not the
controller's own float64 layout (strided views, lists), which must take the checked path."""

from __future__ import annotations

import numpy as np
import pytest

from flexbiped.control.compiled_step import encoder_step
from flexbiped.control.controller import Controller
from flexbiped.control.estimation.fusion_kernel import fusion_step
from flexbiped.control.gain_sets import gain_set
from flexbiped.control.kinematics import _rotate_into_support_frame
from flexbiped.control.measurement import Measurement
from flexbiped.control.walker import Walker
from flexbiped.model.biped import build_model
from flexbiped.params import Config
from flexbiped.pattern.walking_pattern import WalkingPattern
from flexbiped.sim.walk import SETTLE, run_walk, walk_reference


@pytest.fixture(scope="module")
def walk():
    """A 2-step gravity-aware walk's measurements (fusion estimator, the default)."""
    cfg = Config()
    cfg = cfg.model_copy(update={"gait": cfg.gait.model_copy(update={"steps": 2})})
    got = []
    run_walk(cfg, "gravity-aware", observer=lambda rig, k: got.append(rig.loop.measurement))
    _, model = build_model(cfg.robot.as_designed(), cfg.sensors.laser, cfg.belief.z_g,
                           cfg.sim.timestep)
    return cfg, model, got


def _controller(cfg, model, n):
    ref = walk_reference(WalkingPattern(cfg.gait, cfg.belief.gravity), cfg.sim.control_period,
                         n)
    return Controller(cfg, gain_set("gravity-aware", cfg), ref, model=model,
                      calibrate=(0.3, SETTLE - 0.1))


def _plain(c: Controller) -> Controller:
    """The controller with its fast calls replaced by the plain ones: the encoders through
    NumPy and ``PseudoDifferentiator`` (as when a reading is held), the rotation through
    numba's dispatcher."""
    c._encoders = lambda *args: False
    c.kin._rotate = _rotate_into_support_frame
    return c


def _same_commands(fast, plain, ctrl_fast, ctrl_plain, meas, plain_meas=None):
    modes = set()
    for i, m in enumerate(meas):
        a = fast.step(m)
        b = plain.step(m if plain_meas is None else plain_meas[i])
        np.testing.assert_array_equal(a.tau, b.tau)
        assert (a.mode, a.stop) == (b.mode, b.stop)
        modes.add(a.mode)
    np.testing.assert_array_equal(ctrl_fast.velocity.v, ctrl_plain.velocity.v)
    np.testing.assert_array_equal(ctrl_fast._q_good, ctrl_plain._q_good)
    np.testing.assert_array_equal(ctrl_fast.fusion.S, ctrl_plain.fusion.S)
    return modes


def test_the_fast_calls_are_in_force(walk):
    """Not a vacuous comparison: a fresh controller calls entry points, not dispatchers
    (while each kernel has its one compiled version; another test may have made more)."""
    cfg, model, meas = walk
    c = _controller(cfg, model, len(meas))
    for fast, kernel in ((c.kin._rotate, _rotate_into_support_frame),
                         (c._encoders, encoder_step)):
        assert (fast is not kernel) == (len(kernel.signatures) == 1)
    assert len(encoder_step.signatures) == 1  # nothing else calls it


def test_controller_fast_and_plain_calls_give_identical_commands(walk):
    cfg, model, meas = walk
    fast = _controller(cfg, model, len(meas))
    plain = _plain(_controller(cfg, model, len(meas)))
    modes = _same_commands(fast, plain, fast, plain, meas)
    assert len(meas) > 5000 and "two-lasers" in modes
    assert fast.support == "left"  # rooted on both feet in turn


def test_walker_fast_and_plain_calls_give_identical_commands(walk):
    cfg, model, meas = walk
    cfg = cfg.model_copy(update={"balance": cfg.balance.model_copy(
        update={"dcm_feedback": True})})
    gains = gain_set("gravity-aware", cfg)
    fast = Walker(cfg, gains, cfg.gait, start=SETTLE, model=model)
    plain = Walker(cfg, gains, cfg.gait, start=SETTLE, model=model)
    _plain(plain.controller)
    _same_commands(fast, plain, fast.controller, plain.controller, meas)
    np.testing.assert_array_equal(fast.dcm, plain.dcm)


@pytest.mark.filterwarnings("ignore::numba.NumbaPendingDeprecationWarning")  # a list's typing
def test_a_driver_with_other_array_layouts_gets_the_same_commands(walk):
    """Strided readings and lists (a driver's log columns): the encoder angles copied into
    the controller's buffer, the fusion's readings through numba's dispatcher, which
    converts — the float64 driver's commands."""
    cfg, model, meas = walk
    meas = meas[:1500]  # calibration, then the first steps of the pattern
    odd = []
    for m in meas:
        laser, gyro, accel = (np.zeros((n, 2)) for n in (2, 3, 3))
        laser[:, 1], gyro[:, 1], accel[:, 1] = m.laser, m.gyro, m.accel
        odd.append(Measurement(t=m.t, q=m.q.tolist(), laser=laser[:, 1],
                               laser_valid=m.laser_valid.tolist(), gyro=gyro[:, 1],
                               accel=accel[:, 1],
                               gyro_valid=m.gyro_valid, accel_valid=m.accel_valid))
    a, b = _controller(cfg, model, len(meas)), _controller(cfg, model, len(meas))
    _same_commands(a, b, a, b, meas, odd)
    assert any(sig[6].layout == "A" for sig in fusion_step.signatures)  # another version
