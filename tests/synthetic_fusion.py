"""A fused estimator on synthetic signals (shared by the fusion tests): the design robot's
belief and sensors, a period of 1 ms, and the rigid kinematics' vectors of a body standing
straight over its hinge with both beams pointing straight down."""

from __future__ import annotations

import numpy as np

from flexbiped.control.estimation.fusion import DeflectionFusion
from flexbiped.model.biped import build_model
from flexbiped.params import Config

DT = 0.001
CFG = Config()
B = CFG.belief
_, MODEL = build_model(CFG.robot.as_designed(), CFG.sensors.laser, B.z_g, CFG.sim.timestep)
SRC_X, SRC_Z, HALF = 0.44, 0.63, 0.205  # rigid beam sources [m] (straight down)


def new_fusion(monitor_hold: float = 0.0) -> DeflectionFusion:
    """The estimator as the controller builds it (0.41 m beam spacing, 50 ms hold)."""
    return DeflectionFusion(DT, 0.41, B.pendulum_length, B, CFG.sensors.imu,
                            CFG.sensors.laser, MODEL, CFG.controller.laser_gate, 0.05,
                            monitor_hold=monitor_hold)


def design_vectors() -> np.ndarray:
    """(9, 3) ``SupportKinematics.vectors`` rows: swing foot, COG, beam sources, beams."""
    V = np.zeros((9, 3))
    V[0], V[1] = (0.0, 0.2, 0.0), (0.0, 0.0, 0.56)
    V[2:4] = ((SRC_X, HALF, SRC_Z), (SRC_X, -HALF, SRC_Z))
    V[4:6] = (0.0, 0.0, -1.0)
    return V
