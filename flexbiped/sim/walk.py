"""Walking the flexible-ankle robot along the LIPM pattern (Figs. 13 and 14).

The robot starts at rest in the nominal double stance; it stands still for ``settle`` seconds
(the laser zero reference is taken then), then tracks the pattern of Fig. 8. A fall (pelvis
below ``walk.fall_height``, or any contact with the floor other than the bushes, or a blown-up
state) stops the run and is reported. An optional push acts during the walk
(``walk.push_at``, ``walk_push_force``, ``walk_push_duration``).
"""

from __future__ import annotations

from collections.abc import Callable

from flexbiped.params import Config
from flexbiped.pattern.walking_pattern import WalkingPattern
from flexbiped.sim.loop import finite_state
from flexbiped.sim.recorder import Recorder
from flexbiped.sim.sensors import beam_hits
from flexbiped.sim.setup import build_rig

SETTLE = 1.0  # standing still before the pattern starts [s]


class DelayedReference:
    """The pattern started ``delay`` seconds late (the robot stands still until then)."""

    def __init__(self, pattern, delay: float):
        self.pattern = pattern
        self.delay = delay

    def sample(self, t: float):
        return self.pattern.sample(t - self.delay)


def run_walk(cfg: Config, controller: str,
             progress: Callable[[float], None] | None = None) -> tuple[dict, dict, WalkingPattern]:
    """Run the walk; returns (columns, summary, pattern). See ``sim.recorder`` for columns."""
    pattern = WalkingPattern(cfg.gait, cfg.cog_model.gravity)
    ref = DelayedReference(pattern, SETTLE)
    rig = build_rig(cfg, controller, ref, None, calibrate=(0.3, SETTLE - 0.1))
    dt = cfg.sim.control_period
    n = int(round((SETTLE + pattern.duration + 1.0) / dt))
    rec = Recorder(n)
    w = cfg.walk
    floor_id = 0
    fell, fall_time, reason = False, None, None
    for k in range(n):
        t = k * dt
        push = w.walk_push_force if w.push_at >= 0 and w.push_at <= t < w.push_at + \
            w.walk_push_duration else 0.0
        rig.loop.set_push(push)
        rig.loop.step()
        if not finite_state(rig.data):
            fell, fall_time, reason = True, t, "simulation state not finite"
            break
        hits = beam_hits(rig.model, rig.data)
        rec.record(rig, ref.sample(t), push, beam_ok=all(h == floor_id for h in hits))
        if rec.cols["pelvis_z"][k] < w.fall_height:
            fell, fall_time, reason = True, t, "pelvis below fall height"
            break
        if rig.truth.contacts(rig.data)[2]:
            fell, fall_time, reason = True, t, "a body other than the feet touched the floor"
            break
        if progress is not None and k % 200 == 0:
            progress(k / n)
    cols = rec.columns()
    cols["beam_hit_other"] = rec.beam_hit_other[: rec.k]
    summary = {
        "controller": controller,
        "fell": fell,
        "fall_time": fall_time,
        "fall_reason": reason,
        "settle_time": SETTLE,
        "planned_distance": pattern.planned_distance,
        "steps": cfg.gait.steps,
        "saturated_periods": rig.controller.saturated,
    }
    return cols, summary, pattern
