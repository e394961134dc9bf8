"""The push-while-walking figure (issue 15) draws from a walk log without the simulator."""

import numpy as np

from flexbiped.analysis.plot_push_walk import push_walk_figure


def test_figure_from_a_synthetic_log(tmp_path):
    t = np.arange(0.0, 3.0, 0.001)
    x = 0.2 * t
    y = 0.05 * np.sin(np.pi * t)
    cols = {"t": t, "x_com_true": x, "y_com_true": y, "xi_x": x + 0.05, "xi_y": y,
            "zmp_cmd_x": x - 0.02, "zmp_cmd_y": y * 1.5, "x_cop_true": x,
            "y_cop_true": y * 1.6}
    summary = {"controller": "gravity-aware", "settle_time": 1.0, "fell": False,
               "landings_planned": [[0.125, 0.08], [0.375, -0.08]],
               "landings": [[0.125, 0.08], [0.45, -0.08]],
               "adaptations": [{"t": 1.7, "step": 2, "landing": [0.45, -0.08]}],
               "push": {"at": 1.5, "force": 50.0, "duration": 0.2, "direction": "x",
                        "impulse": 10.0}}
    out = push_walk_figure(cols, summary, tmp_path / "push.png", 0.09, 0.13, 0.06)
    assert out.exists() and out.stat().st_size > 10_000
