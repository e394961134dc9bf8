"""The ground under the laser beams, relative to the support sole: what eqs. (1)–(4) assume.

**The assumption.** Eqs. (1)–(4) compare each beam's reading d_i with the length d_i^des the
rigid model predicts to the plane of the support sole (``deflection.predicted_beams``: the
plane z = 0 of the support-foot frame). Both see the same floor only if the floor under the
beams *is* the support sole's plane: flat and level between the foot and the beams' spots,
≈ 0.4–0.6 m ahead of the support hinge. Let the floor under beam i lie h_i above that plane
(measured along the sole's normal). A beam near the vertical (direction u, u_z ≈ −1) then
reads d_i = d_i^des − l Δq − h_i/|u_z| (the lean Δq lowers a source at lever l by l Δq), so

    r_i := d_i^des − d_i = l Δq + h_i,

and eq. (3) returns Δq̂ = atan((r − c)/l) ≈ Δq + h/l with h = (h_l + h_r)/2 (c the zero
reference), eq. (4) Δx̂_g = ℓ tan Δq̂ ≈ Δx_g + ℓ h / l. The floor offset reads as a
deflection amplified by ℓ/l (≈ 0.50/0.45 ≈ 1.1 on this robot): the 2 cm step at the beams reads
as Δx_g ≈ 22 mm — four times the walk's whole Δx_g band RMS — and the reaction-force term
K_r K_g Δx_g of eq. (22) turns it into ≈ 2.4 m/s² of COG acceleration command. Cases:

* *Feet and beams on one plane* (a uniform ramp, the feet already on it): h = 0, eqs. (1)–(4)
  hold in the tilted support frame; nothing to correct.
* *Beams on a ramp of slope σ [rad] starting at X, the sole still level*: h = tan σ (x_b − X),
  growing with the beams' travel x_b past X, until the support foot stands on the ramp
  (≈ 2 steps later: the beams lead the support hinge by ≈ 0.45 m). At 5°, 0.45 m of lead:
  h ≈ 39 mm, Δx̂_g error ≈ 44 mm. The reverse at the ramp's end (sole tilted, beams level).
* *A beam crossing a step edge of height H*: r jumps by H within a millisecond — a jump no
  lean can make (the hip plate moves ≲ 0.2 mm per ms; ``LaserGate`` refuses it and then, its
  allowance grown, accepts the new level, which then reads as Δx_g ≈ 1.1 H). When the support
  foot then lands on the step, the *prediction* shifts by H at the re-rooting (the new sole is
  H higher) and the error vanishes — or, for the beam that crossed while the foot stays
  behind, lasts a whole step.
* *Rough ground*: h varies along the beams' path at the rate the robot walks (3 cm bumps at
  0.2 m/s: ≈ 1 Hz), in the band of the ankle resonance itself: no filter of r alone can tell a
  bump from a lean.

**The fix (this estimator).** Keep, per beam, an estimate ĥ_i of h_i and hand eqs. (1)–(4) the
readings d_i + ĥ_i |u_z| (the floor moved back onto the sole's plane):

1. *Step edges re-reference.* e_i := r_i − l Δq_ref is the part of r_i the lean does not
   explain. A change of e_i between accepted samples larger than ``jump`` + ``v_max`` · (time
   since the last accepted sample) is ground, not lean (the same bound ``LaserGate`` uses):
   ĥ_i jumps by the same amount, so e_i − ĥ_i stays continuous. This also absorbs the
   re-rooting shift when the support foot lands on the step (the kinematics then predict a
   jump the measurement does not show).
2. *Slopes and slow ground* need a lean reference the ground does not affect: the support
   ankle's load torque τ_load from its joint DOB (force-sensorless, as the paper's
   observers: between the actuated ankle and the passive hinge there is almost no mass, so the
   motor carries the spring, τ_load ≈ k_θ Δq + c_θ Δq̇; DESIGN.md's findings) — or the IMU
   tilt filter (``estimation.tilt_filter``) where there is one. The belief's k_θ is not good
   enough for it: eq. (5)'s point-mass pendulum gives 447 N m/rad, the logged walks fit
   τ_load / Δq_true ≈ 630 (the hinge has 650), and a 45 % gain error in the lean read from the
   torque made the closed loop fall on the level floor. So a Kalman filter learns the
   stiffness with the ground, from the mean r̄ of the two beams (per-beam edges removed):

       state x = [κ, h, σ]  (κ = 1/k_θ [rad/(N m)], h the ground under the beams [m], σ its
                             slope relative to the sole along the beams' travel [–])
       κ⁺ = κ,  h⁺ = h + σ Δx_b,  σ⁺ = σ + n_σ,  h gets n_h too
                             (Δx_b: the beams' advance in the support frame this period, from
                             the kinematics; 0 across a re-rooting)
       r̄ = l τ_load κ + h + v,   v ~ N(0, R)  (R: the lean the torque does not explain —
                             DOB lag, friction, the 3.5 cm between the actuated ankle and the
                             hinge — and the bushes)

   κ is observable because the lean swings every step (τ_load changes by ≈ 30 N m) while the
   ground changes only with the beams' travel; a ramp is a constant σ (h grows with x_b, not
   with time). The initial κ is the belief's 1/k_θ with a 50 % σ. Without a torque
   (``tau`` None) only the edges are tracked: steps are fixed, slopes are not.

What the fix cannot do: rough ground whose bumps pass the beams faster than the filter
follows (n_h, n_σ) still reads as lean, bounded by the bump height · ℓ/l; a beam that meets the
robot's own foot looks like a step up and back (``LaserGate`` and ``beam_hit_other`` deal with
that); when the robot falls the lean no longer follows the spring and κ wanders.

Tested in ``tests/test_ground_estimator.py`` on synthetic beams over known ramps, steps and
bumps with a known lean, and in the closed loop across a step.

**The map.** Every ``MAP_STEP`` of the beams' travel the estimator keeps (spot, ground height)
in the support frame, moved along at each re-rooting: :meth:`GroundEstimator.height_at` gives
the ground a landing will meet (the beams passed over the next footprint during the previous
step), and the re-rooting takes the landed sole's height from it rather than from the rigid
kinematics (which misplace the landed sole by the old hinge's lean × the step length when the
swing law does not press the foot to z = 0, e.g. when a walker holds it at its touchdown).

Measured in the closed loop (gravity-aware, the fusion estimator and main's DCM stabilizer,
the paper's gait, 8 steps, 2026-12-15; error RMS of the Δx_g estimate against the truth from
the start of the walk until a foot reaches the terrain, i.e. while only the beams see it):
ramps of ±3° and ±5° from x = 0.4 m: off 3.2–5.4 mm, ``edges`` the same, ``torque`` 0.5–0.6 mm;
a 2 cm step up / down at x = 0.765 m (the beams cross the edge at t ≈ 4.7 s,
``docs/terrain_step_up.png``): off 11.1 / 22.6 mm, ``edges`` 0.47 / 2.7 mm, ``torque`` 1.3 /
1.4 mm; rough ±1 cm: off 0.91, ``torque`` 0.88 mm; the level floor: off 0.63, ``edges`` 0.61,
``torque`` 1.80 mm (Δx_g band RMS 5.85 / 5.76 / 6.25 mm, 8/8 steps, travel 98.0 / 98.3 /
98.2 %). Walks: −3° with every mode (8/8, 101 %), −5° only with ``torque`` (8/8, 103 %; off
falls at 5.7 s). The robot still falls on +3°, +5°, the steps and rough ground, at or after
the first landing on them, with the estimate right until then: the swing foot meets ground
the pattern does not know (the walker's part: ``estimation.touchdown``, landing heights from
:meth:`~GroundEstimator.height_at`, footsteps clear of the edges).

**The landed sole's height (issue 16, touchdown-ended swings).** With the walker holding the
foot where it touched (``control.swing``) the rigid kinematics put the landed sole
+1.5…+12 mm high on a level walk (the support hinge's lean and the roll on the sole's edge,
which the encoders miss, times the foot's lever); the controller hands :meth:`reroot` the
encoders' height less :func:`sole_lean` (+0.2…+2.0 mm left). **A zero taken on terrain**: the
beams stand ≈ 0.5 m ahead of the ankles, so terrain from x = 0.4 m is under them while eq. 3's
zero is taken: the zero absorbs its height (a 2 cm step reads as level ground; the edge itself,
between the toes and the beams, is never under a beam). Only a foot can tell: :meth:`touchdown`
re-references every height the beams hold to a landed sole. It is off at the re-rooting by
default (``reref_at_reroot``): once a walk on terrain is disturbed the landed height from the
encoders was 4–13 mm off, worse than the map it would correct.
"""

from __future__ import annotations

import math

import numpy as np

#: The map of the ground along the beams' path: a sample every ``MAP_STEP`` of travel [m],
#: the last ``MAP_SIZE`` kept (≈ 2 m), read within ``MAP_RADIUS`` [m].
MAP_STEP = 0.005
MAP_SIZE = 400
MAP_RADIUS = 0.02


def sole_lean(dx_g: float, dy_g: float, ell: float, z_g: float, x: float, y: float) -> float:
    """How much higher the rigid (encoder) model puts a sole at (x, y) [m] of the support
    frame than it is [m]: the whole robot tilts on the support hinge by Δx_g/ℓ (eq. 4) and
    rolls on the sole's edge by Δy_g/z_g (eq. 1's roll as a lateral lean), which the encoders
    do not see: x Δx_g/ℓ + y Δy_g/z_g, bounded ±5 cm.

    Measured on a level walk (gravity-aware, 8 steps, stabilizer on, 2026-12-15; the
    swing sole's true height from the simulator): true minus model fits
    −1.13 x Δx_g/ℓ − 1.23 y Δy_g/z_g with 0.26 mm RMS residual (of 4.3 mm); at the root
    switches of a level walk with touchdown-ended swings the model put the landed sole
    +1.5…+12 mm high, this correction left +0.2…+2.0 mm."""
    dz = dx_g / ell * x + dy_g / z_g * y
    return min(max(dz, -0.05), 0.05)


class GroundEstimator:
    """ĥ_l, ĥ_r [m]: the floor under each beam above the support sole's plane.

    Args:
        dt: period [s].
        k_theta: the belief's hinge stiffness [N m/rad] (the filter's initial 1/κ).
        jump: smallest change of a beam's unexplained part taken as a ground edge [m].
        v_max: largest plausible rate of that part from lean alone [m/s] (the hip plate's,
            as ``LaserGate``).
        blank: after a re-rooting no edge is read and the filter is not updated for this long
            [s] (the lean jumps there: another hinge carries the body; its DOB settles).
        height_walk, slope_walk: σ of n_h [m] and n_σ [–] per period.
        residual: √R [m].
        reref_min: smallest touchdown-found map error taken as a re-reference [m]
            (:meth:`touchdown`; above the ≈ 2 mm of the landed height's kinematics).
        reref_at_reroot: re-reference at each re-rooting to the landed sole's height.
    """

    def __init__(self, dt: float, k_theta: float = 447.0, jump: float = 0.004,
                 v_max: float = 0.2, blank: float = 0.03, height_walk: float = 2e-6,
                 slope_walk: float = 1e-3, residual: float = 2e-3, reref_min: float = 0.005,
                 reref_at_reroot: bool = False):
        self.dt = dt
        self.jump = jump
        self.v_max = v_max
        self.blank = blank
        self._blank_until = -math.inf
        self.x = np.array([1.0 / k_theta, 0.0, 0.0])
        self.P = np.diag([(0.5 / k_theta) ** 2, 1e-4, 1e-4])
        self.Q = np.diag([0.0, height_walk ** 2, slope_walk ** 2])
        self.R = residual ** 2
        self.offset = [0.0, 0.0]  # per-beam edges [m]
        self.h = [0.0, 0.0]
        self._e = [math.nan, math.nan]
        self._t = [-math.inf, -math.inf]
        self._lever = math.nan
        #: Ground edges detected so far, and touchdown re-references (telemetry).
        self.edges = 0
        self.rereferences = 0
        self.reref_min = reref_min
        #: Re-reference the map to the landed sole at each re-rooting (:meth:`touchdown`
        #: with ``z_landed``; the controller hands the true height, ``sole_lean``). Off by
        #: default: measured with touchdown-ended swings on a 2 cm step at 0.765 m (edges,
        #: 8 steps) the landed height from the encoders less the lean was 4–13 mm off the
        #: truth once the walk was disturbed (the map: < 1 mm), and re-referencing to it
        #: moved the Δx_g estimate 15–40 mm off after the landing on the step.
        self.reref_at_reroot = reref_at_reroot
        #: The landed sole's height used at the last re-rooting [m].
        self.z_landed = 0.0
        self._map_x: list[float] = []  # the map: beam spots (support frame) [m] ...
        self._map_h: list[float] = []  # ... and the ground there above the sole [m] ...
        self._map_s: list[bool] = []  # ... and whether it was taken in single support ...
        self._map_r: list[float] = []  # ... and the reading itself, r̄ − l τ κ [m]
        #: The walk is in single support this period (the walker sets it; each map sample
        #: records it: :meth:`line_at` reads single-support samples only).
        self.single = True
        #: The RMS residual of the last :meth:`line_at` fit [m].
        self.line_residual = math.nan
        #: The sole's heel and toe lengths [m] (design data; the walker's
        #: ``terrain_landing_pitch`` sets them): the raw map then moves at :meth:`reroot` by
        #: :meth:`raw_height_at`, else by the filtered map's height, as the rest.
        self.sole: tuple[float, float] | None = None
        #: The raw map's shift at the last re-rooting [m].
        self.z_landed_raw = 0.0

    @property
    def stiffness(self) -> float:
        """The learnt hinge stiffness 1/κ [N m/rad]."""
        return 1.0 / self.x[0]

    @property
    def slope(self) -> float:
        """σ: the ground's slope under the beams relative to the support sole [–]."""
        return float(self.x[2])

    def height_at(self, x: float) -> float | None:
        """The ground the beams saw at x [m] (support frame, along the sole's x), above the
        support sole's plane [m]: the median of the map within ``MAP_RADIUS``; None if the
        beams never passed there. A walker can take a landing's height from it."""
        xs, hs = self._map_x, self._map_h
        near = [h for xm, h in zip(xs, hs, strict=True) if abs(xm - x) <= MAP_RADIUS]
        if not near:
            return None
        near.sort()
        return near[len(near) // 2]

    def plane_at(self, x0: float, x1: float, max_residual: float = 0.002,
                 min_cover: float = 0.8) -> tuple[float, float] | None:
        """A plane fitted by least squares to the map over [x0, x1] [m] (support frame; a
        sole's length): (height at the middle [m], slope dz/dx [–]) — or None unless the
        map covers ``min_cover`` of the span (5 mm grid) and the fit's residual RMS is at
        most ``max_residual`` [m]: ground that is one smooth plane under the whole sole.
        Why the gate: the slope of two map heights 14 cm apart read 9° across a 2 cm step
        edge (the previous ``map_pitch``); a step's two levels fit a plane with a residual
        of ≈ H/4 (5 mm for 2 cm), a 5° ramp with the map's ±1 mm
        (``tests/test_ground_estimator.py``)."""
        lo, hi = min(x0, x1), max(x0, x1)
        pts = [(xm, h) for xm, h in zip(self._map_x, self._map_h, strict=True)
               if lo <= xm <= hi]
        if len(pts) < max(3, min_cover * (hi - lo) / MAP_STEP):
            return None
        a = np.array(pts)
        xc = 0.5 * (lo + hi)
        A = np.column_stack((np.ones(len(a)), a[:, 0] - xc))
        coef, *_ = np.linalg.lstsq(A, a[:, 1], rcond=None)
        res = float(np.sqrt(np.mean((A @ coef - a[:, 1]) ** 2)))
        if res > max_residual:
            return None
        return float(coef[0]), float(coef[1])

    def line_at(self, x0: float, x1: float, margin: float = 0.05, end_samples: int = 3,
                raw: bool = True) -> tuple[float, float] | None:
        """A line fitted by least squares to the map's *single-support* samples over
        [x0 − margin, x1 + margin] [m] (support frame; a sole's length and a margin):
        (height at the middle of [x0, x1] [m], slope dz/dx [–]); None unless each end
        third of the span (with its margin) holds ``end_samples`` of them.

        Why single support only: in double support the rear (support) sole turns toe-up
        about its heel by 0.01–0.02 rad (the rigid model keeps it flat), which lifts the
        beams' sources by that times their ≈ 0.6 m lever and the map reads the ground low:
        on ``slope:5@1.0`` the double-support samples on the ramp read 10–19 mm below the
        truth, the single-support ones within 3 mm (the sole lies flat while it carries
        the whole weight). The beams travel ≈ 40 % of each step in single support, so the
        samples come in patches; the ends' test asks one patch under the heel and one under
        the toe. Samples without a phase (written directly) count as single-support."""
        lo, hi = min(x0, x1), max(x0, x1)
        third = (hi - lo) / 3.0
        xs = self._map_x
        hs = self._map_r if raw and len(self._map_r) == len(xs) else self._map_h
        flags = self._map_s if len(self._map_s) == len(xs) else [True] * len(xs)
        pts = [(xm, h) for xm, h, f in zip(xs, hs, flags, strict=True)
               if f and lo - margin <= xm <= hi + margin and math.isfinite(h)]
        n_lo = sum(1 for xm, _ in pts if xm <= lo + third)
        n_hi = sum(1 for xm, _ in pts if xm >= hi - third)
        if n_lo < end_samples or n_hi < end_samples:
            return None
        a = np.array(pts)
        xc = 0.5 * (lo + hi)
        A = np.column_stack((np.ones(len(a)), a[:, 0] - xc))
        coef, *_ = np.linalg.lstsq(A, a[:, 1], rcond=None)
        self.line_residual = float(np.sqrt(np.mean((A @ coef - a[:, 1]) ** 2)))
        return float(coef[0]), float(coef[1])

    def raw_height_at(self, x: float) -> float | None:
        """The raw single-support map's ground at x [m] (support frame) above the support
        sole's plane [m]: :meth:`line_at` over the sole (``sole``: heel and toe lengths [m])
        evaluated at x; None without ``sole`` or where the map holds no such line.

        Why (the raw map's shift at :meth:`reroot`): the raw samples are taken in single
        support, the sole lying flat; moved into the landed sole's frame they must drop by the
        ground's height at the landing *in that same map*. :meth:`height_at` reads the
        filtered map, which also holds the double-support samples (the rear sole toe-up): on
        the level floor it put the landings +3.0…+3.3 mm (right foot) and −4.3…−4.9 mm (left)
        high, the true ground 0 (``slope`` of the next landing's line then ±0.016…0.023 by
        foot, the previous frame's samples ±3–6 mm off the new ones; flat, 1 ms, commit
        9195485). The line's own height leaves both frames' samples on one line."""
        if self.sole is None:
            return None
        heel, toe = self.sole
        line = self.line_at(x - heel, x + toe)
        if line is None:
            return None
        return line[0] - line[1] * 0.5 * (toe - heel)  # the line's middle is x + (toe − heel)/2

    def turn(self, pitch: float) -> None:
        """The map turned into a new support frame whose sole is pitched ``pitch`` [rad]
        (toe up +) relative to the old one about its origin (call after :meth:`reroot`, which
        moved the origin): each height h at x becomes h − x tan(pitch). :meth:`reroot`
        shifts the map by the landed sole's height only; without the turn, samples taken
        in the old frame keep the slope they had there, and a sole landed on a ramp from
        level ground would see the ramp's slope behind it and none ahead (the samples the
        beams take in the new frame)."""
        if pitch == 0.0:
            return
        tp = math.tan(pitch)
        self._map_h = [h - xm * tp for xm, h in zip(self._map_x, self._map_h, strict=True)]
        self._map_r = [h - xm * tp for xm, h in zip(self._map_x, self._map_r, strict=False)]

    def edge_between(self, x0: float, x1: float, width: float = 0.04) -> float:
        """The largest change of the mapped ground across ``width`` [m] between x0 and x1
        [m] (support frame), signed (+: up in the direction of x1) [m]; 0 where the beams
        never passed. A step edge of H reads ≈ H; a ramp of slope σ, σ · width (5°: 3.5 mm)."""
        return self.edge_at(x0, x1, width, 0.01)[1]

    def edge_at(self, x0: float, x1: float, width: float = 0.04, step: float = 0.005
                ) -> tuple[float, float]:
        """Where the mapped ground changes most across ``width`` [m] between x0 and x1 [m]
        (support frame, scanned every ``step`` [m]) and by how much, signed as
        :meth:`edge_between`: (x [m], change [m]); (NaN, 0) where the beams never passed.
        A step edge reads its full height over a plateau of windows (each side's median of
        :meth:`height_at` reads one level while the edge lies within ``width`` / 2 of x):
        x is the middle of the run of scan points around the largest change that read at
        least ``0.8`` of it — the edge to about ``step`` (``tests/test_ground_estimator.py``)."""
        lo, hi = min(x0, x1), max(x0, x1)
        n = int(math.floor((hi - lo) / step + 1e-9))
        xs, cs = [], []
        for i in range(n + 1):
            x = lo + i * step
            a, b = self.height_at(x - 0.5 * width), self.height_at(x + 0.5 * width)
            xs.append(x)
            cs.append(math.nan if a is None or b is None else b - a)
        k = max(range(len(cs)), key=lambda i: -1.0 if math.isnan(cs[i]) else abs(cs[i]),
                default=None)
        if k is None or math.isnan(cs[k]) or cs[k] == 0.0:
            return math.nan, 0.0
        best = cs[k]

        def strong(i: int) -> bool:
            return not math.isnan(cs[i]) and cs[i] * best >= 0.8 * best * best

        i0, i1 = k, k
        while i0 > 0 and strong(i0 - 1):
            i0 -= 1
        while i1 < len(cs) - 1 and strong(i1 + 1):
            i1 += 1
        return 0.5 * (xs[i0] + xs[i1]), (best if x1 >= x0 else -best)

    def reroot(self, t: float, z_landed: float, x_landed: float | None = None) -> None:
        """The support switches at t [s] to the foot that landed at ``x_landed`` [m] (old
        support frame; ``SupportKinematics.p_f[0]``), whose sole the rigid kinematics put
        ``z_landed`` [m] above the old support sole (``p_f[2]``: ±0.3 mm on the level floor
        while the swing law presses the foot to z = 0, +H on a step of H, but off by the old
        hinge's lean × 0.25 m when it does not). The landed sole's height is taken from the
        map where the beams passed over the landing (else ``z_landed``): the ground under
        the beams, and the map, are that much lower relative to the new sole. The lean jumps
        too (another hinge carries the body): nothing is read for ``blank``."""
        if x_landed is not None and self.reref_at_reroot:
            self.touchdown(x_landed, z_landed)  # the map re-referenced to the landed sole
        z = None if x_landed is None else self.height_at(x_landed)
        if z is None:
            z = z_landed
        self.z_landed = z
        self.offset[0] -= z
        self.offset[1] -= z
        if x_landed is not None:
            zr = self.raw_height_at(x_landed)
            zr = z if zr is None else zr
            self.z_landed_raw = zr
            self._map_x = [xm - x_landed for xm in self._map_x]
            self._map_h = [h - z for h in self._map_h]
            self._map_r = [h - zr for h in self._map_r]
        self._blank_until = t + self.blank
        self._lever = math.nan
        self._e = [math.nan, math.nan]
        self.h = [self.offset[0] + self.x[1], self.offset[1] + self.x[1]]

    def touchdown(self, x: float, z: float) -> float:
        """Re-reference at a touchdown: the swing foot met the ground at x [m] (support frame)
        with its sole z [m] above the support sole's plane (the encoders' height less the
        lean the lasers see, ``sole_lean``: within ≈ 2 mm on a level walk). The map says
        :meth:`height_at` there; a difference larger than ``reref_min`` is ground the
        beams' zero reference absorbed (they stood on terrain while eq. 3's zero was taken,
        or crossed an edge unseen: in a blank, or while a beam was invalid) — every height
        the beams hold (per-beam offsets and the map) moves by it. Returns the shift [m]
        (0: none, or the beams never passed over x)."""
        h = self.height_at(x)
        if h is None:
            return 0.0
        d = z - h
        if abs(d) < self.reref_min:
            return 0.0
        self.offset[0] += d
        self.offset[1] += d
        self._map_h = [v + d for v in self._map_h]
        self._map_r = [v + d for v in self._map_r]
        self.h = [self.h[0] + d, self.h[1] + d]
        self._e = [e - d for e in self._e]  # the same readings: no edge to find next
        self.rereferences += 1
        return d

    def update(self, t: float, r: tuple[float, float], lever: float,
               tau: float | None = None) -> tuple[float, float]:
        """One pair of beams: r_i = d_i^des − d_i − c [m] (c: eq. 3's zero reference; NaN:
        that beam invalid), the lever l [m] and the support ankle's DOB load torque τ_load
        [N m] (None/NaN: none, edges only). Returns (ĥ_l, ĥ_r)."""
        use = tau is not None and math.isfinite(tau)
        x, P = self.x, self.P
        blank = t < self._blank_until
        if use:  # predict: the ground moves with the beams' travel
            dxb = lever - self._lever if self._lever == self._lever else 0.0
            F = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, dxb], [0.0, 0.0, 1.0]])
            x[:] = F @ x
            P[:] = F @ P @ F.T + self.Q
        self._lever = lever
        lean = lever * tau * x[0] if use else 0.0
        z, zr, m = 0.0, 0.0, 0
        for i in (0, 1):
            ri = r[i]
            if not math.isfinite(ri):
                continue
            e = ri - lean - x[1] - self.offset[i]  # what neither lean nor ground explains
            last = self._e[i]
            if not blank and last == last and \
                    abs(e - last) > self.jump + self.v_max * (t - self._t[i]):
                self.offset[i] += e - last  # a ground edge: re-reference, read no lean
                self.edges += 1
                e = last
            self._e[i], self._t[i] = e, t
            z += ri - self.offset[i]
            zr += ri
            m += 1
        if use and m and not blank:
            H = np.array([lever * tau, 1.0, 0.0])
            PH = P @ H
            K = PH / (H @ PH + self.R)
            x += K * (z / m - H @ x)
            P -= np.outer(K, PH)
        h = x[1] if use else 0.0
        self.h = [self.offset[0] + h, self.offset[1] + h]
        if m and not blank and (not self._map_x or abs(lever - self._map_x[-1]) >= MAP_STEP):
            self._map_x.append(lever)  # the beams' spot ≈ the sources' x (beams near vertical)
            self._map_h.append(0.5 * (self.h[0] + self.h[1]))
            self._map_s.append(self.single)
            self._map_r.append(zr / m - lean if use else math.nan)
            if len(self._map_x) > MAP_SIZE:
                del self._map_x[0], self._map_h[0], self._map_s[0], self._map_r[0]
        return self.h[0], self.h[1]

    def corrected(self, d: tuple[float, float], u_z: tuple[float, float]) -> tuple[float, float]:
        """The readings as if the floor were the sole's plane: d_i + ĥ_i / |u_z,i| [m]."""
        return (d[0] + self.h[0] / abs(u_z[0]), d[1] + self.h[1] / abs(u_z[1]))
