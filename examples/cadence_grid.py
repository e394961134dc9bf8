"""Issue 15's cadence × step-length grid: 10-step walks at step periods 0.6–1.2 s (single
support 2/3, double support 1/3 of it) and the 0.6 s + 0.2 s gait, step lengths 0.10–0.35 m;
per cell: fell, steps completed, travel / plan, Δx_g band RMS. Two processes at most.

    PYTHONPATH=. python examples/cadence_grid.py gravity-aware '{"balance.dcm_feedback": true}' \
        out.json [PERIODS]

The overrides are dotted ``Config`` keys (``params.with_overrides``); PERIODS (optional, e.g.
``1.2,0.8``) keeps only those step periods (0.8 is the 0.6 s + 0.2 s gait).

Measured on branch cadence (main 7745899 merged; the defaults there are main's behaviour),
gravity-aware, 10 steps. Per cell: ``ok`` (no fall) or ``F<n>`` (fell, n steps completed),
travel / plan, Δx_g band RMS [mm]. Columns: stabilizer off (the default) and on
(``balance.dcm_feedback``), each at sensor delay 0 and 0.001 s; ``closing``:
``gait.closing_step``; ``stiff DS*``: the non-root foot's stiff gains (K_fp) in the walking
double supports, compliant only in the final one — a controller change tested by patching
``Controller._foot_gains`` (not in the code), with the closing step. The must-show (every cell
no fall, travel ≥ 0.9) is **not met**: the causes are in ``pattern.lateral``.

    Ts + Td      L     off         on          off 1 ms    on 1 ms     closing     stiff DS*+close
    0.4+0.2    0.10  F10 .95 5.5  F8 .50 3.0   F4 -.16 4.3 F6 .45 3.3  ok .89 3.1  F5 -.05 6.3
    0.4+0.2    0.20  F4 .43 4.7   F5 .14 7.8   F4 .44 4.0  F6 .06 5.5  F4 .45 4.7  F6 .67 4.4
    0.4+0.2    0.25  F4 .36 4.8   F5 .11 8.2   F3 .38 4.0  F4 .21 6.4  F4 .38 4.8  F4 .36 4.6
    0.4+0.2    0.30  F3 .29 4.4   F4 .24 5.0   F3 .28 3.2  F4 .18 6.3  F3 .30 4.4  F4 .41 4.3
    0.4+0.2    0.35  F3 .62 4.4   F4 .24 5.4   F3 .59 4.2  F4 .17 6.9  F3 .21 4.5  F3 .17 10.7
    0.533+0.267 0.10 F4 .66 5.4   F3 .35 5.8   F5 -.09 8.7 F3 .39 5.9  F4 .69 5.4  F4 .53 3.1
    0.533+0.267 0.20 F3 .40 5.6   F4 .44 7.8   F3 .49 5.7  F4 .38 6.7  F3 .43 5.6  F4 .57 5.0
    0.533+0.267 0.25 F3 .33 6.8   F4 .33 6.4   F3 .41 6.8  F3 .28 6.7  F3 .35 6.8  F4 .62 6.8
    0.533+0.267 0.30 F3 .40 7.7   F3 .29 7.2   F3 .40 6.9  F3 .29 6.8  F3 .42 7.7  F5 .56 9.4
    0.533+0.267 0.35 F3 .40 10.3  F3 .30 7.5   F3 .30 15.3 F3 .30 7.1  F3 .43 10.0 F4 .45 9.6
    0.6+0.2    0.10  F8 -.19 5.8  F3 .35 4.3   F8 .74 6.8  F3 .35 4.2  F7 1.13 7.7 F3 .37 3.9
    0.6+0.2    0.20  F3 .40 5.5   F5 .33 9.0   F3 .39 5.3  F4 .36 8.2  F3 .42 5.5  F4 .68 7.1
    0.6+0.2    0.25  F3 .37 6.4   F8 .49 11.7  F3 .32 6.4  F10 1.07 12.5 F3 .39 6.4 F5 .63 9.2
    0.6+0.2    0.30  F3 .36 7.7   F6 .58 9.8   F3 .32 7.5  F10 .58 12.5 F3 .39 7.8 F4 .48 8.3
    0.6+0.2    0.35  F3 .29 8.4   F4 .23 6.9   F3 .26 7.9  F4 .16 7.4  F3 .31 8.2  F4 .36 7.7
    0.667+0.333 0.10 ok .96 3.3   ok .97 4.0   F4 .97 3.6  F4 .45 7.1  ok .96 3.3  ok .95 2.5
    0.667+0.333 0.20 F3 .33 3.4   F5 .76 8.7   F3 .38 3.2  F3 .35 4.6  F3 .35 3.4  ok .97 3.8
    0.667+0.333 0.25 F3 .29 4.0   F5 .58 8.7   F3 .35 3.8  F3 .27 5.0  F3 .31 4.0  ok .97 5.2
    0.667+0.333 0.30 F3 .28 4.7   F5 .47 11.2  F4 .52 6.8  F3 .25 5.4  F3 .30 4.7  ok .98 6.3
    0.667+0.333 0.35 F3 .29 5.4   F4 .46 9.2   F10 .88 7.6 F3 .25 6.1  F3 .30 5.4  F8 .93 10.0
    0.8+0.4    0.10  ok .97 3.5   ok .98 3.5   ok .97 3.2  ok .98 3.2  ok .97 3.4  ok .98 3.2
    0.8+0.4    0.20  ok .98 4.1   ok .98 4.2   ok .97 3.6  ok .98 4.0  ok .98 3.9  ok .99 3.3
    0.8+0.4    0.25  ok .98 5.6   ok .98 5.9   ok .98 4.9  ok .98 5.4  ok .98 5.3  ok .99 4.6
    0.8+0.4    0.30  F10 .87 6.6  F10 .86 7.6  F10 .87 6.2 F10 .87 7.2 ok .98 6.4  ok .99 5.5
    0.8+0.4    0.35  F6 .51 6.8   F10 .89 8.5  F4 .31 5.7  F10 .89 8.1 F6 .53 6.0  F4 .33 4.7
    cells that walk  4            4            3           3           5           8

Robust and paper gains (stabilizer off): robust walks only 0.8+0.4 × 0.10 m (band 7.8 mm),
falls at step 3–4 everywhere else at 1.2, 0.8 (0.533+0.267) and 0.6+0.2; paper falls at step
3–5 in every one of those cells (at 0.8+0.4 × 0.10 m after 8 steps).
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
