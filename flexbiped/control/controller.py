"""The whole-body controller of Fig. 5: ``Controller.step(measurement) -> command`` at 1 kHz.

One period:
1. encoders → joint velocities (filtered derivative); support-first order;
2. rigid support-foot kinematics: p_g, J_g, p_f, J_f, laser geometry (eqs. 6–13);
3. lasers → Δq_ankle, Δx_g (eqs. 1–4) with validity handling;
4. COG law (22) with the reaction force (21), swing law (23);
5. workspace observers; joint accelerations by eq. (18) with the null space (19)–(20);
6. joint DOBs → torques τ = J_n q̈ + τ̂_dis (+ the ankle-spring feed-forward), saturated.

The controller sees only :class:`Measurement`s and its own rigid copy of the robot model.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco
import numpy as np

from flexbiped.control.deflection import DeflectionEstimator, LaserGate, predicted_beams
from flexbiped.control.feedforward import PendulumInverse
from flexbiped.control.filters import PseudoDifferentiator, ScalarLowPass
from flexbiped.control.joint_order import ANKLE_PITCH, SUPPORT_FIRST
from flexbiped.control.kinematics import SupportKinematics
from flexbiped.control.measurement import Command, Measurement
from flexbiped.control.nominal_inertia import effective_joint_inertia
from flexbiped.control.observers import JointDisturbanceObserver, WorkspaceObserver
from flexbiped.control.posture_constraints import null_space_acceleration
from flexbiped.control.whole_body import joint_accelerations
from flexbiped.model.names import LEG_JOINTS
from flexbiped.params import Config


@dataclass
class Gains:
    """The gains the COG law uses (any object with these attributes works, e.g. GainSet).

    Attributes: K_gp (3,) [1/s²], K_gv (3,) [1/s], K_r [1/kg].
    """

    K_gp: np.ndarray
    K_gv: np.ndarray
    K_r: float


class Controller:
    """Robust acceleration controller with equivalent reaction-force feedback.

    Args:
        cfg: parameters (robot model, sensors, controller, COG model).
        gains: COG gains (x: robust/paper/proposed; y, z robust).
        reference: task reference with ``sample(t)`` (see ``control.reference``).
        model: the controller's own rigid copy of the robot (built from cfg if None).
        calibrate: (t0, t1) window [s] in which the laser zero reference is taken
            (robot standing still); the reaction-force feedback starts at t1.
    """

    def __init__(self, cfg: Config, gains, reference, model: mujoco.MjModel | None = None,
                 calibrate: tuple[float, float] = (0.3, 1.0)):
        from flexbiped.model.biped import build_model

        c = cfg.controller
        self.cfg = cfg
        self.dt = cfg.sim.control_period
        self.gains = gains
        self.reference = reference
        if model is None:
            _, model = build_model(cfg.robot, cfg.sensors.laser, cfg.cog_model.z_g,
                                   cfg.sim.timestep)
        self.model = model
        self.kin = SupportKinematics(model)
        self.deflection = DeflectionEstimator(cfg.sensors.laser.spacing,
                                              cfg.cog_model.pendulum_length)
        self.calibrate = calibrate
        self.gate = LaserGate(c.laser_gate)
        cm = cfg.cog_model
        self.inverse = PendulumInverse(cm.mass, cm.stiffness, cm.pendulum_length, cm.gravity)
        self.feedforward = bool(c.pattern_feedforward and gains.K_r > 0)
        self._ff_weight = ScalarLowPass(1.0 / 0.02, self.dt)  # single support: 1, double: 0
        self.K_fp, self.K_fv = np.array(c.K_fp), np.array(c.K_fv)
        self.null_Kp, self.null_Kv = np.array(c.null_Kp), np.array(c.null_Kv)
        self.w_inv = 1.0 / np.array(c.weights)
        self.damping = c.singularity_damping
        r = cfg.robot
        per_leg = np.array([getattr(r, f"torque_limit_{j}") for j in LEG_JOINTS])
        self.tau_max = np.concatenate((per_leg, per_leg))  # actuator order
        self.k_theta = r.ankle_stiffness  # the design value: the controller's belief
        self.K_g = cfg.cog_model.stiffness
        self.velocity = PseudoDifferentiator(c.velocity_filter_cutoff, self.dt, 12)
        self.dx_filter = ScalarLowPass(c.deflection_filter_cutoff, self.dt)
        self.wob = WorkspaceObserver(c.workspace_observer_cutoff, self.dt, 6)
        self.dob: JointDisturbanceObserver | None = None
        self._inertia: dict[str, np.ndarray] = {}
        self.support: str | None = None
        #: World position of the root sole as the controller believes it [m]: the pattern's
        #: first footprint, then advanced at each re-rooting by the measured swing sole.
        self.origin = np.zeros(3)
        self.tau = np.zeros(12)
        self._tau_dob_in = np.zeros(12)  # torque applied last period, minus the known part
        self._a6 = np.zeros(6)  # task accelerations applied last period [a_f; a_g]
        self._pos6, self._vel6, self._acc6 = np.zeros(6), np.zeros(6), np.zeros(6)
        self._Kp6 = np.concatenate((self.K_fp, np.zeros(3)))
        self._Kv6 = np.concatenate((self.K_fv, np.zeros(3)))
        self._perm = SUPPORT_FIRST["right"]
        self.spring_ff = c.ankle_spring_feedforward
        self.lateral_tilt = c.lateral_tilt_compensation
        self.lateral_tilt_limit = c.lateral_tilt_limit
        self.reaction_in_ds = c.reaction_in_double_support
        self._ds_filter = ScalarLowPass(1.0 / 0.03, self.dt, 1.0)
        self._qdd_act = np.zeros(12)
        self._acc_hist = [0.0, 0.0, 0.0]  # pattern ẍ at t, t − dt, t − 2 dt
        self._last_good_t = -math.inf
        self._dx_held = 0.0
        self._dy_held = 0.0
        self.dy_g = 0.0
        #: Laser-trust weight: 0 = fallback gains (robust x, K_r = 0), 1 = the chosen set.
        self.beta = 0.0
        self._K_gp_fallback = np.array(c.K_gp_robust)
        self._K_gv_fallback = np.array(c.K_gv_robust)
        # Telemetry (read by loggers; support-foot frame).
        self.p_g = np.zeros(3)
        self.v_g = np.zeros(3)
        self.p_f = np.zeros(3)
        self.p_g_cmd = np.zeros(3)
        self.dx_g = 0.0
        self.dq_ankle = 0.0
        self.laser_ok = False
        self.saturated = 0
        self.tau_max_abs = 0.0
        self.ref = None

    # -- helpers -----------------------------------------------------------------------
    def _nominal_inertia(self, q: np.ndarray, support: str) -> np.ndarray:
        if support not in self._inertia:
            self._inertia[support] = effective_joint_inertia(self.model, q, support)
        return self._inertia[support]

    def _switch_support(self, support: str, q: np.ndarray, qd: np.ndarray) -> None:
        J_n = self._nominal_inertia(q, support)
        if self.dob is None:
            c = self.cfg.controller
            self.dob = JointDisturbanceObserver(J_n, c.joint_dob_cutoff, self.dt)
            self.dob.reset(qd, 0.0)
        else:  # keep the torque estimate continuous across the new nominal inertias
            tau_dis = self.dob.tau_dis.copy()
            self.dob.J_n = J_n.copy()
            self.dob.reset(qd, tau_dis)
        self.support = support

    def _deflection(self, m: Measurement) -> float:
        """Δx_g [m] from the lasers (eqs. 1–4), and the laser-trust weight β.

        β ∈ [0, 1] blends the COG gains from the fallback set (robust x gains, no reaction
        force) at 0 to the chosen set at 1. It rises while calibrated, plausible laser data
        arrive, and falls once the data have been invalid for longer than the hold time —
        both over ``laser_blend_time`` — so neither a fault nor its recovery puts a step into
        the COG reference. While held, the last good estimate is used.
        """
        c = self.cfg.controller
        t = m.t
        ok_l, ok_r = m.laser_valid.tolist()
        kin = self.kin
        pred = predicted_beams(kin.laser_pos, kin.laser_dir)
        valid = ok_l and ok_r and self.gate.accept(t, m.laser, pred)
        rate = self.dt / c.laser_blend_time
        if valid:
            diff = self.deflection.raw_difference(m.laser, kin.laser_pos, kin.laser_dir, pred)
            if self.calibrate[0] <= t < self.calibrate[1]:
                self.deflection.add_calibration_sample(diff)
            dq, dx = self.deflection.estimate(diff)
            valid = math.isfinite(dx)
            if valid:
                self.dq_ankle = dq
                self._dx_held = self.dx_filter(dx)
                self._dy_held = self.deflection.lateral_deviation(self.cfg.cog_model.z_g)
                self._last_good_t = t
        self.laser_ok = valid
        calibrated = t >= self.calibrate[1]
        if valid and calibrated:
            self.beta = min(1.0, self.beta + rate)
        elif not calibrated or t - self._last_good_t > c.laser_hold_time:
            self.beta = max(0.0, self.beta - rate)
        return self._dx_held if calibrated else 0.0

    def _ds_weight(self, ref) -> float:
        """Weight of the reaction-force term: 1, or with ``reaction_in_double_support`` off a
        low-passed 0 in double support (there Δx_g relative to the rear foot is no pendulum
        deflection: the front foot carries the body)."""
        if self.reaction_in_ds:
            return 1.0
        return self._ds_filter(1.0 if ref.phase == "single" else 0.0)

    def _cog_command(self, ref, t: float):
        """COG command in the support frame: the pattern, or with the feed-forward through
        the flexible ankle (single support, K_r > 0) its motor-side equivalent.

        Returns (p (3,), v (3,), a (3,), expected Δx_g [m])."""
        p = ref.com_pos - self.origin
        v, a = ref.com_vel, ref.com_acc
        hist = self._acc_hist
        hist[2], hist[1], hist[0] = hist[1], hist[0], float(a[0])
        w = self._ff_weight(1.0 if ref.phase == "single" else 0.0) * self.beta
        if not self.feedforward or w < 1e-6:
            return p, v, a, 0.0
        # Jerk and snap of the pattern by backward differences of its (analytic) ẍ: no extra
        # pattern evaluations in the 1 kHz step; the one-period lag is 1 ms.
        hist, dt = self._acc_hist, self.dt
        jerk = (hist[0] - hist[1]) / dt
        snap = (hist[0] - 2 * hist[1] + hist[2]) / (dt * dt)
        xm, vm, am = self.inverse.motor_side(p[0], v[0], a[0], jerk, snap)
        p, v, a = p.copy(), v.copy(), a.copy()
        dx_expected = w * (p[0] - xm)
        p[0] += w * (xm - p[0])
        v[0] += w * (vm - v[0])
        a[0] += w * (am - a[0])
        return p, v, a, dx_expected

    # -- the 1 kHz step ----------------------------------------------------------------
    def step(self, m: Measurement) -> Command:
        """One control period: encoders and lasers in, motor torques out.

        The two tasks run stacked, swing foot first (rows 0–2) and COG second (rows 3–5), as
        the Jacobian of eq. (18)."""
        ref = self.reference.sample(m.t)
        self.ref = ref
        q_act = m.q
        if self.support is None:
            self.velocity.reset(q_act)
            qd_act = np.zeros(12)
        else:
            qd_act = self.velocity(q_act)
        if ref.support != self.support:
            # Re-root at the measured position of the new root (the foot that landed), not
            # the planned footprint: the COG error then stays continuous (no bump).
            if self.support is None:
                self.origin = np.array(ref.support_pos, dtype=float)
            else:
                self.origin = self.origin + np.array([self.kin.p_f[0], self.kin.p_f[1], 0.0])
            self._switch_support(ref.support, q_act, qd_act)
            self._perm = SUPPORT_FIRST[self.support]
            self.wob.reset_channels(slice(0, 3), np.zeros(3))
        perm = self._perm
        q, qd = q_act[perm], qd_act[perm]
        self.dob.update(self._tau_dob_in, qd_act)

        kin = self.kin
        kin.update(q_act, self.support)
        v6 = kin.J @ qd
        self.p_g, self.p_f, self.v_g = kin.p_g, kin.p_f, v6[3:6]
        # Workspace observers: the previous period's applied task accelerations.
        d6 = self.wob.update(self._a6, v6)

        dx = self._deflection(m)
        self.dx_g = dx
        g = self.gains
        b = self.beta
        Kp6, Kv6 = self._Kp6, self._Kv6
        if b >= 1.0:
            Kp6[3:6], Kv6[3:6], K_r = g.K_gp, g.K_gv, g.K_r
        else:
            Kp6[3:6] = b * g.K_gp + (1.0 - b) * self._K_gp_fallback
            Kv6[3:6] = b * g.K_gv + (1.0 - b) * self._K_gv_fallback
            K_r = b * g.K_r
        p_cmd, v_cmd, a_cmd, dx_expected = self._cog_command(ref, m.t)
        pos6, vel6, acc6 = self._pos6, self._vel6, self._acc6
        pos6[0:3] = ref.swing_pos
        pos6[0:3] -= self.origin
        pos6[3:6] = p_cmd
        vel6[0:3], vel6[3:6] = ref.swing_vel, v_cmd
        acc6[0:3], acc6[3:6] = ref.swing_acc, a_cmd
        if self.lateral_tilt and m.t >= self.calibrate[1]:
            # Beyond the paper: the whole robot rolling on a foot edge moves the true COG by
            # Δy_g, unseen by the encoders; the y command follows it (bounded, β-weighted)
            # instead of pulling the encoder COG back against the tipping.
            lim = self.lateral_tilt_limit
            self.dy_g = b * max(-lim, min(lim, self._dy_held))
            pos6[4] += self.dy_g
        self.p_g_cmd = pos6[3:6]
        # Eqs. (23) and (22); the reaction force (21), F_reac,x = −K_g Δx_g, enters (22) as
        # −K_r F_reac (relative to the deflection the feed-forward expects).
        a6 = acc6 + Kp6 * (pos6 - kin.p6) + Kv6 * (vel6 - v6)
        a6[3] += K_r * self._ds_weight(ref) * self.K_g * (dx - dx_expected)
        a6 += d6
        self._a6 = a6

        phi = null_space_acceleration(q, qd, kin.R_swing_shank, self.null_Kp, self.null_Kv)
        qdd = joint_accelerations(kin.J, a6, phi, self.w_inv, self.damping)
        qdd_act = self._qdd_act
        qdd_act[perm] = qdd
        tau = self.dob.torque(qdd_act)
        ff = 0.0
        if self.spring_ff and b > 0.0:
            # Support-side ankle motor carries the spring torque k_θ Δq (forward lean +);
            # weighted by β like the reaction force, so a laser fault fades it out.
            ff = b * self.k_theta * self.dq_ankle
            tau[perm[ANKLE_PITCH]] += ff
        mag = np.abs(tau)
        if not (mag <= self.tau_max).all():  # saturated, or a NaN somewhere
            tau = np.clip(np.nan_to_num(tau, nan=0.0), -self.tau_max, self.tau_max)
            mag = np.abs(tau)
            self.saturated += 1
        self.tau_max_abs = float(mag.max())
        self.tau = tau
        # The DOB will see the torque really applied over this period, minus the known part.
        tau_in = tau.copy()
        tau_in[perm[ANKLE_PITCH]] -= ff
        self._tau_dob_in = tau_in
        return Command(tau=tau.copy())
