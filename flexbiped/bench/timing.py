"""The timings of ``flexbiped bench``: controller step, bare mj_step, closed loop, real-time
factor — all on the robot and gait of the given Config, in microseconds unless named."""

from __future__ import annotations

import time

import mujoco
import numpy as np

from flexbiped.params import Config


def _stats(samples_s: list[float]) -> tuple[float, float]:
    a = np.asarray(samples_s) * 1e6
    return float(np.median(a)), float(np.percentile(a, 99))


def closed_loop(cfg: Config, controller: str = "proposed") -> dict:
    """Run a walk, timing every control period (sensors, controller, physics, log) between
    two observer calls; also keep the walk's measurements for :func:`controller_step`."""
    from flexbiped.sim.walk import run_walk

    stamps: list[float] = []
    measurements = []

    def observer(rig, k):
        stamps.append(time.perf_counter())
        measurements.append(rig.loop.measurement)  # a new object every period: no copy

    t0 = time.perf_counter()
    cols, summary, pattern = run_walk(cfg, controller, observer=observer)
    wall = time.perf_counter() - t0
    per = np.diff(stamps)
    med, p99 = _stats(list(per))
    sim_time = float(cols["t"][-1] + cfg.sim.control_period)
    loop_wall = float(stamps[-1] - stamps[0]) * len(stamps) / max(len(stamps) - 1, 1)
    return {
        "closed_loop_step_us": med, "closed_loop_step_p99_us": p99,
        "realtime_factor": sim_time / loop_wall,
        "walk_wall_s": wall, "walk_sim_s": sim_time, "walk_fell": summary["fell"],
        "_measurements": measurements,
    }


def controller_step(cfg: Config, measurements: list, controller: str = "proposed") -> dict:
    """Replay recorded measurements through a fresh controller, timing each ``step``."""
    from flexbiped.control.controller import Controller
    from flexbiped.control.gain_sets import gain_set
    from flexbiped.model.biped import build_model
    from flexbiped.pattern.walking_pattern import WalkingPattern
    from flexbiped.sim.walk import SETTLE, walk_reference

    _, model = build_model(cfg.robot, cfg.sensors.laser, cfg.cog_model.z_g, cfg.sim.timestep)
    ref = walk_reference(WalkingPattern(cfg.gait, cfg.cog_model.gravity),
                         cfg.sim.control_period, len(measurements))
    ctrl = Controller(cfg, gain_set(controller, cfg), ref, model=model,
                      calibrate=(0.3, SETTLE - 0.1))
    times = []
    pc = time.perf_counter
    for m in measurements:
        t0 = pc()
        ctrl.step(m)
        times.append(pc() - t0)
    med, p99 = _stats(times[100:])
    return {"controller_step_us": med, "controller_step_p99_us": p99,
            "controller_steps_timed": len(times) - 100}


def bare_mj_step(cfg: Config, n: int = 20000) -> dict:
    """MuJoCo's own ``mj_step`` on the same model from the nominal keyframe, zero torques."""
    from flexbiped.model.biped import build_model

    _, model = build_model(cfg.robot, cfg.sensors.laser, cfg.cog_model.z_g, cfg.sim.timestep)
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, 0)
    times = []
    pc = time.perf_counter
    for _ in range(n):
        t0 = pc()
        mujoco.mj_step(model, data)
        times.append(pc() - t0)
        if data.time > 0.5:  # stay near the standing posture
            mujoco.mj_resetDataKeyframe(model, data, 0)
    med, p99 = _stats(times)
    return {"mj_step_us": med, "mj_step_p99_us": p99}


def run_all(cfg: Config, controller: str = "proposed") -> dict:
    """Every timing of ``flexbiped bench`` in one run."""
    out: dict = {"controller": controller, "steps": cfg.gait.steps}
    out.update(bare_mj_step(cfg))
    loop = closed_loop(cfg, controller)
    meas = loop.pop("_measurements")
    out.update(loop)
    out.update(controller_step(cfg, meas, controller))
    out["closed_loop_over_mj_step"] = out["closed_loop_step_us"] / out["mj_step_us"]
    return out
