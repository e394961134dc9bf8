"""Building a simulated robot, its controller and the loop from a Config."""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from flexbiped.control.controller import Controller
from flexbiped.control.gain_sets import gain_set
from flexbiped.model.biped import build_model
from flexbiped.params import Config
from flexbiped.sim.loop import ClosedLoop
from flexbiped.sim.sensors import SensorSuite
from flexbiped.sim.truth import GroundTruth


@dataclass
class Rig:
    """Everything one run needs: robot, state, controller, sensors, loop, ground truth."""

    cfg: Config
    model: mujoco.MjModel
    data: mujoco.MjData
    controller: Controller
    loop: ClosedLoop
    truth: GroundTruth


def build_rig(cfg: Config, controller_name: str, reference, qpos0: np.ndarray | None = None,
              calibrate: tuple[float, float] = (0.3, 1.0), walker=None) -> Rig:
    """Simulated robot (flexible, ``ankle_stiffness_scale`` applied) + a controller with its
    own rigid copy built from the unscaled parameters (its belief model).

    ``walker``: a callable ``(cfg, gains, ctrl_model) -> Walker``; the loop then drives the
    walker and ``Rig.controller`` is its whole-body controller (``reference`` unused)."""
    r = cfg.robot
    _, model = build_model(r, cfg.sensors.laser, cfg.belief.z_g, cfg.sim.timestep)
    _, ctrl_model = build_model(r.as_designed(), cfg.sensors.laser, cfg.belief.z_g,
                                cfg.sim.timestep)
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, 0)
    if qpos0 is not None:
        data.qpos[:] = qpos0
    mujoco.mj_forward(model, data)
    gains = gain_set(controller_name, cfg)
    if walker is not None:
        driven = walker(cfg, gains, ctrl_model)
        controller = driven.controller
    else:
        driven = controller = Controller(cfg, gains, reference, model=ctrl_model,
                                         calibrate=calibrate)
    sensors = SensorSuite(model, cfg.sensors, seed=cfg.sim.seed, dt=cfg.sim.control_period)
    loop = ClosedLoop(model, data, driven, sensors, cfg.sim.substeps,
                      cfg.sim.delay_periods)
    truth = GroundTruth(model)
    return Rig(cfg, model, data, controller, loop, truth)


def controller_report(rig: Rig) -> dict:
    """What every run's JSON summary states about its controller: the options in force, the
    belief it ran on, and the robot-grade counters (encoder readings held, joints left limp,
    reference samples off the clock grid)."""
    c = rig.controller
    ref = c.reference
    return {
        "options": c.options(),
        "belief": c.belief(),
        "encoder_hold_periods": c.encoder_holds,
        "limp_joints": sorted(c.limp_joints),
        "reference_jitter_count": getattr(ref, "jitter_count", 0),
    }
