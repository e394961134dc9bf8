"""Where the controller step goes, piece by piece: ``python benchmarks/step_pieces.py
[--walker]``. Replays an 8-step walk's measurements (as ``flexbiped bench``) through a fresh
``Controller`` (or ``Walker``) whose sub-calls are wrapped with perf_counter; prints each
piece's median per call. A wrapper costs ≈ 0.1 µs, so the pieces read a little high and the
step itself (printed first) more so; the sum of the pieces is not the step (the step's own
lines are not wrapped). Use it to find the piece to work on, and ``flexbiped bench`` for the
number. Compare two trees in the same minute: the machine is shared."""

from __future__ import annotations

import sys
import time

import numpy as np

from flexbiped.bench.timing import closed_loop, measurements, timed_steps
from flexbiped.control.compiled_step import dense_step
from flexbiped.control.controller import Controller
from flexbiped.control.fast_call import single_entry_point
from flexbiped.control.gain_sets import gain_set
from flexbiped.control.walker import Walker
from flexbiped.model.biped import build_model
from flexbiped.params import Config
from flexbiped.pattern.walking_pattern import WalkingPattern
from flexbiped.sim.walk import SETTLE, walk_reference

pc = time.perf_counter


def wrap(obj, name: str, label: str, samples: dict) -> None:
    """Replace ``obj.name`` by a timed wrapper; its per-call seconds go to samples[label]."""
    f = getattr(obj, name)
    got = samples.setdefault(label, [])

    def timed(*args):
        t0 = pc()
        r = f(*args)
        got.append(pc() - t0)
        return r

    setattr(obj, name, timed)


if __name__ == "__main__":
    cfg = Config()
    meas = measurements(closed_loop(cfg)["_readings"])
    _, model = build_model(cfg.robot.as_designed(), cfg.sensors.laser, cfg.belief.z_g,
                           cfg.sim.timestep)
    gains = gain_set("gravity-aware", cfg)
    samples: dict[str, list[float]] = {}
    if "--walker" in sys.argv:
        top = Walker(cfg, gains, cfg.gait, start=SETTLE, model=model)
        c = top.controller
        for name in ("_stabilize", "_fill", "_measured"):
            wrap(top, name, f"Walker.{name}", samples)
        wrap(c, "step", "Controller.step", samples)
    else:
        ref = walk_reference(WalkingPattern(cfg.gait, cfg.belief.gravity),
                             cfg.sim.control_period, len(meas))
        top = c = Controller(cfg, gains, ref, model=model, calibrate=(0.3, SETTLE - 0.1))
        wrap(c.reference, "sample", "reference.sample", samples)
    for obj, names in ((c.kin, ("update",)),
                       (c.heading, ("update", "rotate", "posture_angles", "weights")),
                       (c.occlusion, ("update",)), (c.fusion, ("update",)),
                       (c, ("_fused", "_cog_gains", "_foot_gains", "_cog_feedforward",
                            "_ds_weight"))):
        if obj is None:
            continue
        for name in names:
            wrap(obj, name, f"{type(obj).__name__}.{name}", samples)
    # the controller takes dense_step's entry point after two periods: take it now
    c._dense, c._dense_calls = single_entry_point(dense_step), 2
    wrap(c, "_dense", "dense_step", samples)
    steps = timed_steps(top, meas)
    print(f"{type(top).__name__}.step (all wrapped): median {np.median(steps[100:]) * 1e6:.2f} us")
    for label, v in samples.items():
        print(f"  {label:32s} {np.median(v) * 1e6:6.2f} us  ({len(v) / len(meas):.2f} per step)")
