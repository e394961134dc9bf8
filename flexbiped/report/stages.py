"""One function per stage of the reproduction: compute it, write its files, return its result.

Each returns a JSON-ready dict (file names relative to the output folder); the simulated
stages also return the log columns that the figures overlaying the controllers need, so the
parent process can draw them. They call the library (and the stage commands' helpers); none
re-implements a computation.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from flexbiped.params import GAIN_SETS, Config

Tick = Callable[[float], None]

#: Columns the overlay figures of Figs. 12–14 read (the CSVs hold every column).
PUSH_PLOT_COLUMNS = ("t", "x_g", "dx_g_est", "dx_g_true", "x_com_true", "x_cop_true")
WALK_PLOT_COLUMNS = ("t", "phase", "x_cmd", "x_g", "dx_g_est", "dx_g_true", "x_com_true",
                     "x_cop_true", "x_zmp_est", "y_cmd", "y_com_true", "y_cop_true",
                     "y_zmp_est")


@dataclass(frozen=True)
class ClipSpec:
    """A video to record during a run: the first ``seconds`` [s] (``None``: all), size [px]."""

    seconds: float | None = None
    width: int = 640
    height: int = 360


def _pairs(poles) -> list[list[float]]:
    return [[float(p.real), float(p.imag)] for p in poles]


def design(cfg: Config, folder: Path, tick: Tick) -> dict[str, Any]:
    """Eq. (29) and the gravity-aware gains, their poles on both plants, design.png.

    Poles are for D_g = 0 (the design condition of eq. 24) and for the configured D_g.
    ``gravity_aware.dc_gain_pendulum`` is x_com/x_cmd at s = 0 on the pendulum plant.
    """
    import control

    from flexbiped.analysis.plot_design import plot_design
    from flexbiped.control.resonance_ratio import (
        characteristic_polynomial,
        closed_loop_poles,
        closed_loop_tf,
        gravity_aware_design,
        paper_design,
    )

    cog = cfg.belief
    M, K, D, ell, g = cog.mass, cog.stiffness, cog.damping, cog.pendulum_length, cog.gravity
    paper = paper_design(M, K)
    ga = gravity_aware_design(M, K, ell, g)
    tick(0.3)
    pend = closed_loop_poles(paper.gains, M, K, 0.0, ell, g)
    result = {
        "mass": M, "stiffness": K, "damping": D, "pendulum_length": ell, "gravity": g,
        "omega_a": paper.omega_a, "omega_m": paper.omega_m,
        "resonance_ratio": paper.resonance_ratio,
        "k_gp": paper.gains.k_gp, "k_gv": paper.gains.k_gv, "K_r": paper.gains.K_r,
        "poles": _pairs(closed_loop_poles(paper.gains, M, K, 0.0)),
        "poles_damped": _pairs(closed_loop_poles(paper.gains, M, K, D)),
        "paper_poles_pendulum": _pairs(pend),
        "paper_pendulum_max_real_pole": float(pend.real.max()),
        "paper_pendulum_constant_term": float(
            characteristic_polynomial(paper.gains, M, K, 0.0, ell, g)[-1]),
        "gravity_aware": {
            "k_gp": ga.k_gp, "k_gv": ga.k_gv, "K_r": ga.K_r,
            "resonance_ratio": (1.0 + ga.K_r * M) ** 0.5,
            "poles": _pairs(closed_loop_poles(ga, M, K, 0.0, ell, g)),
            "poles_damped": _pairs(closed_loop_poles(ga, M, K, D, ell, g)),
            "poles_two_mass": _pairs(closed_loop_poles(ga, M, K, 0.0)),
            "dc_gain_pendulum": float(np.real(control.dcgain(
                closed_loop_tf(ga, M, K, D, ell, g)))),
            "dc_gain_two_mass": float(np.real(control.dcgain(closed_loop_tf(ga, M, K, D)))),
        },
    }
    tick(0.7)
    plot_design(folder / "design.png", paper.gains, ga, M, K, 0.0, ell, g)
    result["files"] = ["design.png"]
    return result


def linear(cfg: Config, folder: Path, tick: Tick) -> dict[str, Any]:
    """The Fig. 6 loop on the pattern's x command for every gain set (Fig. 9), one figure."""
    from flexbiped.analysis.linear_model import metrics, pattern_command, simulate
    from flexbiped.analysis.plot_linear_compare import plot_linear_compare
    from flexbiped.control.gain_sets import gain_set
    from flexbiped.log import write_csv
    from flexbiped.pattern.walking_pattern import WalkingPattern

    cog = cfg.belief
    pattern = WalkingPattern(cfg.gait, gravity=cog.gravity)
    t, x, v, a = pattern_command(pattern)
    result: dict[str, Any] = {"plant": "two-mass", "damping": cog.damping, "z_g": cog.z_g,
                              "pattern_duration": pattern.duration, "duration": float(t[-1])}
    responses = {}
    for i, name in enumerate(GAIN_SETS):
        gains = gain_set(name, cfg).x_gains
        resp = simulate(gains, cog.mass, cog.stiffness, cog.damping, cog.z_g, t, x, v, a,
                        gravity=cog.gravity, command_end=pattern.duration)
        responses[name] = resp
        result[name] = {"k_gp": gains.k_gp, "k_gv": gains.k_gv, "K_r": gains.K_r,
                        **metrics(resp)}
        write_csv(folder / f"linear_{name}.csv", {
            "t": resp.t, "x_cmd": resp.x_cmd, "x_g": resp.x_g, "dx_g": resp.dx_g,
            "x_com": resp.x_com, "x_zmp": resp.x_zmp, "x_zmp_cmd": resp.x_zmp_cmd})
        tick((i + 1) / (len(GAIN_SETS) + 1))
    plot_linear_compare(folder / "linear.png", responses, f"{cfg.gait.steps} steps")
    result["files"] = ["linear.png", *(f"linear_{n}.csv" for n in GAIN_SETS)]
    return result


def pattern(cfg: Config, folder: Path, tick: Tick) -> dict[str, Any]:
    """The walking pattern (Fig. 8): its timing, distance, footprints; pattern.png/.csv."""
    from flexbiped.analysis.plot_pattern import plot_pattern
    from flexbiped.log import write_csv
    from flexbiped.pattern.walking_pattern import WalkingPattern

    wp = WalkingPattern(cfg.gait, gravity=cfg.belief.gravity)
    table = wp.table()
    tick(0.5)
    g = cfg.gait
    write_csv(folder / "pattern.csv", table)
    plot_pattern(folder / "pattern.png", table, f"{g.steps} steps")
    return {
        "steps": g.steps, "duration": wp.duration, "planned_distance": wp.planned_distance,
        "omega": wp.omega, "step_time": g.single_support + g.double_support,
        "first_step_time": g.first_double_support + g.single_support,
        "single_support": g.single_support, "double_support": g.double_support,
        "step_length": g.step_length, "first_step_length": g.first_step_length,
        "foot_height": float(np.max(table["z_f"])), "z_g": g.z_g,
        "max_lateral_excursion": float(np.max(np.abs(table["y_g"]))),
        "footprints": [{"side": s, "x": fx, "y": fy} for s, fx, fy in wp.footprints],
        "files": ["pattern.png", "pattern.csv"],
    }


def model(cfg: Config, folder: Path, tick: Tick) -> dict[str, Any]:
    """Build the robot, write biped.xml, measure it (``sim.model_summary.model_summary``)."""
    from flexbiped.model.biped import build_model
    from flexbiped.sim.model_summary import model_summary

    spec, mj = build_model(cfg.robot, cfg.sensors.laser, cfg.belief.z_g, cfg.sim.timestep)
    (folder / "biped.xml").write_text(spec.to_xml(), encoding="utf-8")
    tick(0.5)
    return {**model_summary(mj), "files": ["biped.xml"]}


def identify(cfg: Config, folder: Path, tick: Tick) -> dict[str, Any]:
    """Fig. 3 → eq. (5): push under robust control, fit K_g, D_g; identify.png/.csv/.json."""
    from flexbiped.analysis.plot_identify import plot_identify
    from flexbiped.log import write_csv, write_json
    from flexbiped.sim.identify import run_identification

    cols, summary, fits = run_identification(cfg, tick)
    write_csv(folder / "identify.csv", {k: cols[k] for k in (
        "t", "dx_g_est", "dx_g_true", "x_g", "x_com_true", "push_force")})
    write_json(folder / "identify.json", summary)
    files = ["identify.csv", "identify.json"]
    if fits:
        plot_identify(cols, summary, fits, folder / "identify.png")
        files.insert(0, "identify.png")
    return {**summary, "files": files}


def _clip(cfg: Config, scenario: str, controller: str, folder: Path, tick: Tick,
          clip: ClipSpec | None) -> tuple[dict, dict, dict | None]:
    if clip is None:
        if scenario == "push":
            from flexbiped.sim.push import run_push

            cols, summary = run_push(cfg, controller, progress=tick)
        else:
            from flexbiped.sim.walk import run_walk

            cols, summary, _ = run_walk(cfg, controller, progress=tick)
        return cols, summary, None
    from flexbiped.sim.render import record_run

    cols, summary, info = record_run(cfg, scenario, controller,
                                     folder / f"{scenario}_{controller}.mp4", tick,
                                     clip.seconds, clip.width, clip.height)
    info["file"] = Path(info["file"]).name
    info["poster"] = Path(info["poster"]).name if info.get("poster") else None
    return cols, summary, info


def push(cfg: Config, controller: str, folder: Path, tick: Tick,
         clip: ClipSpec | None = None) -> tuple[dict[str, Any], dict]:
    """The push experiment (Fig. 12) for one gain set; push_C.csv/.json (and the clip).

    Returns:
        (summary, columns for the overlay figure).
    """
    from flexbiped.log import write_csv, write_json

    cols, summary, info = _clip(cfg, "push", controller, folder, tick, clip)
    write_csv(folder / f"push_{controller}.csv", cols)
    write_json(folder / f"push_{controller}.json", summary)
    summary = {**summary, "clip": info,
               "files": [f"push_{controller}.csv", f"push_{controller}.json"]}
    return summary, {k: cols[k] for k in PUSH_PLOT_COLUMNS}


def walk(cfg: Config, controller: str, folder: Path, tick: Tick,
         clip: ClipSpec | None = None) -> tuple[dict[str, Any], dict]:
    """The walk (Figs. 13–14) for one gain set; walk_C.csv/.json (and the clip).

    Returns:
        (summary, columns for the overlay figures).
    """
    from flexbiped.log import write_csv, write_json
    from flexbiped.log.layouts import WALK_COLUMNS

    cols, summary, info = _clip(cfg, "walk", controller, folder, tick, clip)
    write_csv(folder / f"walk_{controller}.csv", {k: cols[k] for k in WALK_COLUMNS})
    write_json(folder / f"walk_{controller}.json", summary)
    summary = {**summary, "clip": info,
               "files": [f"walk_{controller}.csv", f"walk_{controller}.json"]}
    return summary, {k: cols[k] for k in WALK_PLOT_COLUMNS}


def overlay_figures(push_runs: dict[str, tuple[dict, dict]],
                    walk_runs: dict[str, tuple[dict, dict]], folder: Path) -> list[str]:
    """Figs. 12, 13, 14 with every controller overlaid (or stacked); ``{name: (cols,
    summary)}`` as the plotting functions take them. Returns the file names."""
    from flexbiped.analysis.plot_push import plot_push
    from flexbiped.analysis.plot_walk import (
        plot_walk_cog,
        plot_walk_cycles,
        plot_walk_lateral,
        plot_walk_zmp,
    )

    files = []
    if push_runs:
        files.append(plot_push(push_runs, folder / "push.png").name)
    if walk_runs:
        # The COG figure draws the command and the phase shading from its first run: put the
        # longest (a robot that did not fall) first so they cover the whole walk.
        longest = dict(sorted(walk_runs.items(), key=lambda kv: -len(kv[1][0]["t"])))
        files.append(plot_walk_cog(longest, folder / "walk_cog.png").name)
        files.append(plot_walk_zmp(walk_runs, folder / "walk_zmp.png").name)
        files.append(plot_walk_cycles(walk_runs, folder / "walk_cycles.png").name)
        files.append(plot_walk_lateral(longest, folder / "walk_lateral.png").name)
    return files

