"""The Δx_g estimate across a step edge the controller is not told (issue 16's step-up figure).

Walks the paper's gait (gravity-aware gains, 8 steps) onto a 2 cm step whose edge lies in the
gap between two footprints (x = 0.77 m: the third landing's toe reaches 0.755 m, the fourth's
heel 0.785 m), once per ground-estimator mode (``controller.ground_estimator``: off = eqs. 1–4
as the paper, edges, torque), and draws the estimate against the truth with the moment the
beams reach the edge and the moment the first ankle passes it (the foot then lands on the
step; with ``--terrain-swing`` the swing rises first onto it, ``control.swing``). Usage::

    python examples/terrain_step_up.py [--terrain step:0.02@0.77] [--out DIR]
        [--stabilizer] [--terrain-swing] [--modes off,edges,torque]

``docs/terrain_step_up.png``: ``--stabilizer --terrain-swing`` (touchdown-ended swings), the
three modes. Measured (commit of the figure): off falls at 7.43 s (the estimate 21 mm off from
the moment the beams cross the edge); edges 8/8, 98.3 %, error RMS 2.9 mm; torque 8/8,
98.9 %, 2.8 mm.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from flexbiped.analysis.plot_terrain import beam_edge_time, plot_step_estimate
from flexbiped.analysis.terrain_metrics import estimate_error
from flexbiped.params import Config, with_overrides
from flexbiped.params.terrain import parse_terrain
from flexbiped.sim.estimation_log import run_walk_logged


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--terrain", default="step:0.02@0.77")
    ap.add_argument("--modes", default="off,edges,torque")
    ap.add_argument("--out", type=Path, default=Path("."))
    ap.add_argument("--stabilizer", action=argparse.BooleanOptionalAction, default=None,
                    help="balance.dcm_feedback (default: the config's)")
    ap.add_argument("--terrain-swing", action=argparse.BooleanOptionalAction, default=None,
                    help="balance.terrain_swing: touchdown-ended swings (control.swing)")
    a = ap.parse_args()
    edge = parse_terrain(a.terrain).start
    a.out.mkdir(parents=True, exist_ok=True)
    runs, rows, events = {}, [], {}
    for mode in a.modes.split(","):
        cfg = with_overrides(Config(), {"terrain": a.terrain,
                                        "controller.ground_estimator": mode,
                                        "dcm_feedback": a.stabilizer,
                                        "balance.terrain_swing": a.terrain_swing})
        cols, summary, internals = run_walk_logged(cfg, "gravity-aware")
        runs[mode] = (cols, summary)
        t = np.asarray(cols["t"])
        te = beam_edge_time(t, internals["laser"])
        if te is not None:
            events["beams reach the edge"] = min(te, events.get("beams reach the edge", te))
        on = np.flatnonzero((np.asarray(cols["right_x"]) > edge)
                            | (np.asarray(cols["left_x"]) > edge))
        if len(on):
            ta = float(t[on[0]])
            events["an ankle past the edge"] = min(ta, events.get("an ankle past the edge", ta))
        t_end = (summary["fall_time"] or summary["settle_time"] + summary["pattern_duration"])
        rows.append({"mode": mode, "terrain_swing": cfg.balance.terrain_swing,
                     "stabilizer": cfg.balance.dcm_feedback,
                     "fell": summary["fell"], "fall_time": summary["fall_time"],
                     "steps": summary["steps_completed"],
                     "travel": summary["travelled_distance"] / summary["planned_distance"],
                     **estimate_error(cols, summary["settle_time"], t_end - 0.5)})
    name = a.terrain.replace(":", "_").replace("@", "_at_")
    path = plot_step_estimate(runs, a.out / f"terrain_{name}.png",
                              [(te, label) for label, te in events.items()],
                              title=f"Δx_g across a step the controller is not told "
                                    f"({a.terrain}, gravity-aware)",
                              scale_until=events.get("an ankle past the edge"))
    print(json.dumps({"figure": str(path), "runs": rows}, indent=2))


if __name__ == "__main__":
    main()
