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
from flexbiped.control.terrain_walk import LANDING_PITCH_MIN, LANDING_PITCH_RATE, TerrainWalk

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
    support samples read 15 mm low; a line through all samples is off by ≈ 0.018."""
    x = np.arange(-0.2, 0.6, 0.005)
    single = (np.mod(x + 0.2, 0.25) < 0.1)  # 10 cm of each 25 cm step
    g = _ramp_map(single)
    h, s = g.line_at(0.1, 0.32)
    assert s == pytest.approx(SLOPE, abs=1e-9)
    assert h == pytest.approx(SLOPE * 0.21, abs=1e-9)
    g_all = _ramp_map(np.ones_like(single))
    g_all._map_r = list(np.array(g._map_r))  # the same readings, all taken as trusted
    assert abs(g_all.line_at(0.1, 0.32)[1] - SLOPE) >= 0.015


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
