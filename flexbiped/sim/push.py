"""The push experiment of Fig. 12 (and the free response of Fig. 3).

Single-leg stance on the right foot; after ``settle_time`` a horizontal force ``push_force``
(world x, negative = backward as in the paper) acts on the pelvis for ``push_duration``, then
is released; ``duration`` seconds are logged after the release. The laser zero reference is
taken while standing still before the push.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from flexbiped.analysis.oscillation import push_metrics
from flexbiped.params import Config
from flexbiped.sim.recorder import Recorder
from flexbiped.sim.setup import build_rig, controller_report
from flexbiped.sim.stance import single_stance


def run_push(cfg: Config, controller: str,
             progress: Callable[[float], None] | None = None,
             observer: Callable[[object, int], None] | None = None) -> tuple[dict, dict]:
    """Run the push experiment; ``observer(rig, k)`` is called after every period (e.g. to
    render frames).

    Returns:
        (columns, summary): the per-period log (see ``sim.recorder``) and a JSON-ready
        summary with ``fell``, ``fall_time``, ``release_time``, the push and the oscillation
        metrics of the true COG (``analysis.oscillation.push_metrics``).
    """
    p = cfg.push
    q0, ref = single_stance(cfg)
    settle = p.settle_time
    rig = build_rig(cfg, controller, ref, q0, calibrate=(0.3, max(0.4, settle - 0.3)))
    dt = cfg.sim.control_period
    t_on, t_off = settle, settle + p.push_duration
    n = int(round((t_off + p.duration) / dt))
    rec = Recorder(n, rig)
    fell, fall_time = False, None
    for k in range(n):
        t = k * dt
        force = p.push_force if t_on <= t < t_off else 0.0
        rig.loop.set_push(force)
        rig.loop.step()
        if rig.loop.blown_up():
            fell, fall_time = True, t
            break
        rec.record(rig, force)
        if observer is not None:  # every recorded period, a fall's last one too
            observer(rig, k)
        if rig.truth.pelvis_height(rig.data) < cfg.walk.fall_height or \
                rig.truth.other_contact:
            fell, fall_time = True, t
            break
        if progress is not None and k % 200 == 0:
            progress(k / n)
    cols = rec.columns()
    summary = {
        "controller": controller,
        "fell": fell,
        "fall_time": fall_time,
        "release_time": t_off,
        "push_force": p.push_force,
        "push_duration": p.push_duration,
        "push_start": t_on,
        "gains": {"K_gp": rig.controller.gains.K_gp, "K_gv": rig.controller.gains.K_gv,
                  "K_r": rig.controller.gains.K_r},
        **controller_report(rig),
        "saturated_periods": rig.controller.saturated,
        "joint_limit_periods": rec.joint_limit_periods(),
        "laser_valid_fraction": float(np.mean(cols["laser_valid"])) if len(cols["t"]) else None,
    }
    t = cols["t"]
    if not fell:
        summary["metrics_x_com_true"] = push_metrics(t, cols["x_com_true"], t_off)
        summary["metrics_dx_g_true"] = push_metrics(t, cols["dx_g_true"], t_off)
        after = t >= t_off
        summary["peak_x_com_true_m"] = float(np.max(np.abs(cols["x_com_true"])))
        summary["estimator_error_rms_m"] = float(
            np.sqrt(np.mean((cols["dx_g_est"][after] - cols["dx_g_true"][after]) ** 2)))
    cop = cols["x_cop_true"]
    summary["cop_range_m"] = ([float(np.nanmin(cop)), float(np.nanmax(cop))]
                              if np.any(np.isfinite(cop)) else None)
    return cols, summary
