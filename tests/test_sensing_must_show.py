"""Issue 14's must-shows on the gravity-aware 8-step walk with the fusion (the default
estimator): the delay study and the faults the ladder must walk through (at the default
delay, one control period). The safe stop
(``lasers@5`` + ``imu@7``) is ``tests/test_ladder.py``'s. Each case is one walk (≈ 5–10 s);
the rows run through ``report.sensing_runs`` as the reproduce report's table does, so the
table and these tests are the same runs."""

from __future__ import annotations

import pytest

from flexbiped.params import Config
from flexbiped.report import sensing_runs

#: Travel at least this share of the plan (issue 14: ≥ 90 %).
TRAVEL = 0.90


def _row(key: str) -> dict:
    row, _ = sensing_runs.sensing_walk(Config(), key, None, None)
    return row


@pytest.mark.parametrize("key", ["delay_0", "delay_2", "delay_4", "laser_left", "lasers",
                                 "dropout"])
def test_walks_through_delay_and_faults(key):
    """No fall, all 8 steps, travel ≥ 90 % of the plan, a finite band RMS; the faults keep
    a rung above ``encoders`` (no safe stop); the estimate error is reported."""
    r = _row(key)
    assert not r["fell"], r
    assert r["steps_completed"] == r["steps"] == 8
    assert r["travelled_distance"] >= TRAVEL * r["planned_distance"]
    assert 0.0 < r["band_rms_m"] < 0.01
    assert r["safe_stop_time"] is None
    assert r["final_mode"] == {"laser_left": "laser-imu", "lasers": "imu"}.get(
        key, "two-lasers")
    assert 0.0 < r["estimate_error_rms_m"] < 0.005


def test_cases_and_quick_cases():
    """The table's rows: the delay study 0/1/2/4 ms and the six faults; --quick two rows."""
    keys = [c.key for c in sensing_runs.cases(False)]
    assert keys[:4] == ["delay_0", "delay_1", "delay_2", "delay_4"]
    assert len(keys) == 10 and len(set(keys)) == 10
    delays = [c.overrides["sim.sensor_delay"] for c in sensing_runs.cases(False)]
    assert delays == [0.0, 0.001, 0.002, 0.004] + [None] * 6  # faults: the default delay
    assert len(sensing_runs.cases(True)) == 2
    with pytest.raises(ValueError, match="delay_0"):
        sensing_runs.case("nope")
