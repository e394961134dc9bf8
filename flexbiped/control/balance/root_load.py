"""The root hinge's deflection as far as the root foot can carry it (``balance.root_load_bound``).

The lasers (and the IMU, through the rigid kinematics) measure the whole robot's pitch over
the root sole, Δθ_L: the passive hinge Δq *and* the root sole's own pitch on the floor. The
spring feed-forward (k_θ Δq into the root ankle motor) and the reaction force (21) (−K_g Δx_g,
Δx_g = ℓ tan Δq) want the hinge alone. While the root sole is flat the sole's share is its
rocking on the bushes (``belief.foot_rocking``, taken out by the estimator). When the sole
rolls onto its heel or toe edge it is not: the roll enters Δq one for one.

Measured (agile preset, 0.30 m at 0.533 s + 0.267 s, the lasers' estimate against the sim's
truth): in each late double support the rear (root) foot, carrying 100–150 N, rolls onto its
heel by 20–55 mrad (COP on the heel bushes); the estimate reads −33 … −37 mm where the hinge
holds −9 … −11 mm, the error ≈ ℓ × the sole's pitch. The feed-forward then puts
k_θ Δq ≈ −35 N m (toe up) on the rear ankle, where the hinge carries ≈ −9 N m and the foot can
hold F_z · l_heel ≈ 10 N m: the surplus rolls the foot further, which the lasers read as more
deflection — a positive feedback through the sole's roll, after which the ankle loop chatters
(contact forces 0–1400 N at ~10 Hz, torques at their limits) from the next lift-off on.

The bound: the foot below the hinge is light (1.5 kg of 35), so the hinge torque is the moment
of the foot's contact forces about the hinge axis, k_θ Δq = Σ f_z,i x_i (+ the friction
forces' moment over the hinge height, and the foot's weight, both left out), with the contact
points x_i between the heel bushes at −l_h and the toe bushes at +l_t (the design's bush
centres, ``model.biped.bush_offsets``). So

    −F_root l_h ≤ k_θ Δq ≤ F_root l_t,

F_root the root foot's normal load. A reading beyond it is the sole's roll, not the spring. In
single support F_root = M g (the design's weight: Δq within −0.054 … +0.082 rad, never reached
in the walks here); in double support F_root = M g − F̂_front, the front foot's load from its
joint DOBs (the walker's ``_front_load``). As the load leaves the rear foot the bound closes,
and the feed-forward and the reaction force leave the rear hinge with it — the reaction
force's default fade-out in double support (``controller.reaction_in_double_support`` off),
now by the measured load instead of by the phase.
"""

from __future__ import annotations

import math


class RootLoadBound:
    """Bounds on the root hinge's deflection from the root foot's load.

    Args:
        k_theta: the hinge stiffness of the belief [N m/rad].
        heel: the heel contact points behind the hinge axis, l_h > 0 [m].
        toe: the toe contact points ahead of it, l_t > 0 [m].
        weight: the robot's weight from the design masses, M g [N].
        ell: the pendulum length ℓ of eq. (4) [m].
    """

    def __init__(self, k_theta: float, heel: float, toe: float, weight: float, ell: float):
        self.k_theta, self.heel, self.toe = k_theta, heel, toe
        self.weight, self.ell = weight, ell
        #: the root foot's normal load [N] (the walker sets it each period)
        self.root_load = weight
        #: periods in which a bound was active (telemetry)
        self.active = 0

    def limits(self) -> tuple[float, float]:
        """(Δq_min, Δq_max) [rad] for the current :attr:`root_load`."""
        f = min(max(self.root_load, 0.0), self.weight)
        return -f * self.heel / self.k_theta, f * self.toe / self.k_theta

    def deflection(self, dq: float, dx: float) -> tuple[float, float]:
        """(Δq, Δx_g) [rad, m] bounded to what the root foot carries (eq. 4: Δx_g = ℓ tan Δq
        at the bound; inside it both pass unchanged)."""
        lo, hi = self.limits()
        if dq < lo:
            self.active += 1
            return lo, self.ell * math.tan(lo)
        if dq > hi:
            self.active += 1
            return hi, self.ell * math.tan(hi)
        return dq, dx
