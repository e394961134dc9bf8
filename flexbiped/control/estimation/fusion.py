"""One estimator of the ankle deflection from the encoders, the pelvis IMU and the two lasers.

Beyond the paper (its Sec. II estimates Δx_g from the lasers alone; better sensing is its
further work). Everything here runs on the controller's side: the Measurement, the rigid
model's geometry (:class:`~flexbiped.control.kinematics.SupportKinematics`), the belief and
the sensors' data-sheet figures (``params.sensors``).

Angles (support-foot frame; pitch about +y, forward lean positive; roll about +x, left side
up positive):

* θ_r, φ_r — the pelvis pitch and roll the **rigid** kinematics predict from the encoders
  (foot flat, hinges at zero); read off the rigid beam direction u (rows 4–5 of
  ``SupportKinematics.vectors``, the design beam points straight down the pelvis −z):
  θ_r = atan2(−u_x, −u_z), φ_r = atan2(u_y, −u_z).
* Θ, Φ — the pelvis pitch and roll relative to the floor, the filter states. The gyro
  measures their rates (ω_y, ω_x in the pelvis frame, + bias).
* The laser deflection Δθ_L = Θ − θ_r is what the lasers and the IMU both see: the passive
  hinge Δθ *and* the support foot pitching on its rubber bushes. Both turn under the same
  ankle torque, so the foot's share is a fixed ratio ρ (``belief.foot_rocking``), plus the
  static pitch of the load on a foot whose bushes are centred ahead of the hinge
  (φ_load = ``belief.foot_load_pitch`` · W_root, W_root the root's share of the weight: all
  of it in single support, in double support by where the COG lies between the soles):
  Δθ_L = (1 + ρ) Δθ + φ_load. Eq. (4) needs the hinge alone:
  **Δx_g = ℓ tan((Δθ_L − φ_load) / (1 + ρ))** (the truth, ``dx_g_true``, is measured in the
  support sole's frame: the foot's own pitch is not a deflection). Identification: the
  laser angle over the hinge angle is 1.048 — the 4.8 % scale error of eqs. (1)–(4).

Per beam i (left at y = +L/2, right at −L/2) the rigid prediction d_i^des = −z_i/u_z,i (beam
source height over the floor along its direction) and the difference D_i = d_i^des − d_i:

    D_l = l Δθ_L − (L/2) Δφ + c_l,   D_r = l Δθ_L + (L/2) Δφ + c_r      (eqs. 1–3, linearised)

with l the lever (x of the beam sources from the hinge axis), Δφ = Φ − φ_r the whole-body roll
and c_i the zero reference. So two beams give Δθ_L = mean(D − c)/l and Δφ =
((D_r − c_r) − (D_l − c_l))/L (eq. 1 relative to the rigid prediction); one beam gives Δθ_L
with Δφ from the roll filter.

**Filter** (per axis, :class:`~flexbiped.control.estimation.tilt_filter.TiltFilter`): state
[Θ, b_gyro], Θ_{k+1} = Θ_k + dt (ω_k − b_k), b a random walk; Q = diag(σ_g² dt, σ_b² dt),
σ_g = ``gyro_noise_density``·s [rad/s/√Hz], σ_b = ``gyro_bias_walk``·s [rad/s/√s], initial
σ(b) = ``gyro_bias_sigma``·s (BMI088 figures, s = ``noise_scale``). Updates:

* lasers: z = θ_r + Δθ_L(lasers), R = σ_D²/(n l²) for n beams, σ_D² = res²/12 + noise²
  (50 µm quantisation: σ_D = 14.4 µm; at l = 0.44 m two beams give 2.3e-5 rad); one beam adds
  the roll filter's variance (L/2)² P_Φ / l²;
* accelerometer (for the pitch when no laser is alive, for the roll when fewer than two
  are: one beam cannot see the roll): tilt z = (a_x − f_x)/f_z, roll (f_y − a_y)/f_z
  with f the specific force and a the commanded COG acceleration (the pelvis moves with the
  COG), minus an offset learnt (τ = 2 s) while the lasers saw that angle (the 20 mg zero-g
  offset would be a 0.02 rad tilt); R = (0.05 rad)²: walking accelerations the command does
  not predict, ~0.5 m/s². It only bounds the gyro's slow drift, and corrects the angle alone
  (a Schmidt "consider" update: too coarse to teach the gyro's bias; measured on
  ``--fault lasers@5``: 2.2 mm RMS against 2.8 mm with the full update). On one beam the
  roll was the gyro's alone and drifted with its bias's error (0.3 mrad/s on
  ``--fault laser-stuck-left@5``: +3.8 mrad by 13 s); with the accelerometer it stays
  within 1.5 mrad, and the one-beam pitch (which uses that roll) improves: Δx_g error
  ``laser-left@5`` 0.73 → 0.56 mm, ``laser-stuck-left@5`` 0.72 → 0.57 mm.
* gyro bias steps (the ``imu-bias`` fault, a knock): the data sheet's bias walk would take
  hours to follow 1 °/s. The lasers' innovation, averaged over 0.1 s, turns one-signed after
  a step (≈ 5e-5 rad for 1 °/s); beyond 20 σ of that average the bias covariance re-opens to
  its start-up value and the lasers learn the bias again within ≈ 1 s. The monitor can rest
  after every support switch (``monitor_hold``; off by default, see ``fusion_kernel``: a
  0.3 s rest made the −5° ramp fall in the hand-written driver): the new root still
  rocks on its toe bushes then, and the beams' reading jumps by 5–7 mrad against the gyro —
  a step of the laser model, which the monitor took for a bias step at every switch (20
  times in the 8-step walk; the re-opened bias then swung to 1.46 rad/s). With the rest
  (``walk --json``, gravity-aware, reproduce's belief): ``--fault lasers@5`` Δx_g error
  3.0 → 1.0 mm RMS (the IMU-only rung starts from a sane bias), 4 ms delay 1.20 → 0.78 mm;
  1 ms healthy 0.429 → 0.428 mm.

Without a valid gyro the filter is a random walk on the absolute readings (lasers alone: the
paper's sensing). The rates: Δθ̇_L = (ω_y − b) − θ̇_r (θ̇_r from successive θ_r); Δẋ_g = ℓ Δθ̇.

**Zero reference** (the laser calibration bias of issue 14): the paper takes c while standing
still "with the spring unloaded". The stance is not unloaded: its COG target puts the whole
robot's COG over the ankle, but the support foot (1.5 kg, its COM ≈ 25 mm ahead of the hinge)
is below the spring, so the mass above the hinge sits ≈ 1.1 mm behind it and the spring holds
Δθ ≈ −1 mrad, Δx_g ≈ −0.5 mm (measured in the identification: the true Δx_g over the window is
−0.50 mm; the laser estimate was biased by +0.49 mm). Here each calibration sample subtracts
the deflection the belief expects, from the rigid model's masses (design data):

    x_a = (M_tot x_g − Σ m_f x_f) / (M_tot − Σ m_f)          (COG above the hinge(s))
    Δθ_s = M_g g x_a / (n k_θ − M_g g ℓ),   k_θ = K_g ℓ² + M_g g ℓ   (n = feet on the floor)

(single stance: Δx_s = M_g g x_a / (K_g ℓ), the static deflection of the pendulum plant of
``control.feedforward``). The robot is not quite still in the window either: after the
initial drop it rings on the spring(s) (the walk's 0.3–0.9 s window holds about one cycle of
±0.5 mrad). So D_i − l((1 + ρ)Δθ_s + φ_load) is fitted by least squares with the belief's
free response, c + e^{−σt}(A cos ω_d t + B sin ω_d t) (σ, ω_d from M_g, K_g, D_g on one
spring, or from 2 k_θ on two), and c_i is the constant of the fit.

**Stuck beams**: besides the jump and the rigid-motion tests of ``LaserGate``, a beam whose
reading has stood still for 20 ms while the lasers pulled the roll more than 0.5 mrad away
from the gyro's integral is stuck (a frozen beam shows up as a roll the gyro does not see);
the filters rewind to their whole state (angles, biases, covariances) after the period
before its reading froze (a 512-period history) and re-predict on the raw gyro readings since
with the bias of that period, so the frozen beam's pull is undone — and so is what it taught
the biases: a frozen beam also makes the lasers' innovation one-signed, the bias-step monitor
re-opens the bias covariance, and the frozen beam then drags the biases (measured on
``--fault laser-stuck-left@5``: to −0.43 rad/s roll, +0.16 rad/s pitch within 10 ms, before
the stuck test fires at 5.02 s). Rewinding to the gyro's *bias-corrected* increments, as this
did before, kept those 8 ms of a wrong bias: +3.6 mrad of roll that one beam cannot see (the
roll is the gyro's alone on ``laser-imu``), Δy_g off by −2 mm and growing with the roll
bias's own error (0.3 mrad/s): the lateral sway grew over the last two steps until the robot
tipped over the left sole's outer edge at 11.78 s, the right beam leaving its range at 11.38 s
(the ladder's drop to ``imu`` was that fall, not its cause); on a belief with K_g 0.3 N/m
higher it stood. Now the roll is 0.1 mrad off after the rewind and the walk stands for K_g
1185–1200 N/m (``tests/test_stuck_beam.py``).

Measured (``flexbiped identify --json``, default world): ``estimator_error_fraction`` =
RMS(Δx_g est − true)/RMS(true) after the release 0.9 % (eqs. (1)–(4) with the paper's zero
reference: 10.3 %), bias 0.04 mm (0.49 mm). Walking (8 steps, the same recorded run replayed
through both, an earlier commit): 0.53 mm RMS (eqs. 1–4: 0.62 mm); the rest is the support
foot's pitch on its bushes, which every sensor sees and the sole-frame truth excludes (the
budget below).

Walking error budget (issue 14's target ≤ 0.2 mm RMS is not met). ``walk --json`` reports
``metrics.dx_g_error_rms_m`` over the pattern; gravity-aware 8-step walk on reproduce's
belief (K_g 1192.97 N/m): 0.43 mm at the default 1 ms delay (mean −0.21 mm), 0.48 mm at 0,
0.53 at 2 ms (measured earlier on 2026-12-15). Measured again 2026-12-15 (``walk --seed N
--json``, default belief): 1 ms, sensor seeds 0–7, 0.417–0.535 mm (pooled RMS 0.437); 0 ms
0.481, 2 ms 0.473 (seed 0); 4 ms, seeds 0–7, 2.00 / 1.49 / 0.74 / 1.59 / 1.28 / 0.67 / 1.24
/ 1.38 mm (pooled 1.36; the 0.78 mm once written here is an earlier measurement's seed 0, as is
the monitor rest's 1.20 → 0.78 above — the rest is off). The error is no lag (shifting the
estimate by ±1 ms raises it to 0.67–0.72 mm) and eq. (4) itself is not it: ℓ tan(true
root hinge) matches the truth to 0.06 mm. The estimate's hinge angle is off by 0.85 mrad
RMS. Where, by phase of the step (time since the root switched; the simulator's root-sole
forces for the COP; 1 ms):

=============================================  ======  =======  ======  ========  =========
window                                         time    RMS      mean    share of  root COP
                                                       [mm]     [mm]    MS error  [mm]
=============================================  ======  =======  ======  ========  =========
0–0.1 s after the switch (new root on its      6 %     1.00     −0.73   33 %      +70
toe line, heel up ≈ 1.2 mm, 5 mrad toe-down)
0.1–0.25 s single support                      9 %     0.46     −0.40   10 %      +16
0.25–0.6 s single support                      21 %    0.12     +0.02   2 %       +6
0.6–0.8 s single support (COP to the heel)     19 %    0.32     −0.12   10 %      −24
double support, root loaded                    40 %    0.31     −0.20   22 %      −34
double support, root unloading (< 100 N,       4 %     0.96     −0.60   22 %      −79
pivoting on its heel line, toe up ≈ 4 mrad)
=============================================  ======  =======  ======  ========  =========

So two thirds of the squared error is the root foot **pivoting** on one bush line (toe
+0.12 m / heel −0.08 m from the hinge): after each switch the new root still stands on its
toe bushes, and late in double support the rear root, unloaded by the front foot, rocks on
its heel. There the foot's pitch is not the bushes' linear response that (1 + ρ) and
φ_load model (ρΔθ + φ_load: 0.87 mrad RMS off the true sole pitch overall, 1.8 mrad right
after a switch). What was tried, each on the same recorded run replayed offline or post hoc
(``walk`` inputs and the simulator's truth), and why it fails:

* the pelvis pitch from the gyro, the beams down-weighted (a laser model error σ of 0.3, 1,
  3 mrad in R; or 2–30 mrad decaying over 50–200 ms after each switch): Θ gets closer to the
  true pitch (1.03 → 0.31 mrad RMS) but Δx_g worsens (0.52–0.73 mm). The beams read a
  pivoting foot's pitch with (x_s − x_pivot)/l ≈ 0.73 (toe, x_pivot +0.12 m) / 1.18 (heel,
  −0.08 m; 0.82 was written here before: the exact beam kinematics of
  ``examples/foot_gyro_feasibility.py`` give 1.18) of the gyro's weight and its lifted hinge
  as a backward tilt, which partly cancels the missing foot pitch; with the true pelvis
  pitch and today's foot model the error is 0.46 mm, with the true pelvis *and* sole pitch
  0.09 mm;
* the foot's pitch from that beams-vs-gyro difference (a pivot state): the difference is
  λ φ_f with λ = |x_pivot|/l = 0.27 / 0.18, so 0.2 mrad of pelvis-pitch error is 0.75–1.1
  mrad of foot pitch (0.37–0.55 mm); post hoc even with the true sole height 0.65–0.98 mm;
* the sole's sinking as a laser term s_z (N_root − N_cal) (s_z 0.3–1.5 µm/N, N from the COG
  share or the true forces): 0.45–0.55 mm — the sole's height runs from +0.8 to −0.3 mm
  within one stance at about constant load (the pivot and the contacts' creep, not
  compression);
* the joint DOB's support-ankle torque (+ the spring feed-forward) as a hinge reading:
  2.5 mrad RMS in single support, 3.7 in double — worse than the beams; the pivot's moment
  balance (hinge torque = N x_pivot − F_x h) needs N to ≈ 1 N (0.18 mrad/N);
* a static least-squares fit *on the truth* of the hinge against every controller-side
  signal (laser angle, load share, commanded and measured acceleration, rates): 0.35 mm,
  an optimistic bound for any static foot model.

Below ≈ 0.35 mm needs a measurement of the sole's contact (a force/COP sensor per foot, or
the sole's pitch), which none of the controller's sensors gives — so the seventh design adds
one: a **gyro on each foot** (``sensors.foot_gyros``, off by default;
``control.estimation.hinge_gyro``): the hinge rate from the gyros' difference, anchored to this
filter's estimate mid-stance. Post hoc on recorded walks (``examples/foot_gyro_feasibility.py``)
0.16–0.23 mm; in the loop (``walk --config fg.toml --seed N --json``, 8 steps, the default
belief) at 1 ms 0.169 / 0.160 / 0.173 / 0.217 mm on sensor seeds 0–3 (seen while designing)
and 0.193 / 0.201 / 0.180 / 0.167 on seeds 4–7 (held out): pooled 0.183 mm, 2 of 8 above
0.2 (this filter alone: 0.417–0.535); seeds 0–3 at 0 ms 0.148–0.192, 2 ms 0.174–0.232,
4 ms 0.490–0.516 (this filter: 0.67–2.0 over seeds 0–7). Using the beams every period with a
model that knows the sole's pitch does not help: the sole point's height on its bushes
(0.27 mm RMS), which no sensor sees, costs them 0.34 mm even with the true pitch
(``hinge_gyro``'s note, ``examples/foot_gyro_feasibility.py --beams``). Only Δx_g comes
from it: with its hinge also in the spring feed-forward (``dq``) the 4 ms walk fell in 2 of 4
seeds, in the hand-written driver too (not understood; the gyro hinge carries the pivots'
fast content, which reaches the ankle 4 ms late). Two fixes here did help the laser-loss
rungs, not the healthy walk: the bias-step monitor's rest after a switch (above) and the stuck
beam's full rewind.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from flexbiped.control.estimation import fusion_kernel as fk
from flexbiped.control.estimation.hinge_gyro import HingeGyro
from flexbiped.model.names import SOLE_SITES

#: Accelerometer tilt variance [rad²] (see the module note).
ACCEL_TILT_VAR = 0.05 ** 2
#: Time constant of the accelerometer-offset learning [s].
ACCEL_OFFSET_TAU = 2.0
_SUPPORT = {"right": 0, "left": 1}


def foot_masses(model: mujoco.MjModel) -> tuple[float, float, float, float]:
    """(robot mass [kg], one foot's mass below the hinge [kg], the foot COM's x ahead of its
    sole point [m], the hinge axis's height above the sole [m]) from the controller's rigid
    model (design data)."""
    site = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, SOLE_SITES[0])
    foot = int(model.site_bodyid[site])
    return (float(sum(model.body_mass)), float(model.body_mass[foot]),
            float(model.body_ipos[foot][0] - model.site_pos[site][0]),
            -float(model.site_pos[site][2]))


class DeflectionFusion:
    """Δθ, Δx_g (eq. 4), their rates and the body roll from encoders, IMU and lasers.

    The arithmetic of a period runs compiled (``fusion_kernel``) on one state vector.

    Args:
        dt: control period [s]. spacing: L [m]. ell: ℓ [m]. belief: ``BeliefParams``.
        imu: ``ImuParams`` (data-sheet figures). laser: ``LaserParams``.
        model: the controller's rigid model (masses and hinge height: design data).
        gate: laser plausibility gate [m] (as ``LaserGate``: jumps and stuck readings).
        hold: a source counts as alive this long after its last accepted reading [s].
        min_lever: |l| below this [m] refuses the lasers (ill-conditioned eq. 3).
        foot_gyros: the robot has a gyro on each foot (``sensors.foot_gyros``): Δx_g and
            its rate then come from the root hinge of :class:`~flexbiped.control.estimation.
            hinge_gyro.HingeGyro`, anchored to this filter's estimate; ``dq`` (the spring
            feed-forward's Δθ) stays this filter's (measured: the gyro hinge in the ankle
            feed-forward made the 4 ms walk fall in 2 of 4 seeds; in Δx_g alone 0 of 4).
            Off: today's fusion.

    Read after :meth:`update`: ``dq`` (hinge Δθ [rad]), ``dx`` (Δx_g [m]), ``dx_rate``
    [m/s], ``roll`` (Δφ [rad]), ``sigma_dx`` [m], ``n_lasers`` (beams alive, 0–2),
    ``lasers_now`` (beams used this period), ``gyro_alive``, ``switch_dtheta`` (the rigid
    pelvis pitch's change at a support switch [rad]: the new root's hinge carries
    Δθ_old + θ_r,old − θ_r,new), ``static_dq`` (the expected static Δθ_s of the last
    calibration sample), ``gyro_bias`` [rad/s] and ``offset`` (c_l, c_r) [m].
    """

    def __init__(self, dt: float, spacing: float, ell: float, belief, imu, laser,
                 model: mujoco.MjModel, gate: float, hold: float = 0.05,
                 min_lever: float = 0.05, monitor_hold: float = 0.0, foot_gyros: bool = False):
        self.dt, self.L, self.ell = dt, spacing, ell
        #: The foot-gyro hinge filter (``sensors.foot_gyros``), None without foot gyros.
        self.hinge = HingeGyro(dt, imu, model) if foot_gyros else None
        s = imu.noise_scale
        m_tot, m_foot, x_foot, h = foot_masses(model)
        M, g = belief.mass, belief.gravity
        Pm = np.zeros(fk.PARAM_SIZE)
        Pm[fk.DT], Pm[fk.SPACING], Pm[fk.ELL] = dt, spacing, ell
        Pm[fk.RHO], Pm[fk.LOAD_PITCH] = belief.foot_rocking, belief.foot_load_pitch
        Pm[fk.WEIGHT], Pm[fk.HINGE_H] = m_tot * g, h
        Pm[fk.MG], Pm[fk.K_THETA] = M * g, belief.k_theta
        Pm[fk.M_TOT], Pm[fk.M_FOOT], Pm[fk.X_FOOT] = m_tot, m_foot, x_foot
        Pm[fk.VAR_D] = laser.resolution ** 2 / 12.0 + laser.noise ** 2
        Pm[fk.HOLD], Pm[fk.MIN_LEVER] = hold, min_lever
        Pm[fk.GATE_W], Pm[fk.V_MAX], Pm[fk.STUCK_T], Pm[fk.STUCK_M] = gate, 0.2, 0.15, 1e-3
        Pm[fk.Q_TH] = (imu.gyro_noise_density * s) ** 2 * dt
        Pm[fk.Q_B] = (imu.gyro_bias_walk * s) ** 2 * dt
        Pm[fk.Q_FREE] = 0.5 ** 2 * dt  # no gyro: a random walk that follows ~0.5 rad/s
        Pm[fk.ACC_A], Pm[fk.ACC_VAR] = dt / ACCEL_OFFSET_TAU, ACCEL_TILT_VAR
        Pm[fk.BIAS_VAR0] = (imu.gyro_bias_sigma * s) ** 2
        Pm[fk.MON_HOLD] = monitor_hold  # the bias-step monitor's rest after a switch [s]
        # the free response of the belief's plant on one / two springs (calibration fit)
        for feet, (i_s, i_w) in ((1, (fk.CAL_S1, fk.CAL_WD1)), (2, (fk.CAL_S2, fk.CAL_WD2))):
            stiff = max(feet * belief.k_theta - M * g * ell, 1e-9) / (ell * ell)  # N/m
            wn = math.sqrt(stiff / M)
            zeta = min(0.9, feet * belief.damping / (2.0 * math.sqrt(stiff * M)))
            Pm[i_s], Pm[i_w] = zeta * wn, wn * math.sqrt(1.0 - zeta * zeta)
        self.Pm = Pm
        self.S = fk.initial_state(imu.gyro_bias_sigma * s)
        self.H = np.zeros((fk.HISTORY, fk.H_WIDTH))
        self._cal_done = False
        self.dx = self.dq = self.roll = self.dx_rate = self.switch_dtheta = 0.0
        self.static_dq = 0.0
        self.sigma_dx = math.inf
        self.n_lasers = self.lasers_now = 0
        self.gyro_alive = False
        # compile (or load) now, not inside a 1 kHz period: one step on a copy
        V = np.zeros((9, 3))
        V[2:4, 2] = 0.6
        V[4:6, 2] = -1.0
        fk.fusion_step(self.S.copy(), self.H.copy(), Pm, 0.0, V, 0, np.full(2, 0.6),
                       np.ones(2, dtype=bool), np.zeros(3), True, np.array([0.0, 0.0, 9.81]),
                       True, 0.0, 0.0, True, False)

    @property
    def offset(self) -> tuple[float, float]:
        """The zero references (c_l, c_r) [m]."""
        return float(self.S[fk.OFFSET]), float(self.S[fk.OFFSET + 1])

    @property
    def gyro_bias(self) -> float:
        """The pitch gyro's bias estimate [rad/s]."""
        return float(self.S[fk.P_B])

    @property
    def roll_bias(self) -> float:
        """The roll gyro's bias estimate [rad/s]."""
        return float(self.S[fk.R_TH + 1])

    def expected_static(self, x_g: float, x_swing: float | None) -> float:
        """Δθ_s [rad]: the hinge deflection the belief expects at rest with the rigid COG at
        x_g [m] (support frame); ``x_swing``: the other sole's x [m] if it stands on the
        floor too (double stance), else None (module note; the kernel's formula)."""
        Pm = self.Pm
        feet = 1 if x_swing is None else 2
        moment = Pm[fk.M_FOOT] * Pm[fk.X_FOOT]
        if x_swing is not None:
            moment += Pm[fk.M_FOOT] * (x_swing + Pm[fk.X_FOOT])
        x_a = (Pm[fk.M_TOT] * x_g - moment) / (Pm[fk.M_TOT] - feet * Pm[fk.M_FOOT])
        return float(Pm[fk.MG] * x_a / (feet * Pm[fk.K_THETA] - Pm[fk.MG] * Pm[fk.ELL]))

    def update(self, t: float, V: np.ndarray, support: str, laser: np.ndarray,
               valid: np.ndarray, gyro: np.ndarray, gyro_ok: bool, accel: np.ndarray,
               accel_ok: bool, a_cmd: tuple[float, float], calibrating: bool,
               double: bool, foot_gyro: np.ndarray | None = None,
               foot_valid: np.ndarray | None = None,
               sole_xmat: np.ndarray | None = None) -> None:
        """One period.

        Args:
            t: time [s]. V: (9, 3) ``SupportKinematics.vectors`` (rigid geometry, support
                frame). support: the root ("right"/"left").
            laser: (2,) [d_l, d_r] [m]; valid: (2,) bool. gyro, accel: (3,) readings
                (pelvis frame) [rad/s], [m/s²], and their validity. a_cmd: commanded COG
                (ẍ, ÿ) [m/s²] (support frame). calibrating: inside the zero-reference
                window (standing still). double: both feet on the floor.
            foot_gyro, foot_valid: (2, 3) [rad/s] and (2,) ``Measurement.foot_gyro`` (read
                only with ``foot_gyros``); sole_xmat: the rigid model's ``site_xmat``
                (``SupportKinematics.data``, this period's encoders).
        """
        if not self._cal_done and not calibrating and self.S[fk.CAL_N] > 0:
            self._solve_calibration()
        (self.dx, self.dq, self.roll, self.n_lasers, self.lasers_now, self.gyro_alive,
         self.sigma_dx, self.dx_rate, self.switch_dtheta, dqs) = fk.fusion_step(
            self.S, self.H, self.Pm, t, V, _SUPPORT[support], laser, valid, gyro, gyro_ok, accel,
            accel_ok, a_cmd[0], a_cmd[1], calibrating, double)
        if calibrating:
            self.static_dq = dqs
        hg = self.hinge
        if hg is not None and foot_gyro is not None:
            hg.update(t, gyro, gyro_ok, foot_gyro, foot_valid, sole_xmat, _SUPPORT[support],
                      not double, calibrating, self.dq, self.lasers_now)
            if hg.active:  # Δx_g (eq. 4) from the gyro hinge; ``dq`` stays this filter's
                self.dx = self.ell * math.tan(hg.dq)
                self.dx_rate = self.ell * hg.rate

    def _solve_calibration(self) -> None:
        """At the end of the window: c_i the constant of the fit of D_i − l((1+ρ)Δθ_s +
        φ_load) with the belief's free response (the mean if singular)."""
        self._cal_done = True
        S = self.S
        AtA = S[fk.CAL_ATA:fk.CAL_ATA + 9].reshape(3, 3)
        Atb = S[fk.CAL_ATB:fk.CAL_ATB + 6].reshape(3, 2)
        try:
            x = np.linalg.solve(AtA, Atb)
        except np.linalg.LinAlgError:
            return
        if np.all(np.isfinite(x[0])):
            S[fk.OFFSET], S[fk.OFFSET + 1] = x[0, 0], x[0, 1]
