"""Footstep plans (issue 16): generators, TOML, the plan's LIPM pattern, the CLI's bad input,
and closed-loop walks of a turn, an arc, side steps and a pause (final pose against the plan).

The pattern's truths are independent of its code: the LIPM's own equation (ZMP = COG − ÿ/ω² on
the support sole in single support), the periodic lateral amplitude of ``pattern.lateral``
(derived in closed form there), finite differences of the yaw columns, geometry of the plans.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from flexbiped.errors import ConfigError
from flexbiped.params import Config, GaitParams
from flexbiped.params.config import with_overrides
from flexbiped.pattern import footsteps as fs
from flexbiped.pattern.lateral import periodic_lateral_amplitude
from flexbiped.pattern.lipm import lipm_omega
from flexbiped.pattern.plan_pattern import PlanPattern

G = GaitParams(steps=8)


def _rows(pattern, dt=0.001):
    t = np.arange(0.0, pattern.duration, dt)
    rows, idx = pattern.sample_many(t)
    return t, rows, idx


# -- generators and TOML ------------------------------------------------------------------
def test_turn_plan_reaches_the_angle_and_closes_the_stance():
    plan = fs.turn_plan(G, math.radians(90.0))
    assert [f.side for f in plan.steps[:2]] == ["left", "right"]  # a left turn opens left
    last2 = plan.steps[-2:]
    assert all(f.yaw == pytest.approx(math.pi / 2) for f in last2)
    # the feet end side by side about the start midpoint, width apart
    (xa, ya), (xb, yb) = ((f.x, f.y) for f in last2)
    assert math.hypot(xa - xb, ya - yb) == pytest.approx(G.step_width)
    assert plan.final_pose() == pytest.approx((0.0, 0.0, math.pi / 2), abs=1e-12)
    right = fs.turn_plan(G, math.radians(-45.0))
    assert right.first_support == "left" and right.steps[0].side == "right"


def test_arc_plan_midline_on_the_circle():
    R = 1.0
    plan = fs.arc_plan(G, R)
    for f in plan.steps:  # each sole point width/2 from the circle, yaw its tangent
        d = math.hypot(f.x - 0.0, f.y - R)
        assert abs(d - R) == pytest.approx(G.step_width / 2, abs=1e-12)
        assert d < R if f.side == "left" else d > R
        assert math.atan2(f.x, R - f.y) == pytest.approx(f.yaw, abs=1e-12)
    with pytest.raises(ConfigError, match="radius"):
        fs.arc_plan(G, 0.1)


def test_side_step_and_pause_plans():
    plan = fs.side_step_plan(G, 0.05)
    assert plan.final_pose() == pytest.approx((0.0, 0.05 * G.steps / 2, 0.0))
    assert all(f.x == 0.0 and f.yaw == 0.0 for f in plan.steps)
    pause = fs.pause_plan(G, 3.0)
    assert [f.double_support for f in pause.steps][3] == 3.0
    assert PlanPattern(pause, G).duration == pytest.approx(
        PlanPattern(fs.straight_plan(G), G).duration + 3.0 - G.double_support)


def test_plan_checks_name_the_step(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text('[[step]]\nx = 0.1\ny = 0.08\n\n[[step]]\nx = 0.9\ny = -0.08\n')
    with pytest.raises(ConfigError, match="step 2: lands"):
        fs.load_plan(bad, G)
    bad.write_text('[[step]]\nx = 0.1\ny = 0.08\nside = "right"\n')
    with pytest.raises(ConfigError, match="sides alternate"):
        fs.load_plan(bad, G)
    bad.write_text('[[step]]\nx = 0.1\ny = 0.08\nyaw = 3\n')
    with pytest.raises(ConfigError, match="unknown key 'yaw'"):
        fs.load_plan(bad, G)
    bad.write_text('[[step]]\nx = 0.1\ny = 0.08\nyaw_deg = 75\n')
    with pytest.raises(ConfigError, match="yaw differs"):
        fs.load_plan(bad, G)
    bad.write_text('[[step]]\nx = "a"\ny = 0.08\n')
    with pytest.raises(ConfigError, match="finite number"):
        fs.load_plan(bad, G)
    with pytest.raises(ConfigError, match="choose one"):
        fs.plan_from_options(G, turn_deg=90.0, side_step=0.05)


@pytest.mark.parametrize("name", ["corner", "side_and_back"])
def test_example_plans_load(name):
    plan = fs.load_plan(f"examples/plans/{name}.toml", G)
    assert len(plan.steps) >= 6
    PlanPattern(plan, G)


# -- the pattern --------------------------------------------------------------------------
@pytest.mark.parametrize("plan", [fs.turn_plan(G, math.radians(90)), fs.arc_plan(G, 1.0),
                                  fs.side_step_plan(G, 0.05), fs.pause_plan(G, 2.0)],
                         ids=["turn", "arc", "side", "pause"])
def test_zmp_on_the_support_sole_in_single_support(plan):
    """The LIPM's eq. (30): x − ÿ z_g/g is the ZMP; in single support it must be the support
    sole point in both axes, whatever the yaw; the COG starts and ends at rest."""
    p = PlanPattern(plan, G)
    t, r, idx = _rows(p)
    single = np.array([p.phases[i].kind == "single" for i in idx])
    k = G.z_g / 9.81
    assert np.abs(r[single, 3] - k * r[single, 15] - r[single, 18]).max() < 1e-9
    assert np.abs(r[single, 4] - k * r[single, 16] - r[single, 19]).max() < 1e-9
    end = p.end_pose
    last, _ = p.sample_many(np.array([p.duration]))
    assert last[0, 3:5] == pytest.approx(end[:2], abs=1e-9)
    assert np.abs(last[0, 9:11]).max() < 1e-9
    # C¹ COG: no jump in position or velocity between consecutive samples
    assert np.abs(np.diff(r[:, 3:5], axis=0)).max() < 2e-3 * 0.5
    assert np.abs(np.diff(r[:, 9:11], axis=0)).max() < 0.02


def test_free_constants_give_the_periodic_lateral_swing():
    """All (c, d) free and jerk-minimal: the regular steps' lateral peak equals the periodic
    LIPM gait's amplitude derived in closed form (``pattern.lateral``) to 0.2 mm."""
    g = GaitParams(steps=10)
    p = PlanPattern(fs.straight_plan(g), g)
    A = periodic_lateral_amplitude(g.step_width, g.single_support, g.double_support,
                                   lipm_omega(g.z_g))
    for ph in [ph for ph in p.phases if ph.kind == "single"][3:-3]:
        row, _ = p.sample_row(0.5 * (ph.t0 + ph.t1))
        assert abs(row[4]) == pytest.approx(A, abs=2e-4)


def test_yaw_columns():
    p = PlanPattern(fs.turn_plan(G, math.radians(90)), G)
    dt = 0.001
    t, r, idx = _rows(p, dt)
    # rates are the derivatives of the yaws (central differences); the swing foot changes
    # identity at lift-off (the root switch), the pelvis (their mean) is continuous
    same = (idx[2:] == idx[:-2])
    for pos, vel, where in ((28, 29, same), (31, 32, np.ones_like(same))):
        fd = (r[2:, pos] - r[:-2, pos]) / (2 * dt)
        assert np.abs(fd - r[1:-1, vel])[where].max() < 2e-3
    # pelvis = mean of the feet; the swing foot ends on its landing's yaw at touchdown
    assert np.allclose(r[:, 31], 0.5 * (r[:, 27] + r[:, 28]))
    for ph in p.phases:
        if ph.kind == "single":
            row, _ = p.sample_row(ph.t1 - 1e-9)
            assert row[28] == pytest.approx(ph.swing_yaw_to, abs=1e-6)
            assert row[29] == pytest.approx(0.0, abs=1e-6)


def test_sole_gap_against_hand_geometry():
    """Separating-axis gap of two design soles (heel 0.09, toe 0.13, half-width 0.06 m)."""
    assert fs.sole_gap((0, 0.08, 0), (0, -0.08, 0)) == pytest.approx(0.04)  # side by side
    assert fs.sole_gap((0.5, 0, 0), (0, 0, 0)) == pytest.approx(0.5 - 0.22)  # toe to heel
    # a foot turned 90 deg: its sole spans x in [-0.06, 0.06]; the other's heel is at 0.21
    assert fs.sole_gap((0, 0, math.pi / 2), (0.3, 0, 0)) == pytest.approx(0.15)
    assert fs.sole_gap((0, 0, 0), (0.05, 0.02, 0.3)) < 0  # overlap


def test_a_turn_too_fast_for_the_soles_is_refused():
    """90 deg in 4 steps turns a foot 30 deg per step: its heel corner lands inside the other
    sole (worked by hand: (-0.088, -0.028) against the other's y <= -0.02)."""
    with pytest.raises(ConfigError, match="collide"):
        fs.turn_plan(G.model_copy(update={"steps": 4}), math.radians(90))
    assert fs.turn_plan(G, math.radians(90)).steps  # 8 steps: 12.9 deg per step clears


def test_plans_are_checked_against_the_configured_soles():
    """The 8-step 90 deg turn clears the design soles (0.22 m) but not 0.30 m ones: the
    walk's plan is checked against the robot it is for, not the design's feet."""
    from flexbiped.params import RobotParams

    assert fs.plan_from_options(G, turn_deg=90.0, robot=RobotParams()) is not None
    long_feet = RobotParams().model_copy(update={"foot_length": 0.30, "heel_length": 0.13})
    with pytest.raises(ConfigError, match="step 2: the sole lands 2 mm"):
        fs.plan_from_options(G, turn_deg=90.0, robot=long_feet)


# -- CLI ------------------------------------------------------------------------------------
@pytest.mark.parametrize("args, msg", [
    (["--turn", "90", "--side-step", "0.05"], "choose one"),
    (["--arc-radius", "0.1"], "radius"),
    (["--plan", "/nonexistent.toml"], "not found"),
    (["--side-step", "0.5"], "side step"),
    (["--odometry", "gps"], "--odometry"),
    (["--turn", "nan"], "turn"),
    (["--turn", "90", "--terrain-swing"], "terrain-swing"),
    (["--turn", "90", "--steps", "4"], "collide"),
])
def test_bad_plan_options_exit_2_with_one_line(cli, args, msg):
    r = cli("walk", *args, "--json")
    assert r.returncode == 2, r.stderr
    assert msg in r.stderr and len(r.stderr.strip().splitlines()) == 1
    assert "Traceback" not in r.stderr and r.stdout == ""


# -- closed loop: final pose against the plan ------------------------------------------------
def _walk(plan, **over):
    from flexbiped.sim.walk import run_walk

    cfg = with_overrides(Config(), {"sim.sensor_delay": 0.001, **over})
    return run_walk(cfg, "gravity-aware", plan=plan)[1]


@pytest.mark.parametrize("stabilizer", [False, True], ids=["plain", "stabilizer"])
def test_ninety_degree_turn_in_eight_steps(stabilizer):
    s = _walk(fs.turn_plan(G, math.radians(90)), dcm_feedback=stabilizer)
    assert not s["fell"] and s["steps_completed"] == 8
    assert s["plan"] == "turn(deg=90, steps=8)"
    e = s["final_pose_error"]
    assert abs(e["yaw_deg"]) < 5.0 and math.hypot(e["x"], e["y"]) < 0.05


def test_one_metre_arc():
    s = _walk(fs.arc_plan(G, 1.0), **{"controller.odometry": "imu"})
    assert not s["fell"]
    e = s["final_pose_error"]
    assert abs(e["yaw_deg"]) < 5.0 and math.hypot(e["x"], e["y"]) < 0.1


def test_side_steps_and_a_pause():
    side = _walk(fs.side_step_plan(G, 0.05), **{"controller.odometry": "imu"})
    assert not side["fell"]
    assert abs(side["final_pose_error"]["y"]) < 0.05
    pause = _walk(fs.pause_plan(G, 3.0), **{"controller.odometry": "imu"})
    assert not pause["fell"] and pause["steps_completed"] == 8
    assert abs(pause["heading_error_deg"]) < 3.0 and abs(pause["lateral_error_m"]) < 0.05
