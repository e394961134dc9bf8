"""Metrics of walks on terrain (issue 16): the deflection estimate's error against the truth,
and the DOB touchdown detector replayed on a logged walk against the true contact forces."""

from __future__ import annotations

import math

import numpy as np

from flexbiped.control.estimation.touchdown import TouchdownDetector

#: The true touchdown: the swing foot's bush forces above this for ``TRUE_HOLD`` [N].
TRUE_FORCE = 20.0
TRUE_HOLD = 0.005
#: The lifted foot counts as free after this long below 1 N [s].
FREE_TIME = 0.02


def estimate_error(cols: dict, t0: float, t1: float) -> dict[str, float]:
    """``dx_g_est − dx_g_true`` over [t0, t1] [s]: RMS and max |·| [m] (laser-valid rows)."""
    t = cols["t"]
    e = np.asarray(cols["dx_g_est"]) - np.asarray(cols["dx_g_true"])
    m = (t >= t0) & (t <= t1) & np.isfinite(e)
    if not m.any():
        return {"dx_g_error_rms_m": math.nan, "dx_g_error_max_m": math.nan}
    return {"dx_g_error_rms_m": float(np.sqrt(np.mean(e[m] ** 2))),
            "dx_g_error_max_m": float(np.max(np.abs(e[m])))}


def _swing_force(cols: dict) -> np.ndarray:
    return np.where(np.asarray(cols["support"]) == "right", cols["left_fz"], cols["right_fz"])


def true_touchdowns(cols: dict, t_planned: np.ndarray, window: float = 0.3) -> list[float]:
    """Per planned touchdown T: in its single-support phase (which begins after the previous
    T; NaN if the log ended before it), once the lifted foot has been free
    (true force < 1 N) for ``FREE_TIME``, the first time up to T + ``window`` that its true
    force stays above ``TRUE_FORCE`` for ``TRUE_HOLD``; NaN if none or the log ended first."""
    t, f = np.asarray(cols["t"]), _swing_force(cols)
    single = np.asarray(cols["phase"]) == "single"
    dt = float(t[1] - t[0]) if len(t) > 1 else 1e-3
    need, free_need = max(1, int(round(TRUE_HOLD / dt))), max(1, int(round(FREE_TIME / dt)))
    out = []
    previous = -math.inf
    for T in t_planned:
        k = int(np.searchsorted(t, T - 0.5 * dt)) - 1
        if k < 0 or not single[k]:
            out.append(math.nan)
            previous = T
            continue
        while k > 0 and single[k - 1]:
            k -= 1
        if t[k] <= previous:  # the log ended before this step's swing began
            out.append(math.nan)
            previous = T
            continue
        previous = T
        hit, free, run = math.nan, 0, 0
        for j in range(k, int(np.searchsorted(t, T + window))):
            if free < free_need:
                free = free + 1 if f[j] < 1.0 else 0
                continue
            run = run + 1 if f[j] > TRUE_FORCE else 0
            if run >= need:
                hit = float(t[j - need + 1])
                break
        out.append(hit)
    return out


def replay_touchdowns(cols: dict, internals: dict, **detector) -> tuple[TouchdownDetector,
                                                                        list[float]]:
    """Run :class:`TouchdownDetector` over a logged walk (``sim.estimation_log``): from each
    lift-off (the start of single support) until the contact, into the double support if the
    foot is late, the swing leg's DOB load torques and Jacobian (columns 6–11: the non-root
    foot). Returns the detector (its counts) and, per planned touchdown, the detected time
    (NaN: none)."""
    t = np.asarray(cols["t"])
    dt = internals["dt"]
    det = TouchdownDetector(dt, **detector)
    planned = internals["t_touchdown_planned"]
    phase = np.asarray(cols["phase"])
    tau_c = np.take_along_axis(internals["tau_load"], internals["perm"], 1)
    J = internals["J_f"]
    found = {T: math.nan for T in planned}
    prev_single = False
    T = None
    for k in range(len(t)):
        single = phase[k] == "single"
        if single and not prev_single:  # lift-off: a new swing toward the next touchdown
            det.start_swing(float(t[k]))
            T = next((p for p in planned if p >= t[k] - 1e-9), None)
        prev_single = single
        # the swing lasts until contact, into the double support if the foot is late
        if T is None or det.contact:
            continue
        if det.update(float(t[k]), tau_c[k, 6:12], J[k, :, 6:12], T):
            found[T] = det.t_contact
    return det, [found[T] for T in planned]


def replay_ground(cols: dict, internals: dict, spacing: float, ell: float, k_theta: float,
                  reference: bool = True, calibrate: tuple[float, float] = (0.3, 1.0),
                  **estimator) -> np.ndarray:
    """Eqs. (1)–(4) re-run over a logged walk with the :class:`GroundEstimator` correcting the
    beams: the Δx_g estimate [m] per period (NaN where a beam is invalid). ``reference``: use
    the support ankle's DOB load torque (``k_theta``: the filter's initial stiffness), else
    edges only.
    No low-pass, no laser gate: the open-loop effect of the correction alone."""
    from flexbiped.control.deflection import DeflectionEstimator
    from flexbiped.control.estimation.ground import GroundEstimator
    from flexbiped.control.joint_order import ANKLE_PITCH

    t = np.asarray(cols["t"])
    n = len(t)
    ground = GroundEstimator(internals["dt"], k_theta=k_theta, **estimator)
    defl = DeflectionEstimator(spacing, ell)
    ank = internals["perm"][:, ANKLE_PITCH]
    tau = internals["tau_load"][np.arange(n), ank]
    laser, pred, uz = internals["laser"], internals["laser_pred"], internals["beam_uz"]
    valid = internals["laser_valid"].all(axis=1)
    support = np.asarray(cols["support"])
    z_swing = np.asarray(cols["z_swing"])
    out = np.full(n, np.nan)
    for k in range(n):
        if k > 0 and support[k] != support[k - 1]:
            ground.reroot(float(t[k]), float(z_swing[k - 1]))
        if not valid[k]:
            continue
        lever = float(internals["lever"][k])
        dl, dr = float(laser[k, 0]), float(laser[k, 1])
        if t[k] >= calibrate[1]:  # after the zero reference: the ground relative to it
            c = defl.offset
            r = (float(pred[k, 0]) - dl - c, float(pred[k, 1]) - dr - c)
            ground.update(float(t[k]), r, lever, float(tau[k]) if reference else None)
            dl, dr = ground.corrected((dl, dr), (float(uz[k, 0]), float(uz[k, 1])))
        diff = defl.difference(dl, dr, float(pred[k, 0]), float(pred[k, 1]), lever)
        if calibrate[0] <= t[k] < calibrate[1]:
            defl.add_calibration_sample(diff)
        out[k] = defl.estimate(diff)[1]
    return out


def walk_case(cfg, controller: str = "gravity-aware") -> dict:
    """One walk on ``cfg.sim.terrain`` (``sim.walk.run_walk``) as a row of the terrain table:
    the terrain named, fell / fall_time, steps (completed, planned), the travel's fraction of
    the plan, the Δx_g estimate's error against the truth over the walk (from the pattern's
    start to its end or 0.5 s before the fall; :func:`estimate_error`) and the walker's
    touchdown counts (``touchdowns``: early / late / on time)."""
    from flexbiped.sim.walk import run_walk

    cols, s, _ = run_walk(cfg, controller)
    t_end = s["fall_time"] - 0.5 if s["fell"] else s["settle_time"] + s["pattern_duration"]
    return {"terrain": s["terrain"], "fell": s["fell"], "fall_time": s["fall_time"],
            "steps": s["steps_completed"], "steps_planned": s["steps"],
            "travel_fraction": s["travelled_distance"] / s["planned_distance"],
            **estimate_error(cols, s["settle_time"], t_end),
            "touchdowns": s.get("touchdowns", {}),
            "sensor_delay": cfg.sim.sensor_delay, "stabilizer": cfg.balance.dcm_feedback,
            "ground_estimator": cfg.controller.ground_estimator}
