"""The identification experiment of Fig. 3 → eq. (5).

Robust control holds the single-leg stance of Fig. 2(a); the pelvis is pushed backward for
0.5 s and released (``sim.push``); the laser estimate Δx_g (eq. 4) of the free response after
the release is fitted with the Fig. 4 two-mass model with the paper's M_g (30 kg), giving K_g
and D_g. The same fit on the simulator's true deviation checks the estimator.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import asdict

import numpy as np

from flexbiped.analysis.identification import FreeResponseFit, fit_free_response
from flexbiped.params import BeliefParams, Config
from flexbiped.sim.push import run_push


def _fit_dict(fit: FreeResponseFit) -> dict:
    return {k: v for k, v in asdict(fit).items()}


def run_identification(cfg: Config, progress: Callable[[float], None] | None = None
                       ) -> tuple[dict, dict, dict[str, FreeResponseFit]]:
    """Returns (log columns, summary, {"estimate": fit, "true": fit}).

    The summary has ``M_g, K_g, D_g, omega_n, zeta, release_time`` from the laser estimate
    and ``true`` with the same fit of the true deviation.
    """
    cols, push = run_push(cfg, "robust", progress)
    if push["fell"]:
        return cols, {"fell": True, "fall_time": push["fall_time"],
                      "release_time": push["release_time"], "options": push["options"]}, {}
    t0 = push["release_time"]
    M = cfg.belief.mass
    est = fit_free_response(cols["t"], cols["dx_g_est"], M, t_start=t0)
    true = fit_free_response(cols["t"], cols["dx_g_true"], M, t_start=t0)
    after = cols["t"] >= t0
    err = cols["dx_g_est"][after] - cols["dx_g_true"][after]
    rms_true = float(np.sqrt(np.mean(cols["dx_g_true"][after] ** 2)))
    summary = {
        "fell": False,
        "M_g": M, "K_g": est.K_g, "D_g": est.D_g, "omega_n": est.omega_n, "zeta": est.zeta,
        "release_time": t0, "r_squared": est.r_squared, "fit_window": [est.t_start, est.t_end],
        "push_force": push["push_force"], "push_duration": push["push_duration"],
        "paper": {"M_g": 30.0, "K_g": 1200.0, "D_g": 30.0},
        "estimate": _fit_dict(est), "true": _fit_dict(true),
        "ankle_stiffness": cfg.robot.ankle_stiffness * cfg.robot.ankle_stiffness_scale,
        "ankle_damping": cfg.robot.ankle_damping,
        "options": push["options"],
        # RMS(Δx_g est − true) / RMS(true) over the free response (issue 14: ≤ 3 %)
        "estimator_error_fraction": float(np.sqrt(np.mean(err ** 2))) / rms_true,
        "estimator_bias_m": float(np.mean(err)),
        "estimator": push["options"].get("estimator"),
    }
    return cols, summary, {"estimate": est, "true": true}


def identified_belief(cfg: Config, summary: dict) -> BeliefParams | None:
    """The belief a user of the robot would write down after this experiment: K_g, D_g of
    the laser-estimate fit (what a real robot measures, not the true deviation's fit), M_g
    as assumed by the fit; z_g, ℓ and g are kept from ``cfg.belief`` (design geometry).
    ``None`` if the robot fell (nothing was identified)."""
    if summary.get("fell", True):
        return None
    r = cfg.robot
    world = (f"k_θ scale {r.ankle_stiffness_scale:g}, c_θ scale {r.ankle_damping_scale:g}, "
             f"payload {r.payload_mass:g} kg, laser mount error {r.laser_mount_pitch_error:g} rad"
             f", laser noise {cfg.sensors.laser.noise:g} m, dropout "
             f"{cfg.sensors.laser.dropout:g}, seed {cfg.sim.seed}")
    source = (f"identify: laser free response (Fig. 3), M_g = {summary['M_g']:g} kg; "
              f"world {world}")
    return cfg.belief.model_copy(update={"stiffness": float(summary["K_g"]),
                                         "damping": float(summary["D_g"]), "source": source})
