"""The whole-body controller of Fig. 5: ``Controller.step(measurement) -> command`` at 1 kHz.

One period:
1. encoders → joint velocities (filtered derivative); support-first order;
2. rigid support-foot kinematics: p_g, J_g, p_f, J_f, laser geometry (eqs. 6–13);
3. Δq_ankle, Δx_g: the lasers alone (eqs. 1–4, ``controller.estimator = "lasers"``) or
   fused with the IMU and the encoders (``"fusion"``, ``control.estimation.fusion``), the
   degradation ladder's mode and the safe-stop request (``control.modes``);
4. COG law (22) with the reaction force (21), swing law (23);
5. workspace observers; joint accelerations by eq. (18) with the null space (19)–(20);
6. joint DOBs → torques τ = J_n q̈ + τ̂_dis (+ the ankle-spring feed-forward), saturated.

Designed for a sensing-to-actuation delay (``control.delay_design``, at construction): the
joint DOBs' nominal inertia J_n is the coupled 12×12 matrix, the workspace-observer cut-offs
and a bound on each task direction's PD gains come from the exact discrete loop at the design
delay (:attr:`delay_design`), and the observers are fed the torque really applied
(``command_history``).

The controller sees only :class:`Measurement`s and its own rigid copy of the robot model.

Speed (issue 7): the step runs on preallocated buffers. The 12 joint DOBs (acceleration
units, u = τ/J_n) and the 6 workspace-observer channels are one 18-channel observer; the
task reference, its gains and the measured task state are stacked 18-/12-vectors, so that
eq. (22)–(23) is a handful of array operations; scalar logic (lasers, gains, feed-forward)
runs on Python floats. The encoders' part (finite check, last good angles, filtered
derivative, the rigid model's qpos) is one compiled call (``compiled_step.encoder_step``;
a held reading takes the NumPy path), and the compiled kernels whose arguments are all
the controller's own are called through their entry points (``control.fast_call``; the
fusion's, fed the driver's arrays, keeps the dispatcher); ``arr.item(i)``, not
``arr[i].item()`` (a NumPy scalar first: 4× slower). Measured (``flexbiped bench
--repeat 2``, this 2-core machine, the same minute): step median 20 µs with the fusion
estimator (27.6 µs for the code as it stood earlier on 2026-12-15).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import mujoco
import numpy as np

from flexbiped.control.command_history import AppliedTorqueHistory, exchange_pair
from flexbiped.control.compiled_step import (
    SATURATED,
    SINGULAR,
    WORK_SIZE,
    dense_step,
    encoder_step,
    finish_step,
    singular_system,
)
from flexbiped.control.deflection import DeflectionEstimator, LaserGate
from flexbiped.control.delay_design import cap_pd_gains, design_for_delay
from flexbiped.control.estimation.beam_occlusion import BeamOcclusion
from flexbiped.control.estimation.fusion import DeflectionFusion
from flexbiped.control.estimation.ground import GroundEstimator, sole_lean
from flexbiped.control.estimation.pendulum_model import PendulumPrediction
from flexbiped.control.fast_call import single_entry_point
from flexbiped.control.feedforward import PendulumInverse
from flexbiped.control.filters import PseudoDifferentiator, ScalarLowPass
from flexbiped.control.heading import HeadingTask
from flexbiped.control.joint_order import ANKLE_PITCH, SUPPORT_FIRST
from flexbiped.control.kinematics import SupportKinematics
from flexbiped.control.measurement import Command, Measurement
from flexbiped.control.modes import Ladder
from flexbiped.control.nominal_inertia import coupled_inertia, effective_joint_inertia
from flexbiped.control.observers import VelocityDisturbanceObserver
from flexbiped.control.posture_constraints import PostureLaw, level_angles_from_row
from flexbiped.control.whole_body import TaskSpaceSolver, least_squares_or_nan
from flexbiped.model.names import ACTUATED_JOINTS, LEG_JOINTS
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
        gains: COG gains (x: robust/paper/gravity-aware; y, z robust).
        reference: task reference with ``sample(t)`` (see ``control.reference``).
        model: the controller's own rigid copy of the robot (built from cfg if None).
        calibrate: (t0, t1) window [s] in which the laser zero reference is taken
            (robot standing still); the reaction-force feedback starts at t1.
        compiled: run the dense part of the step compiled (``compiled_step``, default) or
            with the NumPy classes (the reference it is tested against; ~2× slower).

    Telemetry attributes (support-foot frame, read by loggers) are views of the step's
    buffers: copy what must outlive the next step.
    """

    def __init__(self, cfg: Config, gains, reference, model: mujoco.MjModel | None = None,
                 calibrate: tuple[float, float] = (0.3, 1.0), compiled: bool = True):
        from flexbiped.model.biped import build_model

        c = cfg.controller
        self.cfg = cfg
        self.dt = cfg.sim.control_period
        self.gains = gains
        self.reference = reference
        if model is None:
            _, model = build_model(cfg.robot.as_designed(), cfg.sensors.laser, cfg.belief.z_g,
                                   cfg.sim.timestep)
        self.model = model
        self.kin = SupportKinematics(model)
        self.deflection = DeflectionEstimator(cfg.sensors.laser.spacing,
                                              cfg.belief.pendulum_length)
        self.calibrate = calibrate
        self.gate = LaserGate(c.laser_gate)
        self._laser_valid = np.zeros(2, dtype=bool)
        #: beams that may meet a foot (rigid kinematics), invalid while they may; None: off
        self.occlusion = (BeamOcclusion(model, c.beam_occlusion_margin) if c.beam_occlusion
                          else None)
        #: ``cfg.controller.estimator``: "lasers" (eqs. 1–4, the paper) or "fusion".
        self.estimator = c.estimator
        self.fusion = (DeflectionFusion(self.dt, cfg.sensors.laser.spacing,
                                        cfg.belief.pendulum_length, cfg.belief, cfg.sensors.imu,
                                        cfg.sensors.laser, model, c.laser_gate,
                                        c.laser_hold_time,
                                        foot_gyros=cfg.sensors.foot_gyros)
                       if c.estimator == "fusion" else None)
        #: The encoders-only rung's deflection: the belief's plant (``pendulum_model``).
        self.pendulum = PendulumPrediction(self.dt, cfg.belief)
        self._dx_prev = 0.0
        #: The degradation ladder (``control.modes``): mode, timeline, safe-stop latch.
        self.ladder = Ladder()
        cm = cfg.belief
        self.inverse = PendulumInverse(cm.mass, cm.stiffness, cm.pendulum_length, cm.gravity)
        self.feedforward = bool(c.pattern_feedforward and gains.K_r > 0)
        self._ff_weight = ScalarLowPass(1.0 / 0.02, self.dt)  # single support: 1, double: 0
        self.K_fp, self.K_fv = np.array(c.K_fp), np.array(c.K_fv)
        self.null_Kp, self.null_Kv = np.array(c.null_Kp), np.array(c.null_Kv)
        self.posture = PostureLaw(self.null_Kp, self.null_Kv)
        #: Beyond the paper (issue 16): the support frame's world yaw (odometry) and the
        #: hip-yaw rows (``control.heading``); idle on the paper's straight gait (``auto``).
        self.heading = HeadingTask(self.dt, c.odometry, self.null_Kp, self.null_Kv)
        self.w_inv = 1.0 / np.array(c.weights)
        self.damping = c.singularity_damping
        self.solver = TaskSpaceSolver(self.w_inv, self.damping)
        r = cfg.robot
        per_leg = np.array([getattr(r, f"torque_limit_{j}") for j in LEG_JOINTS])
        self.tau_max = np.concatenate((per_leg, per_leg))  # actuator order
        self._tau_lim = self.tau_max.tolist()
        self.k_theta = cfg.belief.k_theta  # from K_g through the geometry (BeliefParams)
        self.K_g = cfg.belief.stiffness
        # Nominal inertias of both supports at construction (≈ 1 ms each: never inside a
        # 1 kHz period), at the model's nominal keyframe posture (the design posture).
        q_nominal = _nominal_encoder_angles(model)
        if c.nominal_inertia == "coupled":  # one matrix for both supports (robot free)
            J_c = coupled_inertia(model, q_nominal)
            self._inertia = {side: J_c for side in ("right", "left")}
        else:
            self._inertia = {side: np.diag(effective_joint_inertia(model, q_nominal, side))
                             for side in ("right", "left")}
        self._inertia_inv = {side: np.linalg.inv(J) for side, J in self._inertia.items()}
        #: The delay-aware design in force (``control.delay_design``, formula 5).
        self.delay_design = design_for_delay(cfg, model, q_nominal, self._inertia["right"])
        self.velocity = PseudoDifferentiator(c.velocity_filter_cutoff, self.dt, 12)
        self._vel_y, self._vel_alpha = self.velocity._lp.y, float(self.velocity._lp.alpha)
        self._vel_gain = float(self.velocity._gain)
        self._q_in = np.zeros(12)  # this period's encoder angles (the driver's, copied)
        #: ``compiled_step.encoder_step`` as called (its single compiled version, loaded
        #: by the warm-up: every argument is this controller's own buffer; fast_call)
        self._encoders = encoder_step
        self.dx_filter = ScalarLowPass(c.deflection_filter_cutoff, self.dt)
        # Joint DOBs (channels 0-11, actuator order, u = τ/J_n) and the workspace observers
        # of the swing foot and the COG (12-17), one vectorised observer.
        self.observer = VelocityDisturbanceObserver(
            np.r_[np.full(12, self.delay_design.joint_dob_cutoff),  # formula 6
                  self.delay_design.workspace_observer_cutoff],
            self.dt, 18)
        self._u18 = u18 = np.zeros(18)  # last period's inputs [τ/J_n; a6]
        self._v18 = v18 = np.zeros(18)  # velocities now [q̇; J q̇]
        est = self.observer.estimate  # updated in place: its views stay valid
        self.compiled = compiled
        self._work = np.zeros(WORK_SIZE)
        self._obs_y = self.observer._lp.y
        self._obs_alpha, self._obs_c = self.observer._lp.alpha, self.observer.c
        # Views of the stacked buffers, made once (a slice costs as much as an operation).
        self._u12, self._a6 = u18[0:12], u18[12:18]
        self._qd_act, self._v6 = v18[0:12], v18[12:18]
        self._d12, self._d6 = est[0:12], est[12:18]
        self._J_n: np.ndarray | None = None  # (12, 12), actuator order
        self._J_inv = np.eye(12)
        self._acc12 = np.zeros(12)
        self.support: str | None = None
        #: World position of the root sole as the controller believes it [m]: the pattern's
        #: first footprint, then advanced at each re-rooting by the measured swing sole.
        self.origin = np.zeros(3)
        self._origin18 = np.zeros(18)  # the origin under both task positions
        self.tau = np.zeros(12)
        self._tau_in = np.zeros(12)  # torque applied last period, minus the known part
        # the torque that reached the motors d periods after it was computed (sim.sensor_delay)
        self._applied = AppliedTorqueHistory(cfg.sim.delay_periods)
        self._applied_a6 = AppliedTorqueHistory(cfg.sim.delay_periods, 6)  # WOB inputs
        self._task = task = np.zeros(18)  # [pos6; vel6; acc6] commanded, support frame
        self._err = err = np.zeros(12)  # [K_p (pos6 − p6); K_v (vel6 − v6)]
        self._pos6, self._vel6, self._acc6 = task[0:6], task[6:12], task[12:18]
        self._err_p, self._err_v = err[0:6], err[6:12]
        self._K12 = np.zeros(12)  # [K_fp, K_gp, K_fv, K_gv]
        self._K12[0:3], self._K12[6:9] = self.K_fp, self.K_fv
        self.compliant_ds = c.compliant_double_support
        self._K_fp_ds = np.array(c.K_fp_double_support)
        self._K_fv_ds = np.array(c.K_fv_double_support)
        self._foot_stiff = ScalarLowPass(1.0 / 0.02, self.dt, 1.0)  # 1: K_fp; 0: the DS gains
        self._foot_w = 1.0  # the weight the gains hold
        #: before this time [s] a double support is a walking one: the non-root foot keeps
        #: K_fp, K_fv (the walker sets it to the final double support's start with
        #: ``gait.stiff_walking_double_support``); −inf: compliant in every double support
        self.stiff_double_support_until = -math.inf
        self._perm = SUPPORT_FIRST["right"]
        self._ankle = int(self._perm[ANKLE_PITCH])  # actuator index of the support ankle
        self._qdd_act = np.zeros(12)
        # The paper's robust baseline reads no laser: the laser-driven terms act only with
        # reaction-force feedback (K_r > 0) or when switched on for K_r = 0 by name.
        laser_terms = gains.K_r > 0 or c.laser_terms_for_robust
        self.spring_ff = bool(c.ankle_spring_feedforward and laser_terms)
        self.lateral_tilt = bool(c.lateral_tilt_compensation and laser_terms)
        #: Whether any control term reads the lasers (False: they are telemetry only).
        self.lasers_used = bool(gains.K_r > 0 or self.spring_ff or self.lateral_tilt)
        self.lateral_tilt_limit = c.lateral_tilt_limit
        self.reaction_in_ds = c.reaction_in_double_support
        self._ds_filter = ScalarLowPass(1.0 / 0.03, self.dt, 1.0)
        self._last_good_t = -math.inf
        self._dx_held = 0.0
        self._dy_held = 0.0
        self._blend_rate = self.dt / c.laser_blend_time
        self._hold_time = c.laser_hold_time
        self._z_g = cfg.belief.z_g
        self.dy_g = 0.0
        #: Laser-trust weight: 0 = fallback gains (robust x, K_r = 0), 1 = the chosen set.
        self.beta = 0.0
        self._K_gp_fallback = np.array(c.K_gp_robust)
        self._K_gv_fallback = np.array(c.K_gv_robust)
        if c.delay_aware_gains:
            self._cap_gains(self.delay_design.omega_n)
            self.K_fp, self.K_fv = cap_pd_gains(self.K_fp, self.K_fv,
                                                self.delay_design.omega_n[0:3])
            self._K12[0:3], self._K12[6:9] = self.K_fp, self.K_fv
        self._K_set: tuple[float, float] | None = None  # (β, K_r) the gains hold
        # Telemetry (read by loggers; support-foot frame).
        self.p_g = self.kin.p_g
        self.p_f = self.kin.p_f
        self.v_g = v18[15:18]
        self.p_g_cmd = self._task[3:6]
        #: The task accelerations handed to eq. (18) this period, [swing (3); COG (3)].
        self.a6 = self._a6
        self.dx_g = 0.0
        self.dq_ankle = 0.0
        self.laser_ok = False
        self.saturated = 0
        #: Periods with at least one encoder reading held (non-finite), and the joints
        #: (actuator indices) ever left limp because their reading stayed lost.
        self.encoder_holds = 0
        self.limp_joints: set[int] = set()
        self._limp: np.ndarray | None = None
        self._q_good = _nominal_encoder_angles(model)
        self._q_good_t = np.full(12, -math.inf)
        self._encoder_hold_time = c.encoder_hold_time + 0.5 * self.dt  # clock rounding
        self.ref = None
        #: Beyond the paper (issue 16, ``controller.ground_estimator``): the ground under the
        #: beams relative to the support sole (``estimation.ground``); None when off.
        self.ground = GroundEstimator(self.dt, self.k_theta) \
            if c.ground_estimator != "off" else None
        self._ground_torque = c.ground_estimator == "torque"
        self._ff_last = 0.0  # the support ankle's spring feed-forward of the last period [N m]
        #: ``dense_step`` as called (``control.fast_call``: every argument is this
        #: controller's own float64 buffer, so its types never change after warm-up).
        self._dense = dense_step
        self._dense_calls = 0
        #: The swing sole's pitch relative to the support sole that the walker asks [rad]
        #: (toe up +; ``control.swing``: the ground's slope at the landing). 0: parallel.
        self.swing_pitch = 0.0
        #: The swing sole's roll relative to the support sole [rad] (left side up +;
        #: ``control.balance.landing_compliance``). 0: parallel.
        self.swing_roll = 0.0
        #: The share of ``lateral_tilt_compensation`` in force, 0…1 (the walker's; 1: all).
        self.lateral_tilt_gate = 1.0
        if compiled:
            self._warm_up()

    def _warm_up(self) -> None:
        """Load (or compile) the compiled step now, not in the first 1 kHz period — on a
        robot the first period must not take a tenth of a second. Runs it once on copies."""
        z12, z18 = np.zeros(12), np.zeros(18)
        dense_step(np.zeros((6, 12)), np.zeros(6), z12, z12, self._perm, z18, self._K12, 0.0,
                   z18.copy(), self._obs_alpha, self._obs_c, z18.copy(), z18.copy(),
                   z18.copy(), self.posture.G, self.posture.Kv, 0.0, 0.0, 0.0, 0.0,
                   self.w_inv, 1.0, np.eye(12), np.eye(12), self._ankle, 0.0, self.tau_max,
                   z12.copy(), z12.copy(), np.zeros(WORK_SIZE))
        z6 = np.zeros(6)
        encoder_step(z12, 0.0, z12.copy(), z12.copy(), True, z12.copy(), 0.5, 0.5, z12.copy(),
                     z12.copy(), z12.copy(), z6, z6.copy())
        self._encoders = single_entry_point(encoder_step)

    def options(self) -> dict:
        """The options in force for this controller, as every result must state them: the
        gain set, its K_r, and each beyond-the-paper term as it actually acts (an option
        switched on that its gain set does not use reads false)."""
        K_r = float(self.gains.K_r)
        return {
            "gain_set": getattr(self.gains, "name", None),
            "K_r": K_r,
            "lasers_used": self.lasers_used,
            "pattern_feedforward": self.feedforward,
            "ankle_spring_feedforward": self.spring_ff,
            "lateral_tilt_compensation": self.lateral_tilt,
            "reaction_in_double_support": bool(K_r > 0 and self.reaction_in_ds),
            "compliant_double_support": bool(self.compliant_ds),
            "laser_terms_for_robust": self.cfg.controller.laser_terms_for_robust,
            "ground_estimator": self.cfg.controller.ground_estimator,
            "estimator": self.estimator,
            # the foot gyros act through the fusion only (``sensors.foot_gyros``)
            "foot_gyros": bool(self.fusion is not None and self.fusion.hinge is not None),
            "nominal_inertia": self.cfg.controller.nominal_inertia,
            "delay_design": self.delay_design.as_dict(),
        }

    @property
    def dy_roll(self) -> float:
        """Lateral COG shift of the measured whole-robot roll (eq. 1), unlimited [m] (the
        last good laser estimate; ``dy_g`` is its limited, β-weighted command share)."""
        return self._dy_held

    def belief(self) -> dict:
        """The belief the controller runs on (``cfg.belief``) with the k_θ, c_θ it derives."""
        b = self.cfg.belief
        return {**b.model_dump(), "k_theta": b.k_theta, "c_theta": b.c_theta}

    def _cap_gains(self, omega_n: np.ndarray) -> None:
        """Bound the COG gains (the set's and the fallback) by the delay design's ω_n (6,)
        [swing; COG] rad/s."""
        omega_n = omega_n[3:6]
        K_gp, K_gv = cap_pd_gains(self.gains.K_gp, self.gains.K_gv, omega_n)
        if np.any(K_gp != self.gains.K_gp) or np.any(K_gv != self.gains.K_gv):
            self.gains = dataclasses.replace(self.gains, K_gp=K_gp, K_gv=K_gv)
        self._K_gp_fallback, self._K_gv_fallback = cap_pd_gains(
            self._K_gp_fallback, self._K_gv_fallback, omega_n)

    # -- helpers -----------------------------------------------------------------------
    def _nominal_inertia(self, support: str) -> np.ndarray:
        return self._inertia[support]

    def _switch_support(self, ref, q_act: np.ndarray, qd_act: np.ndarray) -> None:
        """Re-root at the measured position of the new root (the foot that landed), not
        the planned footprint: the COG error then stays continuous (no bump)."""
        if self.support is None:
            self.origin = np.array(ref.support_pos, dtype=float)
            self.heading.start(self.origin, ref)
        elif self.heading.active:  # the landed sole through the odometry (a turning plan)
            self.origin = self.heading.reroot(self.kin, ref)
        else:
            self.origin = self.origin + np.array([self.kin.p_f[0], self.kin.p_f[1], 0.0])
            self.heading.follow(self.origin)
        self._origin18[0:3] = self._origin18[3:6] = self.origin
        support = ref.support
        J_n = self._nominal_inertia(support)
        obs = self.observer
        J_inv = self._inertia_inv[support]
        if self._J_n is None:
            obs.reset_channels(slice(0, 12), qd_act, 0.0)
        else:  # keep the torque estimate continuous across the new nominal inertias
            tau_dis = self._J_n @ self._d12
            obs.reset_channels(slice(0, 12), qd_act, J_inv @ tau_dis)
        self._J_n = J_n.copy()
        self._J_inv = J_inv.copy()
        # The swing-foot task changes feet: its workspace channels restart from rest.
        obs.reset_channels(slice(12, 15), np.zeros(3))
        self._applied_a6.clear(slice(0, 3), self._a6)
        self.support = support
        self._perm = SUPPORT_FIRST[support]
        self._ankle = int(self._perm[ANKLE_PITCH])

    def _deflection(self, t: float, laser: list[float], valid_l: bool, valid_r: bool,
                    geometry: list[list[float]]) -> float:
        """Δx_g [m] from the lasers (eqs. 1–4), and the laser-trust weight β.

        ``geometry``: the rows of :attr:`SupportKinematics.vectors` (beam sources in rows 2–3,
        directions in rows 4–5). β ∈ [0, 1] blends the COG gains from the fallback set
        (robust x gains, no reaction force) at 0 to the chosen set at 1. It rises while
        calibrated, plausible laser data arrive, and falls once the data have been invalid
        for longer than the hold time — both over ``laser_blend_time`` — so neither a fault
        nor its recovery puts a step into the COG reference. While held, the last good
        estimate is used.
        """
        (xl, _, zl), (xr, _, zr), (_, _, ul), (_, _, ur) = geometry[2:6]
        pred = (-zl / ul, -zr / ur)  # the rigid model's beams to the floor z = 0
        if self.ground is not None and valid_l and valid_r and t >= self.calibrate[1]:
            laser = self._ground_corrected(t, laser, pred, (ul, ur), 0.5 * (xl + xr))
        valid = valid_l and valid_r and self.gate.accept(t, laser, pred)
        if valid:
            est = self.deflection
            diff = est.difference(laser[0], laser[1], pred[0], pred[1], 0.5 * (xl + xr))
            if self.calibrate[0] <= t < self.calibrate[1]:
                est.add_calibration_sample(diff)
            dq, dx = est.estimate(diff)
            valid = math.isfinite(dx)
            if valid:
                self.dq_ankle = dq
                self._dx_held = self.dx_filter(dx)
                self._dy_held = est.lateral_deviation(self._z_g)
                self._last_good_t = t
        self.laser_ok = valid
        calibrated = t >= self.calibrate[1]
        self.ladder.update(t, 2 if t - self._last_good_t <= self._hold_time else 0, False,
                           math.inf, False)  # the paper's sensing: lasers or nothing
        if valid and calibrated:
            self.beta = min(1.0, self.beta + self._blend_rate)
        elif not calibrated or t - self._last_good_t > self._hold_time:
            self.beta = max(0.0, self.beta - self._blend_rate)
        return self._dx_held if calibrated else 0.0

    def _fused(self, t: float, m: Measurement, ref) -> float:
        """Δx_g [m] from the fusion of encoders, IMU and lasers, the ladder's mode and the
        trust weight β (as :meth:`_deflection`: β rises while the mode is above
        ``encoders``, falls once it has been there longer than the hold time)."""
        f = self.fusion
        t0, t1 = self.calibrate
        double = ref.phase != "single"
        task = ref.task
        laser = m.laser
        valid = self._laser_valid
        if self.ground is not None and t >= t1 and any(valid.tolist()):  # issue 16
            # per beam: while one beam is lost (a swing foot under it), the other one's
            # edges must still be read as ground — else the fusion's gate, its allowance
            # grown over the gap, takes a 2 cm step down as 22 mm of Δx_g (measured on
            # step:-0.02@0.77: the right beam on the swing foot while the left crossed)
            (xl, _, zl), (xr, _, zr), (_, _, ul), (_, _, ur) = self.kin.vectors[2:6].tolist()
            seen = np.where(valid, laser, np.nan).tolist()
            laser = np.array(self._ground_corrected(t, seen, (-zl / ul, -zr / ur),
                                                    (ul, ur), 0.5 * (xl + xr), f.offset))
        f.update(t, self.kin.vectors, self.support, laser, valid, m.gyro,
                 m.gyro_valid, m.accel, m.accel_valid,
                 self.heading.to_support(task.item(15), task.item(16)),
                 t0 <= t < t1, double, *((m.foot_gyro, m.foot_gyro_valid, self.kin.data.site_xmat)
                                         if f.hinge is not None else ()))
        calibrated = t >= t1
        lad = self.ladder
        if f.n_lasers != 2 or lad.mode != "two-lasers":  # (the common case changes nothing)
            # the safe stop only for a law that reads the deflection (robust: none to lose)
            lad.update(t, f.n_lasers, f.gyro_alive, f.sigma_dx,
                       calibrated and self.lasers_used)
        valid = lad.mode != "encoders"  # Ladder.trusted, inline (issue 14: step ≤ 25 µs)
        self.laser_ok = f.lasers_now == 2
        pend = self.pendulum
        if valid:
            dx = f.dx
            self.dq_ankle = f.dq
            # no extra low-pass: the filter already weighs the lasers against the gyro, and
            # a lag would smear the step of Δx_g at a support switch (the new root's)
            self._dx_held = self.dx_filter.y = dx
            self._dy_held = -self._z_g * math.tan(f.roll)
            self._last_good_t = t
            rate = f.dx_rate if f.gyro_alive else (dx - self._dx_prev) / self.dt
            if math.isfinite(dx + rate):  # PendulumPrediction.follow, inline
                pend.dx, pend.rate = dx, rate
            self._dx_prev = dx
        elif calibrated and lad.stop:
            # encoders only: the belief's plant from the last trusted state, for the stop
            pend.dx += self.cfg.belief.pendulum_length * f.switch_dtheta
            dx = pend.predict(self.kin.vectors.item(1, 0), float(self._a6[3]), double)
            self._dx_held = self.dx_filter.y = dx
            self.dq_ankle = math.atan(dx / self.cfg.belief.pendulum_length)
            self._dy_held *= 1.0 - self._blend_rate  # no roll estimate: Δy_g fades out
            self._last_good_t = t
            valid = True
        if valid and calibrated:
            if self.beta < 1.0:
                self.beta = min(1.0, self.beta + self._blend_rate)
        elif not calibrated or t - self._last_good_t > self._hold_time:
            self.beta = max(0.0, self.beta - self._blend_rate)
        return self._dx_held if calibrated else 0.0

    def load_torques(self) -> np.ndarray:
        """Each joint's load torque τ̂_load = J_n d̂ [N m] from the joint DOBs of the last step
        (J_n the nominal inertia matrix), actuator order; the support ankle's spring
        feed-forward, left out of its DOB input, is not in it."""
        if self._J_n is None:
            return np.zeros(12)
        return self._J_n @ self._d12

    def support_ankle_torque(self) -> float:
        """The support ankle pitch's spring torque [N m]: its DOB load torque plus the spring
        feed-forward it carried (the lean reference of ``estimation.ground``)."""
        if self._J_n is None:
            return 0.0
        return float(self._J_n[self._ankle] @ self._d12) + self._ff_last

    def swing_load_torques(self) -> np.ndarray:
        """The non-root leg's :meth:`load_torques`, controller order (hip yaw … ankle roll;
        ``estimation.touchdown``)."""
        return self.load_torques()[self._perm[6:12]]

    def _ground_corrected(self, t: float, laser: list[float], pred: tuple[float, float],
                          u_z: tuple[float, float], lever: float,
                          zero: tuple[float, float] | None = None) -> list[float]:
        """The beams with the ground under them moved back onto the support sole's plane
        (``estimation.ground``); with ``torque`` the support ankle's DOB load torque (its
        estimate plus the spring feed-forward it carried) is the lean reference. ``zero``:
        the beams' zero references (c_l, c_r) [m] (default: eq. 3's, both beams)."""
        cl, cr = zero if zero is not None else (self.deflection.offset, self.deflection.offset)
        tau = None
        if self._ground_torque and self._J_n is not None:
            tau = self.support_ankle_torque()
        self.ground.update(t, (pred[0] - laser[0] - cl, pred[1] - laser[1] - cr), lever, tau)
        return list(self.ground.corrected((laser[0], laser[1]), u_z))

    def _cog_gains(self) -> float:
        """Blend the COG gains by β into the stacked gain vector; returns K_r."""
        b, g = self.beta, self.gains
        if not self.lasers_used:  # the robust set: its own gains, whatever the lasers do
            b = 1.0
        K_r = g.K_r if b >= 1.0 else b * g.K_r
        if self._K_set != (b, K_r):  # only while β moves
            K = self._K12
            K[3:6] = b * np.asarray(g.K_gp) + (1.0 - b) * self._K_gp_fallback
            K[9:12] = b * np.asarray(g.K_gv) + (1.0 - b) * self._K_gv_fallback
            self._K_set = (b, K_r)
        return K_r

    def _foot_gains(self, ref) -> None:
        """With ``compliant_double_support``: the non-root foot's gains blend (20 ms) to the
        double-support gains while it stands on the floor, and back at lift-off; stiff in the
        double supports before ``stiff_double_support_until``."""
        stiff = ref.phase == "single" or ref.t < self.stiff_double_support_until
        w = self._foot_stiff(1.0 if stiff else 0.0)
        if abs(w - self._foot_w) > 1e-4:  # only while the blend moves
            K = self._K12
            K[0:3] = self._K_fp_ds + w * (self.K_fp - self._K_fp_ds)
            K[6:9] = self._K_fv_ds + w * (self.K_fv - self._K_fv_ds)
            self._foot_w = w

    def _ds_weight(self, ref) -> float:
        """Weight of the reaction-force term: 1, or with ``reaction_in_double_support`` off a
        low-passed 0 in double support (there Δx_g relative to the rear foot is no pendulum
        deflection: the front foot carries the body)."""
        if self.reaction_in_ds:
            return 1.0
        return self._ds_filter(1.0 if ref.phase == "single" else 0.0)

    def _cog_feedforward(self, ref, task: np.ndarray) -> float:
        """With the feed-forward through the flexible ankle (single support, K_r > 0), replace
        the x entries of the COG command in ``task`` (support frame, [pos6; vel6; acc6]) by
        their motor-side equivalent; returns the expected Δx_g [m].

        Jerk and snap come from the pattern's closed form (``ref.com_jerk``, ``com_snap``;
        a reference without them counts as zero), not from differences of ẍ: the C² pattern's
        jerk jumps at every phase boundary, and a second difference of ẍ there spiked the
        acceleration command to ≈ −141 m/s² for one period."""
        w = self._ff_weight(1.0 if ref.phase == "single" else 0.0) * self.beta
        if not self.feedforward or w < 1e-6:
            return 0.0
        x, v, a = task.item(3), task.item(9), task.item(15)  # (a[i].item(): 4× slower)
        jerk, snap = self.heading.along_x(getattr(ref, "com_jerk", _NO_DERIVATIVES),
                                          getattr(ref, "com_snap", _NO_DERIVATIVES))
        xm, vm, am = self.inverse.motor_side(x, v, a, jerk, snap)
        task[3] = x + w * (xm - x)
        task[9] = v + w * (vm - v)
        task[15] = a + w * (am - a)
        return w * (x - xm)

    # -- the 1 kHz step ----------------------------------------------------------------
    def step(self, m: Measurement) -> Command:
        """One control period: encoders and lasers in, motor torques out.

        The two tasks run stacked, swing foot first (rows 0–2) and COG second (rows 3–5), as
        the Jacobian of eq. (18). The scalar logic (reference, lasers, gains, feed-forward)
        runs here; the dense part in :meth:`_dense_numpy` or its compiled twin."""
        t = m.t
        ref = self.reference.sample(t)
        self.ref = ref
        # into the controller's own float64 buffer (any dtype or strides the driver has),
        # the buffer the compiled kernels were loaded for
        q_act = self._q_in
        q_act[:] = m.q
        qd_act = self._qd_act
        kin = self.kin
        if self.compiled and self._encoders(  # all finite: the common case, one call
                q_act, t, self._q_good, self._q_good_t, self.support is not None,
                self._vel_y, self._vel_alpha, self._vel_gain, self.velocity.v,
                self.velocity._step, qd_act, kin._qpos_r, kin._qpos_l):
            self._limp = None
            qpos_loaded = True
        else:
            qpos_loaded = False
            if math.isfinite(q_act.sum()):
                self._q_good[:] = q_act
                self._q_good_t[:] = t
                self._limp = None
            else:
                q_act = self._hold_encoders(t, q_act)
            if self.support is None:
                self.velocity.reset(q_act)
                qd_act[:] = 0.0
            else:
                qd_act[:] = self.velocity(q_act)
        if ref.support != self.support:
            if self.ground is not None and self.support is not None:  # the landed sole
                fx, fy, fz = self.kin.p_f.tolist()  # its true height: less the lean's share
                self.ground.reroot(t, fz - sole_lean(self.dx_g, self.beta * self.dy_roll,
                                                     self.cfg.belief.pendulum_length,
                                                     self._z_g, fx, fy), fx)
            self._switch_support(ref, q_act, qd_act)
        kin.update(q_act, self.support, qpos_loaded)
        self.heading.update(t, kin, m, ref, t >= self.calibrate[0])

        V = kin.vectors
        occ = self.occlusion
        self._laser_valid = m.laser_valid  # less the beams that may meet a foot
        if occ is not None and occ.update(kin.data, self.dq_ankle):
            self._laser_valid = m.laser_valid & ~occ.occluded
        if self.fusion is None:
            ok_l, ok_r = self._laser_valid.tolist()
            dx = self._deflection(t, m.laser.tolist(), ok_l, ok_r, V.tolist())
        else:  # the rows it needs read inside (a whole tolist() costs ≈ 1 µs of 25)
            dx = self._fused(t, m, ref)
        self.dx_g = dx
        K_r = self._cog_gains()
        if self.compliant_ds:
            self._foot_gains(ref)
        task = self._task
        np.subtract(ref.task, self._origin18, out=task)
        self.heading.rotate(task)  # world axes → the support foot's (a turning plan)
        dx_expected = self._cog_feedforward(ref, task)
        if self.lateral_tilt and t >= self.calibrate[1]:
            # Beyond the paper: the whole robot rolling on a foot edge moves the true COG by
            # Δy_g, unseen by the encoders; the y command follows it (bounded, β-weighted)
            # instead of pulling the encoder COG back against the tipping.
            lim = self.lateral_tilt_limit
            self.dy_g = self.beta * self.lateral_tilt_gate * max(-lim, min(lim, self._dy_held))
            task[4] += self.dy_g
        # The reaction force (21), F_reac,x = −K_g Δx_g, enters (22) as −K_r F_reac
        # (relative to the deflection the feed-forward expects).
        reaction = K_r * self._ds_weight(ref) * self.K_g * (dx - dx_expected)
        # row 2 of R_swing_shank (rows 6-8 of the geometry are its columns)
        q_pitch, q_roll = level_angles_from_row(V.item(6, 2), V.item(7, 2), V.item(8, 2))
        q_pitch -= self.swing_pitch  # the walker's swing-sole pitch (control.swing; toe up +)
        q_roll += self.swing_roll  # the landed sole's roll (balance.landing_compliance)
        b = self.beta
        # Support-side ankle motor carries the spring torque k_θ Δq (forward lean +);
        # weighted by β like the reaction force, so a laser fault fades it out.
        ff = b * self.k_theta * self.dq_ankle if self.spring_ff and b > 0.0 else 0.0
        self._ff_last = ff
        exchange_pair(self._applied, self._tau_in, self._applied_a6, self._a6)
        q_post = self.heading.posture_angles(q_act, qd_act, self._perm, kin, ref)
        if self.compiled:
            post = self.posture
            if self._dense_calls < 2:  # the first real period through the dispatcher
                self._dense_calls += 1
                if self._dense_calls == 2:  # then its only compiled version (fast_call)
                    self._dense = single_entry_point(dense_step)
            status = self._dense(
                kin.J, kin.p6, q_post, qd_act, self._perm, task, self._K12, reaction,
                self._obs_y, self._obs_alpha, self._obs_c, self._u18, self._v18,
                self.observer.estimate, post.G, post.Kv, post._kp_pitch, post._kp_roll,
                q_pitch, q_roll, self.heading.weights(self.w_inv, ref), self.damping,
                self._J_n, self._J_inv, self._ankle,
                ff, self.tau_max, self._tau_in, self.tau, self._work)
            if status == SINGULAR:  # eq. (18) by least squares, as TaskSpaceSolver
                y = least_squares_or_nan(*singular_system(self._work))
                status = finish_step(y, self._perm, self._J_n, self._ankle, ff, self.tau_max,
                                     self._tau_in, self.tau, self._work)
            self.saturated += status & SATURATED
        else:
            self._dense_numpy(q_post, reaction, q_pitch, q_roll, ff)
        if self._limp is not None:  # joints whose encoder is lost beyond the hold time
            self.tau[self._limp] = 0.0
            self._tau_in[self._limp] = 0.0
        lad = self.ladder
        return Command(self.tau.copy(), lad.mode, lad.stop)  # (positional: 0.25 µs less)

    def _hold_encoders(self, t: float, q: np.ndarray) -> np.ndarray:
        """A non-finite encoder angle holds that joint's last good value for at most
        ``encoder_hold_time`` (counted in :attr:`encoder_holds`); after it the joint's motor
        goes limp (zero torque, :attr:`limp_joints`) while the other joints go on."""
        bad = ~np.isfinite(q)
        q = q.copy()
        q[bad] = self._q_good[bad]
        good = ~bad
        self._q_good[good] = q[good]
        self._q_good_t[good] = t
        self.encoder_holds += 1
        lost = bad & (t - self._q_good_t > self._encoder_hold_time)
        self._limp = np.flatnonzero(lost) if lost.any() else None
        if self._limp is not None:
            self.limp_joints.update(self._limp.tolist())
        return q  # a joint never seen good holds the nominal posture's angle

    def _dense_numpy(self, q_act: np.ndarray, reaction: float, q_pitch: float, q_roll: float,
                     ff: float) -> None:
        """The dense part of the step with the NumPy classes (the reference for
        ``compiled_step.dense_step``): observers, eqs. (23), (22), (19)–(20), (18), the DOB
        torque and the clip. Writes ``self.tau``."""
        kin, perm = self.kin, self._perm
        qd_act = self._qd_act
        q, qd = q_act[perm], qd_act[perm]
        J, v6 = kin.J, self._v6
        np.dot(J, qd, out=v6)  # [ṗ_f; ṗ_g]
        # Joint DOBs and workspace observers: the previous period's inputs, velocities now.
        np.dot(self._J_inv, self._tau_in, out=self._u12)
        self.observer.update(self._u18, self._v18)
        err, a6 = self._err, self._a6  # a6: also the WOB input of the next period
        np.subtract(self._pos6, kin.p6, out=self._err_p)
        np.subtract(self._vel6, v6, out=self._err_v)
        err *= self._K12
        np.add(self._acc6, self._err_p, out=a6)
        a6 += self._err_v
        a6 += self._d6
        a6[3] += reaction
        phi = self.posture(q, qd, q_pitch, q_roll)
        qdd_act = self._qdd_act
        self.solver.w_inv = self.heading.weights(self.w_inv, self.ref)  # as the compiled step
        qdd_act[perm] = self.solver(J, a6, phi)
        acc = self._acc12
        np.add(qdd_act, self._d12, out=acc)
        tau = self.tau
        np.dot(self._J_n, acc, out=tau)  # τ = J_n (q̈_ref + d̂) = J_n q̈_ref + τ̂_dis
        tau[self._ankle] += ff
        if not all(map(_within, tau.tolist(), self._tau_lim)):  # saturated, or a NaN
            np.clip(np.nan_to_num(tau, nan=0.0), -self.tau_max, self.tau_max, out=tau)
            self.saturated += 1
        # The DOB will see the torque really applied over this period, minus the known part.
        tau_in = self._tau_in
        tau_in[:] = tau
        tau_in[self._ankle] -= ff


_NO_DERIVATIVES = np.zeros(2)


def _nominal_encoder_angles(model: mujoco.MjModel) -> np.ndarray:
    """(12,) actuated joint angles [rad] of the model's first keyframe (its nominal posture;
    ``qpos0`` without one), actuator order."""
    qpos = model.key_qpos[0] if model.nkey else model.qpos0
    adr = [model.jnt_qposadr[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, n)]
           for n in ACTUATED_JOINTS]
    return np.array(qpos[adr], dtype=float)


def _within(x: float, limit: float) -> bool:
    return -limit <= x <= limit  # False for NaN
