"""``control.balance.landing_compliance``: the landed sole's roll onto its ground (issue 16).

Unit tests on a stand-in controller (the DOB torques and the swing Jacobian are set by hand, so
the COP and the load the law reads are known exactly), and one closed-loop walk: on the level
floor the landed sole no longer stands on its outer edge at lift-off (the sim's truth)."""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest

from flexbiped.control.balance import landing_compliance as lc
from flexbiped.control.balance.landing_compliance import LandingCompliance

DT = 0.001
W = 0.05  # bush half spacing [m]
WEIGHT = 343.0  # [N]


class _Ctrl:
    """The controller's few members the law reads: ``swing_load_torques`` (hip yaw … ankle
    roll), ``kin.J_f`` (3, 12) and ``support``; J_f's swing columns are the identity on the
    first three joints, so F̂_z = −τ₂ and the roll torque is τ₅."""

    def __init__(self):
        J = np.zeros((3, 12))
        J[:, 6:9] = np.eye(3)
        self.kin = SimpleNamespace(J_f=J)
        self.support = "left"
        self.swing_roll = 0.0
        self.lateral_tilt_gate = 1.0
        self.tau = np.zeros(6)
        self.root_tau = np.zeros(6)  # the root leg's load torques (hip yaw … ankle roll)
        self._perm = np.arange(12)  # actuator order = support first (root leg 0–5)

    def swing_load_torques(self):
        return self.tau.copy()

    def load_torques(self):
        return np.concatenate([self.root_tau, self.tau])

    def load(self, fz: float, y: float) -> None:
        """The landed sole carries fz [N] at lateral COP y [m] (sole axes, left +): the DOB
        roll torque reads −F_z y (the sign measured in the walk, ``sign = −1``)."""
        self.tau[:] = 0.0
        self.tau[2] = -fz
        self.tau[5] = -fz * y


def _law(c):
    law = LandingCompliance(c, DT, 0.0, W, WEIGHT)
    single = SimpleNamespace(kind="single", t0=0.0, t1=1.0)
    c.load(0.0, 0.0)
    for k in range(1000):  # the swing's middle: the free leg's own load (zero here)
        law.update(k * DT, single, True)
    return law


DOUBLE = SimpleNamespace(kind="double", t0=1.0, t1=1.4)


def test_inside_the_dead_band_the_sole_stays():
    c = _Ctrl()
    law = _law(c)
    c.load(300.0, 0.75 * W)  # 37.5 mm: inside 0.8 w
    for k in range(200):
        law.update(1.0 + k * DT, DOUBLE, True)
    assert law.delta == 0.0 and c.swing_roll == 0.0
    assert law.y == pytest.approx(0.75 * W)
    assert law.fz == pytest.approx(300.0)


@pytest.mark.parametrize("side", [1.0, -1.0])
def test_on_an_edge_the_sole_turns_toward_it_at_the_derived_rate(side):
    c = _Ctrl()
    law = _law(c)
    c.load(WEIGHT, side * W)  # the whole weight on one edge: e = W (w − w_c), rate 0.5 rad/s
    n = 100
    for k in range(n):
        law.update(1.0 + k * DT, DOUBLE, True)
    assert law.b == pytest.approx(WEIGHT * W * (1 - lc.DEAD_FRACTION) / lc.TURN_RATE)
    # COP on the left (+y) edge: the ground pushes that side up, the sole turns left side up
    assert law.delta == pytest.approx(side * lc.TURN_RATE * n * DT, rel=1e-9)
    assert c.swing_roll == law.delta


def test_rate_bounded_by_the_edge_and_load_scaled():
    c = _Ctrl()
    law = _law(c)
    c.load(0.5 * WEIGHT, 2.0 * W)  # an estimate beyond the bushes counts as on the edge
    for k in range(100):
        law.update(1.0 + k * DT, DOUBLE, True)
    assert law.delta == pytest.approx(0.5 * lc.TURN_RATE * 0.1, rel=1e-9)


def test_bounded_light_load_ignored_and_reset_at_the_root_switch():
    c = _Ctrl()
    law = _law(c)
    c.load(lc.LOAD_MIN - 1.0, W)
    for k in range(100):
        law.update(1.0 + k * DT, DOUBLE, True)
    assert law.delta == 0.0 and math.isnan(law.y)
    c.load(WEIGHT, -W)
    for k in range(2000):  # 2 s on the edge: bounded
        law.update(1.1 + k * DT, DOUBLE, True)
    assert law.delta == pytest.approx(-lc.LIMIT)
    c.support = "right"  # lift-off: the landed sole is the root
    law.update(3.2, SimpleNamespace(kind="single", t0=3.2, t1=4.0), True)
    assert law.delta == 0.0 and c.swing_roll == 0.0


def test_no_turn_after_the_root_switch_in_double_support():
    c = _Ctrl()
    law = _law(c)
    c.load(WEIGHT, W)
    law.update(1.0, DOUBLE, False)  # the root is already the landed foot
    assert law.delta == 0.0


@pytest.mark.parametrize("y, share", [(0.0, 0.0), (0.8 * W, 0.0), (0.9 * W, 0.5),
                                      (-W, 1.0), (2 * W, 1.0)])
def test_lateral_tilt_compensation_only_by_the_root_soles_share_on_its_edge(y, share):
    c = _Ctrl()
    law = _law(c)
    c.root_tau[5] = -WEIGHT * y  # single support: the root carries the weight at COP y
    law.update(2.0, SimpleNamespace(kind="single", t0=1.4, t1=2.2), True)
    assert c.lateral_tilt_gate == pytest.approx(share, abs=1e-9)
    c.load(0.5 * WEIGHT, 0.0)  # double support: the root carries W less the landed sole's
    c.root_tau[5] = -0.5 * WEIGHT * y
    law.update(2.3, DOUBLE, True)
    assert c.lateral_tilt_gate == pytest.approx(share, abs=1e-9)


def _lift_off_roll(on: bool) -> tuple[bool, float, list[float]]:
    """Flat walk, 4 steps: fell, travel fraction, the true roll of each landed sole at its
    lift-off [rad] (|roll|, steps 2–4)."""
    from flexbiped.params import Config, with_overrides
    from flexbiped.sim.walk import run_walk

    cfg = with_overrides(Config(), {
        "gait.steps": 4, "dcm_feedback": True, "controller.ground_estimator": "torque",
        "balance.terrain_swing": True, "balance.landing_compliance": on})
    rolls, last = [], {}

    def obs(rig, k):
        d, tr = rig.data, rig.truth
        sup = "left" if rig.controller.support == "left" else "right"
        if last.get("sup") not in (None, sup):  # the root switched: the new root's roll
            R = d.site_xmat[tr.sole[sup]].reshape(3, 3)
            rolls.append(abs(math.atan2(R[2, 1], R[2, 2])))
        last["sup"] = sup

    _, s, _ = run_walk(cfg, "gravity-aware", observer=obs)
    return s["fell"], s["travelled_distance"] / s["planned_distance"], rolls[1:4]


def test_level_walk_lands_flat():
    """Measured (1 ms delay, 4 steps): without the law the landed soles stand on their outer
    edge at lift-off, rolled 0.021 and 0.027 rad; with it 0.008 and 0.007 rad, and the walk
    walks (98.9 % of the plan)."""
    fell0, _, off = _lift_off_roll(False)
    fell1, travel, on = _lift_off_roll(True)
    assert not fell0 and not fell1 and travel > 0.9
    assert min(off) > 0.015
    assert max(on) < 0.5 * min(off)
