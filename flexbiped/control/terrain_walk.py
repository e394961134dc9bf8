"""The walker's side of the swing on unknown ground (``balance.terrain_swing``; issue 16).

:class:`~flexbiped.control.swing.TerrainSwing` owns one swing's state machine (lift-off, the
landing's height and pitch, the DOB touchdown, the reference it reshapes). What it needs from
the walk, and what the walk needs from it, happens here, once per period in
:meth:`TerrainWalk.update` (before the reference fill) and :meth:`TerrainWalk.fill` (after
it): at the root switch the rear foot starts from the height the front foot landed on; once
the new root is in place the ground map (``estimation.ground``) gives the landing's height,
the edge the sole would straddle (the landing moved off it, the pattern re-planned) and the
pitch; an actual landing off the plan re-plans the pattern from where the foot is; a
touchdown far from the planned landing holds the foot where it touched (or, before a mapped
step down, scrapes on). The plan itself stays the walker's: it is re-planned through the
``replan`` callback the walker hands over (``Walker._replan_landing``).

Nothing here reads the simulator: the controller's state (``control.controller``), the
walker's landings and the sole's design size.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import replace
from typing import TYPE_CHECKING

import numpy as np

from flexbiped.control.estimation.ground import sole_lean
from flexbiped.control.estimation.sole_tilt import SoleTilt
from flexbiped.control.swing import EDGE_CLEAR, EDGE_MIN, TerrainSwing, blend, clear_of_edge

if TYPE_CHECKING:
    from flexbiped.control.controller import Controller

#: A swing that touches down farther than this from its planned landing [m] is held where it
#: touched (``control.swing``), not finished along the plan on the ground.
HOLD_DISTANCE = 0.02

#: The landing pitch (``TerrainSwing.landing_pitch``) is read from the map over the first
#: ``LANDING_PITCH_UNTIL`` of the single support and moves toward it at most
#: ``LANDING_PITCH_RATE`` [rad/s] (the swing sole's pitch target blends toward it).
LANDING_PITCH_UNTIL = 0.6
LANDING_PITCH_RATE = 0.5
#: Fitted slopes below this are taken as level [–] (0.052 ≈ 3°): measured reads of the line
#: on the level floor ±0.025, on the −5° ramp's uniform part up to 0.035, on ``slope:5@0.77``
#: 0.037 (the support already on the ramp: truth 0); the first landing on ``slope:5@1.0``
#: read 0.070 (truth 0.087).
LANDING_PITCH_MIN = 0.052
#: A line whose residual RMS exceeds this is no ramp [m] (the pitch is left as it is): the
#: lines over ramps and level ground read 0.3–2.3 mm, those across the 2 cm steps' edges
#: 5.7–26 mm (``step:±0.02@0.77``, 0 and 1 ms: pitched there, the step down fell at 7.5 s).
LANDING_PITCH_RESIDUAL = 0.004

#: The COG lean over a newly pitched root (``TerrainSwing.cog_lean``) blends in over this
#: fraction of the single support (0: a step at the root switch).
LEAN_BLEND = 0.6
#: With ``TerrainSwing.pitch_feedforward`` the lean is a step at the root switch instead.
LEAN_STEP = True

#: With ``TerrainSwing.pitch_feedforward``, a pitched root's pitch is re-measured by the IMU
#: (``estimation.sole_tilt.SoleTilt.pitch``, the gyro and encoders): averaged over
#: ``TILT_READ`` (s after the root switch, in single support) and, where it differs from the
#: map's by more than ``TILT_MIN`` [rad], the lean and the feed-forward's gravity move to it
#: by b(s) over ``TILT_BLEND`` (s after the switch); the root's pitch is then the IMU's.
TILT_READ = (0.15, 0.3)
TILT_BLEND = (0.3, 0.75)
TILT_MIN = 0.005

#: ``replan(k, j, (x, y))``: the walker's pattern re-planned at index k with step j landed at
#: (x, y) [m] (world); returns the phase in force at k.
Replan = Callable[[int, int, tuple[float, float]], object]


class TerrainWalk:
    """The touchdown-ended swings on unknown ground, as the walker runs them.

    Args:
        swing: the swing's state machine (``control.swing.TerrainSwing``).
        controller: the whole-body controller the walker owns (its root, kinematics, ground
            map, DOB torques and laser deflections are read; its ``swing_pitch`` written).
        replan: the walker's re-plan of one landing (:data:`Replan`).
        start: standing time before the pattern starts [s] (pattern time = t − start).
        heel, toe: the sole's length behind and ahead of the ankle [m] (design data).
        ell, z_g: the belief's pendulum length and COG height [m] (``sole_lean``, the COG
            lean over a pitched root sole).
        window: the standing window [s] (the IMU's gyro bias, ``estimation.sole_tilt``).
    """

    def __init__(self, swing: TerrainSwing, controller: Controller, replan: Replan,
                 start: float, heel: float, toe: float, ell: float, z_g: float,
                 window: tuple[float, float] = (0.3, 1.0)) -> None:
        self.swing = swing
        self.c = controller
        self._replan = replan
        self.start = start
        self._heel, self._toe = heel, toe
        self._ell, self._z_g = ell, z_g
        if swing.landing_pitch and controller.ground is not None:
            # the raw map's re-rooting shift from its own line at the landing (estimation.ground)
            controller.ground.sole = (heel, toe)
        self._heights = False  # the swing's heights still to be read (new frame)
        self._turn = 0.0  # the new root's landed pitch (the map turns by it)
        #: The COG lean over the pitched root applied now [m] (``TerrainSwing.cog_lean``;
        #: the walker's stabilizer measures the COG less it) and its blend (from, to, t0).
        self.lean_x = 0.0
        self._lean_blend = (0.0, 0.0, -math.inf)
        #: (t, step, fitted slope [–]) of the landing-pitch reads (telemetry)
        self.pitch_reads: list[tuple[float, int, float]] = []
        self._replanned = False  # this swing's landing re-planned (double support)
        #: the IMU's sole tilt (``pitch_feedforward``; :meth:`observe`), its reads over
        #: ``TILT_READ`` this root, the root switch's time and the correction (from, to) [rad]
        self.tilt = SoleTilt(swing.dt, window) if swing.pitch_feedforward else None
        self._tilt_sum, self._tilt_n = 0.0, 0
        self._t_root = -math.inf
        self._tilt_fix: tuple[float, float] | None = None
        #: (t, step, map pitch, IMU pitch) [rad] of each correction (telemetry)
        self.tilt_fixes: list[tuple[float, int, float, float]] = []

    @property
    def tilted(self) -> bool:
        """The pitched root's gravity in force (``pitch_feedforward`` and the IMU's tilt
        running: its gyro bias learnt in the standing window). Without an IMU the map's
        pitch alone is ≈ 0.02 rad off and the tilted feed-forward with it made the −5° ramp
        from 1.0 m fall earlier (11.4 s against 13.3 s, 1 ms): the lean blends in and the
        feed-forward stays level, as ``terrain_landing_pitch`` alone."""
        return self.tilt is not None and self.tilt.ready

    def observe(self, m) -> None:
        """The IMU's sole tilt, one period (``pitch_feedforward``; the walker calls it with
        the measurement before :meth:`update`): the gyro, the rigid beam direction and the
        support hinge's deflection from the ankle torque (``estimation.sole_tilt``). Over
        ``TILT_READ`` of a pitched root's single support its pitch is averaged; then the
        correction of the lean and of the feed-forward's gravity is set (:meth:`fill`)."""
        tl, c = self.tilt, self.c
        if tl is None or c.support is None:
            return
        kappa = 1.0 / (c.ground.stiffness if c.ground is not None else c.k_theta)
        tl.update(m.t, m.gyro, m.gyro_valid, c.kin.vectors[4],
                  kappa * c.support_ankle_torque())
        ts = self.swing
        if not tl.ready or ts.support_pitch == 0.0 or self._tilt_fix is not None:
            return
        dt = m.t - self._t_root
        if TILT_READ[0] <= dt < TILT_READ[1] and m.gyro_valid:
            self._tilt_sum += tl.pitch
            self._tilt_n += 1
        elif dt >= TILT_READ[1] and self._tilt_n > 0:
            psi = self._tilt_sum / self._tilt_n
            self._tilt_n = 0
            if abs(psi - ts.support_pitch) > TILT_MIN:
                self._tilt_fix = (ts.support_pitch, psi)
                self.tilt_fixes.append((m.t, ts.step, ts.support_pitch, psi))
                ts.support_pitch = psi

    def update(self, t: float, k: int, ph, landings: list[tuple[float, float]]):
        """Lift-off, the landing's height and pitch from the ground estimate, touchdown;
        an actual landing off the plan re-plans the pattern. ``landings``: the walker's
        current landing (x, y) [m] (world) of each step. Returns the phase in force."""
        ts, c = self.swing, self.c
        if ph.kind == "single" and ph.step != ts.step:
            # this period the root switches to the front foot (in c.step): the rear foot
            # starts from the height the front foot landed on, negated (and the ground's pitch)
            z0, prev = (-ts.z_front, ts.pitch) if ts.landing is not None else (0.0, 0.0)
            ts.support_pitch += prev  # the new root's sole pitch to the world [rad]
            self._turn = prev
            self._lean_blend = (self.lean_x, self._z_g * math.tan(ts.support_pitch), t)
            self._t_root, self._tilt_fix = t, None
            self._tilt_sum, self._tilt_n = 0.0, 0
            if self.tilted and c.inverse.pitch != ts.support_pitch:
                # the new root's gravity in the feed-forward (``control.feedforward``)
                c.inverse = replace(c.inverse, pitch=ts.support_pitch)
            ts.lift_off(t, ph.step, z0, 0.0, ph.t1 + self.start, ph.t1 - ph.t0,
                        pitch0=-prev, move=(ph.swing_from, ph.swing_to))
            self._heights = True
            self._replanned = False
            return ph
        if ts.step == 0 or ph.step != ts.step or c.support != ph.support:
            return ph
        if self._heights:  # the new root is in place: its frame's ground map
            self._heights = False
            g = c.ground
            if g is not None and ts.landing_pitch:
                g.turn(self._turn)
            if g is not None:
                x = landings[ts.step - 1][0] - float(c.origin[0])
                h = g.height_at(x)
                ts.h_map = math.nan if h is None else h
                x0 = float(c.p_f[0])  # the lifted foot, new support frame
                ts.edge = g.edge_between(x0, x)
                # the map's landing height only across an edge (on ramps and rough ground
                # the flat plan in the support frame did better: see control.swing)
                use = h is not None and ts.map_height and abs(h) >= ts.map_min and \
                    abs(ts.edge) > EDGE_MIN
                ts.h = h if use else 0.0
                if ts.edge_clear and abs(ts.edge) > EDGE_MIN:
                    ph = self._clear_edge(k, ph, g, x0, x, landings)
                if ts.map_pitch:  # only where the map is one plane under the whole sole
                    plane = g.plane_at(x - self._heel, x + self._toe)
                    if plane is not None and abs(plane[1]) >= ts.pitch_min:
                        ts.pitch = math.atan(plane[1])
        if c.ground is not None:
            c.ground.single = ph.kind == "single"
            if ts.landing_pitch and ph.kind == "single" and ts.landing is None and \
                    t < ts.t0 + LANDING_PITCH_UNTIL * ts.T_ss:
                self._landing_pitch(t, c.ground, landings)
        if ph.kind == "double" and ts.landed and ts.replan and not self._replanned:
            # the first period of the double support: re-plan from where the foot is
            self._replanned = True
            new = (float(c.p_f[0] + c.origin[0]), float(c.p_f[1] + c.origin[1]))
            old = landings[ts.step - 1]
            if math.hypot(new[0] - old[0], new[1] - old[1]) > 0.005:
                ph = self._replan(k, ts.step, new)
        fx, fy, fz = c.p_f.tolist()
        kind = ts.update(t, c.swing_load_torques(), c.kin.J_f[:, 6:12], (fx, fy, fz),
                         self.sole_lean(fx, fy))
        if kind is not None:  # touched away from the planned landing: no dragging it there
            lx, ly = landings[ts.step - 1]
            far = math.hypot(lx - fx - float(c.origin[0]), ly - fy - float(c.origin[1]))
            if far > HOLD_DISTANCE and ph.kind == "single" and ts.scrapes < ts.max_scrapes \
                    and ts.edge < -EDGE_MIN:
                ts.scrape(t)  # the heel on the upper level before a mapped step down
            else:
                ts.hold_xy = ts.hold_xy or (ts.hold_early_xy and far > HOLD_DISTANCE)
        return ph

    def _landing_pitch(self, t: float, g, landings: list[tuple[float, float]]) -> None:
        """The swing's landing pitch ``TerrainSwing.pitch`` [rad] (relative to the support
        sole, toe up +) toward atan of the slope of the map's single-support line under the
        landing sole (``GroundEstimator.line_at`` over the sole's design length), 0 where
        that lies within ``TerrainSwing.pitch_min`` of level, by at most
        ``LANDING_PITCH_RATE`` [rad/s]; unchanged where the map holds no such line.

        Why: the swing plans a sole parallel to the support sole. The first landing on a
        5° ramp then comes down on its toe tip, its heel 14–19 mm above the ramp
        (``slope:5@1.0``: sole pitch 0.022 rad at the touchdown, the ramp 0.087): it carries
        0–60 N in its double support, and as the support foot stands on its toe for 0.15 s
        (true COP +120 mm, the COG 60 mm behind the ankle: ≈ 3 m/s² backward) — the COG
        stalls and falls back over the heel. The beams pass over the landing's heel in the
        previous step's single support and over its toe early in this one (0.44 m ahead of
        the feet), so the fit is there in the swing's first quarter; the rate keeps the
        pitch target continuous (the swing law tracks it in 0.2 s)."""
        ts, c = self.swing, self.c
        x = landings[ts.step - 1][0] - float(c.origin[0])
        line = g.line_at(x - self._heel, x + self._toe)
        if line is None:
            return
        slope = line[1]
        self.pitch_reads.append((t, ts.step, slope, g.line_residual))
        if g.line_residual > LANDING_PITCH_RESIDUAL:
            return
        target = math.atan(slope) if abs(math.atan(slope)) >= LANDING_PITCH_MIN else 0.0
        step = LANDING_PITCH_RATE * ts.dt
        ts.pitch += min(max(target - ts.pitch, -step), step)

    def _clear_edge(self, k: int, ph, g, x0: float, x: float,
                    landings: list[tuple[float, float]]):
        """The swing's landing at x [m] (support frame; from x0) moved off the mapped edge
        its sole would straddle (``control.swing.clear_of_edge``, the sole's design size):
        the pattern re-planned from now (later steps translate with it), the swing's
        height and path re-read. Returns the phase in force."""
        ts, c = self.swing, self.c
        xe, _ = g.edge_at(x0, x + self._toe + EDGE_CLEAR)
        new = clear_of_edge(x, xe, self._heel, self._toe)
        if new == x:
            return ph
        _, ly = landings[ts.step - 1]
        ph = self._replan(k, ts.step, (new + float(c.origin[0]), ly))
        ts.x_move = (ph.swing_from, ph.swing_to)
        ts.edge_moves.append((ts.step, new - x))
        h = g.height_at(new)
        if h is not None and ts.h != 0.0:
            ts.h = h
        return ph

    def fill(self, t: float, ph, buf: np.ndarray) -> None:
        """The swing reference reshaped for the ground, the swing pitch, the COG height
        (``buf``: the walker's reference sample, ``LiveSample._buf``, filled this period)."""
        ts, c = self.swing, self.c
        if ts.step == 0 or ph.step != ts.step:
            return
        ts.shape(t, buf, ph.kind == "single", (float(c.origin[0]), float(c.origin[1])),
                 self.sole_lean(float(c.p_f[0]), float(c.p_f[1])))
        c.swing_pitch = ts.pitch_offset(t)
        if ts.cog_lean:
            # the root's sole pitched by θ to the world: gravity leans by θ in its frame, and
            # the COG over the ankle along gravity lies z_g tan θ ahead of it along the sole
            a, b, t0 = self._lean_blend
            # with the tilted feed-forward a step at the root switch (the world COG stays
            # where it is: the new frame's coordinates jump by the lean), else blended
            fraction = 0.0 if self.tilted and LEAN_STEP else LEAN_BLEND
            if fraction > 0.0:
                w, dw, ddw = blend((t - t0) / (fraction * (ph.t1 - ph.t0)))
                r = 1.0 / (fraction * (ph.t1 - ph.t0))
            else:
                w, dw, ddw, r = 1.0, 0.0, 0.0, 0.0
            if ph.kind != "single":
                w, dw, ddw = 1.0, 0.0, 0.0
            self.lean_x = a + (b - a) * w
            buf[3] += self.lean_x
            buf[9] += (b - a) * dw * r
            buf[15] += (b - a) * ddw * r * r
            if self._tilt_fix is not None:
                self._fix_tilt(t, buf)
        if ph.kind == "double":
            z, vz, az = ts.cog_height(t, ph.t0 + self.start, ph.t1 - ph.t0)
            buf[5] += z
            buf[11] += vz
            buf[17] += az

    def _fix_tilt(self, t: float, buf: np.ndarray) -> None:
        """The IMU's correction of a pitched root (:meth:`observe`): the lean from
        z_g tan(map pitch) to z_g tan(IMU pitch) and the feed-forward's gravity with it, by
        b(s) over ``TILT_BLEND`` after the root switch (``buf``: the reference sample)."""
        p0, p1 = self._tilt_fix
        t0, t1 = self._t_root + TILT_BLEND[0], self._t_root + TILT_BLEND[1]
        r = 1.0 / (t1 - t0)
        w, dw, ddw = blend((t - t0) * r)
        d = self._z_g * (math.tan(p1) - math.tan(p0))
        buf[3] += d * w
        buf[9] += d * dw * r
        buf[15] += d * ddw * r * r
        self.lean_x += d * w
        pitch = p0 + (p1 - p0) * w
        c = self.c
        if c.inverse.pitch != pitch:
            c.inverse = replace(c.inverse, pitch=pitch)

    def sole_lean(self, x: float, y: float) -> float:
        """The rigid model's error in a sole's height at (x, y) [m] (support frame; 0 when the
        set reads no laser): ``estimation.ground.sole_lean``."""
        c = self.c
        if not c.lasers_used:
            return 0.0
        return sole_lean(c.dx_g, c.beta * c.dy_roll, self._ell, self._z_g, x, y)
