"""A step edge crossed by one beam while the other is lost (issue 16, with issue 14's fusion).

On ``step:-0.02@0.77`` the 4th swing foot passes under the right beam (ignored:
``controller.beam_occlusion``) while the left beam crosses the edge. The ground estimator used
to be fed only while both beams were valid, so the left beam's 2 cm step went unseen; the
fusion's gate, its allowance grown over the gap, then took it as a lean: Δx_g read −45 mm
against a true −21 mm just before the landing, and with IMU noise seed 2 the robot landed
leaning back, its front foot lifted off the lower level in the double support, came down on
one bush and slid 23 mm sideways; it fell at 9.09 s (in the hand-written driver,
``examples/run_controller_loop.py``, 2 of 5 seeds fell). Each beam's edges are now read on
their own. Truth: the simulator's hinge deflection (metric only)."""

import numpy as np

from flexbiped.params import Config, with_overrides
from flexbiped.sim.walk import run_walk


def test_step_down_with_one_beam_lost_at_the_edge():
    cfg = with_overrides(Config(), {"terrain": "step:-0.02@0.77", "dcm_feedback": True,
                                    "controller.ground_estimator": "torque",
                                    "balance.terrain_swing": True, "sim.seed": 2})
    cols, s, _ = run_walk(cfg, "gravity-aware")
    assert not s["fell"] and s["steps_completed"] == 8
    t = cols["t"]
    crossing = (t >= 6.3) & (t <= 6.6)  # the left beam crosses, the right one is occluded
    err = np.abs(cols["dx_g_est"] - cols["dx_g_true"])[crossing]
    assert not cols["laser_valid"][crossing].all()  # the case really has a lost beam
    assert err.max() < 0.006  # before: 25 mm
