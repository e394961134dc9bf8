"""Joint order of the controller: support leg first, then the swing leg (Table I, eq. 20).

The robot's actuator order is right leg then left leg (``flexbiped.model.names``); the paper
indexes joints support leg first. These permutations convert between the two.
"""

import numpy as np

#: Controller index -> actuator index, per support leg.
SUPPORT_FIRST: dict[str, np.ndarray] = {
    "right": np.arange(12),
    "left": np.r_[np.arange(6, 12), np.arange(0, 6)],
}
# Within a leg: 0 hip yaw, 1 hip roll, 2 hip pitch, 3 knee, 4 ankle pitch, 5 ankle roll.
HIP_YAW, HIP_ROLL, HIP_PITCH, KNEE, ANKLE_PITCH, ANKLE_ROLL = range(6)


def to_support_first(x_actuator: np.ndarray, support: str) -> np.ndarray:
    """Re-order a (12,) actuator-order vector to support-leg-first order."""
    return x_actuator[SUPPORT_FIRST[support]]


def to_actuator_order(x_controller: np.ndarray, support: str) -> np.ndarray:
    """Re-order a (12,) support-first vector back to actuator order."""
    out = np.empty_like(x_controller)
    out[SUPPORT_FIRST[support]] = x_controller
    return out
