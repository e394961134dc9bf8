"""Issue 15's push table: the largest 0.2 s push impulse a 4-step walk survives, per gait
phase (early/late single support, early/late double support) and direction (forward,
backward, sideways to the left), by doubling from 2 N s to the first fall and bisecting to
0.5 N s (it assumes survival is monotonic in the impulse). Two processes at most.

    PYTHONPATH=. python examples/push_table.py gravity-aware '{"dcm_feedback": true}' out.json

Push times on the walk's clock (1 s standing first): early single support 3.5 s, late 3.95 s,
early double support 4.25 s, late 4.45 s (the first step's single support is 3.4–4.2 s).
"""

import json
import sys
from concurrent.futures import ProcessPoolExecutor

from flexbiped.params import Config, with_overrides
from flexbiped.sim.walk import run_walk

PHASES = {"early_ss": 3.5, "late_ss": 3.95, "early_ds": 4.25, "late_ds": 4.45}
DIRECTIONS = {"fwd": ("x", 1.0), "back": ("x", -1.0), "side": ("y", 1.0)}


def survives(ctrl: str, phase: str, direction: str, impulse: float, over: dict) -> bool:
    axis, sign = DIRECTIONS[direction]
    o = {"gait.steps": 4, "push_at": PHASES[phase], "walk_push_duration": 0.2,
         "walk_push_force": sign * impulse / 0.2, "walk_push_direction": axis, **over}
    return not run_walk(with_overrides(Config(), o), ctrl)[1]["fell"]


def largest(args: tuple) -> tuple:
    ctrl, phase, direction, over = args
    lo, hi, imp = 0.0, None, 2.0
    while hi is None and imp <= 32.0:
        if survives(ctrl, phase, direction, imp, over):
            lo, imp = imp, 2.0 * imp
        else:
            hi = imp
    while hi is not None and lo > 0 and hi - lo > 0.5:
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if survives(ctrl, phase, direction, mid, over) else (lo, mid)
    return args, lo


if __name__ == "__main__":
    ctrl, over, out = sys.argv[1], json.loads(sys.argv[2]), sys.argv[3]
    tasks = [(ctrl, p, d, over) for p in PHASES for d in DIRECTIONS]
    table = {}
    with ProcessPoolExecutor(2) as ex:
        for (_, p, d, _), lo in ex.map(largest, tasks):
            table[f"{p}/{d}"] = lo
            print(ctrl, p, d, lo, flush=True)
    with open(out, "w") as f:
        json.dump({"controller": ctrl, "overrides": over, "largest_survived_Ns": table}, f,
                  indent=1)
