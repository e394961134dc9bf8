"""The two episodes of the environments: standing on one leg (Fig. 12) and walking (Fig. 13).

Each :class:`Episode` is what ``sim/push.py`` and ``sim/walk.py`` set up, cut where the agent
takes over: the rig (simulated robot, flexbiped's controller, sensors, ground truth), the
controller's task reference, the warm-up the controller runs alone before the agent acts
(the laser zero reference is taken then), the last period of the episode, and the push.

* ``stand``: single-leg stance on the right foot in the Fig. 2(a) posture
  (``sim.stance.single_stance``); warm-up ``push.settle_time``; the push of ``[push]``
  (``push_force`` for ``push_duration``) starts when the agent takes over; the episode lasts
  ``push_duration + push.duration`` after the warm-up (defaults: 2 s, then 0.5 + 7 s).
* ``walk``: the Fig. 8 walking pattern of ``[gait]``; warm-up ``sim.walk.SETTLE`` (1 s
  standing still); the episode ends 1 s after the pattern (as ``run_walk``); the optional
  push of ``[walk]`` (``push_at``, ``walk_push_force``, ``walk_push_duration``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from flexbiped.errors import ConfigError
from flexbiped.params import Config

SCENARIOS: tuple[str, ...] = ("stand", "walk")


@dataclass
class Episode:
    """One episode's set-up (times in control periods of ``cfg.sim.control_period``).

    Attributes:
        base: the controller's reference before any residual (``sample(t)``, world frame).
        q0: initial qpos of the simulated robot (``None``: the nominal keyframe).
        calibrate: the controller's laser-calibration window (t0, t1) [s].
        warmup: periods run by flexbiped's controller alone at reset.
        horizon: the episode's last period + 1 (truncation).
        push: (start, stop) periods and force [N] of a pelvis push along world x.
        phase_progress: per period, the fraction of the current pattern phase elapsed, in
            [0, 1) (0 before and after the pattern; all 0 for a stance).
    """

    base: object
    q0: np.ndarray | None
    calibrate: tuple[float, float]
    warmup: int
    horizon: int
    push: tuple[int, int, float]
    phase_progress: np.ndarray


def make_episode(cfg: Config, scenario: str) -> Episode:
    """The :class:`Episode` of ``scenario`` (``stand`` or ``walk``) for ``cfg``."""
    dt = cfg.sim.control_period
    if scenario == "stand":
        from flexbiped.sim.stance import single_stance

        p = cfg.push
        q0, ref = single_stance(cfg)
        warm = int(round(p.settle_time / dt))
        on, off = warm, warm + int(round(p.push_duration / dt))
        horizon = off + int(round(p.duration / dt))
        return Episode(ref, q0, (0.3, max(0.4, p.settle_time - 0.3)), warm, horizon,
                       (on, off, p.push_force), np.zeros(horizon))
    if scenario == "walk":
        from flexbiped.pattern.walking_pattern import WalkingPattern
        from flexbiped.sim.walk import SETTLE, walk_reference

        pattern = WalkingPattern(cfg.gait, cfg.belief.gravity)
        n = int(round((SETTLE + pattern.duration + 1.0) / dt))
        ref = walk_reference(pattern, dt, n)
        w = cfg.walk
        if w.push_at >= 0:
            on = int(round(w.push_at / dt))
            push = (on, on + int(round(w.walk_push_duration / dt)), w.walk_push_force)
        else:
            push = (0, 0, 0.0)
        t = np.arange(n) * dt - SETTLE  # pattern time
        progress = np.zeros(n)
        for ph in pattern.phases:
            sel = (t >= ph.t0) & (t < ph.t1)
            progress[sel] = (t[sel] - ph.t0) / (ph.t1 - ph.t0)
        return Episode(ref, None, (0.3, SETTLE - 0.1), int(round(SETTLE / dt)), n, push,
                       progress)
    raise ConfigError(f"scenario {scenario!r} is not one of {', '.join(SCENARIOS)}")
