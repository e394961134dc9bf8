"""Issue 13: the paper's robust baseline reads no laser; the controller's belief is its own;
the walk's feed-forward, final stance and floor hold up (closed-loop runs, each once)."""

import numpy as np
import pytest

from flexbiped.control.controller import Controller
from flexbiped.control.gain_sets import gain_set
from flexbiped.control.reference import StanceReference
from flexbiped.params import BeliefParams, Config, belief_to_toml, load_belief, with_overrides
from flexbiped.sim.identify import identified_belief, run_identification
from flexbiped.sim.push import run_push
from flexbiped.sim.walk import SETTLE, run_walk


def _short_push(**over):
    return with_overrides(Config(), {"push.duration": 2.0, **over})


def test_robust_push_is_bit_identical_with_every_laser_lost():
    """K_r = 0 and no laser term on: the lasers are telemetry only, so losing every reading
    changes nothing in the true response (bit for bit)."""
    a, sa = run_push(_short_push(), "robust")
    b, sb = run_push(_short_push(**{"sensors.laser.dropout": 1.0}), "robust")
    assert sb["laser_valid_fraction"] == 0.0 and sa["laser_valid_fraction"] == 1.0
    np.testing.assert_array_equal(a["x_com_true"], b["x_com_true"])
    assert sa["options"]["lasers_used"] is False
    assert sa["options"]["ankle_spring_feedforward"] is False
    assert sa["options"]["lateral_tilt_compensation"] is False


def test_robust_walk_is_bit_identical_with_every_laser_lost_until_it_falls():
    """The same for the walk: the robust set's true COG does not depend on the lasers, over
    the whole run (both fall at the same period, or neither does)."""
    cfg = with_overrides(Config(), {"gait.steps": 3})
    a, sa, _ = run_walk(cfg, "robust")
    b, sb, _ = run_walk(with_overrides(cfg, {"sensors.laser.dropout": 1.0}), "robust")
    assert sb["metrics"]["laser_valid_fraction"] == 0.0
    assert sa["fell"] == sb["fell"] and sa["fall_time"] == sb["fall_time"]
    np.testing.assert_array_equal(a["x_com_true"], b["x_com_true"])


def test_robust_uses_the_lasers_only_when_switched_on_by_name():
    """With ``laser_terms_for_robust`` the spring feed-forward acts, and a laser loss shows."""
    over = {"controller.laser_terms_for_robust": True}
    a, sa = run_push(_short_push(**over), "robust")
    b, _ = run_push(_short_push(**over, **{"sensors.laser.dropout": 1.0}), "robust")
    assert sa["options"]["lasers_used"] and sa["options"]["ankle_spring_feedforward"]
    assert np.max(np.abs(a["x_com_true"] - b["x_com_true"])) > 1e-5


def test_the_gravity_aware_set_states_the_lasers_it_uses():
    _, s = run_push(_short_push(), "gravity-aware")
    o = s["options"]
    assert o["gain_set"] == "gravity-aware" and o["lasers_used"] and o["K_r"] > 0
    assert s["belief"]["source"] == "paper eq. (5)" and s["belief"]["stiffness"] == 1200.0


def test_the_default_belief_does_not_follow_the_simulated_ankle():
    """The world's hinge 1.3× stiffer, its damping 2×, a payload, a tilted laser mount: the
    controller's numbers (k_θ, K_g, gains, its rigid model's mass) stay where they were."""
    base = Config()
    world = with_overrides(base, {"robot.ankle_stiffness_scale": 1.3,
                                  "robot.ankle_damping_scale": 2.0, "robot.payload_mass": 5.0,
                                  "robot.laser_mount_pitch_error": 0.01,
                                  "robot.ankle_stiffness": 900.0})
    ref = StanceReference("right", np.zeros(3), np.array([0, 0, 0.56]), np.zeros(3))
    a = Controller(base, gain_set("gravity-aware", base), ref, compiled=False)
    from flexbiped.sim.setup import build_rig

    rig = build_rig(world, "gravity-aware", ref)
    b = rig.controller
    assert a.k_theta == b.k_theta == pytest.approx(1200 * 0.25 + 30 * 9.81 * 0.5)
    assert a.K_g == b.K_g == 1200.0
    np.testing.assert_array_equal(a.gains.K_gp, b.gains.K_gp)
    assert b.model.body_mass.sum() == pytest.approx(a.model.body_mass.sum())
    assert rig.model.body_mass.sum() == pytest.approx(a.model.body_mass.sum() + 5.0)


def test_belief_toml_round_trip_and_bad_files(tmp_path):
    b = BeliefParams(stiffness=1650.5, damping=31.25, source='identify: "quoted"')
    p = tmp_path / "belief.toml"
    p.write_text(belief_to_toml(b, "a comment\nsecond line"), encoding="utf-8")
    assert load_belief(p) == b
    from flexbiped.errors import ConfigError

    (tmp_path / "bad.toml").write_text("[belief]\nstiffness = -3.0\n")
    with pytest.raises(ConfigError, match="belief.stiffness"):
        load_belief(tmp_path / "bad.toml")
    (tmp_path / "none.toml").write_text("[cog]\nx = 1.0\n")
    with pytest.raises(ConfigError, match=r"no \[belief\] table"):
        load_belief(tmp_path / "none.toml")
    with pytest.raises(ConfigError, match="not found"):
        load_belief(tmp_path / "missing.toml")


def test_identified_belief_follows_a_stiffer_ankle():
    """The identification sees the world: a 1.3× stiffer hinge raises the identified K_g
    faster than k_θ (gravity softens the pendulum: K_g ∝ k_θ − m g ℓ), about 1.39×."""
    stiff = with_overrides(Config(), {"ankle_stiffness_scale": 1.3})
    _, s1, _ = run_identification(Config())
    _, s13, _ = run_identification(stiff)
    b1, b13 = identified_belief(Config(), s1), identified_belief(stiff, s13)
    ratio = b13.stiffness / b1.stiffness
    print(f"\nidentified K_g: {b1.stiffness:.1f} -> {b13.stiffness:.1f} N/m (x{ratio:.3f})")
    assert b1.stiffness == pytest.approx(1200, rel=0.03)
    assert 1.33 < ratio < 1.45
    assert "identify" in b13.source and "k_θ scale 1.3" in b13.source


@pytest.fixture(scope="module")
def ga_walk():
    cols, summary, _ = run_walk(Config(), "gravity-aware")
    return cols, summary


def test_feedforward_acceleration_has_no_spike(ga_walk):
    """Jerk and snap from the pattern's closed form: the commanded acceleration p̈_g^cmd after
    the pendulum-inverse feed-forward stays near the pattern's own 1.05 m/s² peak (it was
    ≈ −141 m/s² at every single → double switch with second differences of ẍ)."""
    cols, s = ga_walk
    assert not s["fell"]
    peak = float(np.max(np.abs(cols["ax_cmd"])))
    print(f"\nmax |ax_cmd| {peak:.3f} m/s², max |ax_ref| "
          f"{float(np.max(np.abs(cols['ax_ref']))):.2f} m/s² (eq. 18's input, with the observer)")
    assert peak <= 5.0
    assert 0.5 < peak < 1.5


def test_final_stance_is_quiet(ga_walk):
    """With the front foot compliant in double support, the true COP over the walk's last
    1 s moves ≤ 35 mm at the default one-period delay (31 mm; 16 mm at zero delay; 84 mm
    before ``control.delay_design`` formula 6; it swung 290–320 mm at ≈ 5.8 Hz with
    eq. (23)'s stiff gains)."""
    cols, s = ga_walk
    assert s["options"]["delay_design"]["delay"] == 1  # the default: one control period
    t = cols["t"]
    last = t >= t[-1] - 1.0
    cop = cols["x_cop_true"][last]
    rng = float(np.nanmax(cop) - np.nanmin(cop))
    print(f"\nCOP x range over the last 1 s: {rng * 1e3:.1f} mm")
    assert rng <= 0.035


def test_final_stance_chatters_with_the_papers_stiff_foot_law():
    """The same walk with ``compliant_double_support`` off: the chatter is back (the option
    is what removes it, not something else)."""
    cfg = with_overrides(Config(), {"controller.compliant_double_support": False})
    cols, s, _ = run_walk(cfg, "gravity-aware")
    t = cols["t"]
    cop = cols["x_cop_true"][t >= t[-1] - 1.0]
    assert s["options"]["compliant_double_support"] is False
    assert float(np.nanmax(cop) - np.nanmin(cop)) > 0.1


def test_thirty_steps_keep_the_lasers_on_the_floor():
    """The floor reaches past any walk the gait allows: 30 steps (7.4 m) keep both beams on
    it (a 5 m floor lost them at 25.9 s and the robot fell)."""
    cfg = with_overrides(Config(), {"gait.steps": 30})
    cols, s, _ = run_walk(cfg, "gravity-aware")
    print(f"\n30 steps: fell {s['fell']}, travelled {s['travelled_distance']:.2f} of "
          f"{s['planned_distance']:.2f} m, lasers valid {s['metrics']['laser_valid_fraction']:.4f}")
    assert not s["fell"] and s["steps_completed"] == 30
    assert s["metrics"]["laser_valid_fraction"] >= 0.99
    assert s["travelled_distance"] >= 0.9 * s["planned_distance"]
    assert cols["t"][-1] > SETTLE + 30
