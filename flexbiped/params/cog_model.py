"""The two-mass COG model of Fig. 4 / eq. (5) and the pendulum geometry around it."""

from pydantic import Field

from flexbiped.params.base import NonNegative, Positive, StrictModel


class CogModelParams(StrictModel):
    """Sagittal two-mass spring model of the COG (Fig. 4), as identified in eq. (5).

    Attributes:
        mass: M_g [kg], the mass the identification assumes (eq. 5).
        damping: D_g [N s/m] (eq. 5).
        stiffness: K_g [N/m] (eq. 5); it already contains the gravity softening of the body
            standing on the spring.
        z_g: COG height above the floor in the walking posture [m] (Sec. II, eq. 4, LIPM).
        pendulum_length: ℓ, COG height above the flexible ankle axis [m]; the lever of
            eq. (4) and the pendulum length of the gravity-aware design.
        gravity: g [m/s²].
    """

    mass: Positive = 30.0
    damping: NonNegative = 30.0
    stiffness: Positive = 1200.0
    z_g: Positive = 0.56
    pendulum_length: Positive = 0.50
    gravity: Positive = Field(default=9.81)
