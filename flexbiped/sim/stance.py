"""Single-leg stance on the right foot in the Fig. 2(a) posture: the start of Figs. 3 and 12.

The right sole stands at (0, −hip_width/2, 0); the COG is over it at z_g; the left sole is
lifted ``swing_lift`` beside it. The pelvis is level and both feet are flat; the flexible
hinges start unloaded (the COG is over the support hinge).
"""

from __future__ import annotations

import numpy as np

from flexbiped.control.reference import StanceReference
from flexbiped.model.biped import build_model
from flexbiped.model.posture import single_stance_qpos
from flexbiped.params import Config

SUPPORT = "right"


def single_stance(cfg: Config) -> tuple[np.ndarray, StanceReference]:
    """(initial qpos of the simulated robot, the reference that holds it)."""
    r = cfg.robot
    _, model = build_model(r, cfg.sensors.laser, cfg.belief.z_g, cfg.sim.timestep)
    w = r.hip_width
    sole = np.array([0.0, -w / 2, 0.0])
    lift = cfg.push.swing_lift
    q0 = single_stance_qpos(model, SUPPORT, cfg.belief.z_g, lift, sole, w)
    ref = StanceReference(SUPPORT, sole, [0.0, -w / 2, cfg.belief.z_g],
                          [0.0, w / 2, lift], phase="single")
    return q0, ref
