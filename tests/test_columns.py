"""Every column of every CSV the tools write has a unit and a meaning in ``log.columns``.

The logs are produced the way the tools produce them: a short push run (its CSV holds every
column of the run), the walk CSV's column list, the identify columns, the Fig. 6 loop and the
pattern table.
"""

from __future__ import annotations

import re

import pytest

from flexbiped.log.columns import COLUMNS, describe, kind_of, markdown
from flexbiped.params import Config, with_overrides

UNIT = re.compile(r"^(–|s|m|rad|N|N m|m/s|m/s²)$")


def _assert_all_described(filename: str, names) -> None:
    missing = [n for n in names if describe(filename, n) is None]
    assert not missing, f"{filename}: no entry in log.columns for {missing}"


def test_push_csv_columns_have_entries():
    from flexbiped.sim.push import run_push

    cfg = with_overrides(Config(), {"push.duration": 0.3, "push.settle_time": 0.3})
    cols, _ = run_push(cfg, "robust")
    assert len(cols) > 30  # the push CSV holds every logged column
    _assert_all_described("push_robust.csv", cols)


def test_walk_identify_linear_pattern_columns_have_entries():
    from flexbiped.cli.walk import WALK_COLUMNS
    from flexbiped.pattern.walking_pattern import WalkingPattern

    _assert_all_described("walk_gravity-aware.csv", WALK_COLUMNS)
    _assert_all_described("identify.csv", ("t", "dx_g_est", "dx_g_true", "x_g", "x_com_true",
                                           "push_force"))
    _assert_all_described("linear_paper.csv", ("t", "x_cmd", "x_g", "dx_g", "x_com", "x_zmp",
                                               "x_zmp_cmd"))
    cfg = Config()
    table = WalkingPattern(cfg.gait, cfg.belief.gravity).table()
    _assert_all_described("pattern.csv", table)


def test_state_log_columns_have_entries():
    """The replay state log (qpos names of the simulated robot) is described column by column;
    a name that is no coordinate of the robot is not."""
    from flexbiped.log.state_log import qpos_names
    from flexbiped.model.biped import build_model

    cfg = Config()
    _, model = build_model(cfg.robot, cfg.sensors.laser)
    names = ["t", *qpos_names(model)]
    assert len(names) == model.nq + 1
    _assert_all_described("walk_gravity-aware_state.csv", names)
    assert describe("push_robust_state.csv", "root_qw").unit == "–"
    assert describe("walk_paper_state.csv", "right_knee").unit == "rad"
    assert describe("walk_paper_state.csv", "x_cmd") is None


def test_units_are_si_and_every_entry_is_rendered():
    text = markdown()
    for kind, cols in COLUMNS.items():
        for name, c in cols.items():
            assert UNIT.match(c.unit), (kind, name, c.unit)
            assert c.meaning and len(c.meaning) > 8, (kind, name)
            assert f"`{name}`" in text
    assert "cop_margin" in text and "NaN without contact" in text


@pytest.mark.parametrize("name,kind", [("walk_gravity-aware.csv", "walk"),
                                       ("out/push_paper.csv", "push"),
                                       ("pattern.csv", "pattern"), ("linear_robust.csv",
                                                                    "linear"),
                                       ("walk_paper_state.csv", "state")])
def test_kind_of(name, kind):
    assert kind_of(name) == kind
