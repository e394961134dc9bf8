"""``FlexbipedEnv``: the flexible-ankle biped as a Gymnasium environment.

Registered as ``flexbiped/Stand-v0`` (single-leg stance and a push, Fig. 12) and
``flexbiped/Walk-v0`` (the Fig. 8 walk) on ``import flexbiped.envs``.

* **Observations** — what the controller measures: encoders, their velocity estimate, the two
  lasers and their validity, the reference's support/phase and the time
  (``envs.observation``). No ground truth.
* **Actions** — ``action_mode="residual"`` (default): a bounded offset on the COG x/y command
  with flexbiped's controller underneath; ``"torque"``: the 12 motor torques
  (``envs.actions``).
* **Rewards, terminations** — ``envs.reward``: COG tracking, sway of the flexible ankles,
  effort; a fall terminates (pelvis low, non-bush floor contact, blow-up), the scenario's end
  truncates.
* **Randomisation** — per episode, the simulated ankle stiffness and laser noise/dropout,
  drawn from the reset seed or given as ``reset(options=…)`` (``envs.randomization``).

Timing: the simulation and flexbiped's controller run at the control period (1 ms); one env
step is ``frame_skip`` periods (default 10: the agent acts at 100 Hz). At ``reset`` the rig is
built anew from the episode's config (≈ 10 ms) and flexbiped's controller alone runs the
warm-up (the laser zero reference is taken then: 1 s walking, 2 s standing), in both action
modes; then the agent takes over. Speed (2-core machine shared with other jobs; ``flexbiped
bench`` reports ``env_steps_per_s``): 570–980 env steps/s under random actions (5 700–9 800
control periods/s; flexbiped's controller step is about half of it), a reset ≈ 0.15 s.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import gymnasium as gym
import mujoco
import numpy as np
from gymnasium import spaces

from flexbiped.envs.actions import ACTION_MODES, AgentTorques, ResidualReference
from flexbiped.envs.observation import ObservationBuilder
from flexbiped.envs.randomization import DEFAULT_RANGES, check_ranges, episode_config
from flexbiped.envs.reward import RewardWeights, fall_reason, reward_terms
from flexbiped.envs.scenarios import SCENARIOS, make_episode
from flexbiped.errors import ConfigError
from flexbiped.model.names import FLEX_JOINTS
from flexbiped.params import GAIN_SETS, Config, load_config


class FlexbipedEnv(gym.Env):
    """The biped with flexible ankles, driven by an agent.

    Args:
        scenario: ``"stand"`` or ``"walk"`` (``envs.scenarios``).
        action_mode: ``"residual"`` or ``"torque"`` (``envs.actions``).
        controller: flexbiped's gain set underneath (residual mode; also the warm-up):
            ``robust``, ``paper`` or ``gravity-aware``.
        config: a ``Config``, a TOML path, or ``None`` (the defaults).
        frame_skip: control periods per env step.
        residual_limit: bound of the COG offset [m] (residual mode).
        randomize: ``True`` (the default ranges), ``False``, or ``{key: (low, high)}``
            (``envs.randomization``).
        reward_weights: ``RewardWeights`` (``envs.reward``).
        render_mode: only ``None`` (watch a policy with ``flexbiped view``/``render``).
    """

    metadata = {"render_modes": [], "render_fps": 100}

    def __init__(self, scenario: str = "walk", action_mode: str = "residual",
                 controller: str = "gravity-aware", config: Config | str | None = None,
                 frame_skip: int = 10, residual_limit: float = 0.02,
                 randomize: bool | Mapping[str, tuple[float, float]] = True,
                 reward_weights: RewardWeights | None = None, render_mode: str | None = None):
        if scenario not in SCENARIOS:
            raise ConfigError(f"scenario {scenario!r} is not one of {', '.join(SCENARIOS)}")
        if action_mode not in ACTION_MODES:
            raise ConfigError(f"action_mode {action_mode!r} is not one of "
                              f"{', '.join(ACTION_MODES)}")
        if controller not in GAIN_SETS:
            raise ConfigError(f"controller {controller!r} is not one of {', '.join(GAIN_SETS)}")
        if render_mode is not None:
            raise ConfigError(f"render_mode {render_mode!r}: this environment renders nothing")
        if frame_skip < 1 or not residual_limit > 0:
            raise ConfigError("frame_skip must be ≥ 1 and residual_limit > 0")
        self.scenario, self.action_mode, self.controller_name = scenario, action_mode, controller
        self.base_cfg = config if isinstance(config, Config) else load_config(config)
        self.frame_skip = int(frame_skip)
        self.residual_limit = float(residual_limit)
        if randomize is True:
            self.ranges: dict[str, tuple[float, float]] | None = dict(DEFAULT_RANGES)
        elif randomize is False or randomize is None:
            self.ranges = None
        else:
            self.ranges = check_ranges(randomize)
        self.weights = reward_weights or RewardWeights()
        self.render_mode = None
        cfg = self.base_cfg
        self._dt = cfg.sim.control_period
        self._obs = ObservationBuilder(cfg.controller.velocity_filter_cutoff, self._dt,
                                       cfg.sensors.laser.range_max)
        self.observation_space = spaces.Box(self._obs.low, self._obs.high, dtype=np.float32)
        n_act = 12 if action_mode == "torque" else 2
        self.action_space = spaces.Box(-1.0, 1.0, (n_act,), dtype=np.float32)
        self.rig = None
        self._k = 0

    # -- episode -------------------------------------------------------------------------
    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        super().reset(seed=seed)
        from flexbiped.sim.setup import build_rig

        cfg, drawn = episode_config(self.base_cfg, self.np_random, self.ranges, options)
        self.cfg = cfg
        ep = make_episode(cfg, self.scenario)
        self.episode = ep
        self._residual = ResidualReference(ep.base, self.frame_skip * self._dt)
        rig = build_rig(cfg, self.controller_name, self._residual, ep.q0, ep.calibrate)
        self.rig = rig
        self._tau_max = rig.controller.tau_max.copy()
        self._flex_dof = np.array([rig.model.jnt_dofadr[mujoco.mj_name2id(
            rig.model, mujoco.mjtObj.mjOBJ_JOINT, n)] for n in FLEX_JOINTS])
        self._agent = AgentTorques(self._tau_max) if self.action_mode == "torque" else None
        self._obs.reset()
        self._k = 0
        self._fell: str | None = None
        for _ in range(ep.warmup):  # flexbiped's controller alone
            self._period()
            if self._fell:  # cannot happen with the shipped configs; reported, not hidden
                break
        if self._agent is not None:
            rig.loop.controller = self._agent
        self._k0 = self._k
        info = {"t": self._k * self._dt, "scenario": self.scenario, **drawn}
        if self._fell:
            info["fall_reason"] = self._fell
        return self._observation(), info

    def _period(self) -> None:
        """One control period: push, loop step, contacts, velocity estimate, fall check."""
        rig, ep, k = self.rig, self.episode, self._k
        on, off, force = ep.push
        rig.loop.set_push(force if on <= k < off else 0.0)
        rig.loop.step()
        rig.truth.update_contacts(rig.data)
        self._obs.update(rig.loop.measurement.q)
        self._fell = fall_reason(rig.truth, rig.data, rig.loop, self.cfg.walk.fall_height)
        self._k = k + 1

    def _observation(self) -> np.ndarray:
        ep = self.episode
        k_last = max(self._k - 1, 0)
        t = k_last * self._dt
        span = max(ep.horizon - ep.warmup, 1)
        frac = min(max((self._k - ep.warmup) / span, 0.0), 1.0)
        return self._obs.build(self.rig.loop.measurement, ep.base.sample(t), frac,
                               float(ep.phase_progress[min(k_last, ep.horizon - 1)]))

    def step(self, action):
        if self.rig is None:
            raise RuntimeError("call reset() before step()")
        a = np.asarray(action, dtype=np.float64)
        if a.shape != self.action_space.shape:
            raise ValueError(f"action of shape {a.shape}, expected {self.action_space.shape}")
        if not np.all(np.isfinite(a)):
            raise ValueError("action is not finite")
        a = np.clip(a, -1.0, 1.0)
        if self._agent is not None:
            self._agent.set_action(a)
        else:
            self._residual.set_target(a * self.residual_limit, self._k * self._dt)
        ep = self.episode
        for _ in range(self.frame_skip):
            if self._fell or self._k >= ep.horizon:
                break
            self._period()
        rig = self.rig
        terminated = self._fell is not None
        truncated = not terminated and self._k >= ep.horizon
        t = (self._k - 1) * self._dt
        com_cmd = ep.base.sample(t).task[3:5]
        d = rig.data
        terms = reward_terms(rig.truth.com(d), com_cmd, d.qvel[self._flex_dof],
                             self.cfg.belief.pendulum_length, d.ctrl, self._tau_max,
                             self.weights)
        reward = -self.weights.fall_penalty if terminated else terms["reward"]
        info = {"t": t, **{k: v for k, v in terms.items() if k != "reward"},
                "laser_valid": bool(np.all(rig.loop.measurement.laser_valid))}
        if terminated:
            info["fall_reason"] = self._fell
        return self._observation(), float(reward), terminated, truncated, info

    def close(self) -> None:
        self.rig = None
