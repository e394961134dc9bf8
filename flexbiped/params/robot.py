"""Robot parameters: the 12-DOF biped with flexible ankles of Sec. II / V-B.

All lengths in metres, masses in kilograms, torques in N m, angles in radians.
"""

from pydantic import Field, model_validator

from flexbiped.params.base import Finite, NonNegative, Positive, StrictModel


class RobotParams(StrictModel):
    """Geometry, masses, motors, ankle flexibility and contacts of the simulated biped.

    The chain of one leg, pelvis to floor: hip yaw (z), hip roll (x), hip pitch (y) meeting at
    the hip point; thigh; knee (y); shank; ankle pitch (y) and ankle roll (x) meeting at the
    ankle point ``ankle_height`` above the sole; a short bracket; the passive flexible pitch
    hinge ``hinge_height`` above the sole (spring ``ankle_stiffness``, damper
    ``ankle_damping``); the foot standing on four rubber bushes.

    Attributes:
        torso_mass: pelvis + upper body + sensor bracket [kg].
        torso_com_height: torso COM above the hip point [m].
        torso_size: half extents of the torso box (x, y, z) [m].
        hip_yaw_mass, hip_roll_mass, thigh_mass, shank_mass, ankle_mass, bracket_mass,
            foot_mass: link masses [kg] (per leg).
        hip_width: y distance between the two hip points [m].
        thigh_length, shank_length: hip-knee and knee-ankle distances [m].
        ankle_height: ankle point above the sole [m].
        hinge_height: passive flexible hinge above the sole [m].
        foot_length, foot_width: sole size [m]; heel_length: hinge to heel [m].
        ankle_stiffness: k_θ of the passive hinge [N m/rad].
        ankle_damping: c_θ of the passive hinge [N m s/rad].
        ankle_stiffness_scale: multiplies k_θ in the simulated robot only (model mismatch;
            the controller keeps its belief).
        ankle_damping_scale: multiplies c_θ in the simulated robot only (model mismatch).
        payload_mass: extra mass fixed to the pelvis of the simulated robot only, at the
            torso COM [kg] (model mismatch: the controller's rigid model does not have it).
        laser_mount_pitch_error: pitch error of the laser bracket in the simulated robot only
            [rad], positive tilting the beams forward (model mismatch: the controller
            believes the designed mount).
        armature: reflected rotor inertia of each actuated joint [kg m²].
        joint_friction: Coulomb friction of each actuated joint [N m].
        joint_damping: viscous friction of each actuated joint [N m s/rad].
        torque_limit_*: motor torque limits per joint type [N m].
        bush_radius: radius of the sphere bushes [m].
        bush_timeconst, bush_dampratio: MuJoCo solref of the bush contacts [s, -].
        friction: floor friction coefficient.
    """

    torso_mass: Positive = 19.0
    torso_com_height: Finite = 0.10
    torso_size: list[Positive] = Field(default_factory=lambda: [0.10, 0.14, 0.15])
    hip_yaw_mass: Positive = 0.5
    hip_roll_mass: Positive = 0.5
    thigh_mass: Positive = 3.0
    shank_mass: Positive = 2.0
    ankle_mass: Positive = 0.3
    bracket_mass: Positive = 0.2
    foot_mass: Positive = 1.5
    hip_width: Positive = Field(default=0.16, le=0.6)
    thigh_length: Positive = 0.40
    shank_length: Positive = 0.40
    ankle_height: Positive = 0.095
    hinge_height: Positive = 0.06
    foot_length: Positive = 0.22
    foot_width: Positive = 0.12
    heel_length: Positive = 0.09
    ankle_stiffness: Positive = 650.0
    ankle_damping: NonNegative = 10.3
    ankle_stiffness_scale: Positive = Field(default=1.0, le=10.0)
    ankle_damping_scale: NonNegative = Field(default=1.0, le=100.0)
    payload_mass: NonNegative = Field(default=0.0, le=100.0)
    laser_mount_pitch_error: Finite = Field(default=0.0, ge=-0.2, le=0.2)
    armature: NonNegative = 0.15
    joint_friction: NonNegative = 0.3
    joint_damping: NonNegative = 0.3
    torque_limit_hip_yaw: Positive = 80.0
    torque_limit_hip_roll: Positive = 200.0
    torque_limit_hip_pitch: Positive = 200.0
    torque_limit_knee: Positive = 250.0
    torque_limit_ankle_pitch: Positive = 200.0
    torque_limit_ankle_roll: Positive = 150.0
    bush_radius: Positive = 0.008
    bush_timeconst: Positive = 0.005
    bush_dampratio: Positive = 1.0
    friction: Positive = 1.0

    @model_validator(mode="after")
    def _check(self) -> "RobotParams":
        if len(self.torso_size) != 3:
            raise ValueError("torso_size needs 3 half extents (x, y, z)")
        if self.hinge_height >= self.ankle_height:
            raise ValueError(
                f"hinge_height ({self.hinge_height}) must be below ankle_height "
                f"({self.ankle_height})"
            )
        if self.hinge_height <= 2 * self.bush_radius:
            raise ValueError("hinge_height must be above the bushes (2 * bush_radius)")
        if not 0 < self.heel_length < self.foot_length:
            raise ValueError(
                f"heel_length ({self.heel_length}) must lie in (0, foot_length)"
            )
        return self

    def as_designed(self) -> "RobotParams":
        """The robot as its design data say: every world-only mismatch at nominal. The
        controller's rigid model is built from this, never from the mismatched world."""
        return self.model_copy(update={"ankle_stiffness_scale": 1.0, "ankle_damping_scale": 1.0,
                                       "payload_mass": 0.0, "laser_mount_pitch_error": 0.0})

    @property
    def total_mass(self) -> float:
        """Total mass [kg]."""
        leg = (
            self.hip_yaw_mass + self.hip_roll_mass + self.thigh_mass + self.shank_mass
            + self.ankle_mass + self.bracket_mass + self.foot_mass
        )
        return self.torso_mass + 2 * leg

    @property
    def hip_height_upright(self) -> float:
        """Hip point above the floor with straight legs [m]."""
        return self.thigh_length + self.shank_length + self.ankle_height
