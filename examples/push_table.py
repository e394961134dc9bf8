"""Issue 15's push table: the largest 0.2 s push impulse a 4-step walk survives, per gait
phase (early/late single support, early/late double support) and direction (forward,
backward, sideways to the left), by doubling from 2 N s to the first fall and bisecting to
0.5 N s (it assumes survival is monotonic in the impulse: check it with ``grid``). Two
processes at most.

    PYTHONPATH=. python examples/push_table.py gravity-aware '{"dcm_feedback": true}' out.json
    PYTHONPATH=. python examples/push_table.py grid gravity-aware '{"dcm_feedback": true}'
    PYTHONPATH=. python examples/push_table.py figure gravity-aware '{"dcm_feedback": true}' \\
        early_ss back 10 docs/fig_push_walk.png

The overrides may name a preset as ``"config": FILE`` (e.g. ``'{"config":
"examples/configs/agile_walking.toml"}'``), the defaults otherwise.

``grid``: survival of every cell on 2, 4, …, 10 N s (fore/aft) and 2, 4, 6 N s (sideways),
issue 15's targets and the impulses below them: a fall below a table entry shows a
non-monotonic cell. ``figure``: one pushed walk drawn from above
(``analysis.plot_push_walk``).

Push times on the walk's clock (1 s standing first): early single support 3.5 s, late 3.95 s,
early double support 4.25 s, late 4.45 s (the first step's single support is 3.4–4.2 s).
"""

import json
import sys
from concurrent.futures import ProcessPoolExecutor

from flexbiped.params import Config, with_overrides
from flexbiped.params.config import load_config
from flexbiped.sim.walk import run_walk

PHASES = {"early_ss": 3.5, "late_ss": 3.95, "early_ds": 4.25, "late_ds": 4.45}
DIRECTIONS = {"fwd": ("x", 1.0), "back": ("x", -1.0), "side": ("y", 1.0)}
#: issue 15's targets [N s]
TARGET = {"fwd": 10.0, "back": 10.0, "side": 6.0}


def pushed_walk(ctrl: str, phase: str, direction: str, impulse: float, over: dict):
    """(columns, summary) of a 4-step walk pushed for 0.2 s with ``impulse`` [N s]."""
    axis, sign = DIRECTIONS[direction]
    over = dict(over)
    base = load_config(over.pop("config")) if "config" in over else Config()
    o = {"gait.steps": 4, "push_at": PHASES[phase], "walk_push_duration": 0.2,
         "walk_push_force": sign * impulse / 0.2, "walk_push_direction": axis, **over}
    cols, summary, _ = run_walk(with_overrides(base, o), ctrl)
    return cols, summary


def survives(ctrl: str, phase: str, direction: str, impulse: float, over: dict) -> bool:
    return not pushed_walk(ctrl, phase, direction, impulse, over)[1]["fell"]


def largest(args: tuple) -> tuple:
    ctrl, phase, direction, over = args
    lo, hi, imp = 0.0, None, 2.0
    while hi is None and imp <= 32.0:
        if survives(ctrl, phase, direction, imp, over):
            lo, imp = imp, 2.0 * imp
        else:
            hi = imp
    while hi is not None and hi - lo > 0.5:  # from [0, 2] too when 2 N s falls
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if survives(ctrl, phase, direction, mid, over) else (lo, mid)
    return args, lo


def _grid_cell(args: tuple) -> tuple:
    ctrl, phase, direction, imp, over = args
    return args, survives(ctrl, phase, direction, imp, over)


def grid(ctrl: str, over: dict) -> dict:
    """{"phase/direction": {impulse: survived}} on the grid of the module docstring."""
    tasks = [(ctrl, p, d, float(i), over) for p in PHASES for d in DIRECTIONS
             for i in range(2, int(TARGET[d]) + 1, 2)]
    out: dict = {}
    with ProcessPoolExecutor(2) as ex:
        for (_, p, d, imp, _), ok in ex.map(_grid_cell, tasks):
            out.setdefault(f"{p}/{d}", {})[imp] = ok
            print(ctrl, p, d, imp, "survived" if ok else "fell", flush=True)
    return out


def figure(ctrl: str, over: dict, phase: str, direction: str, impulse: float, path: str):
    from flexbiped.analysis.plot_push_walk import push_walk_figure

    cols, s = pushed_walk(ctrl, phase, direction, impulse, over)
    r = Config().robot.as_designed()
    fell = f"fell at {s['fall_time']:.2f} s" if s["fell"] else "walked on"
    on = [k for k in ("front_foot_follows_lean", "double_support_reaction", "step_adaptation",
                      "lift_off_hold")
          if s["options"].get(k) or over.get(k)]
    title = (f"{ctrl}: {impulse:g} N s {direction} push, {phase.replace('_', ' ')}, {fell}\n"
             f"stabilizer on: {', '.join(on).replace('_', ' ')}")
    print(push_walk_figure(cols, s, path, r.heel_length, r.foot_length - r.heel_length,
                           0.5 * r.foot_width, title=title), s["fell"], s["adaptations"])


if __name__ == "__main__":
    if sys.argv[1] == "grid":
        ctrl, over = sys.argv[2], json.loads(sys.argv[3])
        g = grid(ctrl, over)
        print(json.dumps({"controller": ctrl, "overrides": over, "survived": g}))
    elif sys.argv[1] == "figure":
        ctrl, over, phase, direction, imp, path = sys.argv[2:8]
        figure(ctrl, json.loads(over), phase, direction, float(imp), path)
    else:
        ctrl, over, out = sys.argv[1], json.loads(sys.argv[2]), sys.argv[3]
        tasks = [(ctrl, p, d, over) for p in PHASES for d in DIRECTIONS]
        table = {}
        with ProcessPoolExecutor(2) as ex:
            for (_, p, d, _), lo in ex.map(largest, tasks):
                table[f"{p}/{d}"] = lo
                print(ctrl, p, d, lo, flush=True)
        with open(out, "w") as f:
            json.dump({"controller": ctrl, "overrides": over, "largest_survived_Ns": table},
                      f, indent=1)
