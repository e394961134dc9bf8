"""The landing pitch from the ground map (``balance.terrain_landing_pitch``; issue 16):
the map's single-support line under a sole (``GroundEstimator.line_at``), the map turned into
a pitched support frame (``GroundEstimator.turn``) and the walker's rate-limited, thresholded
read of it (``TerrainWalk._landing_pitch``). Synthetic maps with a known truth; the closed
loop is in ``tests/test_terrain.py``."""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest

from flexbiped.control.estimation.ground import GroundEstimator
from flexbiped.control.swing import TerrainSwing
from flexbiped.control.terrain_walk import (
    LANDING_PITCH_MIN,
    LANDING_PITCH_RATE,
    LANDING_PITCH_RESIDUAL,
    TerrainWalk,
)

SLOPE = math.tan(math.radians(5.0))


def _ramp_map(single: np.ndarray, ds_error: float = -0.015) -> GroundEstimator:
    """A 5° ramp from x = 0 mapped every 5 mm from −0.2 to 0.6 m; samples where ``single`` is
    False (double support) read ``ds_error`` [m] off, as the rear sole's heel turn made them
    read on ``slope:5@1.0`` (10–19 mm low)."""
    x = np.arange(-0.2, 0.6, 0.005)
    g = GroundEstimator(0.001)
    truth = SLOPE * np.maximum(x, 0.0)
    g._map_x = list(x)
    g._map_r = list(truth + np.where(single, 0.0, ds_error))
    g._map_h = list(g._map_r)
    g._map_s = [bool(f) for f in single]
    return g


def test_line_at_reads_the_ramp_from_single_support_patches_only():
    """Patches of single-support samples (40 % of the travel, as in the walk) under the heel
    and the toe of a sole on the ramp: the line's slope is tan 5° to 1e-9 though the double-
    support samples read 15 mm low; a line through all samples is off by ≈ 0.012."""
    x = np.arange(-0.2, 0.6, 0.005)
    single = (np.mod(x + 0.2, 0.25) < 0.1)  # 10 cm of each 25 cm step
    g = _ramp_map(single)
    h, s = g.line_at(0.1, 0.32)
    assert s == pytest.approx(SLOPE, abs=1e-9)
    assert h == pytest.approx(SLOPE * 0.21, abs=1e-9)
    g_all = _ramp_map(np.ones_like(single))
    g_all._map_r = list(np.array(g._map_r))  # the same readings, all taken as trusted
    assert abs(g_all.line_at(0.1, 0.32)[1] - SLOPE) >= 0.01


def test_line_at_needs_samples_under_both_ends():
    """No single-support sample under the toe third: None (the walker keeps its pitch)."""
    x = np.arange(-0.2, 0.6, 0.005)
    g = _ramp_map(x < 0.2)
    assert g.line_at(0.1, 0.32) is None
    assert g.line_at(-0.1, 0.12) is not None


def test_turn_levels_a_ramp_seen_from_a_sole_on_it():
    """A map of the ramp taken from level ground, turned by the ramp's pitch (the new root
    stands on it, origin on the ramp at x = 0): the line under the next landing is level."""
    x = np.arange(0.0, 0.6, 0.005)
    g = _ramp_map(np.ones(160, dtype=bool))
    g._map_x = list(x)
    g._map_r = g._map_h = list(SLOPE * x)
    g.turn(math.atan(SLOPE))
    assert g.line_at(0.16, 0.38)[1] == pytest.approx(0.0, abs=1e-12)
    assert g.height_at(0.3) == pytest.approx(0.0, abs=1e-12)


def _walk(g: GroundEstimator) -> TerrainWalk:
    c = SimpleNamespace(origin=np.zeros(3), ground=g)
    ts = TerrainSwing(0.001)
    ts.step, ts.pitch = 1, 0.0
    return TerrainWalk(ts, c, lambda *a: None, 0.0, 0.09, 0.13, 0.5, 0.56)


def test_landing_pitch_moves_toward_the_ramp_at_its_rate_and_ignores_small_slopes():
    """The landing 0.21 m ahead on the 5° ramp: each period the pitch target moves by
    ``LANDING_PITCH_RATE`` dt toward atan(tan 5°) and stops there; on a map whose slope is
    below ``LANDING_PITCH_MIN`` (a 2.5° ramp) it stays 0."""
    g = _ramp_map(np.ones(160, dtype=bool))
    tw = _walk(g)
    landings = [(0.21, 0.0)]
    tw._landing_pitch(0.0, g, landings)
    assert tw.swing.pitch == pytest.approx(LANDING_PITCH_RATE * 0.001)
    for k in range(400):
        tw._landing_pitch(0.001 * k, g, landings)
    assert tw.swing.pitch == pytest.approx(math.radians(5.0), abs=1e-9)
    small = math.tan(math.radians(2.5))
    assert small < LANDING_PITCH_MIN
    g._map_r = list(small / SLOPE * np.array(g._map_r))
    tw = _walk(g)
    tw._landing_pitch(0.0, g, landings)
    assert tw.swing.pitch == 0.0 and tw.pitch_reads[-1][2] == pytest.approx(small, abs=1e-9)


def test_landing_pitch_leaves_a_step_edge_to_the_edge_logic():
    """A 2 cm step under the landing sole fits a line of slope ≈ 0.1 but with a residual
    of ≈ 6 mm, above ``LANDING_PITCH_RESIDUAL``: the pitch stays 0 (pitched landings on the
    steps made the step down fall); the same map of a 5° ramp fits within 1e-9."""
    x = np.arange(-0.2, 0.6, 0.005)
    g = _ramp_map(np.ones(x.size, dtype=bool))
    g._map_r = list(np.where(x >= 0.2, 0.02, 0.0))
    tw = _walk(g)
    tw._landing_pitch(0.0, g, [(0.21, 0.0)])
    _, _, slope, residual = tw.pitch_reads[-1]
    assert slope > LANDING_PITCH_MIN and residual > LANDING_PITCH_RESIDUAL
    assert residual == pytest.approx(0.006, abs=0.002)
    assert tw.swing.pitch == 0.0


def _walk_pitches(spec: str) -> tuple[dict, dict[int, float]]:
    """One must-show walk (8 steps, 1 ms delay) with ``balance.terrain_landing_pitch``: the
    summary and, per step, the landing pitch target [rad] at the swing's touchdown (read
    from the walker's own state in the loop; nothing of the simulator reaches it)."""
    from flexbiped.params import Config, with_overrides
    from flexbiped.sim.walk import run_walk

    cfg = with_overrides(Config(), {"terrain": spec, "gait.steps": 8, "dcm_feedback": True,
                                    "controller.ground_estimator": "torque",
                                    "balance.terrain_swing": True,
                                    "balance.terrain_landing_pitch": True})
    pitches: dict[int, float] = {}

    def observe(rig, k):
        ts = rig.loop.controller.terrain
        if ts.step and ts.landing is not None and ts.step not in pitches:
            pitches[ts.step] = ts.pitch

    _, summary, _ = run_walk(cfg, "gravity-aware", observer=observe)
    return summary, pitches


def test_the_first_landing_on_a_ramp_comes_down_pitched_to_it():
    """``slope:5@1.0``: the 5th landing (x = 1.125 m, sole 1.035–1.255 m) is the first on the
    ramp, from a level support sole: its pitch target at the touchdown lies within 0.025 rad
    of the ramp's 0.087 (measured 0.070; without the option 0), the landings before it on
    the level floor stay level (with ``terrain_pitch_feedforward``, on by default, the walk
    completes: ``tests/test_terrain_pitch_feedforward.py``)."""
    summary, pitches = _walk_pitches("slope:5@1.0")
    assert summary["options"]["terrain_landing_pitch"]
    assert pitches[5] == pytest.approx(math.radians(5.0), abs=0.025)
    assert all(pitches[j] == 0.0 for j in range(1, 5))


def test_the_level_walk_never_pitches_a_landing():
    """On the level floor every line the map gives stays below ``LANDING_PITCH_MIN`` (reads
    ±0.025): no landing is pitched and the walk is the one without the option (8/8)."""
    summary, pitches = _walk_pitches("flat")
    assert not summary["fell"] and summary["steps_completed"] == 8
    assert len(pitches) == 8 and all(p == 0.0 for p in pitches.values())


@pytest.mark.parametrize("sole", [None, (0.09, 0.13)])
def test_reroot_moves_the_raw_map_by_its_own_line_at_the_landing(sole):
    """The raw single-support map on a 5° ramp; the double-support samples (and so the
    filtered map, ``height_at``) read 15 mm low. Re-rooted onto a sole landed at 0.25 m on
    the ramp and turned by its slope, the raw samples must lie at 0 (the new sole's plane):
    with ``sole`` (the walker's ``terrain_landing_pitch``) they do, to 1e-9; moved by the
    filtered map's height instead (``sole`` None, as before) they sit 15 mm high — the
    offset that made the next landing's line tilt by foot on the level floor."""
    x = np.arange(-0.2, 0.6, 0.005)
    single = (np.mod(x + 0.2, 0.25) < 0.1)
    g = _ramp_map(single)
    # the filtered map (_ramp_map: the same samples) holds the DS samples, 15 mm low at 0.25 m
    g.sole = sole
    xl = 0.25
    g.reroot(0.0, 0.0, xl)
    g.turn(math.atan(SLOPE))
    xs, hr, flags = np.array(g._map_x), np.array(g._map_r), np.array(g._map_s)
    on = flags & (xs >= -0.1) & (xs <= 0.3)  # single-support samples on the ramp, new frame
    err = float(np.max(np.abs(hr[on])))
    if sole is None:
        assert err == pytest.approx(0.015, abs=1e-3)
    else:
        assert err < 1e-9
        assert g.z_landed_raw == pytest.approx(SLOPE * xl, abs=1e-9)
