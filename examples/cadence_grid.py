"""Issue 15's cadence × step-length grid: 10-step walks at step periods 0.6–1.2 s (single
support 2/3, double support 1/3 of it) and the 0.6 s + 0.2 s gait, step lengths 0.10–0.35 m;
per cell: fell, steps completed, travel / plan, Δx_g band RMS. Two processes at most.

    PYTHONPATH=. python examples/cadence_grid.py gravity-aware '{"balance.dcm_feedback": true}' \
        out.json [PERIODS]

The overrides are dotted ``Config`` keys (``params.with_overrides``); PERIODS (optional, e.g.
``1.2,0.8``) keeps only those step periods (0.8 is the 0.6 s + 0.2 s gait).
"""

import json
import sys
from concurrent.futures import ProcessPoolExecutor

from flexbiped.params import Config, with_overrides
from flexbiped.sim.walk import run_walk

CELLS = [(2 * T / 3, T / 3) for T in (0.6, 0.8, 1.0, 1.2)] + [(0.6, 0.2)]
LENGTHS = (0.10, 0.20, 0.25, 0.30, 0.35)


def cell(args: tuple) -> tuple:
    ctrl, ss, ds, length, over = args
    o = {"gait.steps": 10, "gait.single_support": ss, "gait.double_support": ds,
         "gait.step_length": length, **over}
    _, s, _ = run_walk(with_overrides(Config(), o), ctrl)
    return args, {"fell": s["fell"], "steps": s["steps_completed"],
                  "travel": s["travelled_distance"] / s["planned_distance"],
                  "band_rms_m": s["metrics"].get("dx_g_true_band_rms_m")}


if __name__ == "__main__":
    ctrl, over, out = sys.argv[1], json.loads(sys.argv[2]), sys.argv[3]
    keep = ({round(float(p), 4) for p in sys.argv[4].split(",")} if len(sys.argv) > 4
            else None)
    tasks = [(ctrl, round(ss, 4), round(ds, 4), L, over) for ss, ds in CELLS for L in LENGTHS
             if keep is None or round(ss + ds, 4) in keep]
    rows = []
    with ProcessPoolExecutor(2) as ex:
        for (_, ss, ds, L, _), r in ex.map(cell, tasks):
            print(ss, ds, L, r, flush=True)
            rows.append({"single_support": ss, "double_support": ds, "step_length": L, **r})
    with open(out, "w") as f:
        json.dump({"controller": ctrl, "overrides": over, "cells": rows}, f, indent=1)
