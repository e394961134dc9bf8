"""A physics blow-up in the very first period (MuJoCo resets the state and warns; the loop's
``blown_up`` reports it) must end a run as a fall with a sane summary, not a crash on an
empty log."""

import pytest

from flexbiped.params import Config
from flexbiped.sim.loop import ClosedLoop
from flexbiped.sim.push import run_push
from flexbiped.sim.walk import run_walk


@pytest.fixture
def blows_up_at_once(monkeypatch):
    monkeypatch.setattr(ClosedLoop, "blown_up", lambda self: True)


def test_walk_that_blows_up_in_its_first_period_is_a_fall(blows_up_at_once):
    cols, summary, _ = run_walk(Config(), "gravity-aware")
    assert len(cols["t"]) == 0
    assert summary["fell"] and summary["fall_time"] == 0.0
    assert summary["fall_reason"] == "the physics blew up (MuJoCo reset the state)"
    assert summary["steps_completed"] == 0  # a fall at t = 0 is a fall, not "no fall"
    assert summary["travelled_distance"] == 0.0 and summary["metrics"] == {}


def test_push_that_blows_up_in_its_first_period_is_a_fall(blows_up_at_once):
    cols, summary = run_push(Config(), "gravity-aware")
    assert len(cols["t"]) == 0
    assert summary["fell"] and summary["fall_time"] == 0.0
    assert summary["cop_range_m"] is None and summary["laser_valid_fraction"] is None
