"""The walking controller a robot driver builds: ``Walker(cfg, gains, plan).step(m) -> Command``.

One object composes, inside ``flexbiped.control``: the footstep plan and its LIPM pattern
(``flexbiped.pattern``, re-planned when a step is adapted), the DCM stabilizer and the step
adaptation (``control.balance``), and the paper's whole-body controller (``control.controller``,
eqs. 1–29), which tracks the reference the walker hands it. The paper-only path — a
``Controller`` on a fixed pattern — stays as it was for the reproduction.

One period, top to bottom (:meth:`Walker.step`):

1. the plan's row at t (COG, swing foot, ZMP, jerk and snap; world frame);
2. from the last period, the encoder COG x_g (world, through the controller's re-rooted
   origin) and the load x_g + Δx_g (eq. 4) with the lateral shift of the measured roll
   (eq. 1) where the gain set reads the lasers; at a root switch the encoder COG's jump (the
   new root's rigid frame is tilted by the hinge deflections) goes into the COG reference
   offset, so the COG law sees no kick;
3. the DCM stabilizer (``control.balance``): its measured deviation (encoder COG by default)
   filtered into ξ_e, the ZMP offset within the support box, and the COG reference offset
   (position … snap), in the phases ``balance.dcm_phases`` (double support by default; else
   the offset relaxes to the plan); beside it an estimator of the *load's* DCM (lasers);
4. in single support, step adaptation from the load's DCM: a landing moved by the error
   predicted at touchdown re-plans the pattern from the adapted steps; the reference stays
   continuous (the COG jump goes into the offset, the swing-foot jump into a quintic that
   vanishes at touchdown); the swing height follows the tilt the lasers see; in double
   support the front foot follows the measured backward lean down (it hovered: the cause of
   the lost backward pushes, ``params.balance``); in double support the lift-off waits
   while the load's DCM is behind the schedule or the front ankle (step-timing adaptation,
   ``control.balance.lift_off_hold``: the pattern re-planned with that double support
   longer);
5. the whole-body controller's step on the modified reference: torques (with the
   stabilizer and a set whose COG law is stable on the pendulum plant, the reaction force
   acts in double support too, as in the paper).

Beyond the paper, off by default (issue 15, cadence; ``gait``): in double support the front
foot's height follows the lean the lasers see (``landing_lean``) or the plan's share of the
weight measured by the DOBs (``double_support_load``); the walking double supports keep the
stiff foot gains (``stiff_walking_double_support``); the swing ankle's posture law follows its
level target's rate in single support (``swing_level_rate``,
``control.balance.swing_ankle_rate``). With the stabilizer, the lean the front foot follows
down is bounded by the rear foot's measured load (``balance.front_lean_by_root_load``,
``FrontFoot.lean_bound``; the front foot's laws: ``control.balance.front_foot``), the load
law's share follows the ZMP the stabilizer asks for, not the plan's
(``balance.load_share_from_zmp_cmd``: the front foot takes no weight the DCM cannot carry
yet), and step adaptation's prediction counts the swing foot's own braking
(``balance.adaptation_swing_momentum``). Off, none of them touches the reference.

On unknown ground (issue 16, off by default), two collaborators the walker owns and calls in
the period: the touchdown-ended swings (``balance.terrain_swing``,
``control.terrain_walk.TerrainWalk`` around ``control.swing.TerrainSwing``) and the COG lean
over a tilted support sole (``balance.terrain_lean``, ``control.balance.terrain_lean``).

The per-period arithmetic of 3 and the reference fill run compiled
(``control.balance.dcm_kernel``; the Python reference stays in ``DcmStabilizer``): the walker
adds ≈ 6.5 µs to the controller's step (was ≈ 23 µs; ``flexbiped bench``'s
``walker_step_us``).

With ``balance.dcm_feedback`` false none of 2–4 touches the reference (the paper's path, bit
for bit); the DCM telemetry is still computed.

Nothing here reads the simulator: only the ``Measurement``, the belief (``cfg.belief``) and
the robot's design data (foot size, via ``cfg.robot.as_designed()``).
"""

from __future__ import annotations

import math
import time

import numpy as np

from flexbiped.control.balance.dcm_kernel import fill_reference
from flexbiped.control.balance.dcm_stabilizer import DcmStabilizer
from flexbiped.control.balance.front_foot import FrontFoot
from flexbiped.control.balance.landing_compliance import LandingCompliance
from flexbiped.control.balance.lift_off_hold import LiftOffHold
from flexbiped.control.balance.loop_model import cog_law_growth
from flexbiped.control.balance.step_adaptation import StepAdapter, swing_terms
from flexbiped.control.balance.swing_ankle_rate import SwingAnkleRate
from flexbiped.control.balance.terrain_lean import TerrainLean
from flexbiped.control.controller import Controller
from flexbiped.control.heading import yawed_support_box
from flexbiped.control.measurement import Command, Measurement
from flexbiped.control.swing import TerrainSwing
from flexbiped.control.terrain_walk import TerrainWalk
from flexbiped.params import Config, GaitParams
from flexbiped.pattern.footsteps import FootstepPlan
from flexbiped.pattern.plan_pattern import PlanPattern
from flexbiped.pattern.polynomials import poly_eval, quintic
from flexbiped.pattern.swing_momentum import feedforward_terms, swing_momentum_coefficients
from flexbiped.pattern.swing_profile import sole_margin_profile, sole_rooms
from flexbiped.pattern.walking_pattern import WalkingPattern

#: Standing time before the pattern starts [s] (the laser zero reference is taken then).
START = 1.0
#: Plan-row columns the stabilizer reads each period: COG x, y, its velocity x, y, ZMP x, y.
_PLAN_COLS = [3, 4, 9, 10, 21, 22]
#: Largest correction of the last step's swing yaw [rad] (:meth:`Walker._last_step_yaw`).
FINAL_YAW_FIX = math.radians(6.0)


class LiveSample:
    """The reference sample the walker hands its controller each period (the attributes of
    :class:`~flexbiped.control.reference.GridSample`, views of one buffer)."""

    __slots__ = ("t", "phase", "support", "task", "support_pos", "com_jerk", "com_snap",
                 "yaw", "_buf")

    def __init__(self, yaw: bool = False) -> None:
        self._buf = b = np.zeros(32)
        self.t, self.phase, self.support = 0.0, "double", "right"
        self.task, self.support_pos = b[0:18], b[18:21]
        self.com_jerk, self.com_snap = b[21:23], b[23:25]
        #: a footstep plan's yaws (``pattern.plan_pattern.YAW_COLUMNS``), None when straight
        self.yaw = b[25:32] if yaw else None

    com_pos = property(lambda self: self.task[3:6])
    com_vel = property(lambda self: self.task[9:12])
    com_acc = property(lambda self: self.task[15:18])
    swing_pos = property(lambda self: self.task[0:3])


class _LiveReference:
    """``sample(t)`` returns the walker's current sample (built before the controller runs)."""

    def __init__(self, sample: LiveSample):
        self.s = sample
        self.jitter_count = 0

    def sample(self, t: float) -> LiveSample:
        return self.s


class Walker:
    """DCM-stabilised walking on a re-plannable LIPM pattern around the paper's controller.

    Args:
        cfg: parameters; ``cfg.belief`` is the plant model, ``cfg.balance`` the stabilizer.
        gains: the COG gain set (``control.gain_sets.gain_set``).
        plan: the gait (default ``cfg.gait``: the straight ``WalkingPattern``), or a footstep
            plan (``pattern.footsteps``: the ``PlanPattern`` with yaw; issue 16).
        start: standing time before the pattern starts [s].
        tail: time tabulated after the pattern's end [s] (the robot stands).
        model: the controller's rigid model (built from the design data if None).
        compiled: the compiled dense step (see ``Controller``).

    Telemetry (world frame, read by loggers): ``dcm`` (x, y) the measured (filtered) DCM of
    the load, ``dcm_ref`` the plan's, ``zmp_cmd`` the ZMP the stabilizer asks for,
    ``landings`` the current landing of each step, ``adaptations`` [(t, step, (x, y))],
    ``replan_time_max`` the longest re-plan [s].
    """

    def __init__(self, cfg: Config, gains, plan: GaitParams | FootstepPlan | None = None,
                 start: float = START, tail: float = 1.0, model=None, compiled: bool = True):
        self.cfg = cfg
        #: the footstep plan (None: the straight gait's pattern)
        self.footsteps = plan if isinstance(plan, FootstepPlan) else None
        if self.footsteps is not None:
            self.gait = cfg.gait.model_copy(update={"steps": len(plan.steps),
                                                    "first_support": plan.first_support})
        else:
            self.gait = plan if plan is not None else cfg.gait
        self.dt = dt = cfg.sim.control_period
        self.start = start
        self.bal = b = cfg.balance
        self.g = cfg.belief.gravity
        if model is None:  # the controller's rigid model (design data), built once here
            from flexbiped.model.biped import build_model
            _, model = build_model(cfg.robot.as_designed(), cfg.sensors.laser, cfg.belief.z_g,
                                   cfg.sim.timestep)
        #: the swing leg's momentum in the pattern (``pattern.swing_momentum``), or None
        self.swing_momentum = (swing_momentum_coefficients(model) if self.gait.swing_momentum
                               else None)
        #: (g/ℓ, z_g/g, K_g/M) of the swing-momentum pattern's consistent feed-forward
        #: (:meth:`_swing_feedforward`; the straight gait's pattern carries the momentum, a
        #: footstep plan's does not), or None
        self._swing_ff = ((cfg.belief.gravity / cfg.belief.pendulum_length,
                           self.gait.z_g / self.g, cfg.belief.stiffness / cfg.belief.mass)
                          if self.swing_momentum is not None and self.footsteps is None and
                          self.gait.swing_momentum_feedforward else None)
        #: the swing foot's forward profile (``gait.swing_profile``, ``pattern.swing_profile``)
        self.swing_shape = None
        if self.gait.swing_profile == "sole_margins":
            self.swing_shape = sole_margin_profile(*sole_rooms(cfg.robot.as_designed(),
                                                               cfg.balance.zmp_margin))
        #: per step but the last: its double support's duration [s] (the lift-off hold)
        self._ds = [self.gait.double_support] * max(self.gait.steps - 1, 0)
        self.pattern = self._make_pattern()
        self.omega = self.pattern.omega
        self.n = int(round((start + self.pattern.duration + tail) / dt)) + 1
        self._times = np.arange(self.n) * dt - start
        self._rows, self._idx = self.pattern.sample_many(self._times)
        self._plan_xy: list = []
        self._plan_changed(0)
        self.original_landings = [(x, y) for _, x, y in self.pattern.footprints[2:]]
        self.landings = list(self.original_landings)
        # yaw references: a footstep plan's, or zeros (the straight gait) with a heading kept
        self.sample = LiveSample(yaw=self.footsteps is not None or
                                 cfg.controller.odometry in ("encoders", "imu"))
        #: step adaptation's limits are in world axes: it acts on straight plans only
        self._may_adapt = self.footsteps is None or self.footsteps.is_straight
        #: a plan that turns: the stabilizer runs in the walk's axes (:meth:`_to_walk`)
        self._turns = not self._may_adapt
        self.calibrate = (min(0.3, 0.3 * start), max(start - 0.1, 0.5 * start))
        self.controller = Controller(cfg, gains, _LiveReference(self.sample), model=model,
                                     calibrate=self.calibrate, compiled=compiled)
        #: front foot follows the floor down in double support (see ``_fill``); not with
        #: the touchdown-ended swings (``terrain_swing``), which own the foot's height
        self._lower_front = bool(b.dcm_feedback and b.front_foot_follows_lean and
                                 self.controller.lasers_used and not b.terrain_swing)
        #: the paper's eq. (22) in double support too (``params.balance``), where the
        #: reaction-force loop is stable on the pendulum plant (gravity-aware, not eq. 29),
        #: and only with the front foot down (measured: without it the nominal walk falls,
        #: with the terrain swing too)
        self.ds_reaction = False
        xg = getattr(gains, "x_gains", None)
        if self._lower_front and b.double_support_reaction and xg is not None and xg.K_r > 0:
            bel = cfg.belief
            self.ds_reaction = cog_law_growth(xg, bel.mass, bel.stiffness, bel.damping,
                                              bel.pendulum_length, bel.z_g, bel.gravity) < 0.0
            if self.ds_reaction:
                self.controller.reaction_in_ds = True
        self.stabilizer = DcmStabilizer(self.omega, b.dcm_gain, b.dcm_filter_cutoff, dt,
                                        b.max_offset, compiled=compiled)
        #: the load's DCM (lasers where the set reads them) for step adaptation and telemetry
        self.estimator = DcmStabilizer(self.omega, b.dcm_gain, b.dcm_filter_cutoff, dt,
                                       b.max_offset, compiled=compiled)
        self.adapter = StepAdapter(b, self.omega)
        self.controller.heading.pelvis_on_support = bool(b.heading_pelvis_on_support)
        #: A_x/(M g) [s²] of the swing leg's momentum for step adaptation's prediction
        #: (``balance.adaptation_swing_momentum``), or None
        self._adapt_swing = None
        if b.dcm_feedback and b.step_adaptation and b.adaptation_swing_momentum:
            sm = self.swing_momentum or swing_momentum_coefficients(model)
            self._adapt_swing = sm.a_x / (sm.mass * self.g)
        self._box = (-1.0, 1.0, -1.0, 1.0)
        #: (k0, rows from k0, k1, step, landing): the plan of an adapted step as it stood at
        #: its start, which the estimator measures against until touchdown (index k1)
        self._base: tuple | None = None
        self._step_landing: tuple | None = None  # (step, its landing at the step's start)
        self._pending: tuple | None = None  # (touchdown index, the unadapted plan's row)
        self._pending_offset_done = False
        self._ell, self._z_g = cfg.belief.pendulum_length, cfg.belief.z_g
        #: the swing height follows the tilt the lasers see (``balance.swing_tilt_compensation``,
        #: ``FrontFoot.swing_tilt``)
        self._tilt_swing = bool(b.dcm_feedback and b.swing_tilt_compensation and
                                self.controller.lasers_used)
        #: the swing also lands down by the backward lean (``gait.swing_follows_lean``)
        self._swing_down = bool(self._tilt_swing and self.gait.swing_follows_lean)
        r = cfg.robot.as_designed()  # design data: the sole's size
        self._heel, self._toe = r.heel_length, r.foot_length - r.heel_length
        self._half_w = 0.5 * r.foot_width
        self._lateral = b.dcm_lateral
        #: ``balance.front_lean_by_root_load``: the lean the front foot follows down bounded
        #: by the root's load (``FrontFoot.lean_bound``)
        self._lean_by_load = bool(b.front_lean_by_root_load and self._lower_front)
        #: the swing height follows the measured lean (``gait.landing_lean``, see ``_fill``)
        self._lean_landing = bool(self.gait.landing_lean != "off" and
                                  self.controller.lasers_used)
        self._stiff_ds = bool(self.gait.stiff_walking_double_support)
        #: the front foot's height follows the planned load share (``gait.double_support_load``)
        self._load_ds = bool(self.gait.double_support_load)
        #: ``balance.load_share_from_zmp_cmd``: the load law's share from the ZMP the
        #: stabilizer asks for (``_fill``); a scratch row for it
        self._share_from_cmd = bool(self._load_ds and b.dcm_feedback and
                                    b.load_share_from_zmp_cmd)
        self._zmp_row = np.zeros(self._rows.shape[1])
        #: the non-root foot's height laws (``control.balance.front_foot``; see ``_fill``)
        bel = cfg.belief
        self.front_foot = FrontFoot(
            self.controller, dt, start, self._ell, self._z_g, bel.mass, bel.gravity,
            bel.k_theta, self._heel, b.front_foot_sole_roll,
            float(np.sum(model.body_mass)) * self.g,  # design data [N]
            self._lean_by_load, self.gait.landing_lean == "swing", self._swing_down)
        #: the swing ankle's level target with its rate (``gait.swing_level_rate``)
        cc = cfg.controller
        self.swing_rate = (SwingAnkleRate(cc.null_Kp[10], cc.null_Kv[10], dt)
                           if self.gait.swing_level_rate else None)
        self._swing_fix: tuple | None = None  # (t0, t1, coeffs x, coeffs y)
        self._last_adapt = -math.inf
        self._adapt_count: dict[int, int] = {}
        self.adaptations: list[tuple[float, int, tuple[float, float]]] = []
        self.replan_time_max = 0.0
        self.dcm = [0.0, 0.0]
        self.dcm_ref = [0.0, 0.0]
        self.zmp_cmd = [0.0, 0.0]
        self._held: tuple[float, float] | None = None
        self._last_dev: tuple[float, float] | None = None
        self._last_support: str | None = None
        self._last_enc = (0.0, 0.0)
        self._last_dev_l = (0.0, 0.0)
        #: When the safe stop re-planned the walk to end after the current step [s].
        self.stopped_at: float | None = None
        #: Touchdown-ended swings on unknown ground (``control.swing``; issue 16), or None.
        self.terrain = TerrainSwing(dt) if b.terrain_swing else None
        if self.terrain is not None and b.terrain_cog_follows_search:
            self.terrain.cog_follows_search = True
        if self.terrain is not None and b.terrain_landing_pitch:
            # the landing pitched to the map's line, the COG leaning over the pitched root
            self.terrain.landing_pitch = self.terrain.cog_lean = True
            # the feed-forward through the ankle with gravity tilted by the landed pitch
            self.terrain.pitch_feedforward = b.terrain_pitch_feedforward
        #: The walker's side of those swings (``control.terrain_walk``), or None.
        self.terrain_walk = (TerrainWalk(self.terrain, self.controller, self._replan_landing,
                                         start, self._heel, self._toe, self._ell, self._z_g,
                                         self.calibrate)
                             if self.terrain is not None else None)
        #: The COG lean over a tilted support sole (``control.balance.terrain_lean``; issue
        #: 16), or None; ``tilt`` its sole-tilt estimate (``estimation.sole_tilt``), or None.
        self.lean = TerrainLean(dt, self.calibrate, self._z_g) if b.terrain_lean else None
        self.tilt = self.lean.tilt if self.lean is not None else None
        #: The landed sole's roll onto its ground (``control.balance.landing_compliance``;
        #: the bushes' lateral half spacing and the weight from the design data)
        self.landing = None
        if b.landing_compliance:
            from flexbiped.model.biped import bush_offsets
            w = float(np.max(bush_offsets(cfg.robot.as_designed())[:, 1]))
            self.landing = LandingCompliance(self.controller, dt, start, w,
                                             float(np.sum(model.body_mass)) * self.g)
        #: step-timing adaptation (``control.balance.lift_off_hold``): straight plans only,
        #: not with the touchdown-ended swings (they time the swing themselves)
        self.hold = (LiftOffHold(self._heel, b.hold_fraction, b.hold_increment,
                                 b.max_hold, b.hold_lag_factor, max(tail - 0.5, 0.0))
                     if b.dcm_feedback and b.lift_off_hold and self.footsteps is None
                     and not b.terrain_swing else None)
        #: [(t, step, extension [s])] of the lift-offs held back
        self.holds: list[tuple[float, int, float]] = []
        self._warm_up()

    def _warm_up(self) -> None:
        """Load (or compile) the compiled parts of the period now, on throwaway copies, not
        in the first 1 kHz periods (measured: the first two periods took 3 ms each, numba
        loading ``fill_reference`` and ``dcm_pair`` from its cache)."""
        b = self.bal
        a, e = (DcmStabilizer(self.omega, b.dcm_gain, b.dcm_filter_cutoff, self.dt,
                              b.max_offset) for _ in range(2))
        a.update_with(e, (0.0, 0.0), (0.0, 0.0), (0.0, 0.0), (-1.0, 1.0, -1.0, 1.0), True,
                      (True, True))
        fill_reference(np.zeros_like(self.sample._buf), self._rows[0].copy(), a._s)


    # -- what results state -----------------------------------------------------------
    def options(self) -> dict:
        """The controller's options plus the stabilizer's, as they act."""
        b = self.bal
        return {**self.controller.options(),
                "dcm_feedback": b.dcm_feedback, "dcm_gain": b.dcm_gain,
                "dcm_filter_cutoff": b.dcm_filter_cutoff, "dcm_lateral": b.dcm_lateral,
                "dcm_phases": b.dcm_phases, "dcm_uses_lasers": b.dcm_uses_lasers,
                "switch_continuity": bool(b.dcm_feedback and b.switch_continuity),
                "step_adaptation": bool(b.dcm_feedback and b.step_adaptation),
                "adaptation_swing_momentum": self._adapt_swing is not None,
                "odometry": self.controller.heading.odometry.mode,
                "heading_pelvis_on_support": bool(b.heading_pelvis_on_support and
                                                  self.controller.heading.odometry.mode
                                                  != "plan"),
                "load_share_from_zmp_cmd": self._share_from_cmd,
                "replan_at_touchdown": b.replan_at_touchdown,
                "front_foot_follows_lean": self._lower_front,
                "double_support_reaction": self.ds_reaction,
                "terrain_swing": b.terrain_swing,
                "terrain_cog_follows_search": bool(self.terrain is not None and
                                                   self.terrain.cog_follows_search),
                "terrain_landing_pitch": bool(self.terrain is not None and
                                              self.terrain.landing_pitch),
                # acts only on the IMU's re-read of the root's pitch (TerrainWalk.tilted)
                "terrain_pitch_feedforward": bool(self.terrain is not None and
                                                  self.terrain.landing_pitch and
                                                  self.terrain.pitch_feedforward and
                                                  self.cfg.sensors.imu.enabled),
                "landing_compliance": self.landing is not None,
                "landing_lean": self.gait.landing_lean if self._lean_landing else "off",
                "stiff_walking_double_support": self._stiff_ds,
                "double_support_load": self._load_ds,
                "front_lean_by_root_load": self._lean_by_load,
                "swing_level_rate": self.swing_rate is not None,
                "swing_follows_lean": self._swing_down,
                "lift_off_hold": self.hold is not None,
                "lateral_amplitude": self.pattern.lateral_amplitude,
                # the straight gait's pattern only (a footstep plan's carries neither)
                "swing_momentum": self.swing_momentum is not None and self.footsteps is None,
                "swing_momentum_feedforward": self._swing_ff is not None,
                "swing_profile": (self.gait.swing_profile if self.footsteps is None
                                  else "quintic")}

    def _plan_changed(self, k: int) -> None:
        """The plan rows from index k on changed: refresh the Python floats the period reads
        (COG x, y, its velocity x, y, the ZMP x, y per row; a list read is ~20× cheaper than a
        NumPy scalar)."""
        new = self._rows[k:, _PLAN_COLS].tolist()
        if k == 0:
            self._plan_xy = new
        else:
            self._plan_xy[k:] = new

    @property
    def phases(self):
        return self.pattern.phases

    def _make_pattern(self, landings: list[tuple[float, float]] | None = None,
                      split: tuple | None = None):
        """The pattern of the plan (with ``landings`` (x, y) per step instead of its own;
        ``split``: see ``WalkingPattern``)."""
        if self.footsteps is None:
            ds = self._ds if len(self._ds) == max(self.gait.steps - 1, 0) else \
                self._ds[:max(self.gait.steps - 1, 0)]
            return WalkingPattern(self.gait, self.g, landings, self.swing_momentum, ds, split,
                                  self.swing_shape)
        plan = self.footsteps if landings is None else self.footsteps.with_landings(landings)
        if len(plan.steps) < len(self.footsteps.steps):  # the safe stop: it ends at rest
            plan = plan.with_final_double_support(self.gait.final_double_support)
        return PlanPattern(plan, self.gait, self.g)

    # -- the 1 kHz step -----------------------------------------------------------------
    def step(self, m: Measurement) -> Command:
        """One control period (module docstring)."""
        t = m.t
        k = round(t / self.dt)
        k = 0 if k < 0 or not math.isfinite(t) else (self.n - 1 if k >= self.n else k)
        ph = self.pattern.phases[self._idx[k]]
        c = self.controller
        lean = self.lean
        if lean is not None:
            lean.update(m, c)
        if self.terrain_walk is not None:  # the IMU's tilt of a pitched root (terrain_walk)
            self.terrain_walk.observe(m)
        if c.ladder.stop and self.stopped_at is None:  # control.modes: the safe stop
            self._stop(t, k, ph)
        b = self.bal
        if self._pending is not None:
            self._apply_pending(k)
        ready = t >= self.calibrate[1] and c.support is not None
        if self.hold is not None and ready and ph.kind == "double" and \
                0 < ph.step < self.gait.steps:
            ph = self._hold_lift_off(t, k, ph)
        if c.support is not None:
            phases = b.dcm_phases
            active = b.dcm_feedback and ready and (phases == "both" or ph.kind == phases)
            self._stabilize(k, ph, active)
        if b.dcm_feedback and ready and b.step_adaptation and self._may_adapt and \
                ph.kind == "single" and \
                c.support == ph.support:  # (at lift-off the root switches in c.step)
            self._adapt(t, k, ph)
            ph = self.pattern.phases[self._idx[k]]
        tw = self.terrain_walk
        if tw is not None:
            ph = tw.update(t, k, ph, self.landings)
        if (self._load_ds or self._lean_by_load) and ph.step > 0 and c.support == ph.support:
            self.front_foot.measure_load(t, ph)
        if self._stiff_ds:  # walking double supports stiff, the final one compliant
            c.stiff_double_support_until = self.pattern.phases[-1].t0 + self.start
        self._fill(t, k, ph)
        if tw is not None:
            tw.fill(t, ph, self.sample._buf)
        if lean is not None and (lean.x != 0.0 or lean.y != 0.0):
            lean.fill(self.sample._buf, c.heading)
        if self.landing is not None:
            self.landing.update(t, ph, c.support == ph.support)
        if self.swing_rate is not None:  # (after the terrain swing's pitch, which it adds to)
            lead = self.swing_rate.offset(c.kin.vectors, c.support, ph.kind == "single")
            c.swing_pitch = (c.swing_pitch if self.terrain is not None else 0.0) - lead
        return c.step(m)

    # -- re-planning ----------------------------------------------------------------------
    def _replan_landing(self, k: int, j: int, new: tuple[float, float]):
        """The pattern re-planned from now with step ``j`` landed at ``new`` (x, y) [m]
        (world; later steps translate with it); the COG jump goes into the offset. Returns
        the phase in force at index k (``control.terrain_walk``'s re-plan)."""
        lx, ly = self.landings[j - 1]
        dx, dy = new[0] - lx, new[1] - ly
        for i in range(j - 1, len(self.landings)):
            x, y = self.landings[i]
            self.landings[i] = (x + dx, y + dy)
        self._replan_pattern(k, self._make_pattern(self.landings))
        return self.pattern.phases[self._idx[k]]

    def _hold_lift_off(self, t: float, k: int, ph):
        """The last period of a double support: extend it (``control.balance.lift_off_hold``)
        while the load's DCM is behind the front ankle, and re-plan the rest of the walk from
        the shifted timing (the COG jump goes into the offset). Returns the phase in force."""
        c = self.controller
        t0, t1 = ph.t0 + self.start, ph.t1 + self.start
        if t + 1.5 * self.dt > t1:  # the last period: is the DCM over the front sole?
            front = float(c.p_f[0] + c.origin[0])  # the front ankle (root: the rear foot)
            dt = self.hold.extension(ph.step, self.dcm[0], front)
        elif t - t0 >= self.bal.hold_start and ph.step not in self.hold.lagged:  # late?
            plan, w = self._plan_xy, self.omega
            a = plan[min(round(t0 / self.dt), self.n - 1)]
            b = plan[min(round(t1 / self.dt), self.n - 1)]
            speed = ((b[0] + b[2] / w) - (a[0] + a[2] / w)) / (t1 - t0)
            dt = self.hold.behind_schedule(ph.step, self.dcm[0] - self.dcm_ref[0], speed)
        else:
            return ph
        if dt <= 0.0:
            return ph
        t_wall = time.perf_counter()
        self._ds[ph.step - 1] += dt
        row = self._rows[k]  # the plan re-planned from its own state now: no COG jump
        split = (ph.step, float(self._times[k]), (row[3], row[9], row[15]),
                 (row[4], row[10], row[16]))
        self._replan_pattern(k, self._make_pattern(self.landings, split))
        self.holds.append((t, ph.step, dt))
        self.replan_time_max = max(self.replan_time_max, time.perf_counter() - t_wall)
        return self.pattern.phases[self._idx[k]]

    def _replan_pattern(self, k: int, pattern) -> None:
        """``pattern`` replaces the plan from index k; its COG jump goes into the offset."""
        rows, idx = pattern.sample_many(self._times[k:])
        old, nrow = self._rows[k], rows[0]
        for i in (0, 1):
            dpos, dvel = old[3 + i] - nrow[3 + i], old[9 + i] - nrow[9 + i]
            self.stabilizer.shift(i, dpos, dvel)
            if self._base is None:
                self.estimator.jump(i, dpos, dvel)
        self._rows[k:] = rows
        self._idx[k:] = idx
        self._plan_changed(k)
        self.pattern = pattern

    def _measured(self, ph) -> tuple[tuple[float, float], tuple[float, float],
                                     tuple[float, float]]:
        """The encoder COG, and the load COG the feedback and the adaptation measure (world
        frame, last period) [m], each (x, y).

        The load: the encoder COG plus the laser deflection Δx_g (eq. 4) and the lateral shift
        of the measured roll (eq. 1), when the gain set reads the lasers — live in single
        support, where the reaction-force loop damps the ankle resonance; in double support
        held at its value at touchdown (the controller has no reaction force there, and the
        live deflection fed back through the undamped spring makes the DCM loop unstable:
        ``loop_model``, +2.8 ± 6.2j rad/s at k = 2; in the walk, double-support feedback on
        the live load raised the Δx_g band RMS to 9.4 mm, held 6.2 mm). The feedback measures
        the load only with ``dcm_uses_lasers`` (measured in the walk: it falls, see
        ``params.balance``); otherwise the encoder COG.
        """
        c = self.controller
        ox, oy, _ = c.origin.tolist()
        gx, gy, _ = c.p_g.tolist()
        lean = self.lean
        if lean is not None:  # over a tilted sole (``control.balance.terrain_lean``)
            gx, gy = gx - lean.x, gy - lean.y
        if self.terrain_walk is not None:  # over a pitched landing (``control.terrain_walk``)
            gx -= self.terrain_walk.lean_x
        rot = c.heading.active  # a turning plan: the support frame's axes are yawed
        if rot:
            cs, sn = math.cos(c.heading.yaw), math.sin(c.heading.yaw)
            gx, gy = cs * gx - sn * gy, sn * gx + cs * gy
        enc = (gx + ox, gy + oy)
        if not c.lasers_used:
            return enc, enc, enc
        dx, dy = c.dx_g, c.beta * c.dy_roll
        if rot:
            dx, dy = cs * dx - sn * dy, sn * dx + cs * dy
        live = (enc[0] + dx, enc[1] + dy)
        if not self.bal.dcm_uses_lasers:
            return enc, enc, live
        if ph.kind == "double":
            if self._held is None:
                self._held = (dx, dy)
            dx, dy = self._held
        else:
            self._held = None
        return enc, (enc[0] + dx, enc[1] + dy), live

    def _estimator_row(self, k: int) -> np.ndarray:
        """The plan row the load's DCM is measured against: within a step that was adapted,
        the plan as it stood at the step's start (until its touchdown), then the current one
        (the estimator's filter moves by the difference: no spike)."""
        base = self._base
        if base is None:
            return self._rows[k]
        k0, rows, k1, _, _ = base
        if k <= k1:
            return rows[max(k - k0, 0)]
        old, new = rows[-1], self._rows[k1]
        for i in (0, 1):
            self.estimator.jump(i, old[3 + i] - new[3 + i], old[9 + i] - new[9 + i])
        self._base = None
        return self._rows[k]

    def _stabilize(self, k: int, ph, active: bool) -> None:
        c = self.controller
        kp = k - 1 if k > 0 else 0
        plan = self._plan_xy
        px, py, pvx, pvy, _, _ = plan[kp]
        enc, fb, load = self._measured(ph)
        dev = (fb[0] - px, fb[1] - py)
        st, est = self.stabilizer, self.estimator
        turn = self._turns  # a plan that turns: the stabilizer works in the walk's axes
        if self._base is None:
            ex, ey, evx, evy = px, py, pvx, pvy
        else:
            prev_e = self._estimator_row(kp)
            ex, ey, evx, evy = prev_e[3:5].tolist() + prev_e[9:11].tolist()
        dev_l = (load[0] - ex, load[1] - ey)
        if turn:
            dev, dev_l, enc = (self._to_walk(k, v) for v in (dev, dev_l, enc))
        if self._last_dev is not None and c.support != self._last_support:
            # The root switched. The new root's rigid frame is tilted against the old one by
            # the hinge deflections the encoders cannot see: the encoder COG jumps (≈ −27 mm
            # in x, ±9 mm in y at each lift-off of the paper's gait), the load (with the
            # lasers) far less. (1) With the stabilizer on, the COG reference moves with the
            # encoder COG so that the COG law's error stays continuous (no kick at lift-off);
            # the offset then returns to the plan (feedback, or relaxing). (2) The measured
            # deviation's jump is a position jump of the belief: ξ_e jumps with it, its rate
            # does not.
            for i in (0, 1):
                if self.bal.dcm_feedback and self.bal.switch_continuity:
                    st.offset[i] += enc[i] - self._last_enc[i]
                st.jump(i, dev[i] - self._last_dev[i])
                est.jump(i, dev_l[i] - self._last_dev_l[i])
        self._last_dev, self._last_dev_l, self._last_enc = dev, dev_l, enc
        self._last_support = c.support
        ox, oy, _ = c.origin.tolist()
        m, heel, toe, hw = self.bal.zmp_margin, self._heel, self._toe, self._half_w
        if c.heading.active:  # yawed soles: the box around their rotated rectangles
            box = yawed_support_box(ph.kind == "double", (ox, oy), c.heading.yaw, c.kin,
                                    heel, toe, hw, m)
        elif ph.kind == "single":  # ``support_polygon.support_box``, written out
            box = (ox - heel + m, ox + toe - m, oy - hw + m, oy + hw - m)
        else:
            fx, fy, _ = c.p_f.tolist()
            fx, fy = ox + fx, oy + fy
            x0, x1 = (ox, fx) if ox <= fx else (fx, ox)
            y0, y1 = (oy, fy) if oy <= fy else (fy, oy)
            box = (x0 - heel + m, x1 + toe - m, y0 - hw + m, y1 + hw - m)
        self._box = box
        p_ref = zmp = plan[k][4:6]
        if turn:
            p_ref = self._to_walk(k, p_ref)
            box = yawed_support_box(ph.kind == "double", (ox, oy), c.heading.yaw, c.kin,
                                    heel, toe, hw, m, frame=self._rows[k][31])
        st.update_with(est, dev, dev_l, p_ref, box, active, (True, self._lateral))
        w = self.omega
        rx, ry = ex + evx / w, ey + evy / w
        self.dcm_ref = [rx, ry]
        xi_e, dp = est.dcm_error.tolist(), st.zmp_offset.tolist()
        if turn:
            xi_e, dp = self._from_walk(k, xi_e), self._from_walk(k, dp)
        self.dcm = [rx + xi_e[0], ry + xi_e[1]]
        self.zmp_cmd = [zmp[0] + dp[0], zmp[1] + dp[1]]

    def _last_step_yaw(self, t: float, ph, buf: np.ndarray) -> None:
        """The last step's swing yaw corrected for the support foot's measured turn: the
        walk ends with the feet's mean yaw on the plan's final heading. The support foot turns
        on its bushes during a step (±2° in the straight walk, up to −5.6° in its last step:
        ``estimation.odometry``); the odometry measures it, and the landing foot takes the
        opposite, δ = ψ_sup^plan − ψ_sup (at most :data:`FINAL_YAW_FIX`), blended in over the
        swing by the quintic rest-to-rest shape. Earlier steps are not corrected this way: the
        feet's turns alternate in sign from step to step, and landing each foot against the
        other's would splay them further at every step."""
        c = self.controller
        if not c.heading.active:
            return
        d = math.atan2(math.sin(buf[25] - c.heading.yaw), math.cos(buf[25] - c.heading.yaw))
        d = min(max(d, -FINAL_YAW_FIX), FINAL_YAW_FIX)
        T = ph.t1 - ph.t0
        u = min(max((t - self.start - ph.t0) / T, 0.0), 1.0)
        buf[26] += d * u * u * u * (10.0 - 15.0 * u + 6.0 * u * u)

    def _to_walk(self, k: int, v) -> tuple[float, float]:
        """A world (x, y) in the walk's axes at row k: turned by −θ, θ the plan's pelvis yaw
        (a turning plan: the stabilizer's sagittal-only law acts along the walk, not along
        world x, which is lateral once the robot has turned 90°)."""
        th = self._rows[k][31]
        c, s = math.cos(th), math.sin(th)
        return c * v[0] + s * v[1], -s * v[0] + c * v[1]

    def _from_walk(self, k: int, v) -> tuple[float, float]:
        """The inverse of :meth:`_to_walk`."""
        th = self._rows[k][31]
        c, s = math.cos(th), math.sin(th)
        return c * v[0] - s * v[1], s * v[0] + c * v[1]

    def _fill(self, t: float, k: int, ph) -> None:
        """The controller's reference: the plan's row plus the offsets."""
        s = self.sample
        buf = s._buf
        row = self._rows[k]
        st = self.stabilizer
        if self._turns:
            buf[0:21] = row[0:21]
            buf[21:25] = row[23:27]
        else:  # the copy and the offsets, compiled
            fill_reference(buf, row, st._s)
        if s.yaw is not None:
            if self.footsteps is not None:
                buf[25:32] = row[27:34]
            else:
                buf[25:32] = 0.0
            if ph.kind == "single" and ph.step == self.gait.steps:
                self._last_step_yaw(t, ph, buf)
        if self._turns:  # the offsets are in the walk's axes (frame-rate terms left out)
            for j, name in ((3, "offset"), (9, "offset_vel"), (15, "offset_acc"),
                            (21, "offset_jerk"), (23, "offset_snap")):
                wx, wy = self._from_walk(k, getattr(st, name))
                buf[j] += wx
                buf[j + 1] += wy
        fix = self._swing_fix
        if fix is not None:
            t0, t1, cx, cy = fix
            if t < t1 - 1e-9:
                tau = t - t0
                for i, coef in ((0, cx), (1, cy)):
                    p, v, a = poly_eval(coef, tau)
                    buf[i] += p
                    buf[6 + i] += v
                    buf[12 + i] += a
            else:
                self._swing_fix = None
        if self._swing_ff is not None and ph.kind == "single":
            self._swing_feedforward(row, buf)
        # the non-root sole's height on the real floor (``control.balance.front_foot``)
        c, ff = self.controller, self.front_foot
        if self._load_ds and ph.step > 0 and c.support == ph.support:
            if self._share_from_cmd and ph.kind == "double":
                row = self._zmp_row
                row[21], row[22] = self.zmp_cmd
            buf[2] += ff.load_dz(ph, row)
        if self._lean_landing and ph.step > 0 and c.support == ph.support:
            buf[2] += ff.lean_dz(t, ph, buf[0], buf[1])
        elif self._tilt_swing and ph.kind == "single" and c.support == ph.support:
            ff.swing_tilt(t, ph, buf)  # up by the forward tilt (and down by the backward)
        elif self._lower_front and ph.kind == "double":
            ff.follow_lean(ph, buf)  # down by the backward lean, bounded
        s.t, s.phase, s.support = t, ph.kind, ph.support

    def _swing_feedforward(self, row: np.ndarray, buf: np.ndarray) -> None:
        """The swing-momentum pattern's feed-forward through the flexible ankle, made
        consistent with it (``gait.swing_momentum_feedforward``;
        ``pattern.swing_momentum.feedforward_terms``): the reference's x acceleration, jerk
        and snap gain the terms that make the controller's pendulum inverse read the
        pattern's COG ZMP shift d as the swing leg's, not as spring load; the motor side then
        follows the pattern and the spring stays unloaded. Without it the inverse moved the
        motor side back by ≈ 0.33 d (the measured failure of ``gait.swing_momentum``: "the
        motor-side COG lagged the corrected pattern by 20 mm, then surged", README). While
        the controller blends its feed-forward in after lift-off (20 ms), a share of
        (g/ℓ) d acts as a plain acceleration command."""
        da, dj, ds = feedforward_terms(row, *self._swing_ff)
        buf[15] += da
        buf[21] += dj
        buf[23] += ds

    # -- step adaptation ------------------------------------------------------------------
    def _adapt(self, t: float, k: int, ph) -> None:
        j = ph.step
        if t - self._last_adapt < 0.05 or self._adapt_count.get(j, 0) >= 3:
            return
        est = self.estimator
        c = self.controller
        ox, oy, _ = c.origin.tolist()
        t1 = ph.t1 + self.start
        if t - (ph.t0 + self.start) < self.bal.adaptation_start:
            return  # the lift-off transient of the load is no push
        row = self._rows[k]
        m = self.bal.zmp_margin
        bx = self._box
        f = self.bal.adaptation_zmp_fraction  # the share of the sole the ankle can use
        room = (f * (bx[0] - m - row[21]), f * (bx[1] + m - row[21]),
                f * (bx[2] - m - row[22]), f * (bx[3] + m - row[22]))
        if self._step_landing is None or self._step_landing[0] != j:
            self._step_landing = (j, self.landings[j - 1])  # the plan at the step's start
        base = self._step_landing[1]
        b = self.bal
        w_min = None if b.allow_narrowing else max(b.min_step_width, self.gait.step_width)
        swing = None
        if self._adapt_swing is not None:
            swing = swing_terms(self._adapt_swing, self.omega, t1 - t,
                                self._swing_departure(t, k, j))
        new = self.adapter.propose(t1 - t, tuple(est.dcm_error), room, base,
                                   self.landings[j - 1], self.original_landings[j - 1],
                                   (ox, oy), 1.0 if ph.swing == "left" else -1.0, w_min, swing)
        if new is None:
            return
        if not self.bal.replan_at_touchdown and (self._base is None or self._base[3] != j):
            # the estimator keeps this step's plan while the new one replaces it now
            k1 = min(round(t1 / self.dt), self.n - 1)
            k0 = max(k - 1, 0)
            self._base = (k0, self._rows[k0:k1 + 1].copy(), k1, j, self.landings[j - 1])
        self._replan(t, k, j, new, t1)
        self._last_adapt = t
        self._adapt_count[j] = self._adapt_count.get(j, 0) + 1
        self.adaptations.append((t, j, new))

    def _swing_departure(self, t: float, k: int, j: int) -> tuple[float, float, float]:
        """The commanded swing's x departure (x, ẋ, ẍ) from the plan at step ``j``'s start,
        at row k (the re-planned pattern plus the correction quintic); zero before the step's
        first adaptation."""
        base = self._base
        if base is None or base[3] != j:
            return (0.0, 0.0, 0.0)
        row, b = self._rows[k], base[1][min(max(k - base[0], 0), len(base[1]) - 1)]
        p, v, a = row[0] - b[0], row[6] - b[6], row[12] - b[12]
        fix = self._swing_fix
        if fix is not None and t < fix[1]:
            fp, fv, fa = poly_eval(fix[2], t - fix[0])
            p, v, a = p + fp, v + fv, a + fa
        return (p, v, a)

    def _stop(self, t: float, k: int, ph) -> None:
        """The safe stop: re-plan the walk to end after the current step (its landing
        kept), in the final double support at rest; the reference stays continuous (the
        COG jump goes into the stabilizer's offset, which relaxes)."""
        self.stopped_at = t
        j = max(ph.step, 1)  # before the first step: that step still ends the walk
        if j >= self.gait.steps:
            return  # the plan ends after this step anyway
        self.gait = self.gait.model_copy(update={"steps": j})
        self.landings = self.landings[:j]
        pattern = self._make_pattern(self.landings)
        rows, idx = pattern.sample_many(self._times[k:])
        old, nrow = self._rows[k], rows[0]
        dp, dv = (old[3] - nrow[3], old[4] - nrow[4]), (old[9] - nrow[9], old[10] - nrow[10])
        if self._turns:
            dp, dv = self._to_walk(k, dp), self._to_walk(k, dv)
        for i in (0, 1):
            self.stabilizer.shift(i, dp[i], dv[i])
            if self._base is None:
                self.estimator.jump(i, dp[i], dv[i])
        self._rows[k:] = rows
        self._idx[k:] = idx
        self._plan_changed(k)
        self.pattern = pattern

    def _replan_now(self, t: float, k: int, pattern: WalkingPattern, t1: float) -> None:
        """The new pattern replaces the plan from now: its COG jump goes into the offset."""
        rows, idx = pattern.sample_many(self._times[k:])
        old, nrow = self._rows[k], rows[0]
        st = self.stabilizer
        for i in (0, 1):
            dpos, dvel = old[3 + i] - nrow[3 + i], old[9 + i] - nrow[9 + i]
            st.shift(i, dpos, dvel)
        self._swing_to(t, t1, [old[i] - nrow[i] for i in (0, 1)],
                       [old[6 + i] - nrow[6 + i] for i in (0, 1)],
                       [old[12 + i] - nrow[12 + i] for i in (0, 1)], (0.0, 0.0))
        self._rows[k:] = rows
        self._idx[k:] = idx
        self._plan_changed(k)

    def _replan_at_touchdown(self, t: float, k: int, pattern: WalkingPattern,
                             t1: float) -> None:
        """The current single support keeps its plan (COG and ZMP: the robot is on its way);
        the new pattern takes over at touchdown, where its COG jump goes into the offset
        (:meth:`_apply_pending`); the swing foot reaches the adapted landing by a quintic
        from now to touchdown."""
        k1 = min(round(t1 / self.dt), self.n - 1)
        if self._pending is None or self._pending[0] != k1:
            self._pending = (k1, self._rows[k1].copy())  # the plan's row there, unadapted
        rows, idx = pattern.sample_many(self._times[k1:])
        orig = self._pending[1]
        self._swing_to(t, t1, [0.0, 0.0], [0.0, 0.0], [0.0, 0.0],
                       (rows[0][0] - orig[0], rows[0][1] - orig[1]))
        self._rows[k1:] = rows
        self._idx[k1:] = idx
        self._plan_changed(k1)

    def _apply_pending(self, k: int) -> None:
        """At the touchdown of an adapted step the plan jumps to the re-planned one: the
        commanded reference stays continuous (the offset takes the jump at the touchdown
        index k1) and so do the measured deviations (their filters, one period later: they
        compare the last period's measurement with the plan's row of that period)."""
        k1, orig = self._pending
        if k < k1:
            return
        new = self._rows[k1]
        for i in (0, 1):
            dpos, dvel = orig[3 + i] - new[3 + i], orig[9 + i] - new[9 + i]
            if k == k1 or not self._pending_offset_done:
                self.stabilizer.offset[i] += dpos
                self.stabilizer.offset_vel[i] += dvel
            if k > k1:
                self.stabilizer.jump(i, dpos, dvel)
                self.estimator.jump(i, dpos, dvel)
        self._pending_offset_done = True
        if k > k1:
            self._pending = None
            self._pending_offset_done = False

    def _swing_to(self, t: float, t1: float, p0: list, v0: list, a0: list,
                  target: tuple[float, float]) -> None:
        """The swing-foot correction: a quintic from (the earlier correction +) p0, v0, a0 at
        t to ``target`` at rest at touchdown t1 (x, y)."""
        T = t1 - t
        fix = self._swing_fix
        coeffs = []
        for i in (0, 1):
            p, v, a = p0[i], v0[i], a0[i]
            if fix is not None and t < fix[1]:
                fp, fv, fa = poly_eval(fix[2 + i], t - fix[0])
                p, v, a = p + fp, v + fv, a + fa
            coeffs.append(quintic(T, (p, v, a), (target[i], 0.0, 0.0)))
        self._swing_fix = (t, t1, coeffs[0], coeffs[1])

    def _replan(self, t: float, k: int, j: int, new: tuple[float, float], t1: float) -> None:
        """Re-plan from the adapted landing of step ``j`` (later steps translate with it)."""
        t_wall = time.perf_counter()
        lx, ly = self.landings[j - 1]
        dx, dy = new[0] - lx, new[1] - ly
        for i in range(j - 1, len(self.landings)):
            x, y = self.landings[i]
            self.landings[i] = (x + dx, y + dy)
        pattern = self._make_pattern(self.landings)
        if self.bal.replan_at_touchdown:
            self._replan_at_touchdown(t, k, pattern, t1)
        else:
            self._replan_now(t, k, pattern, t1)
        self.pattern = pattern
        self.replan_time_max = max(self.replan_time_max, time.perf_counter() - t_wall)
