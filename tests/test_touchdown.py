"""TouchdownDetector: on synthetic swing-leg torques with a known contact force, and replayed
on a logged walk (``sim.estimation_log``) against the true bush forces of the swing foot."""

import math

import numpy as np
import pytest

from flexbiped.analysis.terrain_metrics import replay_touchdowns, true_touchdowns
from flexbiped.control.estimation.touchdown import TouchdownDetector

DT = 0.001


def _synthetic(t_contact: float, T: float, t_end: float, seed: int = 0):
    """Swing-leg load torques −Jᵀ F for a leg weight (−50 N, drifting by ±10 N as the leg
    swings), DOB noise of 0.2 N m, and from ``t_contact`` a contact force rising to 200 N
    over 20 ms; J a fixed full-rank 3×6 Jacobian. Returns the detector after the swing."""
    rng = np.random.default_rng(seed)
    J = rng.normal(0.0, 0.3, (3, 6))
    det = TouchdownDetector(DT)
    det.start_swing(0.0)
    for t in np.arange(0.0, t_end, DT):
        F = np.array([0.0, 0.0, -50.0 + 10.0 * math.sin(2.0 * t)])
        if t >= t_contact:
            F[2] += 200.0 * min(1.0, (t - t_contact) / 0.02)
            F[0] -= 30.0 * min(1.0, (t - t_contact) / 0.02)
        tau = -J.T @ F + 0.2 * rng.standard_normal(6)
        det.update(float(t), tau, J, T)
    return det


@pytest.mark.parametrize(("t_contact", "kind"), [(0.75, "on_time"), (0.40, "early"),
                                                 (0.95, "late")])
def test_synthetic_contact_found_and_classified(t_contact, kind):
    det = _synthetic(t_contact, T=0.8, t_end=1.1)
    assert det.contact
    # 20 N of a 200 N/20 ms ramp is reached 2 ms after contact, plus the 5 ms hold
    assert det.t_contact == pytest.approx(t_contact + 0.002, abs=0.002)
    assert det.counts()[kind] == 1 and sum(det.counts().values()) == 1
    assert det.force[2] > 150.0


def test_no_contact_no_touchdown_but_late():
    det = _synthetic(t_contact=9.0, T=0.8, t_end=1.1)
    assert not det.contact and det.counts() == {"early": 0, "late": 1, "on_time": 0}


@pytest.fixture(scope="module")
def flat_walk():
    from flexbiped.params import Config, with_overrides
    from flexbiped.sim.estimation_log import run_walk_logged

    cfg = with_overrides(Config(), {"gait.steps": 4})
    return run_walk_logged(cfg, "gravity-aware")


def test_replayed_on_a_walk_against_the_true_contact_force(flat_walk):
    """Every true touchdown (the swing foot's bush forces > 20 N for 5 ms, after it had left
    the floor) is found within 0–8 ms, none before it, and each is counted early / late /
    on time as its true time is (measured: 1–4 ms after the truth)."""
    cols, summary, internals = flat_walk
    assert not summary["fell"]
    planned = internals["t_touchdown_planned"]
    truth = true_touchdowns(cols, planned)
    det, found = replay_touchdowns(cols, internals)
    pairs = [(a, b) for a, b in zip(truth, found, strict=True) if math.isfinite(a)]
    assert len(pairs) >= 3
    for a, b in pairs:
        assert 0.0 <= b - a <= 0.008, (a, b)
    assert all(math.isnan(b) for a, b in zip(truth, found, strict=True) if math.isnan(a))
    # the counts classify as the truth does (with the stabilizer on, main's default since
    # a3572e7, the second touchdown of this walk comes 143 ms after the plan: late)
    expect = {"early": 0, "late": 0, "on_time": 0}
    for T, a in zip(planned, truth, strict=True):
        if math.isfinite(a):
            expect["early" if a < T - det.early_margin else
                   "late" if a > T + det.late_margin else "on_time"] += 1
    assert det.counts() == expect
    assert {k: summary["touchdowns"][k] for k in expect} == expect  # what the JSON states
    assert summary["touchdowns"]["true_found"] == len(pairs)
