"""Terrain scenes (``params.terrain``, ``model.terrain``): parsing, geometry against MuJoCo's
own ray casts, contact with the bushes, the controller's model kept flat, the ground truth."""

import math

import mujoco
import numpy as np
import pytest

from flexbiped.errors import ConfigError
from flexbiped.model.biped import build_model
from flexbiped.model.names import LASER_SITES
from flexbiped.model.terrain import ROUGH_LENGTH, TERRAIN_PREFIX, TerrainProfile
from flexbiped.params import Config, with_overrides
from flexbiped.params.terrain import TerrainSpec, parse_terrain
from flexbiped.sim.truth import GroundTruth

CFG = Config()
SPECS = ("slope:5@0.4", "slope:-5@0.4", "step:0.02@0.4", "step:-0.02@0.4", "rough:0.01@0.4")


def _world(spec: str, seed: int = 3):
    t = parse_terrain(spec)
    _, m = build_model(CFG.robot, CFG.sensors.laser, CFG.belief.z_g, CFG.sim.timestep,
                       terrain=t, seed=seed)
    d = mujoco.MjData(m)
    mujoco.mj_resetDataKeyframe(m, d, 0)
    mujoco.mj_forward(m, d)
    return t, m, d


def test_parse_forms_and_defaults():
    assert parse_terrain("flat") == TerrainSpec("flat")
    assert parse_terrain("slope:-3@0.6") == TerrainSpec("slope", -3.0, 0.6)
    assert parse_terrain("step:0.02") == TerrainSpec("step", 0.02, 0.4)
    assert parse_terrain("rough:0.01").name == "rough:0.01@0.4"
    assert parse_terrain("step:0") == TerrainSpec("flat")


@pytest.mark.parametrize("bad", ["hill:3", "slope", "slope:x@1", "slope:30", "step:0.5",
                                 "step:0.02@0.0", "rough:-0.01", "rough:nan", "step:0.02@1e9"])
def test_bad_specs_are_one_line_config_errors(bad):
    with pytest.raises(ConfigError) as err:
        with_overrides(CFG, {"terrain": bad})
    assert "\n" not in str(err.value) and "terrain" in str(err.value)


@pytest.mark.parametrize("spec", SPECS)
def test_ground_height_matches_mujocos_ray(spec):
    """The profile (ground truth) equals what a vertical ray in MuJoCo meets, the robot's
    geoms excluded (group 0 only), over the walk region and at the floor's far corners."""
    t, m, d = _world(spec)
    prof = TerrainProfile(t, 3)
    rng = np.random.default_rng(1)
    pts = np.r_[np.c_[rng.uniform(-1, 4, 300), rng.uniform(-0.9, 0.9, 300)],
                [[100.0, 0.0], [-100.0, 50.0], [0.399, 0.0], [0.401, 0.0]]]
    gid = np.zeros(1, np.int32)
    group = np.array([1, 0, 0, 0, 0, 0], np.uint8)
    for x, y in pts:
        dist = mujoco.mj_ray(m, d, np.array([x, y, 20.0]), np.array([0.0, 0.0, -1.0]), group,
                             1, -1, gid)
        assert gid[0] >= 0, (x, y)
        assert 20.0 - dist == pytest.approx(float(prof.height(x, y)), abs=1e-7), (x, y)


def test_profiles_shape():
    up = TerrainProfile(parse_terrain("slope:5@0.4"))
    assert up.height(1.4) == pytest.approx(math.tan(math.radians(5)))
    assert up.height(0.3) == 0.0
    down = TerrainProfile(parse_terrain("step:-0.02@0.4"))
    assert (down.height(0.39), down.height(0.41)) == (0.0, -0.02)
    rough = TerrainProfile(parse_terrain("rough:0.01@0.4"), seed=5)
    x = np.linspace(0.4, 0.4 + ROUGH_LENGTH, 4001)
    h = rough.height(x, 0.1)
    assert np.max(np.abs(h)) <= 0.01 + 1e-12 and np.std(h) > 0.002
    assert h[0] == pytest.approx(0.0, abs=1e-12) and h[-1] == pytest.approx(0.0, abs=1e-12)
    other = TerrainProfile(parse_terrain("rough:0.01@0.4"), seed=6).height(x, 0.1)
    assert np.max(np.abs(other - h)) > 0.005  # seeded: another seed, another ground


def test_bushes_stand_on_a_step_and_bodies_count_as_falls():
    """The robot moved onto a 2 cm step: its bushes touch the step's geom (the floor's contact
    bits), and a shank pushed into it is a body contact (a fall for the ground truth)."""
    t, m, d = _world("step:0.02@0.15")
    step = m.geom(f"{TERRAIN_PREFIX}_step").id
    d.qpos[0] += 0.5
    d.qpos[2] += 0.02 - 0.001  # 1 mm into the step
    mujoco.mj_forward(m, d)
    truth = GroundTruth(m, TerrainProfile(t))
    pairs = {tuple(g) for g in d.contact.geom.tolist()}
    bush = [p for p in pairs if step in p and any(
        (mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_GEOM, g) or "").startswith(("right_bush",
                                                                             "left_bush"))
        for g in p)]
    assert len(bush) == 8
    truth.update_contacts(d)
    assert not truth.other_contact
    d.qpos[2] -= 0.45  # the legs' capsules into the step
    mujoco.mj_forward(m, d)
    truth.update_contacts(d)
    assert truth.other_contact


@pytest.mark.parametrize("spec", ["step:0.02@0.4", "slope:-5@0.4", "rough:0.01@0.4"])
def test_beams_see_the_terrain_and_the_truth_knows_it(spec):
    """At the nominal posture the beams (0.5 m ahead) already meet the terrain: a reading off
    the level floor, yet ``beams_on_floor`` (with the profile) says ground, not robot."""
    t, m, d = _world(spec)
    readings = np.array([d.sensordata[m.sensor_adr[m.sensor(n).id]] for n in LASER_SITES])
    prof = TerrainProfile(t, 3)
    expect = [prof.ray_length(d.site_xpos[m.site(n).id], d.site_xmat[m.site(n).id][2::3])
              for n in LASER_SITES]
    np.testing.assert_allclose(readings, expect, atol=1e-9)
    assert np.max(np.abs(readings - CFG.sensors.laser.height)) > 1e-3
    assert GroundTruth(m, prof).beams_on_floor(d)


def test_the_controller_model_is_flat():
    """``build_rig`` gives the terrain to the world only: the controller's rigid model has no
    terrain geom, the world's has."""
    from flexbiped.sim.setup import build_rig

    cfg = with_overrides(CFG, {"terrain": "step:0.02@0.4"})
    rig = build_rig(cfg, "gravity-aware", None, walker=None)

    def names(model):
        return [mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_GEOM, g) or ""
                for g in range(model.ngeom)]
    assert any(n.startswith(TERRAIN_PREFIX) for n in names(rig.model))
    assert not any(n.startswith(TERRAIN_PREFIX) for n in names(rig.controller.model))
    assert rig.truth.terrain is not None


@pytest.mark.parametrize("command", ["walk", "push", "view"])
def test_cli_bad_terrain_exits_2_with_one_line(cli, command):
    r = cli(command, "--terrain", "step:high")
    assert r.returncode == 2 and r.stderr.count("\n") == 1 and "terrain" in r.stderr
    assert "Traceback" not in r.stderr


def test_cli_terrain_reaches_the_config(cli):
    r = cli("walk", "--terrain", "slope:-3@0.6", "--print-config")
    assert r.returncode == 0 and 'terrain = "slope:-3@0.6"' in r.stdout


def test_cli_ground_estimator_option(cli):
    r = cli("walk", "--ground-estimator", "edges", "--terrain", "step:0.02@0.765",
            "--print-config")
    assert r.returncode == 0 and 'ground_estimator = "edges"' in r.stdout
    bad = cli("walk", "--ground-estimator", "sonar")
    assert bad.returncode == 2 and bad.stderr.count("\n") == 1 and "ground_estimator" in bad.stderr


# -- issue 16's terrain must-show (examples/terrain_cases.py runs the full table) -------------
#: Walked (gravity-aware, stabilizer, ``torque`` ground estimator, touchdown-ended swings).
#: The steps lie mid-way between two planned landings (0.77 m: the third landing's toe
#: reaches 0.755 m, the fourth's heel 0.785 m), where the beams see the edge after the zero.
WALKED = ("slope:-5@0.4", "step:0.02@0.77", "step:-0.02@0.77")
#: Not yet: the up-ramp (the model's foot height is 3 cm off at the first landing on it and
#: the late search pushes the foot into the ramp), rough ground, and steps at 0.4 m (blind
#: to the beams: the zero absorbs them; the second landing straddles the edge).
FALLS = ("slope:5@0.4", "rough:0.01@0.4", "step:0.02@0.4", "step:-0.02@0.4")


def _terrain_walk(spec: str, delay: float | None = None, **options) -> dict:
    from flexbiped.analysis.terrain_metrics import walk_case

    cfg = with_overrides(CFG, {"terrain": spec, "dcm_feedback": True,
                               "controller.ground_estimator": "torque",
                               "balance.terrain_swing": True, "sim.sensor_delay": delay,
                               **options})
    return walk_case(cfg, "gravity-aware")


@pytest.mark.parametrize("spec,delay", [(s, None) for s in WALKED] + [("step:0.02@0.77", 0.0)])
def test_must_show_8_steps_no_fall_90_percent_travel(spec, delay):
    """8/8 steps, no fall, travel ≥ 90 % of the plan, the Δx_g estimate within 5 mm RMS of
    the truth, at the default loop delay of one period (and the step up without it: the
    two used to need contradicting touchdown thresholds). Measured (examples/terrain_cases.py,
    delay 1 ms / 0): −5° 103.1 % 2.5 mm / 103.1 % 2.3 mm; 2 cm up 98.6 % 2.6 mm /
    98.7 % 2.5 mm; 2 cm down 99.7 % 3.0 mm / 99.7 % 2.9 mm."""
    r = _terrain_walk(spec, delay)
    assert r["terrain"] == spec and r["sensor_delay"] == delay
    assert not r["fell"] and r["steps"] == 8 and r["travel_fraction"] >= 0.9
    assert r["dx_g_error_rms_m"] <= 0.005


@pytest.mark.parametrize("delay", [None, 0.0])
def test_down_ramp_from_1m_walks_with_the_landing_pitch(delay):
    """``slope:-5@1.0`` (the robot on the level floor for its first four landings, then down
    the ramp) with ``balance.terrain_landing_pitch`` (and ``terrain_pitch_feedforward``, on by
    default): 8/8 steps, travel ≥ 90 %, Δx_g within 5 mm RMS. Measured (2026-12-15,
    ``examples/terrain_cases.py``, IMU seeds 0–3): 1 ms 99.0–99.3 %, 4.0–4.1 mm; 0 ms
    98.6–99.0 %, 3.7–3.8 mm; ``run_controller_loop.py`` 98.5–99.3 % on the same seeds and
    delays. Without the landing pitch it fell at 13.3 s (README "Terrain")."""
    r = _terrain_walk("slope:-5@1.0", delay, **{"balance.terrain_landing_pitch": True})
    assert r["terrain"] == "slope:-5@1" and r["sensor_delay"] == delay  # the spec normalised
    assert not r["fell"] and r["steps"] == 8 and r["travel_fraction"] >= 0.9
    assert r["dx_g_error_rms_m"] <= 0.005


@pytest.mark.xfail(strict=True, reason="issue 16 open: +5° ramp, rough ground and steps at "
                   "0.4 m still fall (5.5–6.7 s)")
@pytest.mark.parametrize("spec", FALLS)
def test_must_show_not_yet(spec):
    r = _terrain_walk(spec)
    assert not r["fell"] and r["steps"] == 8 and r["travel_fraction"] >= 0.9


def test_cli_terrain_swing_option(cli):
    r = cli("walk", "--terrain-swing", "--terrain", "step:0.02@0.765", "--print-config")
    assert r.returncode == 0 and "terrain_swing = true" in r.stdout


def test_clear_of_edge_moves_a_straddling_landing_off_the_edge():
    """The sole (heel 0.09 m, toe 0.13 m) must clear a mapped edge by 1.5 cm: the delayed
    step up's 4th landing at 0.845 m (edge 0.77 m) moves forward to 0.875 m; a toe over the
    edge moves back; a sole clear of it, one beyond the 6 cm limit, or no edge: unchanged."""
    from flexbiped.control.swing import clear_of_edge

    assert clear_of_edge(0.845, 0.77, 0.09, 0.13) == pytest.approx(0.875)
    assert clear_of_edge(0.65, 0.77, 0.09, 0.13) == pytest.approx(0.625)
    assert clear_of_edge(0.90, 0.77, 0.09, 0.13) == 0.90
    assert clear_of_edge(0.60, 0.77, 0.09, 0.13) == 0.60
    assert clear_of_edge(0.78, 0.77, 0.09, 0.13) == 0.78  # 9.5 cm forward, 13 cm back
    assert clear_of_edge(0.845, math.nan, 0.09, 0.13) == 0.845
