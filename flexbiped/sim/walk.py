"""Walking the flexible-ankle robot along the LIPM pattern (Figs. 13 and 14).

The robot starts at rest in the nominal double stance; it stands still for ``settle`` seconds
(the laser zero reference is taken then), then tracks the pattern of Fig. 8. A fall (pelvis
below ``walk.fall_height``, or any contact with the floor other than the bushes, or a blown-up
state) stops the run and is reported. An optional push acts on the pelvis during the walk
(``walk.push_at``, ``walk_push_force``, ``walk_push_duration``, ``walk_push_direction`` x|y).

The robot walks with the :class:`~flexbiped.control.walker.Walker` (the object a robot driver
builds). With ``balance.dcm_feedback`` false it is the paper-only path, bit for bit:
the ``Controller`` tracking the fixed pattern; with it true (the default since issue 15: early
in single support it catches 10.5 N s forward where the paper's path falls beyond 6), the
DCM stabilizer acts around it (and, with ``balance.step_adaptation``, the pattern is
re-planned from adapted steps). The walker adds the columns
``xi_x, xi_y`` (measured DCM of the load, lasers where the set reads them), ``xi_ref_x,
xi_ref_y`` (the plan's), ``zmp_cmd_x, zmp_cmd_y`` (the plan's ZMP plus the stabilizer's
offset) and ``offset_x, offset_y`` (its COG reference offset), world frame [m], and the
summary the planned and adapted landings and the adaptations.

Double support (the closed chain through the floor): the kinematic root stays the rear foot
until it lifts off (DESIGN.md); the front foot — the one that just landed — is held by the
swing-foot law (23) at its landing position in the rear foot's frame, so both soles stay where
they are while the COG law moves the COG across; the joint DOBs absorb the internal forces of
the closed chain, and the load moves from foot to foot with the COG. At lift-off the root
switches to the front foot, at its measured position (``Controller.origin``), so that the COG
error stays continuous. ``tests/test_scenarios.py`` checks that both feet keep contact and do
not slip during double support.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from flexbiped.analysis.plan_metrics import plan_metrics
from flexbiped.analysis.terrain_metrics import estimate_error
from flexbiped.analysis.walk_metrics import walk_metrics
from flexbiped.control.reference import GridReference
from flexbiped.control.walker import Walker
from flexbiped.params import Config
from flexbiped.pattern.footsteps import FootstepPlan
from flexbiped.pattern.plan_pattern import PlanPattern
from flexbiped.pattern.walking_pattern import WalkingPattern
from flexbiped.sim.recorder import Recorder
from flexbiped.sim.setup import build_rig, controller_report

SETTLE = 1.0  # standing still before the pattern starts [s]
#: Columns the walker adds to the walk log (world frame, m).
WALKER_COLUMNS = ("xi_x", "xi_y", "xi_ref_x", "xi_ref_y", "zmp_cmd_x", "zmp_cmd_y",
                  "offset_x", "offset_y")


def walk_reference(pattern: WalkingPattern, dt: float, n: int) -> GridReference:
    """The controller's reference for a walk of ``n`` periods: the pattern started ``SETTLE``
    seconds late (the robot stands still until then), tabulated on the control grid."""
    return pattern.grid_reference(dt, n, SETTLE)


def run_walk(cfg: Config, controller: str, progress: Callable[[float], None] | None = None,
             observer: Callable[[object, int], None] | None = None,
             plan: FootstepPlan | None = None) -> tuple[dict, dict, WalkingPattern]:
    """Run the walk; returns (columns, summary, pattern). See ``sim.recorder`` for columns;
    the walk adds ``x_zmp_est``, ``y_zmp_est`` (Sec. V-B estimate) and ``beam_hit_other``.
    ``observer(rig, k)`` is called after every period (e.g. to render frames). ``plan``: a
    footstep plan (issue 16; default the straight gait of ``cfg.gait``); the summary adds
    the plan's name and how well it was followed (``analysis.plan_metrics``)."""
    pattern = (WalkingPattern(cfg.gait, cfg.belief.gravity) if plan is None
               else PlanPattern(plan, cfg.gait, cfg.belief.gravity))
    dt = cfg.sim.control_period
    n = int(round((SETTLE + pattern.duration + 1.0) / dt))
    walker: Walker | None = None

    def make(cfg_, gains, model):
        nonlocal walker
        walker = Walker(cfg_, gains, cfg_.gait if plan is None else plan, start=SETTLE,
                        model=model)
        return walker
    rig = build_rig(cfg, controller, None, None, walker=make)
    rec = Recorder(n, rig)
    extra = np.full((n, 8), np.nan)
    w = cfg.walk
    axis = 0 if w.walk_push_direction == "x" else 1
    fell, fall_time, reason = False, None, None
    for k in range(n):
        t = k * dt
        push = w.walk_push_force if w.push_at >= 0 and w.push_at <= t < w.push_at + \
            w.walk_push_duration else 0.0
        rig.loop.set_push(push, axis)
        rig.loop.step()
        if walker is not None:
            st = walker.stabilizer
            extra[k] = (*walker.dcm, *walker.dcm_ref, *walker.zmp_cmd, *st.offset.tolist())
        if rig.loop.blown_up():
            fell, fall_time, reason = True, t, "the physics blew up (MuJoCo reset the state)"
            break
        rec.record(rig, push)
        if observer is not None:  # every recorded period, a fall's last one too
            observer(rig, k)
        if rig.truth.pelvis_height(rig.data) < w.fall_height:
            fell, fall_time, reason = True, t, "pelvis below fall height"
            break
        if rig.truth.other_contact:
            fell, fall_time, reason = True, t, "a body other than the feet touched the floor"
            break
        if progress is not None and k % 200 == 0:
            progress(k / n)
    cols = rec.columns()
    if walker is not None:
        for i, name in enumerate(WALKER_COLUMNS):
            cols[name] = extra[: len(cols["t"]), i]
        pattern = walker.pattern
    t_end = SETTLE + pattern.duration
    g = cfg.gait if plan is None else walker.gait
    x = cols["x_com_true"]  # empty if the physics blew up in the first period
    summary = {
        "controller": controller,
        "fell": fell,
        "fall_time": fall_time,
        "fall_reason": reason,
        "settle_time": SETTLE,
        "pattern_duration": pattern.duration,
        "planned_distance": pattern.planned_distance,
        "travelled_distance": float(x[-1] - x[0]) if len(x) else 0.0,
        "steps": g.steps,
        "steps_completed": _steps_completed(
            pattern, (t_end if fall_time is None else fall_time) - SETTLE),
        "pattern_feedforward": rig.controller.feedforward,
        "saturated_periods": rig.controller.saturated,
        "joint_limit_periods": rec.joint_limit_periods(),
        "gains": {"K_gp": rig.controller.gains.K_gp, "K_gv": rig.controller.gains.K_gv,
                  "K_r": rig.controller.gains.K_r},
        **controller_report(rig),
        "push": {"at": w.push_at, "force": w.walk_push_force,
                 "duration": w.walk_push_duration, "direction": w.walk_push_direction,
                 "impulse": abs(w.walk_push_force) * w.walk_push_duration
                 if w.push_at >= 0 else 0.0},
        "lateral_amplitude": pattern.lateral_amplitude,
    }
    if walker is not None:
        summary["options"] = walker.options()
        summary["landings_planned"] = walker.original_landings
        summary["landings"] = walker.landings
        summary["adaptations"] = [{"t": a, "step": j, "landing": list(p)}
                                  for a, j, p in walker.adaptations]
        summary["replan_time_max_s"] = walker.replan_time_max
        summary["lift_off_holds"] = [{"t": a, "step": j, "extension_s": e}
                                     for a, j, e in walker.holds]
        summary["safe_stop_time"] = walker.stopped_at
        if walker.terrain is not None:  # control.swing: the walker's DOB touchdowns
            summary["touchdowns"] = {**walker.terrain.counts(), "source": "walker (in the loop)"}
    lad = rig.controller.ladder  # control.modes
    summary["mode_timeline"] = [[t, mode] for t, mode in lad.timeline]
    summary["final_mode"] = lad.mode
    summary["plan"] = plan.name if plan is not None else f"straight(steps={g.steps})"
    summary.update(plan_metrics(cols, pattern, SETTLE))
    odo = rig.controller.heading.odometry
    summary["odometry"] = {"mode": odo.mode, "gyro_bias": odo.gyro_bias,
                           "bias_samples": odo.bias_samples, "gyro_periods": odo.gyro_periods,
                           "root": [odo.x, odo.y, odo.yaw],
                           "pelvis_yaw_deg": float(np.degrees(odo.pelvis_yaw))}
    summary["metrics"] = walk_metrics(cols, SETTLE, min(t_end, cols["t"][-1]), g.z_g,
                                      cfg.belief.gravity) if len(x) else {}
    if len(x):  # the controller's Δx_g against the truth while walking (issue 14; metric only)
        summary["metrics"].update(estimate_error(cols, SETTLE, min(t_end, cols["t"][-1])))
    return cols, summary, pattern


def _steps_completed(pattern: WalkingPattern, t: float) -> int:
    """Single-support phases that ended (touchdown) before pattern time t."""
    return sum(1 for ph in pattern.phases if ph.kind == "single" and ph.t1 <= t)
