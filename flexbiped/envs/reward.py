"""Reward and termination of the environments (ground truth: the simulator's, never observed).

Per env step, evaluated on its last control period::

    r = alive − w_track (e_cog / s_track)² − w_sway (v_sway / s_sway)² − w_tau mean((τ/τ_max)²)

* ``alive`` = 1 for a step that did not end in a fall;
* ``e_cog`` [m]: horizontal distance of the true COG from the commanded one — the walking
  pattern's (or the stance's) COG, *without* the agent's residual; scale ``s_track`` = 0.05 m;
* ``v_sway`` [m/s]: the vibration the paper suppresses, ℓ·|θ̇| summed in quadrature over both
  flexible hinges (θ̇ the true hinge rates, ℓ the belief's pendulum length): the speed of the
  COG swaying on the ankle springs; scale ``s_sway`` = 0.15 m/s;
* τ: the torques applied in that period, τ_max the torque limits;
* weights: w_track = 0.5, w_sway = 0.3, w_tau = 0.1.

The scales come from flexbiped's own controller (gravity-aware, zero residual, default
config, no randomisation; ``tests/test_envs.py`` re-measures the walk): walking, e_cog RMS
35 mm and v_sway RMS 0.10 m/s (mean reward ≈ 0.62 per step); standing with the 15 N push,
8.7 mm and 0.013 m/s (≈ 0.98). A policy that beats the controller scores higher.

A fall **terminates** the episode (as ``sim/walk.py``): the pelvis below ``walk.fall_height``,
any contact of the floor with something other than the foot bushes, or the physics blowing up;
the step that falls gets ``−fall_penalty`` (10) instead of the terms above. The end of the
scenario's time **truncates** it (``scenarios``). The terms are returned in ``info``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class RewardWeights:
    """Weights and scales of the reward (module docstring)."""

    alive: float = 1.0
    track: float = 0.5
    sway: float = 0.3
    torque: float = 0.1
    track_scale: float = 0.05  # [m]
    sway_scale: float = 0.15  # [m/s]
    fall_penalty: float = 10.0


def fall_reason(truth, data, loop, fall_height: float) -> str | None:
    """Why the robot has fallen (``sim/walk.py``'s three tests), or ``None``; needs
    ``truth.update_contacts(data)`` after the period."""
    if loop.blown_up():
        return "the physics blew up (MuJoCo reset the state)"
    if truth.pelvis_height(data) < fall_height:
        return "pelvis below fall height"
    if truth.other_contact:
        return "a body other than the feet touched the floor"
    return None


def reward_terms(com: np.ndarray, com_cmd: np.ndarray, flex_rates: np.ndarray,
                 pendulum_length: float, tau: np.ndarray, tau_max: np.ndarray,
                 w: RewardWeights) -> dict[str, float]:
    """The reward's terms (module docstring) and their sum, ``reward``.

    Args:
        com: true COG (≥ 2 entries: x, y) [m]. com_cmd: commanded COG (x, y) [m].
        flex_rates: true rates of both flexible hinges [rad/s].
        pendulum_length: ℓ [m]. tau, tau_max: applied torques, limits [N m].
    """
    e = math.hypot(float(com[0] - com_cmd[0]), float(com[1] - com_cmd[1]))
    v = pendulum_length * float(np.sqrt(np.sum(np.square(flex_rates))))
    u = float(np.mean(np.square(np.asarray(tau) / np.asarray(tau_max))))
    terms = {"cog_error_m": e, "sway_speed_mps": v, "effort": u,
             "reward": w.alive - w.track * (e / w.track_scale) ** 2
             - w.sway * (v / w.sway_scale) ** 2 - w.torque * u}
    return terms
