"""What the controller tracks: a time-indexed task reference (the walking pattern or a stance).

Any object with ``sample(t) -> sample`` works, where the sample has the attributes of
:class:`ReferenceSample` — ``task`` included, the stacked (18,) vector the controller reads
(``flexbiped.pattern.WalkingPattern`` and :class:`GridReference` provide them; a reference
written for the first contract without ``task`` must add it). Positions are in
the world frame; the controller moves them into the support-foot frame with the support
footprint ``support_pos`` (feet do not yaw in these gaits).
"""

from __future__ import annotations

import math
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
        com_jerk, com_snap: (2,) x, y third and fourth derivatives of the COG command
            [m/s³, m/s⁴] (zero for a held posture); the pendulum-inverse feed-forward uses them.
        task: (18,) the stacked task reference [swing_pos, com_pos, swing_vel, com_vel,
            swing_acc, com_acc] (eq. 18's row order), derived from the fields.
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
    com_jerk: np.ndarray = field(default_factory=lambda: np.zeros(2))
    com_snap: np.ndarray = field(default_factory=lambda: np.zeros(2))
    task: np.ndarray = field(init=False, repr=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "task", np.concatenate(
            [np.asarray(v, dtype=float) for v in (self.swing_pos, self.com_pos, self.swing_vel,
                                                  self.com_vel, self.swing_acc, self.com_acc)]))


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


_ZERO2 = np.zeros(2)
_ZERO2.setflags(write=False)


class GridSample:
    """One row of a :class:`GridReference`: the attributes of :class:`ReferenceSample` as
    views of the row (``task`` (18,), ``support_pos`` (3,), then optionally ``com_jerk`` (2,)
    and ``com_snap`` (2,)); cheap to make at 1 kHz."""

    __slots__ = ("t", "phase", "support", "task", "support_pos", "com_jerk", "com_snap")

    def __init__(self, t: float, phase: str, support: str, row: np.ndarray):
        self.t, self.phase, self.support = t, phase, support
        self.task, self.support_pos = row[0:18], row[18:21]
        if len(row) == 25:
            self.com_jerk, self.com_snap = row[21:23], row[23:25]
        else:
            self.com_jerk = self.com_snap = _ZERO2

    swing_pos = property(lambda self: self.task[0:3])
    com_pos = property(lambda self: self.task[3:6])
    swing_vel = property(lambda self: self.task[6:9])
    com_vel = property(lambda self: self.task[9:12])
    swing_acc = property(lambda self: self.task[12:15])
    com_acc = property(lambda self: self.task[15:18])


class GridReference:
    """A task reference tabulated on the control grid t_k = t0 + k dt, k = 0 … n − 1.

    A controller running at the period dt samples only grid times; the table replaces a
    per-period evaluation of the pattern. ``sample(t)`` returns the row nearest to t: a
    simulator's clock accumulates rounding (MuJoCo's ``time`` reads 2.1999999999998687 s for
    2.2 s) and a robot's clock jitters. So every period gets the row of its nominal time, and
    phase changes happen exactly on their planned periods (the pattern's own ``sample`` at
    2.1999… s would still answer with the phase before a boundary at 2.2 s). A time farther
    than 0.1 dt from every grid time is never an error inside the 1 kHz step: it gets the
    nearest row too and is counted in :attr:`jitter_count` (a robot's driver reports it).
    Before t0 and after the last row the first/last row holds (a pattern at rest there);
    a non-finite t gets the first row and is counted.

    Args:
        t0: time of row 0 [s]. dt: grid period [s].
        rows: (n, 21) per row ``task`` (18,) then ``support_pos`` (3,) [m, m/s, m/s²], or
            (n, 25) with ``com_jerk`` (2,) and ``com_snap`` (2,) [m/s³, m/s⁴] after them;
            kept read-only (the samples are views of it).
        phases: (phase, support) per row.
    """

    TOLERANCE = 0.1  # of dt

    def __init__(self, t0: float, dt: float, rows: np.ndarray,
                 phases: list[tuple[str, str]]):
        rows = np.array(rows, dtype=float, order="C")
        if (rows.ndim != 2 or rows.shape[1] not in (21, 25) or len(phases) != len(rows)
                or not len(rows)):
            raise ValueError(f"rows must be (n, 21) or (n, 25) with n phases, got "
                             f"{rows.shape} and {len(phases)}")
        rows.setflags(write=False)
        self.t0, self.dt, self.rows, self.phases = t0, dt, rows, phases
        self._last = len(rows) - 1
        #: Samples whose time was farther than 0.1 dt from the grid (clock jitter), or NaN.
        self.jitter_count = 0

    def sample(self, t: float) -> GridSample:
        """The row nearest to time t [s] (never raises; off-grid times are counted)."""
        x = (t - self.t0) / self.dt
        if not math.isfinite(x):
            self.jitter_count += 1
            x = 0.0
        k = round(x)
        if abs(x - k) > self.TOLERANCE:
            self.jitter_count += 1
        k = 0 if k < 0 else (self._last if k > self._last else k)
        phase, support = self.phases[k]
        return GridSample(t, phase, support, self.rows[k])
