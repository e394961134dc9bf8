"""Names of the robot's joints, bodies and sites: the contract between model, sim and control.

Joint order within a leg is the paper's (Table I): hip yaw, hip roll, hip pitch, knee, ankle
pitch, ankle roll. The model's actuator order is the right leg then the left leg; the
controller re-orders support leg first.
"""

SIDES: tuple[str, str] = ("right", "left")
LEG_JOINTS: tuple[str, ...] = (
    "hip_yaw", "hip_roll", "hip_pitch", "knee", "ankle_pitch", "ankle_roll",
)
#: The 12 actuated joints in actuator order (right leg, then left leg).
ACTUATED_JOINTS: tuple[str, ...] = tuple(f"{s}_{j}" for s in SIDES for j in LEG_JOINTS)
#: The passive flexible ankle-pitch hinge of each leg.
FLEX_JOINTS: tuple[str, str] = ("right_ankle_flex", "left_ankle_flex")
#: Sole point of each foot: on the floor plane directly below the ankle axes.
SOLE_SITES: tuple[str, str] = ("right_sole", "left_sole")
FOOT_BODIES: tuple[str, str] = ("right_foot", "left_foot")
LASER_SITES: tuple[str, str] = ("laser_left", "laser_right")
PELVIS = "pelvis"
FLOOR = "floor"
NOMINAL_KEY = "nominal"


def other(side: str) -> str:
    """The other leg's name."""
    return "left" if side == "right" else "right"
