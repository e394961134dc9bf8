"""Footstep plans (issue 16): where each foot lands, its yaw, and how long each step takes.

A plan is the walk's list of landings. The robot starts at rest with both feet side by side
(soles at x = 0, y = ±width/2, yaw 0, width = ``gait.step_width``, the robot's initial
stance; world frame of DESIGN.md) in an initial double support
of ``gait.first_double_support``; step k (k = 1 … N) is a single support of
``steps[k-1].single_support`` on the other foot while ``steps[k-1].side`` swings to
(x, y, yaw), then a double support of ``steps[k-1].double_support`` (for the last step: the
final double support, ``gait.final_double_support``, unless the step sets its own). Sides
alternate; the first swing is the foot other than ``first_support``.

Generators (each names itself and its arguments in :attr:`FootstepPlan.name`):

* :func:`straight_plan` — the paper's gait (``pattern.walking_pattern.regular_landings``).
* :func:`arc_plan` — the midline along a circle of radius R (R > 0 turns left), each
  footprint ``step_length`` of arc after the one before (the first ``first_step_length``),
  its yaw the circle's tangent, the feet ±width/2 across it.
* :func:`turn_plan` — turn in place by an angle about the start midpoint: footprint k at
  heading θ_k = angle · min(k, N−1)/(N−1) (the last step closes the stance, both feet at the
  final heading); the first swing opens (left foot for a left turn).
* :func:`side_step_plan` — each step moves its foot ``distance`` sideways (the leading foot
  opens the stance, the trailing one closes it); the first swing leads; slower double
  supports (:data:`SIDE_STEP_DOUBLE_SUPPORT`).
* :func:`pause_plan` — the straight gait with a standing pause: the double support after step
  ``at`` lasts ``pause`` seconds (stop and start again).

TOML (``walk --plan FILE``; examples under ``examples/plans/``)::

    name = "square corner"          # optional; the plan's name in results (else the path)
    first_support = "right"         # optional (default: gait.first_support)
    [[step]]
    x = 0.125                       # landing of the sole point, world [m]
    y = 0.08
    yaw_deg = 0.0                   # optional, default 0 [deg]
    side = "left"                   # optional; must alternate if given
    single_support = 0.8            # optional [s] (gait.single_support)
    double_support = 0.4            # optional [s] (gait.double_support; last: final)

Unknown keys and impossible values (non-alternating sides, a step farther than
:data:`MAX_REACH` from the other foot, a foot yawed more than :data:`MAX_SPLAY` from the
other, a sole landing within :data:`SOLE_CLEARANCE` of the other foot's) raise
:class:`~flexbiped.errors.ConfigError` naming the step and the key.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from pathlib import Path

from flexbiped.errors import ConfigError
from flexbiped.params import GaitParams, RobotParams
from flexbiped.params.base import read_toml

_OTHER = {"right": "left", "left": "right"}
#: Largest distance between a landing and the other foot's sole [m] (thigh 0.40 m + shank;
#: a 0.5 m step at z_g = 0.56 m is the gait's own limit, ``GaitParams.step_length``).
MAX_REACH = 0.7
#: Least gap between a landing sole and the other foot's [m]: the soles (the design's,
#: ``params.robot``) must not overlap — the simulated feet do not collide with each other
#: (``model.biped``), a real robot's do — with 1 cm for the landing error.
SOLE_CLEARANCE = 0.01
_SOLE = RobotParams()
#: Largest yaw between the two feet [rad]: each hip yaw then turns by half of it, within its
#: ±0.6 rad range (``model.biped``) with a margin.
MAX_SPLAY = math.radians(60.0)
#: The side steps' double support [s]: the COG crosses the stance sideways in it. Measured
#: (gravity-aware, 8 side steps of 0.04–0.06 m): with the gait's 0.4 s the true COG overshot
#: the pattern's lateral swing by 26–42 mm and the robot fell over the sole's edge at step 3
#: (robust too, at step 5); 0.8 s walked.
SIDE_STEP_DOUBLE_SUPPORT = 0.8
_STEP_KEYS = {"x", "y", "yaw_deg", "side", "single_support", "double_support"}
_TOP_KEYS = {"name", "first_support", "step"}


@dataclass(frozen=True)
class Footstep:
    """One landing of the plan.

    Attributes:
        x, y: the swing sole point's landing, world frame [m].
        yaw: the landed foot's yaw about z [rad] (0: along +x).
        side: the foot that swings to it, ``right`` or ``left``.
        single_support: the swing's duration [s].
        double_support: the double support after the landing [s].
    """

    x: float
    y: float
    yaw: float
    side: str
    single_support: float
    double_support: float


@dataclass(frozen=True)
class FootstepPlan:
    """A walk as footsteps (module docstring).

    Attributes:
        steps: the landings, in order (sides alternate).
        width: the initial stance width [m] (soles at y = ±width/2, x = 0, yaw 0).
        first_support: the foot that carries the first single support.
        name: the generator and its arguments, or the TOML file (results state it).
    """

    steps: tuple[Footstep, ...]
    width: float
    first_support: str
    name: str

    def initial(self, side: str) -> tuple[float, float, float]:
        """(x, y, yaw) of a foot at rest before the walk [m, m, rad]."""
        return (0.0, (0.5 if side == "left" else -0.5) * self.width, 0.0)

    def final_pose(self) -> tuple[float, float, float]:
        """The planned pose at the end: midpoint of each foot's last footprint, and their mean
        yaw (x [m], y [m], yaw [rad])."""
        last = {s: self.initial(s) for s in ("right", "left")}
        for f in self.steps:
            last[f.side] = (f.x, f.y, f.yaw)
        (xa, ya, pa), (xb, yb, pb) = last["right"], last["left"]
        return 0.5 * (xa + xb), 0.5 * (ya + yb), pa + 0.5 * _wrap(pb - pa)

    def with_landings(self, landings: list[tuple[float, float]]) -> FootstepPlan:
        """The plan with each step's (x, y) replaced (step adaptation re-plans with it; the
        yaws and timings stay). Fewer landings than steps truncate the plan."""
        steps = tuple(replace(f, x=float(x), y=float(y))
                      for f, (x, y) in zip(self.steps, landings, strict=False))
        return replace(self, steps=steps)

    def with_final_double_support(self, duration: float) -> FootstepPlan:
        """The plan with its last step's double support set to ``duration`` [s] (a plan cut
        short, e.g. by the safe stop, ends at rest)."""
        return replace(self, steps=(*self.steps[:-1],
                                    replace(self.steps[-1], double_support=duration)))

    @property
    def is_straight(self) -> bool:
        """All yaws zero (the paper's kind of walk: no hip-yaw motion)."""
        return all(f.yaw == 0.0 for f in self.steps)


def _wrap(a: float) -> float:
    """Angle wrapped to (−π, π] [rad]."""
    return math.atan2(math.sin(a), math.cos(a))


def _side_seq(first_support: str, n: int) -> list[str]:
    """The swing side of each of n steps (the first swing: the other foot)."""
    out, side = [], _OTHER[first_support]
    for _ in range(n):
        out.append(side)
        side = _OTHER[side]
    return out


def _steps(gait: GaitParams, first_support: str, poses: list[tuple[float, float, float]],
           double: dict[int, float] | None = None) -> tuple[Footstep, ...]:
    """Footsteps from poses (x, y, yaw) with the gait's timings (``double``: step index →
    its double support)."""
    sides = _side_seq(first_support, len(poses))
    n = len(poses)
    out = []
    for k, ((x, y, yaw), side) in enumerate(zip(poses, sides, strict=True)):
        ds = gait.final_double_support if k == n - 1 else gait.double_support
        if double and k in double:
            ds = double[k]
        out.append(Footstep(float(x), float(y), float(yaw), side, gait.single_support, ds))
    return tuple(out)


def _fmt(v: float) -> str:
    return f"{v:g}"


def straight_plan(gait: GaitParams) -> FootstepPlan:
    """The paper's straight gait as a plan: landings at x = first_step_length + (k − 1)
    step_length, y = ±step_width/2, yaw 0."""
    w = gait.step_width
    poses = []
    for k, side in enumerate(_side_seq(gait.first_support, gait.steps), start=1):
        poses.append((gait.first_step_length + (k - 1) * gait.step_length,
                      (0.5 if side == "left" else -0.5) * w, 0.0))
    return check_plan(FootstepPlan(_steps(gait, gait.first_support, poses), w,
                                   gait.first_support, f"straight(steps={gait.steps})"))


def arc_plan(gait: GaitParams, radius: float) -> FootstepPlan:
    """The midline along a circle of radius ``radius`` [m] (> 0: left turn, < 0: right),
    tangent to +x at the start; footprint k at arc length s_k = first_step_length +
    (k − 1) step_length, yaw s_k / R, the feet ±width/2 across the circle; the gait's first
    support is kept (the paper's right)."""
    if not (math.isfinite(radius) and abs(radius) >= 0.3):
        raise ConfigError(f"arc radius must be a number with |R| >= 0.3 m, got {radius!r}")
    w, R = gait.step_width, radius
    poses = []
    for k, side in enumerate(_side_seq(gait.first_support, gait.steps), start=1):
        s = gait.first_step_length + (k - 1) * gait.step_length
        th = s / R
        cx, cy = R * math.sin(th), R * (1.0 - math.cos(th))
        off = (0.5 if side == "left" else -0.5) * w
        poses.append((cx - off * math.sin(th), cy + off * math.cos(th), th))
    return check_plan(FootstepPlan(_steps(gait, gait.first_support, poses), w,
                                   gait.first_support,
                                   f"arc(radius={_fmt(R)}, steps={gait.steps})"))


def turn_plan(gait: GaitParams, angle: float) -> FootstepPlan:
    """Turn in place by ``angle`` [rad] (> 0: left) over ``gait.steps`` steps (≥ 2) about the
    initial midpoint; the first swing is the foot on the turn's side."""
    n = gait.steps
    if n < 2:
        raise ConfigError(f"a turn needs at least 2 steps, got steps={n}")
    if not (math.isfinite(angle) and abs(angle) <= math.pi):
        raise ConfigError(f"turn angle must be within ±180 deg, got {math.degrees(angle)!r}")
    first = "right" if angle >= 0.0 else "left"  # a left turn opens with the left foot
    w = gait.step_width
    poses = []
    for k, side in enumerate(_side_seq(first, n), start=1):
        th = angle * min(k, n - 1) / (n - 1)
        off = (0.5 if side == "left" else -0.5) * w
        poses.append((-off * math.sin(th), off * math.cos(th), th))
    return check_plan(FootstepPlan(_steps(gait, first, poses), w, first,
                                   f"turn(deg={_fmt(math.degrees(angle))}, steps={n})"))


def side_step_plan(gait: GaitParams, distance: float,
                   double_support: float | None = None) -> FootstepPlan:
    """Side steps: each step moves its foot ``distance`` [m] sideways (> 0: left), the
    leading foot first; x and yaw stay 0. ``gait.steps`` steps move the robot
    distance · steps / 2 (an odd count ends with the stance open). The double supports last
    ``double_support`` [s] (default :data:`SIDE_STEP_DOUBLE_SUPPORT`)."""
    if not (math.isfinite(distance) and 0.0 < abs(distance) <= 0.25):
        raise ConfigError(f"side step must be within 0 < |M| <= 0.25 m, got {distance!r}")
    first = "right" if distance > 0.0 else "left"  # the leading foot swings first
    w = gait.step_width
    poses, at = [], {"right": -0.5 * w, "left": 0.5 * w}
    for side in _side_seq(first, gait.steps):
        at[side] += distance
        poses.append((0.0, at[side], 0.0))
    ds = SIDE_STEP_DOUBLE_SUPPORT if double_support is None else double_support
    timing = {k: ds for k in range(gait.steps - 1)}
    return check_plan(FootstepPlan(_steps(gait, first, poses, timing), w, first,
                                   f"side_step(m={_fmt(distance)}, steps={gait.steps})"))


def pause_plan(gait: GaitParams, pause: float, at: int | None = None) -> FootstepPlan:
    """The straight gait with a standing pause of ``pause`` [s] in the double support after
    step ``at`` (default: the middle step, steps // 2)."""
    n = gait.steps
    at = n // 2 if at is None else at
    if not (1 <= at < n):
        raise ConfigError(f"a pause needs a step before and after it: steps={n}, at={at}")
    if not (math.isfinite(pause) and 0.0 < pause <= 30.0):
        raise ConfigError(f"pause must be within 0 < pause <= 30 s, got {pause!r}")
    base = straight_plan(gait)
    poses = [(f.x, f.y, f.yaw) for f in base.steps]
    return check_plan(FootstepPlan(_steps(gait, gait.first_support, poses, {at - 1: pause}),
                                   base.width, gait.first_support,
                                   f"pause(s={_fmt(pause)}, at={at}, steps={n})"))


def _sole_corners(pose: tuple[float, float, float],
                  sole: RobotParams = _SOLE) -> list[tuple[float, float]]:
    """The sole's four corners in the world [m] for a foot at (x, y, yaw) [m, m, rad]; the
    sole spans ``heel_length`` behind and ``foot_length − heel_length`` ahead of the sole
    point, ± ``foot_width``/2 across (``sole``: the robot's parameters, default the design's)."""
    x, y, yaw = pose
    c, s = math.cos(yaw), math.sin(yaw)
    out = []
    for u in (-sole.heel_length, sole.foot_length - sole.heel_length):
        for v in (-0.5 * sole.foot_width, 0.5 * sole.foot_width):
            out.append((x + c * u - s * v, y + s * u + c * v))
    return out


def sole_gap(a: tuple[float, float, float], b: tuple[float, float, float],
             sole: RobotParams = _SOLE) -> float:
    """Separation of two soles at poses a and b, (x, y, yaw) [m, m, rad]: the largest gap
    along any of the rectangles' edge normals (separating-axis theorem) [m]; ≤ 0 when they
    overlap (then it is minus the smallest penetration along those axes). ``sole``: the
    robot's parameters (foot length, heel length, width)."""
    ca, cb = _sole_corners(a, sole), _sole_corners(b, sole)
    best = -math.inf
    for yaw in (a[2], b[2]):
        for nx, ny in ((math.cos(yaw), math.sin(yaw)), (-math.sin(yaw), math.cos(yaw))):
            pa = [nx * px + ny * py for px, py in ca]
            pb = [nx * px + ny * py for px, py in cb]
            best = max(best, min(pb) - max(pa), min(pa) - max(pb))
    return best


def check_plan(plan: FootstepPlan, robot: RobotParams = _SOLE) -> FootstepPlan:
    """The plan, or ConfigError naming the first impossible step (module docstring);
    ``robot``: whose soles must not collide (default the design robot's)."""
    if not 1 <= len(plan.steps) <= 400:
        raise ConfigError(f"a plan needs 1 to 400 steps, got {len(plan.steps)}")
    if plan.first_support not in _OTHER:
        raise ConfigError(f"first_support must be 'right' or 'left', got "
                          f"{plan.first_support!r}")
    if not (math.isfinite(plan.width) and 0.05 <= plan.width <= 0.6):
        raise ConfigError(f"width must be within 0.05-0.6 m, got {plan.width!r}")
    at = {s: plan.initial(s) for s in _OTHER}
    expected = _OTHER[plan.first_support]
    for k, f in enumerate(plan.steps, start=1):
        where = f"step {k}"
        if f.side != expected:
            raise ConfigError(f"{where}: side must be {expected!r} (sides alternate), "
                              f"got {f.side!r}")
        for key in ("x", "y", "yaw", "single_support", "double_support"):
            if not math.isfinite(getattr(f, key)):
                raise ConfigError(f"{where}: {key} must be finite, got {getattr(f, key)!r}")
        if not 0.2 <= f.single_support <= 5.0:
            raise ConfigError(f"{where}: single_support must be within 0.2-5 s, got "
                              f"{f.single_support!r}")
        if not 0.05 <= f.double_support <= 30.0:
            raise ConfigError(f"{where}: double_support must be within 0.05-30 s, got "
                              f"{f.double_support!r}")
        ox, oy, oyaw = at[_OTHER[f.side]]
        reach = math.hypot(f.x - ox, f.y - oy)
        if reach > MAX_REACH:
            raise ConfigError(f"{where}: lands {reach:.3f} m from the other foot (at most "
                              f"{MAX_REACH} m)")
        splay = abs(_wrap(f.yaw - oyaw))
        if splay > MAX_SPLAY:
            raise ConfigError(f"{where}: yaw differs from the other foot's by "
                              f"{math.degrees(splay):.1f} deg (at most "
                              f"{math.degrees(MAX_SPLAY):.0f})")
        gap = sole_gap((f.x, f.y, f.yaw), (ox, oy, oyaw), robot)
        if gap < SOLE_CLEARANCE:
            raise ConfigError(f"{where}: the sole lands {1000 * gap:.0f} mm from the other "
                              f"foot's (the feet would collide; at least "
                              f"{1000 * SOLE_CLEARANCE:.0f} mm)")
        at[f.side] = (f.x, f.y, f.yaw)
        expected = _OTHER[f.side]
    return plan


def load_plan(path: str | Path, gait: GaitParams) -> FootstepPlan:
    """A plan from TOML (module docstring); timings default to ``gait``'s.

    Raises:
        ConfigError: unreadable file, unknown key, wrong type or impossible step (one line
            naming the file and the key).
    """
    data = read_toml(path, "plan")
    src = str(path)
    bad = set(data) - _TOP_KEYS
    if bad:
        raise ConfigError(f"plan {src!r}: unknown key {sorted(bad)[0]!r} (valid: "
                          f"{', '.join(sorted(_TOP_KEYS))})")
    rows = data.get("step")
    if not isinstance(rows, list) or not rows or not all(isinstance(r, dict) for r in rows):
        raise ConfigError(f"plan {src!r}: needs at least one [[step]] table")
    first = data.get("first_support", gait.first_support)
    if first not in _OTHER:
        raise ConfigError(f"plan {src!r}: first_support must be 'right' or 'left', got "
                          f"{first!r}")
    width = gait.step_width
    sides = _side_seq(first, len(rows))
    steps = []
    for k, (row, side) in enumerate(zip(rows, sides, strict=True), start=1):
        bad = set(row) - _STEP_KEYS
        if bad:
            raise ConfigError(f"plan {src!r} step {k}: unknown key {sorted(bad)[0]!r} "
                              f"(valid: {', '.join(sorted(_STEP_KEYS))})")
        for key in ("x", "y"):
            if key not in row:
                raise ConfigError(f"plan {src!r} step {k}: missing {key!r}")
        last = k == len(rows)
        ds_default = gait.final_double_support if last else gait.double_support
        s = row.get("side", side)
        if not isinstance(s, str):
            raise ConfigError(f"plan {src!r} step {k}: side must be a string, got {s!r}")
        steps.append(Footstep(
            _number(row["x"], src, f"step {k} x"), _number(row["y"], src, f"step {k} y"),
            math.radians(_number(row.get("yaw_deg", 0.0), src, f"step {k} yaw_deg")), s,
            _number(row.get("single_support", gait.single_support), src,
                    f"step {k} single_support"),
            _number(row.get("double_support", ds_default), src, f"step {k} double_support")))
    name = data.get("name", src)
    if not isinstance(name, str):
        raise ConfigError(f"plan {src!r}: name must be a string, got {name!r}")
    try:
        return check_plan(FootstepPlan(tuple(steps), width, first, name))
    except ConfigError as err:
        raise ConfigError(f"plan {src!r}: {err}") from None


def _number(v: object, src: str, key: str) -> float:
    if isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(v):
        raise ConfigError(f"plan {src!r}: {key} must be a finite number, got {v!r}")
    return float(v)


def plan_from_options(gait: GaitParams, plan_file: str | None = None,
                      turn_deg: float | None = None, arc_radius: float | None = None,
                      side_step: float | None = None, pause: float | None = None,
                      double_support: float | None = None,
                      robot: RobotParams | None = None) -> FootstepPlan | None:
    """The plan the ``walk`` options name (at most one of them), or None (the straight gait's
    own pattern). ``double_support``: the value given on the command line, if any (the
    side steps' own default otherwise); ``robot``: the configured robot, whose soles the plan
    is checked against too (its feet may be larger than the design's). Raises ConfigError
    (one line) for two at once or a bad value."""
    plan = _named_plan(gait, plan_file, turn_deg, arc_radius, side_step, pause, double_support)
    if plan is not None and robot is not None:
        check_plan(plan, robot)
    return plan


def _named_plan(gait: GaitParams, plan_file: str | None, turn_deg: float | None,
                arc_radius: float | None, side_step: float | None, pause: float | None,
                double_support: float | None) -> FootstepPlan | None:
    given = {name: v for name, v in (("--plan", plan_file), ("--turn", turn_deg),
                                     ("--arc-radius", arc_radius),
                                     ("--side-step", side_step), ("--pause", pause))
             if v is not None}
    if len(given) > 1:
        raise ConfigError(f"choose one footstep plan, got {' and '.join(given)}")
    if plan_file is not None:
        return load_plan(plan_file, gait)
    if turn_deg is not None:
        if not math.isfinite(turn_deg):
            raise ConfigError(f"--turn must be a finite angle in degrees, got {turn_deg!r}")
        return turn_plan(gait, math.radians(turn_deg))
    if arc_radius is not None:
        return arc_plan(gait, arc_radius)
    if side_step is not None:
        return side_step_plan(gait, side_step, double_support)
    if pause is not None:
        return pause_plan(gait, pause)
    return None
