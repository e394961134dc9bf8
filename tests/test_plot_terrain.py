"""plot_terrain: the edge time from the beams, and the step figure from walk-like columns."""

import numpy as np

from flexbiped.analysis.plot_terrain import beam_edge_time, plot_step_estimate


def test_beam_edge_time_finds_the_first_jump():
    t = np.arange(0.0, 1.0, 0.001)
    laser = np.full((len(t), 2), 0.69) - 0.01 * t[:, None]  # the hip plate sinking slowly
    laser[600:, 1] -= 0.02  # the right beam meets a 2 cm step at t = 0.6 s
    laser[300, 0] = np.nan  # an invalid reading is no edge
    assert beam_edge_time(t, laser) == 0.6
    assert beam_edge_time(t, laser[:500]) is None


def test_step_figure_is_written(tmp_path):
    t = np.arange(0.0, 3.0, 0.001)
    true = 0.005 * np.sin(2 * np.pi * t)
    cols = {"t": t, "phase": np.where(t % 1.0 < 0.3, "double", "single"), "dx_g_true": true,
            "dx_g_est": true + np.where(t > 2.0, 0.02, 0.0)}
    runs = {"off": (cols, {"settle_time": 1.0, "fell": False}),
            "edges": ({**cols, "dx_g_est": true}, {"settle_time": 1.0, "fell": True,
                                                   "fall_time": 2.9})}
    path = plot_step_estimate(runs, tmp_path / "step.png", [(2.0, "beams reach the edge")])
    assert path.stat().st_size > 10_000
