"""Issue 16's terrain must-show, the full set: each terrain the controller is not told, 8 steps.

For each case (±5° ramps, a 2 cm step up and down, rough ±1 cm, each from x = 0.4 m; the
steps also from x = 0.77 m, mid-way between the third landing's toe (0.755 m) and the fourth's
heel (0.785 m), where no landing straddles the edge and the beams meet it after the zero
reference; and the level floor as the reference) one walk of the paper's gait with the
gravity-aware set, and a table: fell (and when), steps completed, travel / plan, the Δx_g
estimate's error against the truth (RMS and max over the walk), the touchdowns the walker's
DOB detector counted (early / late / on time). ``tests/test_terrain.py`` runs the must-show
cases (those that walk as tests, the others strict xfail). The Δx_g error is over the whole
walk, or until 0.5 s before a fall (``analysis.terrain_metrics.walk_case``). Usage::

    python examples/terrain_cases.py [--cases slope:5@0.4,step:0.02@0.4] [--sensor-delay 0.001]
        [--stabilizer] [--ground-estimator torque] [--set balance.terrain_swing=true] [--json]

The must-show configuration is ``--stabilizer --ground-estimator torque --set
balance.terrain_swing=true`` (``tests/test_terrain.py``); a case that needs more names it in
:data:`CASE_OPTIONS`.
"""

from __future__ import annotations

import argparse
import json
import sys
import time

from flexbiped.analysis.terrain_metrics import walk_case
from flexbiped.params import Config, with_overrides

#: The must-show cases (issue 16) and the level floor.
CASES = ("flat", "slope:5@0.4", "slope:-5@0.4", "step:0.02@0.4", "step:-0.02@0.4",
         "rough:0.01@0.4", "step:0.02@0.77", "step:-0.02@0.77", "slope:-5@1.0")
#: The options a case needs beyond the command line's (a ``--set`` of the same key wins):
#: the −5° ramp from 1.0 m walks with the landing pitch (``balance.terrain_landing_pitch``;
#: ``terrain_pitch_feedforward`` is on by default), on IMU seeds 0–3 at 0 and 1 ms, here and in
#: ``examples/run_controller_loop.py`` (98.5–99.3 %; measured 2026-12-15).
CASE_OPTIONS: dict[str, dict[str, object]] = {
    "slope:-5@1.0": {"balance.terrain_landing_pitch": True}}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cases", default=",".join(CASES))
    ap.add_argument("--controller", default="gravity-aware")
    ap.add_argument("--sensor-delay", type=float, default=None)
    ap.add_argument("--ground-estimator", default=None)
    ap.add_argument("--stabilizer", action=argparse.BooleanOptionalAction, default=None)
    ap.add_argument("--steps", type=int, default=8)
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                    help="any other parameter override (value parsed as JSON, else text)")
    ap.add_argument("--json", action="store_true")
    a = ap.parse_args()
    extra = {}
    for item in a.set:
        key, _, text = item.partition("=")
        try:
            extra[key] = json.loads(text)
        except json.JSONDecodeError:
            extra[key] = text
    rows = []
    for spec in a.cases.split(","):
        cfg = with_overrides(Config(), {
            "terrain": spec, "gait.steps": a.steps, "sim.sensor_delay": a.sensor_delay,
            "controller.ground_estimator": a.ground_estimator, "dcm_feedback": a.stabilizer,
            **CASE_OPTIONS.get(spec, {}), **extra})
        t0 = time.perf_counter()
        row = walk_case(cfg, a.controller)
        row["wall_s"] = round(time.perf_counter() - t0, 1)
        rows.append(row)
        if not a.json:
            print(_line(row), file=sys.stderr, flush=True)
    if a.json:
        print(json.dumps({"cases": rows}, indent=2))


def _line(r: dict) -> str:
    td = r["touchdowns"]
    fell = f"fell@{r['fall_time']:.2f}s" if r["fell"] else "walks"
    return (f"{r['terrain']:>16}  {fell:>12}  steps {r['steps']}/{r['steps_planned']}  "
            f"travel {100 * r['travel_fraction']:5.1f} %  Δx_g err rms "
            f"{1e3 * r['dx_g_error_rms_m']:5.2f} mm max {1e3 * r['dx_g_error_max_m']:5.1f} mm  "
            f"touchdowns e/l/o {td.get('early')}/{td.get('late')}/{td.get('on_time')}  "
            f"[{r['wall_s']} s]")


if __name__ == "__main__":
    main()
