"""The LIPM walking pattern of Sec. IV-C / Fig. 8, as issue 2 reads the paper's gait.

Timeline (``gait`` = :class:`~flexbiped.params.GaitParams`):

- t = 0: at rest, both feet side by side at x = 0 (y = ±step_width/2), COG midway (x = y = 0).
- Initial double support (``first_double_support``, 1.2 s) moving the COG onto the first
  support foot (``first_support``, right).
- N steps (``steps``): single support (``single_support``, 0.8 s) while the other foot swings,
  then double support (``double_support``, 0.4 s); after the last step a final double support
  (``final_double_support``) brings the COG to rest midway (x and y) between the last two
  footprints. Duration = T_d0 + N T_s + (N - 1) T_d + T_df (11.6 s for the defaults).
- Footprints: the two initial ones, then landings at x = first_step_length,
  first_step_length + step_length, ... (consecutive footprints ``step_length`` apart).

COG (world frame, z = z_g constant):

- Single support: the closed-form LIPM (eq. 31) with the ZMP exactly at the support ankle,
  written about mid single support, q = p + c cosh ωτ + (d/ω) sinh ωτ, ω = sqrt(g/z_g).
  Eq. (30) applied to it returns the ankle p.
- Double support: quintics meeting position, velocity and acceleration at both ends (C²).
- **Our choice of the single-support constants (c, d)**, per axis:

  - x: all of them minimise the squared jerk ∫ (d³x_g/dt³)² dt over the whole walk, a small
    linear least-squares problem solved once (the constants enter every phase linearly). The
    regular steps (from the third on; the second follows the half first step) come out
    symmetric: the COG passes over the ankle at mid single support (|c| < 0.1 mm for the
    defaults, d ≈ 0.095 m/s); the first and last single supports adapt so that the COG
    leaves and returns to rest without moving backward (minimising ∫ ẍ_g² instead made it
    back up by 2 mm at the start).
  - y (cosh functions): in the regular steps 2..N-1 the COG swings symmetrically about mid
    single support, y - y_s = c cosh ωτ with its peak distance from the midline toward the
    support foot equal to ``lateral_amplitude``. The first and last single supports (start
    and stop) take their (c, d) from the same least-squares criterion, because a symmetric
    swing there would need the COG to first move the wrong way by centimetres (their peak
    is then about 0.07 m from the midline for the defaults). With
    ``lateral_amplitude = 0`` the COG stays at y = 0 and the lateral ZMP with it.

Beyond the paper, off by default (issue 15, measured in ``pattern.lateral``):
``gait.lateral_zmp_inset`` puts the single-support ZMP inside the ankle;
``gait.swing_momentum`` corrects the x pattern for the swing leg's angular momentum
(``pattern.swing_momentum``: the COG's own LIPM ZMP moves by d = L̇_y/(M g), the total ZMP stays
on the ankle; the ``zmp`` output is the total); ``gait.closing_step`` lands the last step
beside the previous footprint.

Swing foot (the sole point below the ankle; z = 0 on the floor): x, y by fifth-order
rest-to-rest polynomials, z by the eighth-order lift 256 h s⁴(1 - s)⁴ (peak ``foot_height`` at
mid-swing).

Kinematic root (``support``, DESIGN.md): switches at lift-off of the rear foot. During a double
support the root is still the rear foot and the swing-foot signals are the front foot's (the
one that last swung), held at its landing position; during the initial double support the root
is ``first_support`` and the swing-foot signals are the foot that will swing next, at rest.
"""

from __future__ import annotations

import math
from bisect import bisect_right
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from flexbiped.control.reference import GridReference
from flexbiped.params import GaitParams
from flexbiped.pattern.lateral import lateral_zmp_inset, periodic_lateral_amplitude
from flexbiped.pattern.lipm import GRAVITY, lipm_omega
from flexbiped.pattern.polynomials import lift, poly_eval, quintic_map, rest_to_rest
from flexbiped.pattern.swing_momentum import SwingMomentum, particular_solution
from flexbiped.pattern.swing_profile import scaled_profile

_OTHER = {"right": "left", "left": "right"}
_GAUSS = np.polynomial.legendre.leggauss(12)


class PatternSample(NamedTuple):
    """The pattern at time t (world frame, SI units). A NamedTuple (immutable, and cheap to
    build at 1 kHz); its arrays are views of one buffer per sample.

    Attributes:
        t: time [s].
        phase: ``single`` or ``double``.
        support: the kinematic root, ``right`` or ``left``.
        com_pos, com_vel, com_acc: COG command p_g^cmd and its derivatives, shape (3,).
        swing_pos, swing_vel, swing_acc: sole point of the non-root foot, shape (3,).
        support_pos: sole point of the root foot (below its ankle), shape (3,).
        zmp: reference ZMP (x, y) [m], eq. (30) on the COG, shape (2,).
        task: (18,) the stacked task reference of eq. (18)'s rows, [swing_pos, com_pos,
            swing_vel, com_vel, swing_acc, com_acc] (the buffer the other arrays view).
        com_jerk, com_snap: (2,) x, y third and fourth derivatives of the COG command
            [m/s³, m/s⁴], from the closed form of the phase (one-sided at a phase boundary,
            where the C² pattern's jerk jumps).
    """

    t: float
    phase: str
    support: str
    com_pos: np.ndarray
    com_vel: np.ndarray
    com_acc: np.ndarray
    swing_pos: np.ndarray
    swing_vel: np.ndarray
    swing_acc: np.ndarray
    support_pos: np.ndarray
    zmp: np.ndarray
    task: np.ndarray
    com_jerk: np.ndarray
    com_snap: np.ndarray


@dataclass(frozen=True)
class Phase:
    """One phase of the timeline.

    Attributes:
        kind: ``single`` or ``double``.
        t0, t1: start and end [s].
        step: 0 for the initial double support; k for single support k and the double
            support after it.
        support: root side; swing: the other side.
        support_xy: root foot (x, y) [m].
        swing_from, swing_to: (x, y) of the swing foot at t0 and t1 (equal in double support).
    """

    kind: str
    t0: float
    t1: float
    step: int
    support: str
    swing: str
    support_xy: tuple[float, float]
    swing_from: tuple[float, float]
    swing_to: tuple[float, float]


def _poly3(c: tuple[float, ...], tau: np.ndarray) -> tuple[np.ndarray, ...]:
    """:func:`poly_eval` on an array of τ."""
    p, v, a = np.zeros_like(tau), np.zeros_like(tau), np.zeros_like(tau)
    for coef in reversed(c):
        a = a * tau + 2.0 * v
        v = v * tau + p
        p = p * tau + coef
    return p, v, a


def _jerk_snap(c: tuple[float, ...], tau: np.ndarray | float
               ) -> tuple[np.ndarray | float, np.ndarray | float]:
    """Third and fourth derivatives of the quintic with ascending coefficients ``c``."""
    return (6 * c[3] + 24 * c[4] * tau + 60 * c[5] * tau * tau, 24 * c[4] + 120 * c[5] * tau)


def _side_y(gait: GaitParams, side: str) -> float:
    return (0.5 if side == "left" else -0.5) * gait.step_width


def regular_landings(gait: GaitParams) -> list[tuple[float, float]]:
    """The landing (x, y) [m] of each step of the regular gait: x = first_step_length +
    (k − 1) step_length, y = ±step_width/2 on the swing foot's side; with
    ``gait.closing_step`` (and at least two steps) the last one lands beside the previous
    footprint (same x), so the walk ends with the feet side by side."""
    out = []
    for k in range(1, gait.steps + 1):
        sup = gait.first_support if k % 2 == 1 else _OTHER[gait.first_support]
        x = gait.first_step_length + (k - 1) * gait.step_length
        if gait.closing_step and k == gait.steps and k >= 2:
            x = out[-1][0]
        out.append((x, _side_y(gait, _OTHER[sup])))
    return out


def _timeline(gait: GaitParams, landings: list[tuple[float, float]] | None = None,
              double_supports: list[float] | None = None,
              split: tuple[int, float] | None = None
              ) -> tuple[list[tuple[str, float, float]], list[Phase]]:
    """Footprints (side, x, y) and phases of the walk (``landings``: (x, y) of each step,
    default :func:`regular_landings`; ``double_supports``: the duration [s] of the double
    support after each step but the last, default ``gait.double_support`` for all; ``split``
    (step j, t_s): the double support after step j is two phases, before and after t_s [s])."""
    landings = regular_landings(gait) if landings is None else landings
    if len(landings) != gait.steps:
        raise ValueError(f"need {gait.steps} landings, got {len(landings)}")
    if double_supports is not None and (
            len(double_supports) != max(gait.steps - 1, 0)
            or not all(d > 0 and math.isfinite(d) for d in double_supports)):
        raise ValueError(f"need {max(gait.steps - 1, 0)} double-support durations > 0 s, "
                         f"got {double_supports!r}")
    first, other = gait.first_support, _OTHER[gait.first_support]
    prints = [(first, 0.0, _side_y(gait, first)), (other, 0.0, _side_y(gait, other))]
    last = {first: prints[0], other: prints[1]}  # each foot's current footprint
    t = 0.0
    phases = [Phase("double", t, t + gait.first_double_support, 0, first, other,
                    prints[0][1:], prints[1][1:], prints[1][1:])]
    t += gait.first_double_support
    for k in range(1, gait.steps + 1):
        sup = first if k % 2 == 1 else other
        sw = _OTHER[sup]
        land = (sw, float(landings[k - 1][0]), float(landings[k - 1][1]))
        phases.append(Phase("single", t, t + gait.single_support, k, sup, sw,
                            last[sup][1:], last[sw][1:], land[1:]))
        t += gait.single_support
        prints.append(land)
        last[sw] = land
        if k == gait.steps:
            T = gait.final_double_support
        else:
            T = gait.double_support if double_supports is None else double_supports[k - 1]
        if split is not None and split[0] == k and t < split[1] < t + T:
            ts = split[1]
            phases.append(Phase("double", t, ts, k, sup, sw, last[sup][1:], land[1:], land[1:]))
            phases.append(Phase("double", ts, t + T, k, sup, sw, last[sup][1:], land[1:],
                                land[1:]))
        else:
            phases.append(Phase("double", t, t + T, k, sup, sw, last[sup][1:], land[1:],
                                land[1:]))
        t += T
    return prints, phases


def _plan_axis(phases: list[Phase], omega: float, ankle: list[float],
               fixed: list[tuple[float, float] | None], start: float, end: float,
               particular: list[np.ndarray] | None = None,
               starts: dict[int, tuple[float, float, float]] | None = None
               ) -> tuple[list[tuple[float, float]], list[tuple[float, ...]]]:
    """LIPM constants (c, d) of each single support and quintics of each double support.

    The free (c, d) (``fixed[j] is None``) minimise the jerk ∫ (d³q/dt³)² dt over the walk
    (Gauss-Legendre quadrature, exact for the quintics); the COG starts at rest at ``start`` and
    ends at rest at ``end``. ``particular[j]``: ascending coefficients (in the time from the
    start of single support j) of a particular solution added to that phase's COG
    (``pattern.swing_momentum``); None: none. ``starts[i]``: the (position, velocity,
    acceleration) a double support ``phases[i]`` starts from (the second part of a split
    double support: the state of the plan the walker re-plans from), and the one before it
    ends at.

    Returns:
        ([(c, d) per single support], [ascending quintic coefficients per double support]).
    """
    free = [j for j, f in enumerate(fixed) if f is None]
    n = 2 * len(free)
    col = {j: 2 * i for i, j in enumerate(free)}
    half = [(ph.t1 - ph.t0) / 2 for ph in phases if ph.kind == "single"]
    P = np.polynomial.polynomial
    part = [None if particular is None else particular[j] for j in range(len(fixed))]

    def part_eval(j: int, tau: float, order: int = 4) -> list[float]:
        """The particular solution of single support j and its derivatives at τ from the
        phase's middle."""
        c = part[j]
        if c is None:
            return [0.0] * (order + 1)
        return [float(P.polyval(tau + half[j], P.polyder(c, k) if k else c))
                for k in range(order + 1)]

    def ss_state(j: int, tau: float) -> tuple[np.ndarray, np.ndarray]:
        """(pos, vel, acc) of single support j at τ from its middle: E @ θ + e."""
        ch, sh = math.cosh(omega * tau), math.sinh(omega * tau)
        basis = np.array([[ch, sh / omega], [omega * sh, ch], [omega**2 * ch, omega * sh]])
        E, e = np.zeros((3, n)), np.array([ankle[j], 0.0, 0.0]) + part_eval(j, tau, 2)
        if fixed[j] is None:
            E[:, col[j]:col[j] + 2] = basis
        else:
            e += basis @ np.asarray(fixed[j])
        return E, e

    def rest(q: float) -> tuple[np.ndarray, np.ndarray]:
        return np.zeros((3, n)), np.array([q, 0.0, 0.0])

    nodes, weights = _GAUSS
    rows, consts, ds_maps = [], [], []
    j = -1  # index of the last single support seen
    starts = starts or {}
    for i_ph, ph in enumerate(phases):
        T = ph.t1 - ph.t0
        taus, wts = (nodes + 1) * T / 2, weights * T / 2
        if ph.kind == "single":
            j += 1
            for tau, w in zip(taus, wts, strict=True):
                E, e = ss_state(j, tau - T / 2)
                pe = part_eval(j, tau - T / 2, 3)
                # jerk = ω² q̇ of the cosh/sinh part, plus the particular solution's own
                rows.append(math.sqrt(w) * omega**2 * E[1])
                consts.append(math.sqrt(w) * (omega**2 * (e[1] - pe[1]) + pe[3]))
        else:
            E0, e0 = rest(start) if j < 0 else ss_state(j, half[j])
            E1, e1 = rest(end) if j + 1 == len(fixed) else ss_state(j + 1, -half[j + 1])
            if i_ph in starts:  # the second part of a split double support
                E0, e0 = np.zeros((3, n)), np.asarray(starts[i_ph], dtype=float)
            if i_ph + 1 in starts:  # the first part ends where the second starts
                E1, e1 = np.zeros((3, n)), np.asarray(starts[i_ph + 1], dtype=float)
            Q = quintic_map(T)
            CE, ce = Q @ np.vstack([E0, E1]), Q @ np.concatenate([e0, e1])
            ds_maps.append((CE, ce))
            for tau, w in zip(taus, wts, strict=True):
                jerk = np.array([0.0, 0.0, 0.0, 6.0, 24 * tau, 60 * tau**2])
                rows.append(math.sqrt(w) * jerk @ CE)
                consts.append(math.sqrt(w) * jerk @ ce)
    theta = (np.linalg.lstsq(np.array(rows), -np.array(consts), rcond=None)[0] if n
             else np.zeros(0))
    cd = [fixed[j] if fixed[j] is not None else (float(theta[col[j]]), float(theta[col[j] + 1]))
          for j in range(len(fixed))]
    quintics = [tuple(float(c) for c in CE @ theta + ce) for CE, ce in ds_maps]
    return cd, quintics


class WalkingPattern:
    """COG, ZMP and swing-foot commands of the walk (see the module docstring).

    Args:
        gait: the gait parameters.
        gravity: g [m/s²] of the LIPM.
        landings: (x, y) [m] of each step's landing (default: the regular gait of ``gait``);
            the walker re-plans with adapted ones (``control.balance.step_adaptation``).
        swing_momentum: the swing leg's momentum model (``pattern.swing_momentum``), or None.
        double_supports: the duration [s] of the double support after each step but the
            last (default ``gait.double_support`` for all); the walker re-plans with a
            lift-off held back (``control.balance.lift_off_hold``).
        split: (step j, t_s [s], (x, ẋ, ẍ), (y, ẏ, ÿ)): the double support after step j
            continues from that COG state at t_s (two phases; the re-plan of a held lift-off
            starts from the state the plan had then, so the COG reference stays continuous).
        swing_shape: the swing foot's normalised forward profile
            (``pattern.swing_profile.sole_margin_profile``; ``gait.swing_profile``), or None:
            the rest-to-rest quintic.

    Attributes:
        duration: length of the walk [s].
        footprints: [(side, x, y)] in order, the two initial ones first.
        planned_distance: final minus initial COG x [m].
        phases: the timeline (:class:`Phase`).
        omega: LIPM ω = sqrt(g/z_g) [rad/s].
    """

    def __init__(self, gait: GaitParams, gravity: float = GRAVITY,
                 landings: list[tuple[float, float]] | None = None,
                 swing_momentum: SwingMomentum | None = None,
                 double_supports: list[float] | None = None,
                 split: tuple[int, float, tuple, tuple] | None = None,
                 swing_shape: tuple[float, ...] | None = None) -> None:
        self.gait = gait
        #: the swing foot's normalised forward profile (``pattern.swing_profile``), or None
        #: (the rest-to-rest quintic, the paper's)
        self.swing_shape = swing_shape
        self.gravity = gravity
        self.omega = lipm_omega(gait.z_g, gravity)
        self.footprints, self.phases = _timeline(
            gait, landings, double_supports, None if split is None else split[:2])
        starts_x: dict[int, tuple] = {}
        starts_y: dict[int, tuple] = {}
        if split is not None:
            for i, ph in enumerate(self.phases):
                if ph.kind == "double" and ph.step == split[0] and ph.t0 == split[1]:
                    starts_x[i], starts_y[i] = tuple(split[2]), tuple(split[3])
        self.duration = self.phases[-1].t1
        singles = [ph for ph in self.phases if ph.kind == "single"]
        # The walk ends midway between each foot's last footprint (with one step the last two
        # footprints are both the left foot's).
        last = {side: (x, y) for side, x, y in self.footprints}
        (xa, ya), (xb, yb) = last["right"], last["left"]
        self._end = (0.5 * (xa + xb), 0.5 * (ya + yb))
        self.planned_distance = self._end[0]

        #: The swing-leg momentum model in force (``pattern.swing_momentum``), or None.
        self.swing_momentum = swing_momentum
        # per single support: the virtual-ZMP offset d (the swing's L̇_y / M g) and the COG's
        # particular solution for it, ascending in the time from the phase's start
        self._zmp_shift: list[np.ndarray | None] = [None] * len(singles)
        self._part_x: list[np.ndarray | None] = [None] * len(singles)
        if swing_momentum is not None:
            P = np.polynomial.polynomial
            for j, ph in enumerate(singles):
                T = ph.t1 - ph.t0
                ax = P.polyder(self._swing_x(T, ph), 2)
                az = P.polyder(lift(T, gait.foot_height), 2)
                n = max(len(ax), len(az))
                d = swing_momentum.zmp_offset(np.pad(ax, (0, n - len(ax))),
                                              np.pad(az, (0, n - len(az))), gravity)
                self._zmp_shift[j] = d
                self._part_x[j] = particular_solution(tuple(d), self.omega)
        cd_x, q_x = _plan_axis(self.phases, self.omega, [ph.support_xy[0] for ph in singles],
                               [None] * len(singles), 0.0, self._end[0],
                               None if swing_momentum is None else self._part_x, starts_x)
        inset = lateral_zmp_inset(gait)
        #: The lateral ZMP inset in force [m]: the single-support ZMP sits that far inside
        #: the support ankle, toward the step's midline (``pattern.lateral``).
        self.lateral_zmp_inset = inset
        A = gait.lateral_amplitude
        if A is None:  # derived from the width and the timing (pattern.lateral)
            A = periodic_lateral_amplitude(gait.step_width - 2.0 * inset, gait.single_support,
                                           gait.double_support, self.omega)
        #: The lateral amplitude in force [m] (given, or derived).
        self.lateral_amplitude = A
        if A == 0.0:  # COG held on the sagittal plane; the lateral LIPM then pivots on y = 0
            y_ankle = [0.0] * len(singles)
            y_fixed: list[tuple[float, float] | None] = [(0.0, 0.0)] * len(singles)
        else:
            mids = self._midlines(singles)
            # the single-support ZMP: ``inset`` inside the support ankle, toward the midline
            y_ankle = [ph.support_xy[1] - math.copysign(inset, ph.support_xy[1] - mid)
                       for ph, mid in zip(singles, mids, strict=True)]
            # regular steps: peak distance A from the midline between the feet (the nominal
            # width w: the peak sits w/2 − inset − A inside the ZMP), toward the support foot
            depth = 0.5 * gait.step_width - inset - A
            y_fixed = [(-math.copysign(depth, ys - mid), 0.0)
                       for ys, mid in zip(y_ankle, mids, strict=True)]
            y_fixed[0] = y_fixed[-1] = None
        cd_y, q_y = _plan_axis(self.phases, self.omega, y_ankle, y_fixed, 0.0, self._end[1],
                               starts=starts_y)

        self._starts = [ph.t0 for ph in self.phases]
        # per phase: (single?, phase, reference time, x constants, y constants, swing polys)
        self._compiled: list[tuple] = []
        singles_xy = iter(zip(cd_x, y_ankle, cd_y, self._part_x, self._zmp_shift,
                              strict=True))
        doubles_xy = iter(zip(q_x, q_y, strict=True))
        for ph in self.phases:
            T = ph.t1 - ph.t0
            if ph.kind == "single":
                (cx, dx), py, (cy, dy), part, shift = next(singles_xy)
                swing = (self._swing_x(T, ph),
                         rest_to_rest(T, ph.swing_from[1], ph.swing_to[1]),
                         lift(T, gait.foot_height))
                # x: the particular solution (and its derivatives up to the 4th) and the ZMP
                # shift d, as tuples for poly_eval-style evaluation; None without the model
                extra = None
                if part is not None:
                    P = np.polynomial.polynomial
                    extra = (tuple(float(c) for c in part),
                             tuple(float(c) for c in P.polyder(part, 2)),
                             tuple(float(c) for c in shift))
                self._compiled.append((True, ph, ph.t0 + T / 2, (ph.support_xy[0], cx, dx),
                                       (py, cy, dy), (swing, extra)))
            else:
                qx, qy = next(doubles_xy)
                self._compiled.append((False, ph, ph.t0, qx, qy, None))

    def _swing_x(self, T: float, ph: Phase) -> tuple[float, ...]:
        """The swing foot's forward move over a single support of T [s]."""
        if self.swing_shape is None:
            return rest_to_rest(T, ph.swing_from[0], ph.swing_to[0])
        return scaled_profile(self.swing_shape, T, ph.swing_from[0], ph.swing_to[0])

    @staticmethod
    def _midlines(singles: list[Phase]) -> list[float]:
        """Per single support, the y [m] midway between the support foot and the foot that
        swings (the midline of that step, for footprints moved sideways by adaptation)."""
        return [0.5 * (ph.support_xy[1] + ph.swing_to[1]) for ph in singles]

    def sample(self, t: float) -> PatternSample:
        """The pattern at time t [s]; before 0 the initial state, after the end the final one."""
        outside = t < 0.0 or t > self.duration
        t = 0.0 if t < 0.0 else (self.duration if t > self.duration else float(t))
        i = bisect_right(self._starts, t) - 1
        single, ph, t_ref, ax, ay, swing = self._compiled[i]
        tau = t - t_ref
        w = self.omega
        zshift = 0.0
        if single:
            swing, extra = swing
            ch, sh = math.cosh(w * tau), math.sinh(w * tau)
            tau = t - ph.t0
            px, cx, dx = ax
            py, cy, dy = ay
            x, vx, accx = px + cx * ch + dx / w * sh, cx * w * sh + dx * ch, w * (cx * w * ch
                                                                                + dx * sh)
            y, vy, accy = py + cy * ch + dy / w * sh, cy * w * sh + dy * ch, w * (cy * w * ch
                                                                                + dy * sh)
            fx, fy, fz = (poly_eval(c, tau) for c in swing)
            # LIPM: x⁽³⁾ = ω² ẋ, x⁽⁴⁾ = ω² ẍ
            jx, jy, sx, sy = w * w * vx, w * w * vy, w * w * accx, w * w * accy
            if extra is not None:  # the swing-momentum particular solution (x)
                p0, p1, p2 = poly_eval(extra[0], tau)
                _, p3, p4 = poly_eval(extra[1], tau)
                x, vx, accx = x + p0, vx + p1, accx + p2
                jx, sx = jx + p3, sx + p4
                zshift = poly_eval(extra[2], tau)[0]
        else:
            x, vx, accx = poly_eval(ax, tau)
            y, vy, accy = poly_eval(ay, tau)
            (jx, sx), (jy, sy) = _jerk_snap(ax, tau), _jerk_snap(ay, tau)
            fx = (ph.swing_to[0], 0.0, 0.0)
            fy = (ph.swing_to[1], 0.0, 0.0)
            fz = (0.0, 0.0, 0.0)
        if outside:  # at rest before and after the walk
            jx = jy = sx = sy = 0.0
        k = self.gait.z_g / self.gravity
        b = np.array((fx[0], fy[0], fz[0], x, y, self.gait.z_g, fx[1], fy[1], fz[1],
                      vx, vy, 0.0, fx[2], fy[2], fz[2], accx, accy, 0.0,
                      ph.support_xy[0], ph.support_xy[1], 0.0, x - k * accx - zshift,
                      y - k * accy,
                      jx, jy, sx, sy))
        return PatternSample(t, ph.kind, ph.support, b[3:6], b[9:12], b[15:18], b[0:3],
                             b[6:9], b[12:15], b[18:21], b[21:23], b[0:18], b[23:25], b[25:27])

    def sample_many(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """:meth:`sample` at many times at once (vectorised per phase).

        Args:
            t: (n,) times [s] (clamped to [0, duration] like :meth:`sample`).
        Returns:
            (rows (n, 27), phase index (n,)): each row is a sample's buffer — ``task`` (18,)
            then ``support_pos`` (3,), ``zmp`` (2,), ``com_jerk`` (2,), ``com_snap`` (2,) — and
            the index into :attr:`phases`.
        """
        t_raw = np.asarray(t, dtype=float)
        t = np.clip(t_raw, 0.0, self.duration)
        idx = np.searchsorted(self._starts, t, side="right") - 1
        rows = np.zeros((len(t), 27))
        w, k = self.omega, self.gait.z_g / self.gravity
        for i, (single, ph, t_ref, ax, ay, swing) in enumerate(self._compiled):
            sel = idx == i
            if not sel.any():
                continue
            tau = t[sel] - t_ref
            r = np.zeros((len(tau), 27))
            shift = 0.0
            if single:
                swing, extra = swing
                ch, sh = np.cosh(w * tau), np.sinh(w * tau)
                for col, (p0, c, d) in ((3, ax), (4, ay)):
                    r[:, col] = p0 + c * ch + d / w * sh
                    r[:, col + 6] = c * w * sh + d * ch
                    r[:, col + 12] = w * (c * w * ch + d * sh)
                    r[:, col + 20] = w * w * r[:, col + 6]  # jerk = ω² ẋ (cols 23, 24)
                    r[:, col + 22] = w * w * r[:, col + 12]  # snap = ω² ẍ (cols 25, 26)
                for col, coef in enumerate(swing):
                    r[:, col], r[:, col + 6], r[:, col + 12] = _poly3(coef, t[sel] - ph.t0)
                if extra is not None:  # the swing-momentum particular solution (x)
                    tl = t[sel] - ph.t0
                    p0, p1, p2 = _poly3(extra[0], tl)
                    _, p3, p4 = _poly3(extra[1], tl)
                    r[:, 3] += p0
                    r[:, 9] += p1
                    r[:, 15] += p2
                    r[:, 23] += p3
                    r[:, 25] += p4
                    shift = _poly3(extra[2], tl)[0]
            else:
                for col, coef in ((3, ax), (4, ay)):
                    r[:, col], r[:, col + 6], r[:, col + 12] = _poly3(coef, tau)
                    r[:, col + 20], r[:, col + 22] = _jerk_snap(coef, tau)
                r[:, 0], r[:, 1] = ph.swing_to
            r[:, 5] = self.gait.z_g
            r[:, 18], r[:, 19] = ph.support_xy
            r[:, 21] = r[:, 3] - k * r[:, 15] - shift
            r[:, 22] = r[:, 4] - k * r[:, 16]
            rows[sel] = r
        rows[(t_raw < 0.0) | (t_raw > self.duration), 23:27] = 0.0  # at rest outside the walk
        return rows, idx

    def grid_reference(self, dt: float, n: int, delay: float = 0.0) -> GridReference:
        """The pattern tabulated for a controller sampling it at t_k = k dt, k = 0 … n − 1,
        started ``delay`` seconds late (the robot stands in the initial state until then).
        One vectorised evaluation instead of a :meth:`sample` per control period."""
        rows, idx = self.sample_many(np.arange(n) * dt - delay)
        phases = [(ph.kind, ph.support) for ph in self.phases]
        return GridReference(0.0, dt, np.hstack((rows[:, 0:21], rows[:, 23:27])),
                             [phases[i] for i in idx.tolist()])

    def table(self, dt: float = 0.001) -> dict[str, np.ndarray]:
        """The pattern sampled every ``dt`` [s] from 0 to the end (both included).

        Columns (world frame, m, m/s, m/s²): ``t, x_g, y_g, z_g`` (COG command), ``x_f, y_f,
        z_f`` (swing-foot sole point, as :meth:`sample`), ``x_zmp, y_zmp`` (reference ZMP),
        ``support`` (root side), ``phase`` (single/double), and ``vx_g, vy_g, ax_g, ay_g``
        (COG velocity, acceleration), ``x_s, y_s`` (root foot's sole point).
        """
        if not (dt > 0 and math.isfinite(dt)):
            raise ValueError(f"dt must be > 0, got {dt!r}")
        n = int(round(self.duration / dt)) + 1
        t = np.arange(n) * dt
        samples = [self.sample(float(tk)) for tk in t]
        pos = np.array([s.com_pos for s in samples])
        vel = np.array([s.com_vel for s in samples])
        acc = np.array([s.com_acc for s in samples])
        foot = np.array([s.swing_pos for s in samples])
        zmp = np.array([s.zmp for s in samples])
        sup = np.array([s.support_pos for s in samples])
        return {
            "t": t, "x_g": pos[:, 0], "y_g": pos[:, 1], "z_g": pos[:, 2],
            "x_f": foot[:, 0], "y_f": foot[:, 1], "z_f": foot[:, 2],
            "x_zmp": zmp[:, 0], "y_zmp": zmp[:, 1],
            "support": np.array([s.support for s in samples]),
            "phase": np.array([s.phase for s in samples]),
            "vx_g": vel[:, 0], "vy_g": vel[:, 1], "ax_g": acc[:, 0], "ay_g": acc[:, 1],
            "x_s": sup[:, 0], "y_s": sup[:, 1],
        }
