"""What the controller tracks: a time-indexed task reference (the walking pattern or a stance).

Any object with ``sample(t) -> sample`` works, where the sample has the attributes of
:class:`ReferenceSample` (``flexbiped.pattern.WalkingPattern`` provides them). Positions are in
the world frame; the controller moves them into the support-foot frame with the support
footprint ``support_pos`` (feet do not yaw in these gaits).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


def _z3() -> np.ndarray:
    return np.zeros(3)


@dataclass(frozen=True)
class ReferenceSample:
    """One instant of a task reference (world frame, SI units).

    Attributes:
        t: time [s]. phase: 'single' | 'double'. support: the kinematic root, 'right' | 'left'.
        com_pos, com_vel, com_acc: (3,) commanded COG (x_cmd …) [m, m/s, m/s²].
        swing_pos, swing_vel, swing_acc: (3,) commanded sole point of the non-root foot.
        support_pos: (3,) sole point of the root foot (its footprint).
    """

    t: float
    phase: str
    support: str
    com_pos: np.ndarray
    com_vel: np.ndarray = field(default_factory=_z3)
    com_acc: np.ndarray = field(default_factory=_z3)
    swing_pos: np.ndarray = field(default_factory=_z3)
    swing_vel: np.ndarray = field(default_factory=_z3)
    swing_acc: np.ndarray = field(default_factory=_z3)
    support_pos: np.ndarray = field(default_factory=_z3)


class StanceReference:
    """Hold a fixed posture: COG and the other sole at fixed world positions.

    Args:
        support: root foot. support_pos, com_pos, swing_pos: (3,) world positions [m].
        phase: 'single' (other foot in the air) or 'double'.
    """

    def __init__(self, support: str, support_pos, com_pos, swing_pos, phase: str = "single"):
        self._s = ReferenceSample(
            t=0.0, phase=phase, support=support, com_pos=np.asarray(com_pos, float),
            swing_pos=np.asarray(swing_pos, float), support_pos=np.asarray(support_pos, float),
        )

    def sample(self, t: float) -> ReferenceSample:
        return self._s
