"""The landed foot's roll finds the ground in double support (``balance.landing_compliance``;
issue 16, rough ground).

Why (traced on ``rough:0.01@0.4``, seed 0, gravity-aware, 1 ms; the sim's truth, for the
notes only): the second landing (right sole at x = 0.373 m) has its four bushes over ground at
+0.9 (toe-inner), −5.5 (toe-outer), 0, 0 mm (heel): no plane holds all four, a rigid sole
stands on one of two tripods, A (toe-inner, heel-inner, heel-outer: level) or C (toe-inner,
toe-outer, heel-outer: rolled 0.064 rad inner-up, pitched 0.028 toe-down), and rocks from one
to the other by 0.072 rad about the diagonal heel-outer–toe-inner when its centre of pressure
crosses it. It landed on the toe-inner bush alone (COP +120, +51 mm, after 0.17 s of double
support at 0 N), settled on A, and as the weight came onto it (4.48–4.60 s) rocked to C — with
the stiff leg holding the sole to the body the whole robot rolled with it: sole roll 0.024 →
0.069 rad at lift-off, true COG −84 mm at −0.33 m/s where the level walk has −58 mm at
−0.21 m/s; the true DCM (≈ −163 mm) lay 28 mm beyond the sole's outer edge (−135 mm) at
lift-off, and the robot rolled over that edge in the next single support (roll 0.2 rad at
5.0 s, fall at 5.5 s). The encoders see none of it (the roll is in the contact, not in a
joint): the stabilizer's DCM read −105 mm.

The law: in double support the non-root (landed) ankle's roll target moves by δ (sole roll,
left side up +) at δ̇ = e / b, e = F̂_z (y − clip(y, −w_c, w_c)), y = τ̂_roll / F̂_z the
DOB's lateral centre of pressure of the landed sole and w_c = ``DEAD_FRACTION`` of the bushes'
half spacing w: only a sole whose load sits on one edge (the other side's bushes in the air:
|y| ≥ w_c) turns, toward its ground, until its other side touches and y comes back inside —
the sole turns, not the body, and the roll it took stays in the ankle joint, where the
encoders (and the COG law) see it. F̂_z = −(J_fᵀ)⁺ τ̂ less the free leg's own, and τ̂_roll
less the free leg's, both from the swing's middle (as ``FrontFoot.measure_load``).

The rate: an edge carries at most e_max = F̂_z (w − w_c); the sole must turn onto its ground
faster than the body would roll with it (0.2 rad/s measured above) but its ankle posture
servo (K_p = 4900 s⁻², 70 rad/s, ``controller.null_Kp``) must follow: b = e_max / ω_turn
with ω_turn = ``TURN_RATE`` = 0.5 rad/s at the weight W: b = W (w − w_c) / 0.5, and the rate
is bounded by it (an estimate beyond the bushes — F_y h, noise — counts as on the edge: an
unbounded rate rocked a sole standing on its toe from corner to corner on the −5° ramp).
When the other side touches, y leaves the dead band and δ stops within one servo lag
(0.5 rad/s / 70 rad/s ≈ 7 mrad, under 1 mm at the sole's edge): no loop closes through the
stiff bushes. |δ| ≤ ``LIMIT`` (the ground's ±1 cm over the 0.1 m bush spacing); δ returns to
0 at the root switch (the landed sole is the new root; the new swing sole starts on its
ground). F_y h (the lateral force times the roll axis' height) enters τ̂_roll as a COP error:
≈ 35 N × 0.06 m ≈ 2 N m, 6 mm at 330 N. The DOB's COP reads the truth's sign reversed (the
roll load torque is −F_z y; measured: −45 mm for +50 mm on the level floor), ``sign``.

With it (``GATE_TILT``) the controller's ``lateral_tilt_compensation`` — the y command moved
by −z_g tan(roll) of the whole robot, for a sole tipping on its edge (``params.controller``,
empirical) — acts only by the root sole's share on its edge (:meth:`edge_share`): a sole the
law has put on its ground tips on no edge, and on tilted ground (the second landing above
stands on C, 0.064 rad) the compensation took the ground's tilt for a tip and moved the COG
command 20 mm (its bound) outward, over the edge. Without the gate, the law alone: the −5°
ramp fell on every seed at 1 ms; the compensation off altogether (``controller.
lateral_tilt_compensation=false``, with the law): level and ±2 cm walk, −5° falls at
7.6–7.9 s on every seed; the compensation off without the law: the level walk falls
(7.8–7.9 s at 0 ms).

Measured (``examples/terrain_cases.py --stabilizer --ground-estimator torque --set
balance.terrain_swing=true [--set balance.landing_compliance=true] --set sim.seed=N``, N =
0–3 — the seed also draws the heightfield —, 8 steps, gravity-aware; travel or fall time;
delay 0 / 1 ms):

=================  ======================================  =================================
case               off (the default)                       on
=================  ======================================  =================================
flat  0 ms         98.1 % on each seed                     99.0 % on each
flat  1 ms         98.3–98.7 %                             99.1 % on each
−5°@0.4  0 ms      103.0–103.1 %                           104.2–105.2 %
−5°@0.4  1 ms      103.1 %                                 103.3, 103.3 %, falls 7.78, 7.92 s
±2 cm@0.77  0 ms   98.4–99.1 %                             99.8 % on each
±2 cm@0.77  1 ms   98.4–99.7 %                             99.7–99.9 %
rough@0.4  0 ms    falls 5.50 / 6.65 / 5.20 / 8.30 s       8.33 / 6.95 / 7.71 / 11.65 s
rough@0.4  1 ms    falls 5.51 / 6.69 / 5.20 / 8.71 s       6.34 / 7.32 / 7.75 / 11.36 s
rough@0.77 0 ms    falls 9.14 / 9.43 / 9.14 / 7.78 s       9.05 / 9.23 / 9.31 / 9.56 s
rough@0.77 1 ms    falls 9.12 / 9.44 / 9.04 / 7.84 s       9.04 / 9.19 / 9.05 / 9.07 s
=================  ======================================  =================================

+5°@0.4 and ±2 cm@0.4 fall off and on (on: 6.71–6.77 s, 5.48–5.55 s, 5.82–5.84 s; off:
7.05–7.17, 5.53–5.54, 5.75–5.77 s). Δx_g error RMS on the level floor 1.49–1.60 mm (off
1.73–2.16). The level walk changes (the landed soles no longer stand on their outer edge at
lift-off: rolled 0.021–0.027 rad off, 0.007–0.008 on, ``tests/test_rough_landing.py``; the
law alone, before the gate, cut the peak lateral COG excursion of the next support from −81
to −73 mm), so the option is off by default; −5° at 1 ms falls for two seeds of four
(sagittal: the support sole tips over its toe, 0.15 → 0.5 rad, as the ramp's walk does with
the compensation off), and no rough walk reaches the plan's end standing.

The hand-written driver (``examples/run_controller_loop.py --scenario walk --json --stabilizer
--terrain T --set controller.ground_estimator=torque --set balance.terrain_swing=true [--set
balance.landing_compliance=true] --seed N``, N = 0–3), off → on: level 99.0–99.9 % → 99.0–99.1
%; ±2 cm@0.77 walk (101.0–101.8 %); −5°@0.4 walks 104.5–104.6 % → falls on every seed
(7.63, 7.71, 7.84, 9.28 s); rough@0.4 falls 5.51 / 7.19 / 5.20 / 7.14 s → 6.32 / 7.08 / 8.20 /
11.71 s; rough@0.77 9.12 / 9.11 / 9.00 / 7.84 s → 9.04 / 9.40 / 8.99 / 9.31 s. Where it still
falls (rough@0.4 seed 0): the landed sole rocks onto its outer tripod at the lift-off itself,
when the law has stopped (δ reached 0.01 rad only: the COP was inside the dead band until
then); the root sole then spends its single support on its outer edge, the COG 40 mm outside
the ankle, and the gate, seeing the edge, lets the compensation follow the tilt outward again.

Also measured on the rough cases and dropped (seeds 0–3, 0.4 / 0.77 m): ``balance.zmp_margin``
0.02 → 0.04 changes nothing, bit for bit — the stabilizer's ZMP limits never bind (at the
lift-off above its ZMP sat at the ankle, −86 mm, the true COP on the edge, −134 mm: the COP
comes from the stiff y law, not from the limits), so shrinking them to the supporting bushes
cannot act; a COG lean z_g tan δ held over the landed sole after the root switch: the level
walk falls (7.3–7.6 s; δ is the body's roll on the old root, not the ground's);
``balance.terrain_lean`` with the law: earlier falls (5.75 s for 5.99 s at seed 0);
``gait.double_support_load`` is overwritten by the terrain swing's double-support height
(``TerrainWalk.fill``) — re-added after it (an experiment in the walker): the front foot lands
20 ms earlier, level 99.4 % (Δx_g error 1.16 mm), rough still falls (5.57–8.18 s);
``balance.step_adaptation``: 5.23–9.68 s; ``balance.dcm_phases = "both"``: earlier falls.

Nothing here reads the simulator: the DOB torques, the rigid Jacobian, design data.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from flexbiped.control.controller import Controller

#: The dead band's share of the bushes' half spacing w: |y| < DEAD_FRACTION w carries no turn.
DEAD_FRACTION = 0.8
#: The sole's turn rate on one edge under the whole weight [rad/s] (b = W w (1 − f) / rate).
TURN_RATE = 0.5
#: Bound of the roll offset [rad] (±1 cm of ground over the 0.1 m bush spacing).
LIMIT = 0.1
#: The least load [N] the landed sole's COP is read at.
LOAD_MIN = 30.0
#: The controller's lateral tilt compensation acts only by the root sole's share on its edge
#: (:meth:`LandingCompliance.edge_share`).
GATE_TILT = True
#: Index of the ankle roll in ``Controller.swing_load_torques`` (hip yaw … ankle roll).
_ROLL = 5


class LandingCompliance:
    """The landed ankle's roll offset δ [rad] (sole roll, left side up +) in double support.

    Args:
        controller: the whole-body controller (its non-root DOB torques and J_f are read; its
            ``swing_roll`` written).
        dt: control period [s].
        start: standing time before the pattern [s].
        half_spacing: the bushes' lateral half spacing w [m] (design data).
        weight: the robot's weight W [N] (design masses).
        sign: +1 or −1, the DOB roll torque's sign against the COP's +y (see :meth:`cop_y`).

    Attributes:
        delta: the roll offset the last :meth:`update` asked [rad].
        y: the landed sole's lateral COP estimate [m] (NaN below ``LOAD_MIN``).
        fz: its load estimate [N].
    """

    def __init__(self, controller: Controller, dt: float, start: float, half_spacing: float,
                 weight: float, sign: float = -1.0) -> None:
        self.c = controller
        self.dt, self.start = dt, start
        self.w = half_spacing
        self.w_c = DEAD_FRACTION * half_spacing
        self.b = weight * (half_spacing - self.w_c) / TURN_RATE
        self.weight = weight
        self.sign = sign
        self.delta = 0.0
        self.y = math.nan
        self.fz = 0.0
        self._root = None
        self._base = None  # the free leg's (F_z, τ_roll), low-passed over the swing's middle
        self._alpha = -math.expm1(-10.0 * dt)

    def _wrench(self) -> tuple[float, float]:
        c = self.c
        tau = c.swing_load_torques()
        fz = -float(np.linalg.lstsq(c.kin.J_f[:, 6:12].T, tau, rcond=None)[0][2])
        return fz, float(tau[_ROLL])

    def update(self, t: float, ph, root_is_rear: bool) -> float:
        """One period: the offset δ [rad] for phase ``ph``; also written to the controller's
        ``swing_roll``. ``root_is_rear``: the controller's root is still the rear foot (the
        double support before the root switch)."""
        c = self.c
        if c.support != self._root:  # the root switched: the landed sole is the root now
            self._root = c.support
            self.delta = 0.0
        if ph.kind == "single":
            self.delta = 0.0
            self.y = math.nan
            tau = (t - self.start - ph.t0) / (ph.t1 - ph.t0)
            if 0.3 <= tau <= 0.8:
                fz, tr = self._wrench()
                if self._base is None:
                    self._base = [fz, tr]
                else:
                    self._base[0] += self._alpha * (fz - self._base[0])
                    self._base[1] += self._alpha * (tr - self._base[1])
        elif not root_is_rear or self._base is None:
            self.delta = 0.0
            self.fz = 0.0  # no landed foot to subtract from the root's load (edge_share)
        else:
            fz, tr = self._wrench()
            fz -= self._base[0]
            tr -= self._base[1]
            self.fz = fz
            if fz < LOAD_MIN:
                self.y = math.nan
            else:
                y = self.sign * tr / fz
                self.y = y
                y = min(max(y, -self.w), self.w)  # (no COP beyond the bushes: F_y h, noise)
                e = fz * (y - min(max(y, -self.w_c), self.w_c))
                rate = min(max(e / self.b, -TURN_RATE), TURN_RATE)
                self.delta = min(max(self.delta + self.dt * rate, -LIMIT), LIMIT)
        c.swing_roll = self.delta
        if GATE_TILT:
            c.lateral_tilt_gate = self.edge_share(ph)
        return self.delta

    def edge_share(self, ph) -> float:
        """How far the root sole's DOB COP sits on its lateral edge, 0…1: 0 inside the dead
        band w_c, 1 at the bushes (w); the controller's ``lateral_tilt_compensation`` acts by
        that share (``GATE_TILT``). The root carries the weight W in single support, W less
        the landed sole's F̂_z in double support."""
        c = self.c
        tau = float(c.load_torques()[c._perm[_ROLL]])
        fz = self.weight - (max(self.fz, 0.0) if ph.kind == "double" else 0.0)
        y = abs(tau) / max(fz, LOAD_MIN)
        return min(max((y - self.w_c) / (self.w - self.w_c), 0.0), 1.0)
