"""The walking controller a robot driver builds: ``Walker(cfg, gains, plan).step(m) -> Command``.

One object composes, inside ``flexbiped.control``: the footstep plan and its LIPM pattern
(``flexbiped.pattern``, re-planned when a step is adapted), the DCM stabilizer and the step
adaptation (``control.balance``), and the paper's whole-body controller (``control.controller``,
eqs. 1–29), which tracks the reference the walker hands it. The paper-only path — a
``Controller`` on a fixed pattern — stays as it was for the reproduction.

One period, top to bottom (:meth:`Walker.step`):

1. the plan's row at t (COG, swing foot, ZMP, jerk and snap; world frame);
2. the measured load COG from the last period — encoder COG x_g plus the laser deflection
   Δx_g of eq. (4) when the gain set reads the lasers, and the lateral tilt shift Δy_g the
   controller believes — minus the plan: the deviation the stabilizer filters into ξ − ξ_ref;
3. the support box from the measured soles (the controller's re-rooted origin and its swing
   foot), the stabilizer's ZMP offset within it and the COG reference offset (pos … snap);
4. in single support, step adaptation: a landing moved by the predicted DCM error re-plans the
   pattern from the adapted steps; the reference stays continuous (the COG jump goes into the
   stabilizer's offset, the swing-foot jump into a quintic that vanishes at touchdown);
5. the whole-body controller's step on the modified reference: torques.

Nothing here reads the simulator: only the ``Measurement``, the belief (``cfg.belief``) and
the robot's design data (foot size, via ``cfg.robot.as_designed()``).
"""

from __future__ import annotations

import math
import time

import numpy as np

from flexbiped.control.balance.dcm_stabilizer import DcmStabilizer
from flexbiped.control.balance.step_adaptation import StepAdapter
from flexbiped.control.balance.support_polygon import support_box
from flexbiped.control.controller import Controller
from flexbiped.control.measurement import Command, Measurement
from flexbiped.params import Config, GaitParams
from flexbiped.pattern.polynomials import poly_eval, quintic
from flexbiped.pattern.walking_pattern import WalkingPattern

#: Standing time before the pattern starts [s] (the laser zero reference is taken then).
START = 1.0


class LiveSample:
    """The reference sample the walker hands its controller each period (the attributes of
    :class:`~flexbiped.control.reference.GridSample`, views of one buffer)."""

    __slots__ = ("t", "phase", "support", "task", "support_pos", "com_jerk", "com_snap",
                 "_buf")

    def __init__(self) -> None:
        self._buf = b = np.zeros(25)
        self.t, self.phase, self.support = 0.0, "double", "right"
        self.task, self.support_pos = b[0:18], b[18:21]
        self.com_jerk, self.com_snap = b[21:23], b[23:25]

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
        plan: the gait (default ``cfg.gait``).
        start: standing time before the pattern starts [s].
        tail: time tabulated after the pattern's end [s] (the robot stands).
        model: the controller's rigid model (built from the design data if None).
        compiled: the compiled dense step (see ``Controller``).

    Telemetry (world frame, read by loggers): ``dcm`` (x, y) the measured (filtered) DCM of
    the load, ``dcm_ref`` the plan's, ``zmp_cmd`` the ZMP the stabilizer asks for,
    ``landings`` the current landing of each step, ``adaptations`` [(t, step, (x, y))],
    ``replan_time_max`` the longest re-plan [s].
    """

    def __init__(self, cfg: Config, gains, plan: GaitParams | None = None,
                 start: float = START, tail: float = 1.0, model=None, compiled: bool = True):
        self.cfg = cfg
        self.gait = plan if plan is not None else cfg.gait
        self.dt = dt = cfg.sim.control_period
        self.start = start
        self.bal = b = cfg.balance
        self.g = cfg.belief.gravity
        self.pattern = WalkingPattern(self.gait, self.g)
        self.omega = self.pattern.omega
        self.n = int(round((start + self.pattern.duration + tail) / dt)) + 1
        self._times = np.arange(self.n) * dt - start
        self._rows, self._idx = self.pattern.sample_many(self._times)
        self.original_landings = [(x, y) for _, x, y in self.pattern.footprints[2:]]
        self.landings = list(self.original_landings)
        self.sample = LiveSample()
        self.calibrate = (min(0.3, 0.3 * start), max(start - 0.1, 0.5 * start))
        self.controller = Controller(cfg, gains, _LiveReference(self.sample), model=model,
                                     calibrate=self.calibrate, compiled=compiled)
        self.stabilizer = DcmStabilizer(self.omega, b.dcm_gain, b.dcm_filter_cutoff, dt,
                                        b.max_offset)
        self.adapter = StepAdapter(b, self.omega)
        r = cfg.robot.as_designed()  # design data: the sole's size
        self._heel, self._toe = r.heel_length, r.foot_length - r.heel_length
        self._half_w = 0.5 * r.foot_width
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

    # -- what results state -----------------------------------------------------------
    def options(self) -> dict:
        """The controller's options plus the stabilizer's, as they act."""
        b = self.bal
        return {**self.controller.options(),
                "dcm_feedback": b.dcm_feedback, "dcm_gain": b.dcm_gain,
                "dcm_filter_cutoff": b.dcm_filter_cutoff, "dcm_lateral": b.dcm_lateral,
                "step_adaptation": bool(b.dcm_feedback and b.step_adaptation),
                "lateral_amplitude": self.pattern.lateral_amplitude}

    @property
    def phases(self):
        return self.pattern.phases

    # -- the 1 kHz step -----------------------------------------------------------------
    def step(self, m: Measurement) -> Command:
        """One control period (module docstring)."""
        t = m.t
        k = round(t / self.dt)
        k = 0 if k < 0 or not math.isfinite(t) else (self.n - 1 if k >= self.n else k)
        ph = self.pattern.phases[self._idx[k]]
        c = self.controller
        active = self.bal.dcm_feedback and t >= self.calibrate[1] and c.support is not None
        if c.support is not None:
            self._stabilize(k, ph, active)
        if active and self.bal.step_adaptation and ph.kind == "single":
            self._adapt(t, k, ph)
            ph = self.pattern.phases[self._idx[k]]
        self._fill(t, k, ph)
        return c.step(m)

    def _measured_load(self, ph) -> tuple[float, float]:
        """The load COG the stabilizer measures (world frame, last period) [m].

        x: the encoder COG plus the laser deflection Δx_g (eq. 4) when the gain set reads the
        lasers — live in single support, where the reaction-force loop damps the ankle
        resonance; in double support held at its value at touchdown (the controller has no
        reaction force there, and the live deflection fed back through the undamped spring
        makes the DCM loop unstable: ``loop_model``, +2.8 ± 6.2j rad/s at k = 2). y: the
        encoder COG plus the lateral shift of the measured roll (eq. 1), held alike.
        """
        c = self.controller
        ox, oy, _ = c.origin.tolist()
        gx, gy, _ = c.p_g.tolist()
        lasers = c.lasers_used and self.bal.dcm_uses_lasers
        dx = c.dx_g if lasers else 0.0
        dy = c.beta * c.dy_roll if lasers else 0.0
        if ph.kind == "double":
            if self._held is None:
                self._held = (dx, dy)
            dx, dy = self._held
        else:
            self._held = None
        return gx + ox + dx, gy + oy + dy

    def _stabilize(self, k: int, ph, active: bool) -> None:
        c = self.controller
        prev = self._rows[k - 1 if k > 0 else 0]
        cx, cy = self._measured_load(ph)
        dev = (cx - prev[3], cy - prev[4])
        st = self.stabilizer
        if self._last_dev is not None and c.support != self._last_support:
            # the root switched: the measurement changes frames (the new root's rigid frame is
            # tilted by the hinge deflections: the encoder COG jumps by ≈ −19 mm at each
            # lift-off of the paper's gait); a position jump of the belief: ξ_e jumps with it,
            # its rate does not (no velocity spike). Absorbing the jump instead (a fading
            # bias) let the offset drift back 4–6 cm and the walk fell (issue 15 note).
            for i in (0, 1):
                st.jump(i, dev[i] - self._last_dev[i])
        self._last_dev, self._last_support = dev, c.support
        if ph.kind == "single":
            ox, oy, _ = c.origin.tolist()
            soles = [(ox, oy)]
        else:
            ox, oy, _ = c.origin.tolist()
            fx, fy, _ = c.p_f.tolist()
            soles = [(ox, oy), (ox + fx, oy + fy)]
        row = self._rows[k]
        box = support_box(soles, self._heel, self._toe, self._half_w, self.bal.zmp_margin)
        st.update(dev, (row[21], row[22]), box, active, (True, self.bal.dcm_lateral))
        w = self.omega
        self.dcm_ref = [prev[3] + prev[9] / w, prev[4] + prev[10] / w]
        self.dcm = [self.dcm_ref[0] + st.dcm_error[0], self.dcm_ref[1] + st.dcm_error[1]]
        self.zmp_cmd = [row[21] + st.zmp_offset[0], row[22] + st.zmp_offset[1]]

    def _fill(self, t: float, k: int, ph) -> None:
        """The controller's reference: the plan's row plus the offsets."""
        s, row = self.sample, self._rows[k]
        buf = s._buf
        buf[0:21] = row[0:21]
        buf[21:25] = row[23:27]
        st = self.stabilizer
        for i in (0, 1):
            buf[3 + i] += st.offset[i]
            buf[9 + i] += st.offset_vel[i]
            buf[15 + i] += st.offset_acc[i]
            buf[21 + i] += st.offset_jerk[i]
            buf[23 + i] += st.offset_snap[i]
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
        s.t, s.phase, s.support = t, ph.kind, ph.support

    # -- step adaptation ------------------------------------------------------------------
    def _adapt(self, t: float, k: int, ph) -> None:
        j = ph.step
        if t - self._last_adapt < 0.05 or self._adapt_count.get(j, 0) >= 3:
            return
        st = self.stabilizer
        c = self.controller
        ox, oy, _ = c.origin.tolist()
        t1 = ph.t1 + self.start
        new = self.adapter.propose(t1 - t, tuple(st.dcm_error), tuple(st.zmp_offset),
                                   self.landings[j - 1], self.original_landings[j - 1],
                                   (ox, oy), 1.0 if ph.swing == "left" else -1.0)
        if new is None:
            return
        self._replan(t, k, j, new, t1)
        self._last_adapt = t
        self._adapt_count[j] = self._adapt_count.get(j, 0) + 1
        self.adaptations.append((t, j, new))

    def _replan(self, t: float, k: int, j: int, new: tuple[float, float], t1: float) -> None:
        """Re-plan from the adapted landing of step ``j`` (later steps translate with it)."""
        t_wall = time.perf_counter()
        lx, ly = self.landings[j - 1]
        dx, dy = new[0] - lx, new[1] - ly
        for i in range(j - 1, len(self.landings)):
            x, y = self.landings[i]
            self.landings[i] = (x + dx, y + dy)
        pattern = WalkingPattern(self.gait, self.g, self.landings)
        rows, idx = pattern.sample_many(self._times[k:])
        old, nrow = self._rows[k], rows[0]
        st = self.stabilizer
        for i in (0, 1):
            st.shift(i, old[3 + i] - nrow[3 + i], old[9 + i] - nrow[9 + i])
        # swing foot: the old total reference (with any earlier fix) minus the new, at t
        T = t1 - t
        fix = self._swing_fix
        coeffs = []
        for i in (0, 1):
            p, v, a = old[i] - nrow[i], old[6 + i] - nrow[6 + i], old[12 + i] - nrow[12 + i]
            if fix is not None and t < fix[1]:
                fp, fv, fa = poly_eval(fix[2 + i], t - fix[0])
                p, v, a = p + fp, v + fv, a + fa
            coeffs.append(quintic(T, (p, v, a), (0.0, 0.0, 0.0)))
        self._swing_fix = (t, t1, coeffs[0], coeffs[1])
        self._rows[k:] = rows
        self._idx[k:] = idx
        self.pattern = pattern
        self.replan_time_max = max(self.replan_time_max, time.perf_counter() - t_wall)
