"""A LIPM walking pattern for any footstep plan (issue 16): turns, arcs, side steps, pauses.

The method of :mod:`flexbiped.pattern.walking_pattern` (Kajita's analytic LIPM: in single
support the closed form of eq. 31 with the ZMP on the support ankle,
q = p + c cosh ωτ + (d/ω) sinh ωτ; in double support C² quintics), generalised from the
straight gait to a :class:`~flexbiped.pattern.footsteps.FootstepPlan`:

* **ZMP on each footstep, per axis.** The LIPM is linear and isotropic, so x and y are two
  independent pendulums whatever the feet's yaw: the ZMP of single support k sits on the
  support sole point (x_k, y_k) in both axes; each phase keeps its own duration.
* **Every (c, d) free, minimising the jerk.** Each axis's constants minimise
  ∫ (d³q/dt³)² dt over the walk (``walking_pattern._plan_axis``, the same least squares),
  from rest at the start midpoint to rest midway between the last footprints. On the straight
  gait this gives the periodic lateral swing of ``pattern.lateral`` by itself: peak
  0.0657 m from the midline in the regular steps against 0.06554 m derived (the straight
  pattern fixes those instead; measured in ``tests/test_plans.py``), so no step needs a
  hand-set lateral amplitude — a turn or a side step has no "midline" to set it from.
* **Yaw.** In single support the swing foot's yaw goes from its last footprint's to its
  landing's by a rest-to-rest quintic (wrapped the short way); the pelvis yaw is the mean of
  the two feet's (so each hip yaw turns by half the feet's difference). In double support
  both are held.

Rows (:meth:`PlanPattern.sample_many`): the 27 columns of ``WalkingPattern.sample_many``
(task (18,), support sole (3,), ZMP (2,), COG jerk (2,), snap (2,)), then :data:`YAW_COLUMNS`
(7): support foot yaw, swing foot yaw, its rate and acceleration, pelvis yaw, its rate and
acceleration [rad, rad/s, rad/s²], world frame.
"""

from __future__ import annotations

from bisect import bisect_right
from dataclasses import dataclass

import numpy as np

from flexbiped.params import GaitParams
from flexbiped.pattern.footsteps import FootstepPlan, _wrap
from flexbiped.pattern.lipm import GRAVITY, lipm_omega
from flexbiped.pattern.polynomials import lift, rest_to_rest
from flexbiped.pattern.walking_pattern import Phase, _jerk_snap, _plan_axis, _poly3

_OTHER = {"right": "left", "left": "right"}
#: Names of the yaw columns after the 27 of the straight pattern's rows.
YAW_COLUMNS = ("support_yaw", "swing_yaw", "swing_yaw_rate", "swing_yaw_acc", "pelvis_yaw",
               "pelvis_yaw_rate", "pelvis_yaw_acc")
#: Columns of a row.
ROW_SIZE = 27 + len(YAW_COLUMNS)


@dataclass(frozen=True)
class PlanPhase(Phase):
    """One phase of a plan's timeline (the fields of ``walking_pattern.Phase`` plus yaw).

    Attributes:
        kind: ``single`` or ``double``. t0, t1: start and end [s]. step: as ``Phase``.
        support, swing: root side and the other side.
        support_xy, swing_from, swing_to: (x, y) [m] as ``Phase``.
        support_yaw, swing_yaw_from, swing_yaw_to: the feet's yaws [rad] (world).
    """

    support_yaw: float
    swing_yaw_from: float
    swing_yaw_to: float


def plan_timeline(plan: FootstepPlan, gait: GaitParams
                  ) -> tuple[list[tuple[str, float, float, float]], list[PlanPhase]]:
    """Footprints (side, x, y, yaw) and phases of a plan (``pattern.footsteps`` docstring)."""
    first = plan.first_support
    other = _OTHER[first]
    prints = [(s, *plan.initial(s)) for s in (first, other)]
    last = {p[0]: p[1:] for p in prints}  # each foot's current footprint (x, y, yaw)
    t = 0.0
    phases = [PlanPhase("double", t, t + gait.first_double_support, 0, first, other,
                        last[first][:2], last[other][:2], last[other][:2], last[first][2],
                        last[other][2], last[other][2])]
    t += gait.first_double_support
    for k, f in enumerate(plan.steps, start=1):
        sw, sup = f.side, _OTHER[f.side]
        land = (f.x, f.y, f.yaw)
        yaw_to = last[sw][2] + _wrap(f.yaw - last[sw][2])  # the short way round
        phases.append(PlanPhase("single", t, t + f.single_support, k, sup, sw, last[sup][:2],
                                last[sw][:2], land[:2], last[sup][2], last[sw][2], yaw_to))
        t += f.single_support
        last[sw] = (f.x, f.y, yaw_to)
        prints.append((sw, *last[sw]))
        phases.append(PlanPhase("double", t, t + f.double_support, k, sup, sw, last[sup][:2],
                                land[:2], land[:2], last[sup][2], yaw_to, yaw_to))
        t += f.double_support
    return prints, phases


class PlanPattern:
    """COG, ZMP, swing-foot and yaw commands for a footstep plan (module docstring).

    Args:
        plan: the footsteps. gait: ``first_double_support``, ``foot_height``, ``z_g`` (the
            step timings are the plan's). gravity: g [m/s²] of the LIPM.

    Attributes (as ``WalkingPattern``'s): duration [s], footprints [(side, x, y)], phases
    (:class:`PlanPhase`), omega [rad/s], planned_distance (final minus initial COG x [m]),
    lateral_amplitude (None: not set by hand, see the module docstring), plan, end_pose
    (x, y, yaw) at rest after the walk [m, m, rad].
    """

    def __init__(self, plan: FootstepPlan, gait: GaitParams, gravity: float = GRAVITY):
        self.plan, self.gait, self.gravity = plan, gait, gravity
        self.omega = w = lipm_omega(gait.z_g, gravity)
        prints, self.phases = plan_timeline(plan, gait)
        self.footprints = [(s, x, y) for s, x, y, _ in prints]
        self.footprint_yaws = [yaw for *_, yaw in prints]
        self.duration = self.phases[-1].t1
        self.end_pose = plan.final_pose()
        self.planned_distance = self.end_pose[0]
        self.lateral_amplitude = None
        singles = [ph for ph in self.phases if ph.kind == "single"]
        free = [None] * len(singles)
        cd_x, q_x = _plan_axis(self.phases, w, [ph.support_xy[0] for ph in singles], free,
                               0.0, self.end_pose[0])
        cd_y, q_y = _plan_axis(self.phases, w, [ph.support_xy[1] for ph in singles], free,
                               0.0, self.end_pose[1])
        self._starts = [ph.t0 for ph in self.phases]
        self._compiled: list[tuple] = []
        it_s = iter(zip(cd_x, cd_y, strict=True))
        it_d = iter(zip(q_x, q_y, strict=True))
        for ph in self.phases:
            T = ph.t1 - ph.t0
            if ph.kind == "single":
                (cx, dx), (cy, dy) = next(it_s)
                swing = (rest_to_rest(T, ph.swing_from[0], ph.swing_to[0]),
                         rest_to_rest(T, ph.swing_from[1], ph.swing_to[1]),
                         lift(T, gait.foot_height),
                         rest_to_rest(T, ph.swing_yaw_from, ph.swing_yaw_to))
                self._compiled.append((True, ph, ph.t0 + T / 2, (ph.support_xy[0], cx, dx),
                                       (ph.support_xy[1], cy, dy), swing))
            else:
                self._compiled.append((False, ph, ph.t0, *next(it_d), None))

    def sample_many(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The pattern at many times (clamped to [0, duration]; at rest outside).

        Returns:
            (rows (n, :data:`ROW_SIZE`), phase index (n,)) — the module docstring's columns.
        """
        t_raw = np.asarray(t, dtype=float)
        t = np.clip(t_raw, 0.0, self.duration)
        idx = np.searchsorted(self._starts, t, side="right") - 1
        rows = np.zeros((len(t), ROW_SIZE))
        w, k = self.omega, self.gait.z_g / self.gravity
        for i, (single, ph, t_ref, ax, ay, swing) in enumerate(self._compiled):
            sel = idx == i
            if not sel.any():
                continue
            tau = t[sel] - t_ref
            r = np.zeros((len(tau), ROW_SIZE))
            if single:
                ch, sh = np.cosh(w * tau), np.sinh(w * tau)
                for col, (p0, c, d) in ((3, ax), (4, ay)):
                    r[:, col] = p0 + c * ch + d / w * sh
                    r[:, col + 6] = c * w * sh + d * ch
                    r[:, col + 12] = w * (c * w * ch + d * sh)
                    r[:, col + 20] = w * w * r[:, col + 6]  # jerk = ω² q̇
                    r[:, col + 22] = w * w * r[:, col + 12]  # snap = ω² q̈
                ts = t[sel] - ph.t0
                for col, coef in enumerate(swing[:3]):
                    r[:, col], r[:, col + 6], r[:, col + 12] = _poly3(coef, ts)
                r[:, 28], r[:, 29], r[:, 30] = _poly3(swing[3], ts)
            else:
                for col, coef in ((3, ax), (4, ay)):
                    r[:, col], r[:, col + 6], r[:, col + 12] = _poly3(coef, tau)
                    r[:, col + 20], r[:, col + 22] = _jerk_snap(coef, tau)
                r[:, 0], r[:, 1] = ph.swing_to
                r[:, 28] = ph.swing_yaw_to
            r[:, 5] = self.gait.z_g
            r[:, 18], r[:, 19] = ph.support_xy
            r[:, 21] = r[:, 3] - k * r[:, 15]
            r[:, 22] = r[:, 4] - k * r[:, 16]
            r[:, 27] = ph.support_yaw
            r[:, 31] = 0.5 * (ph.support_yaw + r[:, 28])  # the pelvis: the feet's mean yaw
            r[:, 32] = 0.5 * r[:, 29]
            r[:, 33] = 0.5 * r[:, 30]
            rows[sel] = r
        rows[(t_raw < 0.0) | (t_raw > self.duration), 23:27] = 0.0  # at rest outside
        return rows, idx

    def sample_row(self, t: float) -> tuple[np.ndarray, PlanPhase]:
        """One row (:meth:`sample_many`) and its phase at time t [s]."""
        rows, idx = self.sample_many(np.array([t]))
        return rows[0], self.phases[int(idx[0])]

    def phase_at(self, t: float) -> PlanPhase:
        """The phase at time t [s] (clamped to the walk)."""
        t = min(max(t, 0.0), self.duration)
        return self.phases[bisect_right(self._starts, t) - 1]


def heading_of(yaw_a: float, yaw_b: float) -> float:
    """The mean of two yaws [rad], the short way round (the pelvis between two feet)."""
    return yaw_a + 0.5 * _wrap(yaw_b - yaw_a)

