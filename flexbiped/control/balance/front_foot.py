"""The non-root foot's height on the real floor: the laws that correct its target for what
the rigid model does not see (the lean the lasers measure, the load the joint DOBs measure).

The controller's rigid model puts the floor in the support (root) sole's plane. The robot
leans on the root's hinge and rolls on its sole's edge, which the encoders cannot see: the
floor under a sole r ahead of the root is r · tilt off the model's. The walker
(``control.walker``, in its reference fill) asks :class:`FrontFoot` for the non-root sole's
height offset, one law per period, in this order of precedence:

* ``gait.double_support_load`` (:meth:`FrontFoot.load_dz`): in double support the front foot
  carries the plan's share of the weight (added to the laws below);
* ``gait.landing_lean`` (:meth:`FrontFoot.lean_dz`): the target follows the lean down, in
  double support and (``"swing"``) over the swing's second half;
* else, with the stabilizer's ``balance.swing_tilt_compensation``, in single support
  (:meth:`FrontFoot.swing_tilt`): the swing height follows the forward tilt up, and with
  ``gait.swing_follows_lean`` the backward lean down (:meth:`FrontFoot.swing_down_dz`);
* else, with ``balance.front_foot_follows_lean``, in double support
  (:meth:`FrontFoot.follow_lean`): the front foot follows the backward lean down, bounded
  (:meth:`FrontFoot.lean_bound`, with ``balance.front_lean_by_root_load`` by the root's
  load).

The front sole's load (:meth:`FrontFoot.measure_load`) is the DOBs' estimate of its normal
force. Everything is off by default but the two stabilizer laws (on with
``balance.dcm_feedback``; ``params.balance``). Nothing here reads the simulator.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from flexbiped.control.controller import Controller

#: The double-support load law's damping b [N s/m] (:meth:`FrontFoot.load_dz`): a 100 N load
#: error moves the front foot by 50 mm/s.
LOAD_DAMPING = 2000.0
#: The least load [N] the law asks of the front foot in double support (contact at once).
LOAD_MIN = 0.0


class FrontFoot:
    """The non-root sole's height offset [m] for the measured lean and load (module notes).

    Args:
        controller: the whole-body controller the walker owns (its laser deflections Δx_g,
            β Δy, root origin, heading, kinematics and DOB torques are read).
        dt: control period [s].
        start: standing time before the pattern starts [s] (pattern time = t − start).
        ell, z_g: the belief's pendulum length and COG height [m].
        mass, gravity, k_theta: the belief's mass [kg], gravity [m/s²] and ankle hinge
            stiffness [N m/rad] (:attr:`tilt_hinge`).
        heel: the sole's length behind the ankle [m] (design data).
        sole_roll: ``balance.front_foot_sole_roll`` [rad].
        weight: the robot's weight [N] (design masses).
        lean_by_load: ``balance.front_lean_by_root_load`` in force (:meth:`lean_bound`).
        lean_swing: ``gait.landing_lean == "swing"`` (:meth:`lean_dz`).
        swing_down: ``gait.swing_follows_lean`` in force (:meth:`swing_tilt`).

    Attributes:
        tilt_hinge: the hinge's lean with the weight on the heel edge [rad], the spring
            torque k_θ Δq against M g heel (belief: −0.059).
        tilt_min: the largest backward lean the front foot follows down [rad]:
            :attr:`tilt_hinge` plus the rear sole's roll onto its heel, ``sole_roll``
            (``params.balance``).
    """

    def __init__(self, controller: Controller, dt: float, start: float, ell: float,
                 z_g: float, mass: float, gravity: float, k_theta: float, heel: float,
                 sole_roll: float, weight: float, lean_by_load: bool, lean_swing: bool,
                 swing_down: bool) -> None:
        self.c = controller
        self.dt, self.start = dt, start
        self._ell, self._z_g = ell, z_g
        self.tilt_hinge = -mass * gravity * heel / k_theta
        self.tilt_min = self.tilt_hinge - sole_roll
        self._sole_roll = sole_roll
        self._weight = weight
        self._lean_by_load = lean_by_load
        self._lean_swing = lean_swing
        self._swing_down = swing_down
        self._fz_base = None  # the free swing leg's own F̂_z [N] (low-passed in single support)
        self._fz = 0.0  # the front sole's measured load F̂_z − base [N] (low-passed)
        self._z_load = 0.0  # the front foot's height offset of the load law [m]
        self._alpha_base = -math.expm1(-10.0 * dt)
        self._alpha_fz = -math.expm1(-50.0 * dt)

    def swing_tilt(self, t: float, ph, buf: np.ndarray) -> None:
        """The swing height in ``buf`` (``LiveSample._buf``; single support) raised by the
        forward tilt (``balance.swing_tilt_compensation``) and, with ``swing_down``, lowered
        by the backward lean (:meth:`swing_down_dz`).

        The whole robot tilts on the support hinge (and rolls on the sole's edge) by what the
        lasers see and the rigid model does not: a swing foot r ahead of the support sole, in
        the tilt's direction, is lower than the model believes by r · tilt (a forward push
        landed the swing foot early, 0.1 m short of its adapted target, and the robot fell
        back). The swing height follows the floor, up by at most 50 mm."""
        c = self.c
        ox, oy, _ = c.origin.tolist()
        tilt_x = c.dx_g / self._ell  # hinge pitch [rad], Δx_g = ℓ Δq
        tilt_y = c.beta * c.dy_roll / self._z_g  # roll [rad] (eq. 1), as a lateral lean
        rx, ry = c.heading.to_support(buf.item(0) - ox, buf.item(1) - oy)  # (support axes)
        if self._swing_down:  # the backward lean too, down (``swing_down_dz``)
            dz = min(max(max(tilt_x, 0.0) * rx + tilt_y * ry, 0.0), 0.05)
            buf[2] = buf.item(2) + dz + self.swing_down_dz(t, ph, tilt_x, rx)
        else:
            dz = tilt_x * rx + tilt_y * ry
            buf[2] = buf.item(2) + min(max(dz, 0.0), 0.05)  # (floats: no NumPy scalars)

    def follow_lean(self, ph, buf: np.ndarray) -> None:
        """The front foot's height in ``buf`` (double support) lowered by the backward lean
        (``balance.front_foot_follows_lean``), bounded by :meth:`lean_bound`.

        Double support: the front foot is held at its landing in the rear root's rigid frame;
        with the body leaning back on the rear hinge (Δx_g < 0, typically −8 to −15 mm at
        touchdown, −20 mm and more after a backward push) the floor under it is r · Δx_g/ℓ
        lower than that frame believes and the foot hovers (nominal walk: first 20 N
        0.03–0.23 s into the 0.4 s double support, no load at all over the first 0.2 s in
        three of seven; after a 10 N s backward push late in single support none in the whole
        double support). The front foot follows the floor down (never up: that would unload
        it), by at most the spring's lean with the weight on the heel edge, plus
        ``balance.front_foot_sole_roll`` of the rear sole's roll onto its heel
        (:attr:`tilt_min`; measured: lowering by the whole lean the lasers see, sole roll
        included, up to 3 or 5 cm changed none of nine push cases; with the lift-off held, a
        roll of 0.12 rad catches 10 N s backward late in single support and loses it early in
        single support: ``params.balance``)."""
        c = self.c
        tilt_x = c.dx_g / self._ell
        if tilt_x < 0.0:
            ox = c.origin.item(0)
            buf[2] = buf.item(2) + max(tilt_x, self.lean_bound(ph)) * (buf.item(0) - ox)

    def swing_down_dz(self, t: float, ph, tilt_x: float, rx: float) -> float:
        """The swing sole's height offset [m] (≤ 0) for the support hinge's backward lean
        (``gait.swing_follows_lean``): max(Δx_g/ℓ, :attr:`tilt_min`) · r for a sole r ahead
        of the support ankle, blended in over the swing's second half by the quintic
        smoothstep (0 at mid-swing, 1 at touchdown).

        Why: the rigid model's floor is the support sole's plane; with the body leaning back
        on the hinge by Δq the real floor r ahead is r Δq lower. At touchdown the double
        support's law (``balance.front_foot_follows_lean``, :meth:`follow_lean`) lowers the
        front foot by the same max(Δx_g/ℓ, bound) · r, so the target is continuous there;
        without this the swing target jumps down by it at touchdown and the foot, which
        reached the model's floor on time, hangs above the real one. Measured (agile preset,
        0.4 s + 0.2 s × 0.25 m, the sim's truth): the hinge leaned back from 0 to −24 mrad
        over the last 150 ms of each single support, the sole hung 5–7 mm above the floor at
        the planned touchdown and took its first 20 N 61–108 ms into the 200 ms double
        support; with this option 21–85 ms. The cells still fall, and the grid loses two
        cells (``examples/cadence_grid.py``): off in the preset."""
        if tilt_x >= 0.0 or rx <= 0.0:
            return 0.0
        tau = 2.0 * (t - self.start - ph.t0) / (ph.t1 - ph.t0) - 1.0  # 0 … 1: second half
        if tau <= 0.0:
            return 0.0
        tau = min(tau, 1.0)
        return max(tilt_x, self.tilt_min) * rx * tau * tau * tau * (
            10.0 + tau * (-15.0 + 6.0 * tau))

    def load_dz(self, ph, row: np.ndarray) -> float:
        """The front foot's height offset [m] that makes it carry the plan's share of the
        weight in double support (``gait.double_support_load``; ``row``: the plan's row this
        period, ``pattern.walking_pattern`` columns, its ZMP at 21, 22).

        The plan's ZMP moves from the rear ankle to the front one over the double support;
        the front sole should carry the share s = (p − r)·(f − r)/|f − r|² ∈ [0, 1] of the
        weight W (r, f the rear and front soles, p the plan's ZMP; W from the design
        masses). Measured without it (gravity-aware, 0.6 s + 0.2 s): the front foot stays in
        the air the whole double support and the rear foot lifts off still carrying
        170–560 N, which the swing law then drags (the feet slide). Its load is the DOB
        estimate F̂_z = −(J_fᵀ)⁺ τ̂_load (``estimation.touchdown``) minus the free leg's own
        (low-passed at 10 rad/s over the swing's middle), low-passed at 50 rad/s
        (:meth:`measure_load`); the offset integrates the load error, ż = (F̂_z − s W) / b,
        b = 2000 N s/m, within [−30, +5] mm; it is reset at each touchdown (the rigid
        model's floor).
        """
        c = self.c
        if ph.kind == "single":
            self._z_load = 0.0
            return 0.0
        if self._fz_base is None:
            return 0.0
        ox, oy, _ = c.origin.tolist()
        ux, uy = float(c.p_f[0]), float(c.p_f[1])  # rear → front sole (support axes)
        px, py = c.heading.to_support(row[21] - ox, row[22] - oy)  # rear → the plan's ZMP
        d2 = ux * ux + uy * uy
        share = 0.0 if d2 < 1e-6 else min(max((px * ux + py * uy) / d2, 0.0), 1.0)
        self._z_load += self.dt * (self._fz - max(share * self._weight, LOAD_MIN)) / LOAD_DAMPING
        self._z_load = min(max(self._z_load, -0.03), 0.005)
        return self._z_load

    def lean_bound(self, ph) -> float:
        """The largest backward lean [rad] (negative) the front foot follows down in double
        support: :attr:`tilt_min`, the hinge's lean with the weight on the heel edge, or
        with ``balance.front_lean_by_root_load`` the lean with the *root's* load on it,
        (M_g g l_h / k_θ) · F_root / (M g), F_root = M g − F̂_front (:meth:`measure_load`).

        Why: the lasers see the rear hinge's lean *and* the rear sole's roll on the floor, as
        one. For the hinge, following it is right (the front foot hovers by r Δq); a roll of
        the rear sole is then followed one for one: lowering the front foot on the floor by
        r θ rolls the rear sole by θ more, which the lasers add to the lean. The front foot's
        stiffness, which held the rear sole flat, is cancelled and the roll drifts to the
        bound. Measured (agile preset, 0.30 m at 0.533 s + 0.267 s, the sim's truth): in each
        late double support the rear sole rolled onto its heel by 30–55 mrad (COP on the
        heel bushes, the rear foot carrying 100–150 N), the estimate read −33 … −37 mm where
        the hinge held −9 … −11 mm (the error ≈ ℓ × the sole's pitch), and the front foot's
        target went 20–28 mm below its landing (up to 11 mm of it the load law's).

        The bound: the foot below the hinge is light (1.5 kg of 35), so the hinge's torque is
        the moment of the foot's contact forces about it, k_θ Δq ≥ −F_root l_h with F_root
        the root foot's normal load — a lean beyond it is the sole's roll, not the spring's.
        As the front foot takes the load (the joint DOBs' estimate) the bound closes: a front
        foot that carries the weight is on the floor and needs no lowering. Measured on the
        same cell (with ``gait.swing_level_rate``): the rear sole's worst heel roll in the
        double supports of steps 2–4 −60 → −37 mrad (over the whole walk −160 → −41), and the
        walk ends instead of falling at step 7; what is left of
        the roll comes with the COG law acting through a root foot that is losing its load
        (the workspace observer's estimate reached −5 m/s² there)."""
        if not self._lean_by_load or ph.kind != "double" or self._fz_base is None:
            return self.tilt_min
        share = 1.0 - min(max(self._fz, 0.0) / self._weight, 1.0)
        return share * self.tilt_hinge - self._sole_roll

    def measure_load(self, t: float, ph) -> None:
        """The non-root sole's measured normal load F̂_z − base [N] (:meth:`load_dz`,
        :meth:`lean_bound`): the DOB estimate F̂_z = −(J_fᵀ)⁺ τ̂_load
        (``estimation.touchdown``) minus the free swing leg's own (low-passed at 10 rad/s over
        the swing's middle, τ ∈ [0.3, 0.8]), low-passed at 50 rad/s in double support."""
        c = self.c
        if ph.kind == "single":
            tau = (t - self.start - ph.t0) / (ph.t1 - ph.t0)
            if 0.3 <= tau <= 0.8:
                f = -np.linalg.lstsq(c.kin.J_f[:, 6:12].T, c.swing_load_torques(),
                                     rcond=None)[0][2]
                self._fz_base = f if self._fz_base is None else \
                    self._fz_base + self._alpha_base * (f - self._fz_base)
                self._fz = 0.0
            return
        if self._fz_base is None:
            return
        f = -np.linalg.lstsq(c.kin.J_f[:, 6:12].T, c.swing_load_torques(), rcond=None)[0][2]
        self._fz += self._alpha_fz * (f - self._fz_base - self._fz)

    def lean_dz(self, t: float, ph, x: float, y: float) -> float:
        """The non-root sole's height correction [m] for the lean (``gait.landing_lean``).

        The whole robot above the support sole tilts by what the lasers see and the rigid
        model does not: pitch Δx_g / ℓ (eq. 4), roll β Δy / z_g (eq. 1). A sole at (x, y)
        [m, world], r = (x, y) − the support sole, is then r · tilt *higher* than the model
        believes when the body leans back or rolls away from it. Measured (gravity-aware,
        0.35 m steps at 0.8 s + 0.4 s, third touchdown): the front sole 23 mm above the floor
        at the planned touchdown, the model's 0 mm; the hinge lean −26 mrad (0.35 m × 26 mrad
        = 9 mm) and the rear sole rolled on its outer edge by 63 mrad (0.16 m × 63 mrad =
        10 mm; the lasers' roll: 63 mrad). The target moves down by r · tilt (the pitch
        bounded by the lean the heel can carry, :attr:`tilt_min`; at most 30 mm), never up:
        the lasers' deflection jumps by +15 mm when the front foot nears a beam at 0.35 m
        steps (the true lean does not), and up would unload a foot on the floor. In double
        support always (the front foot follows the floor down); with ``"swing"`` also ramped
        in over the swing's second half (a quintic smoothstep, full at touchdown, zero at
        lift-off).
        """
        c = self.c
        ox, oy, _ = c.origin.tolist()
        tilt_x = max(c.dx_g / self._ell, self.tilt_min)
        tilt_y = c.beta * c.dy_roll / self._z_g
        rx, ry = c.heading.to_support(x - ox, y - oy)  # (support axes)
        dz = min(max(tilt_x * rx + tilt_y * ry, -0.03), 0.0)
        if ph.kind == "double":
            return dz
        if not self._lean_swing:
            return 0.0
        tau = 2.0 * (t - self.start - ph.t0) / (ph.t1 - ph.t0) - 1.0  # 0 … 1: second half
        if tau <= 0.0:
            return 0.0
        tau = min(tau, 1.0)
        return dz * tau * tau * tau * (10.0 + tau * (-15.0 + 6.0 * tau))
