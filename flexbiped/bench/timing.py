"""The timings of ``flexbiped bench``: controller step (the bare ``Controller`` on the fixed
pattern, and the ``Walker`` a driver builds, with the DCM stabilizer where
``balance.dcm_feedback`` is on), bare mj_step, closed loop, real-time
factor, Gymnasium env steps per second (:func:`env_steps`, once; skipped with a note without
gymnasium) — all on the robot and gait of the given Config, in microseconds unless named.

Each timing runs ``repeat`` times; medians and p99s are over the pooled samples of all runs,
the real-time factor is the median of the runs, and ``*_runs`` list the per-run medians so
that the machine's run-to-run noise is visible (on the 2-core CI machine it is ±20 %). The
NumPy reference path of the controller (``controller_step_numpy_us``) is timed on the first
run's measurements only.
"""

from __future__ import annotations

import gc
import os
import platform
import time

import mujoco
import numpy as np

from flexbiped.errors import FlexbipedError
from flexbiped.params import Config

#: A closed-loop period this long or longer [s] is counted apart (``long_periods``). On a
#: shared machine these are periods in which the process was preempted (measured on the
#: 2-core machine shared by five engineers: 10 to 200 per 8-step walk, 1–9 ms each, with the
#: load; up to 0.8 s added to a 1.1 s loop), while the loop's own first period, its
#: longest, takes 0.42 ms. ``realtime_factor`` keeps them; ``realtime_factor_short`` leaves
#: them out (on an idle machine the two agree: check ``long_periods``).
LONG_PERIOD = 1e-3


def _stats(samples_s: list[float]) -> tuple[float, float]:
    a = np.asarray(samples_s) * 1e6
    return float(np.median(a)), float(np.percentile(a, 99))


def closed_loop(cfg: Config, controller: str = "gravity-aware") -> dict:
    """Run a walk, timing every control period (sensors, controller, physics, log, the walk's
    checks) between two observer calls; also keep the walk's readings for
    :func:`controller_step` (``_readings``: :func:`measurements` makes them Measurements
    again). Returns per-period seconds in ``_periods``.

    The readings are kept as tuples of the Measurement's fields, not as the Measurement
    objects: 13 600 objects that the garbage collector tracks, kept alive, made its older
    generations run inside the timed walk — the bench's own cost, not the loop's (measured
    with ``gc.callbacks`` inside the loop of an 8-step walk, after a warm-up walk: keeping
    the Measurements 35 young and 4 middle collections, 19 ms; keeping these tuples 18 and
    2, 1.6 ms, as keeping nothing). A tuple of untracked values (floats, bools, arrays) is
    untracked by the first young collection."""
    from flexbiped.sim.walk import run_walk

    stamps: list[float] = []
    readings = []

    def observer(rig, k):
        stamps.append(time.perf_counter())
        m = rig.loop.measurement  # a new object every period: no copy
        readings.append((m.t, m.q, m.laser, m.laser_valid, m.gyro, m.accel, m.gyro_valid,
                         m.accel_valid))  # the order of _FIELDS

    t0 = time.perf_counter()
    cols, summary, pattern = run_walk(cfg, controller, observer=observer)
    wall = time.perf_counter() - t0
    if len(stamps) < 100:
        raise FlexbipedError(f"the timed walk ended after {len(stamps)} periods "
                             f"({summary['fall_reason']}): nothing to time")
    sim_time = float(cols["t"][-1] + cfg.sim.control_period)
    loop_wall = float(stamps[-1] - stamps[0]) * len(stamps) / max(len(stamps) - 1, 1)
    periods = np.diff(stamps)
    short = periods[periods < LONG_PERIOD]
    return {
        "realtime_factor": sim_time / loop_wall,
        # the same without the periods of LONG_PERIOD or more (module note), and those
        "realtime_factor_short": (cfg.sim.control_period / float(np.mean(short))
                                  if len(short) else float("nan")),
        "long_periods": int(len(periods) - len(short)),
        "long_periods_s": float(np.sum(periods[periods >= LONG_PERIOD])),
        "walk_wall_s": wall, "walk_sim_s": sim_time, "walk_fell": summary["fell"],
        "_periods": list(periods), "_readings": readings,
    }


def measurements(readings: list[tuple]) -> list:
    """The Measurements of :func:`closed_loop`'s ``_readings``."""
    from flexbiped.control.measurement import Measurement

    return [Measurement(**dict(zip(_FIELDS, r, strict=True))) for r in readings]


_FIELDS = ("t", "q", "laser", "laser_valid", "gyro", "accel", "gyro_valid", "accel_valid")


def controller_step(cfg: Config, measurements: list, controller: str = "gravity-aware",
                    compiled: bool = True, walker: bool = False) -> list[float]:
    """Replay recorded measurements through a fresh controller (built, its compiled kernels
    loaded, before the first period); seconds per ``step``, every period of the walk.

    ``walker``: time the :class:`~flexbiped.control.walker.Walker` a driver builds (the
    controller plus the plan and, with ``balance.dcm_feedback``, the DCM stabilizer and the
    load's DCM estimator) instead of the bare ``Controller`` on the fixed pattern."""
    from flexbiped.control.controller import Controller
    from flexbiped.control.gain_sets import gain_set
    from flexbiped.control.walker import Walker
    from flexbiped.model.biped import build_model
    from flexbiped.pattern.walking_pattern import WalkingPattern
    from flexbiped.sim.walk import SETTLE, walk_reference

    _, model = build_model(cfg.robot.as_designed(), cfg.sensors.laser, cfg.belief.z_g,
                           cfg.sim.timestep)
    if walker:
        ctrl = Walker(cfg, gain_set(controller, cfg), cfg.gait, start=SETTLE, model=model,
                      compiled=compiled)
    else:
        ref = walk_reference(WalkingPattern(cfg.gait, cfg.belief.gravity),
                             cfg.sim.control_period, len(measurements))
        ctrl = Controller(cfg, gain_set(controller, cfg), ref, model=model,
                          calibrate=(0.3, SETTLE - 0.1), compiled=compiled)
    return timed_steps(ctrl, measurements)


def timed_steps(ctrl, measurements: list) -> list[float]:
    """Seconds per ``ctrl.step(m)``, every measurement in order. As a real-time driver does
    after its set-up, every object alive now is moved out of the garbage collector's reach:
    without it a full collection walks the recorded walk's ~14 000 measurements inside some
    period (measured: 8–12 ms steps); with it the collector only sees what the steps
    themselves allocate."""
    times = []
    pc = time.perf_counter
    gc.collect()
    gc.freeze()
    for m in measurements:
        t0 = pc()
        ctrl.step(m)
        times.append(pc() - t0)
    gc.unfreeze()
    return times


def bare_mj_step(cfg: Config, n: int = 20000) -> list[float]:
    """MuJoCo's own ``mj_step`` on the same model from the nominal keyframe, zero torques;
    seconds per step."""
    from flexbiped.model.biped import build_model

    _, model = build_model(cfg.robot, cfg.sensors.laser, cfg.belief.z_g, cfg.sim.timestep)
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
    return times


def env_steps(cfg: Config, controller: str = "gravity-aware", n: int = 1000) -> dict:
    """Steps per second of ``flexbiped/Walk-v0`` (residual mode, ``frame_skip`` 10: 10 control
    periods per step) under uniform random actions, resets excluded (their time is reported
    apart). Without gymnasium (the ``gym`` extra) the numbers are ``None`` with a note."""
    try:
        import gymnasium  # noqa: F401
    except ImportError:
        return {"env_steps_per_s": None,
                "env_note": "skipped: gymnasium not installed (pip install 'flexbiped[gym]')"}
    from flexbiped.envs import FlexbipedEnv

    env = FlexbipedEnv("walk", "residual", controller=controller, config=cfg)
    env.action_space.seed(0)
    pc = time.perf_counter
    t0 = pc()
    env.reset(seed=0)
    resets, reset_s, step_s = 1, pc() - t0, 0.0
    for _ in range(n):
        a = env.action_space.sample()
        t0 = pc()
        _, _, term, trunc, _ = env.step(a)
        step_s += pc() - t0
        if term or trunc:
            t0 = pc()
            env.reset()
            reset_s += pc() - t0
            resets += 1
    return {"env_steps_per_s": n / step_s, "env_control_periods_per_step": env.frame_skip,
            "env_reset_s": reset_s / resets, "env_resets": resets}


def machine() -> dict:
    """What the numbers were measured on."""
    import numba

    return {"cpu_count": os.cpu_count(), "python": platform.python_version(),
            "mujoco": mujoco.__version__, "numpy": np.__version__, "numba": numba.__version__}


def run_all(cfg: Config, controller: str = "gravity-aware", repeat: int = 3) -> dict:
    """Every timing of ``flexbiped bench`` in one run (``repeat`` times each, pooled)."""
    out: dict = {"controller": controller, "steps": cfg.gait.steps, "repeat": repeat}
    mj, loop, ctrl, rtf, runs, longest, walk, longest_w = [], [], [], [], [], [], [], []
    stab: list[float] = []
    per_run: dict[str, list[float]] = {"mj_step": [], "closed_loop": [], "controller": [],
                                       "walker": [], "walker_stabilizer": []}
    # issue 15's line: the Walker with the DCM stabilizer on, replaying the same readings
    cfg_stab = cfg.model_copy(update={"balance": cfg.balance.model_copy(
        update={"dcm_feedback": True})})
    for _ in range(repeat):
        s = bare_mj_step(cfg)
        mj += s
        per_run["mj_step"].append(_stats(s)[0])
        r = closed_loop(cfg, controller)
        loop += r["_periods"]
        per_run["closed_loop"].append(_stats(r["_periods"])[0])
        rtf.append(r["realtime_factor"])
        runs.append(r)
        meas = measurements(r["_readings"])
        c_all = controller_step(cfg, meas, controller)
        longest.append(max(c_all))
        c = c_all[100:]  # the statistics leave the first 100 periods (caches warming) out
        ctrl += c
        per_run["controller"].append(_stats(c)[0])
        w_all = controller_step(cfg, meas, controller, walker=True)
        s_all = controller_step(cfg_stab, meas, controller, walker=True)[100:]
        stab += s_all
        per_run["walker_stabilizer"].append(_stats(s_all)[0])
        del meas  # not alive during the next run's walk (see closed_loop)
        longest_w.append(max(w_all))
        w = w_all[100:]
        walk += w
        per_run["walker"].append(_stats(w)[0])
    # the NumPy reference path, for comparison: one run only
    numpy_ctrl = controller_step(cfg, measurements(runs[0]["_readings"]), controller,
                                 compiled=False)[100:]
    out["mj_step_us"], out["mj_step_p99_us"] = _stats(mj)
    out["closed_loop_step_us"], out["closed_loop_step_p99_us"] = _stats(loop)
    out["realtime_factor"] = float(np.median(rtf))
    out["controller_step_us"], out["controller_step_p99_us"] = _stats(ctrl)
    out["controller_steps_timed"] = len(ctrl)
    # the walker (what a driver calls; the stabilizer on with ``balance.dcm_feedback``)
    out["walker_step_us"], out["walker_step_p99_us"] = _stats(walk)
    out["walker_dcm_feedback"] = cfg.balance.dcm_feedback
    # the same readings through a Walker with balance.dcm_feedback on (the readings come from
    # the walk above, so its step adaptation acts only where that walk's DCM asks for it)
    out["walker_stabilizer_step_us"], out["walker_stabilizer_step_p99_us"] = _stats(stab)
    # The longest single step of each walk, its first period and every support switch
    # included: a robot's period is 1 ms, so this must stay below 1000 µs.
    out["controller_step_max_us"] = 1e6 * max(longest)
    out["controller_step_max_us_runs"] = [round(1e6 * v, 1) for v in longest]
    out["walker_step_max_us"] = 1e6 * max(longest_w)  # the same for the Walker
    out["controller_step_numpy_us"] = _stats(numpy_ctrl)[0]
    out["closed_loop_over_mj_step"] = out["closed_loop_step_us"] / out["mj_step_us"]
    out["walk_wall_s"] = float(np.median([r["walk_wall_s"] for r in runs]))
    out["walk_sim_s"] = runs[0]["walk_sim_s"]
    out["walk_fell"] = runs[0]["walk_fell"]
    for name, values in per_run.items():
        out[f"{name}_us_runs"] = [round(v, 2) for v in values]
    out["realtime_factor_runs"] = [round(v, 2) for v in rtf]
    out["realtime_factor_short"] = float(np.median([r["realtime_factor_short"] for r in runs]))
    out["long_periods_runs"] = [r["long_periods"] for r in runs]
    out["long_periods_s_runs"] = [round(r["long_periods_s"], 3) for r in runs]
    out.update(env_steps(cfg, controller))
    out["machine"] = machine()
    return out
