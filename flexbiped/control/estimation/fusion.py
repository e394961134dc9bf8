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
  hinge Δθ *and* the support foot rocking on its rubber bushes. Both rotate under the same
  ankle torque, so the foot's share is a fixed ratio ρ (``belief.foot_rocking``):
  Δθ_L = (1 + ρ) Δθ. Eq. (4) needs the hinge alone: **Δx_g = ℓ tan(Δθ_L / (1 + ρ))**.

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
* accelerometer (only when no laser is alive): tilt z = (a_x − f_x)/f_z, roll (f_y − a_y)/f_z
  with f the specific force and a the commanded COG acceleration (the pelvis moves with the
  COG), minus an offset learnt (τ = 2 s) while the lasers were alive (the 20 mg zero-g offset
  would be a 0.02 rad tilt); R = (0.05 rad)²: walking accelerations the command does not
  predict, ~0.5 m/s². It only bounds the gyro's slow drift.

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
``control.feedforward``), so that c_i = mean(D_i) − l (1 + ρ) Δθ_s.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from flexbiped.control.deflection import LaserGate
from flexbiped.control.estimation.tilt_filter import TiltFilter
from flexbiped.model.names import SOLE_SITES

#: Accelerometer tilt variance [rad²] (see the module note).
ACCEL_TILT_VAR = 0.05 ** 2
#: Time constant of the accelerometer-offset learning [s].
ACCEL_OFFSET_TAU = 2.0


def foot_masses(model: mujoco.MjModel) -> tuple[float, float, float]:
    """(robot mass [kg], one foot's mass below the hinge [kg], the foot COM's x ahead of its
    sole point [m]) from the controller's rigid model (design data)."""
    site = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, SOLE_SITES[0])
    foot = int(model.site_bodyid[site])
    total = float(sum(model.body_mass))
    return total, float(model.body_mass[foot]), float(model.body_ipos[foot][0]
                                                       - model.site_pos[site][0])


class DeflectionFusion:
    """Δθ, Δx_g (eq. 4), their rates and the body roll from encoders, IMU and lasers.

    Args:
        dt: control period [s]. spacing: L [m]. ell: ℓ [m]. belief: ``BeliefParams``.
        imu: ``ImuParams`` (data-sheet figures). laser: ``LaserParams``.
        model: the controller's rigid model (masses for the zero reference).
        gate: laser plausibility gate [m] (``LaserGate``). hold: a source counts as alive
            this long after its last accepted reading [s]. min_lever: |l| below this [m]
            refuses the lasers (ill-conditioned eq. 3).

    Read after :meth:`update`: ``dq`` (hinge Δθ [rad]), ``dx`` (Δx_g [m]), ``dq_rate``,
    ``dx_rate``, ``roll`` (Δφ [rad]), ``sigma_dx`` [m], ``n_lasers`` (beams alive, 0–2),
    ``gyro_alive``, ``lasers_now`` (beams used this period), ``gyro_bias`` [rad/s].
    """

    def __init__(self, dt: float, spacing: float, ell: float, belief, imu, laser,
                 model: mujoco.MjModel, gate: float, hold: float = 0.05,
                 min_lever: float = 0.05):
        self.dt, self.L, self.ell = dt, spacing, ell
        self.rho = belief.foot_rocking
        self._load_pitch = belief.foot_load_pitch  # rad/N
        s = imu.noise_scale
        sg, sw, sb = imu.gyro_noise_density * s, imu.gyro_bias_walk * s, imu.gyro_bias_sigma * s
        # the random walk without a gyro must follow the body (≈ 0.5 rad/s peak rates)
        self.pitch = TiltFilter(dt, sg, sw, sb, free_walk=0.5)
        self.roll_f = TiltFilter(dt, sg, sw, sb, free_walk=0.5)
        self.var_d = laser.resolution ** 2 / 12.0 + laser.noise ** 2
        self.gates = (LaserGate(gate), LaserGate(gate))
        self.hold, self.min_lever = hold, min_lever
        M, g = belief.mass, belief.gravity
        self._Mg, self._k_theta = M * g, belief.k_theta
        self._m_tot, self._m_foot, self._x_foot = foot_masses(model)
        self._weight = self._m_tot * g
        site = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, SOLE_SITES[0])
        self._h = -float(model.site_pos[site][2])  # hinge axis above the sole (design) [m]
        self._cal_n = 0
        self._cal_done = False
        self._cal_t0 = math.nan
        self._cal_AtA = np.zeros((3, 3))
        self._cal_Atb = np.zeros((3, 2))
        self._cal_sum = [0.0, 0.0]
        self._K, self._D = belief.stiffness, belief.damping
        self._M = M
        self.offset = [0.0, 0.0]
        self._last_ok = [-math.inf, -math.inf]
        self._gyro_t = -math.inf
        self._acc_off = [0.0, 0.0]
        self._acc_a = dt / ACCEL_OFFSET_TAU
        self._theta_r = math.nan
        self._support = ""
        self.dq = self.dx = self.dq_rate = self.dx_rate = self.roll = 0.0
        self.sigma_dx = math.inf
        self.n_lasers = 0
        self.lasers_now = 0
        self.gyro_alive = False
        self.gyro_bias = 0.0
        self.static_dq = 0.0
        self.foot_pitch = 0.0
        self.switch_dtheta = 0.0

    def expected_static(self, x_g: float, x_swing: float | None) -> float:
        """Δθ_s [rad]: the hinge deflection the belief expects at rest with the rigid COG at
        x_g [m] (support frame); ``x_swing``: the other sole's x [m] if it stands on the
        floor too (double stance), else None (module note)."""
        feet = 1 if x_swing is None else 2
        moment = self._m_foot * self._x_foot  # the root foot, x_f from its sole point
        if x_swing is not None:
            moment += self._m_foot * (x_swing + self._x_foot)
        x_a = (self._m_tot * x_g - moment) / (self._m_tot - feet * self._m_foot)
        return self._Mg * x_a / (feet * self._k_theta - self._Mg * self.ell)

    def update(self, t: float, geometry: list[list[float]], support: str,
               laser: list[float], ok: list[bool], gyro, gyro_ok: bool, accel, accel_ok: bool,
               a_cmd: tuple[float, float], calibrating: bool, double: bool) -> None:
        """One period.

        Args:
            t: time [s]. geometry: rows of ``SupportKinematics.vectors``. support: the root.
            laser: [d_l, d_r] [m]; ok: their validity. gyro, accel: (3,) readings (pelvis
                frame) [rad/s], [m/s²] and validity. a_cmd: commanded COG (ẍ, ÿ) [m/s²]
                (support frame). calibrating: inside the zero-reference window (standing
                still). double: both feet on the floor (double support).
        """
        (xl, yl, zl), (xr, yr, zr), (ux, uy, uz) = geometry[2], geometry[3], geometry[4]
        (fx, fy, _), (x_g, gy, _) = geometry[0], geometry[1]
        x_swing = fx if double else None
        w_root = 1.0
        if double:  # the root's share of the weight, by the COG between the soles
            r2 = fx * fx + fy * fy
            lam = (x_g * fx + gy * fy) / r2 if r2 > 1e-6 else 0.5
            w_root = 1.0 - min(1.0, max(0.0, lam))
        self.foot_pitch = phi_load = self._load_pitch * self._weight * w_root
        uzr = geometry[5][2]
        th_r = math.atan2(-ux, -uz)
        ph_r = math.atan2(uy, -uz)
        P, R = self.pitch, self.roll_f
        g_ok = gyro_ok and gyro is not None
        if g_ok:
            wx, wy = float(gyro[0]), float(gyro[1])
            g_ok = math.isfinite(wx) and math.isfinite(wy)
        if g_ok:
            self._gyro_t = t
            P.predict(wy)
            R.predict(wx)
        else:
            P.predict(None)
            R.predict(None)
        self.gyro_alive = t - self._gyro_t <= self.hold
        # -- lasers: the rigid prediction, the gate, the differences
        lever = 0.5 * (xl + xr)
        pred = (-zl / uz, -zr / uzr)
        use = [False, False]
        D = [0.0, 0.0]
        if abs(lever) >= self.min_lever:
            for i in (0, 1):
                d = laser[i]
                if ok[i] and d == d and self.gates[i].accept(t, [d], [pred[i]]):
                    use[i] = True
                    D[i] = pred[i] - d
                    self._last_ok[i] = t
        n_now = use[0] + use[1]
        self.lasers_now = n_now
        self.n_lasers = sum(1 for i in (0, 1) if t - self._last_ok[i] <= self.hold)
        if calibrating and n_now == 2:
            self._calibrate(t, lever, D, x_g, x_swing, phi_load)
        elif not calibrating and self._cal_n and not self._cal_done:
            self._solve_calibration()
        Dl, Dr = D[0] - self.offset[0], D[1] - self.offset[1]
        half = 0.5 * self.L
        if n_now == 2:
            droll = (Dr - Dl) / self.L
            R.update(ph_r + droll, self.var_d * 2.0 / (self.L * self.L))
            # each beam's length with the roll's share removed, then the exact pitch
            a = self._tilt(pred[0] - Dl - half * droll, xl, zl, ux, uz, (Dl + half * droll)
                           / lever)
            b = self._tilt(pred[1] - Dr + half * droll, xr, zr, geometry[5][0], uzr,
                           (Dr - half * droll) / lever)
            P.update(th_r + 0.5 * (a + b), self.var_d / (2.0 * lever * lever))
        elif n_now == 1:
            droll = R.theta - ph_r
            if use[0]:
                a = self._tilt(pred[0] - Dl - half * droll, xl, zl, ux, uz,
                               (Dl + half * droll) / lever)
            else:
                a = self._tilt(pred[1] - Dr + half * droll, xr, zr, geometry[5][0], uzr,
                               (Dr - half * droll) / lever)
            P.update(th_r + a, (self.var_d + half * half * R.p00) / (lever * lever))
        if accel_ok and accel is not None:
            self._accel(accel, a_cmd)
        # -- outputs
        dqL = P.theta - th_r - phi_load
        k = 1.0 / (1.0 + self.rho)
        self.dq = dq = k * dqL
        self.dx = self.ell * math.tan(dq)
        self.roll = R.theta - ph_r
        #: the rigid pelvis pitch's change at a support switch [rad] (0 otherwise): the
        #: new root's hinge carries Δθ_old + θ_r,old − θ_r,new (the closed chain).
        self.switch_dtheta = 0.0
        if support != self._support and self._theta_r == self._theta_r:
            self.switch_dtheta = self._theta_r - th_r
        if support == self._support and self._theta_r == self._theta_r:
            rate_r = (th_r - self._theta_r) / self.dt
            self.dq_rate = k * (P.rate - rate_r) if g_ok else 0.0
        self.dx_rate = self.ell * self.dq_rate
        self._theta_r, self._support = th_r, support
        self.sigma_dx = self.ell * k * P.sigma
        self.gyro_bias = P.bias

    def _tilt(self, d: float, x: float, z: float, ux: float, uz: float, a0: float) -> float:
        """α [rad]: the tilt about the hinge axis (x = 0, z = h in the support frame) of a
        beam whose rigid source is (x, z) and direction (u_x, u_z) that makes it read d [m].
        Rotating both by α, the beam reads d(α) = −z'/u_z' with z' = h + (z − h) cos α −
        x sin α and u_z' = u_z cos α − u_x sin α; Newton from the linear α0 = D/l (eq. 3;
        at 40 mrad the linear form is ≈ 6 % off: the source drops by (z − h) α²/2 and the
        tilted beam is 1/cos α longer)."""
        h = self._h
        a = a0
        for _ in range(2):
            c, s_ = math.cos(a), math.sin(a)
            zp = h + (z - h) * c - x * s_
            uzp = uz * c - ux * s_
            f = -zp / uzp - d
            dzp = -(z - h) * s_ - x * c
            duz = -uz * s_ - ux * c
            df = -(dzp * uzp - zp * duz) / (uzp * uzp)
            a -= f / df
        return a

    def _calibrate(self, t: float, lever: float, D: list[float], x_g: float,
                   x_swing: float | None, phi_load: float) -> None:
        """One zero-reference sample: D_i minus the expected static deflection, fitted with
        the free response of the belief's plant on the spring(s) (module note)."""
        self.static_dq = dqs = self.expected_static(x_g, x_swing)
        c = lever * ((1.0 + self.rho) * dqs + phi_load)
        if self._cal_n == 0:
            self._cal_t0 = t
            feet = 1 if x_swing is None else 2
            ell = self.ell
            K = (feet * self._k_theta - self._Mg * ell) / (ell * ell)  # N/m at the COG
            wn = math.sqrt(max(K, 1e-9) / self._M)
            zeta = min(0.9, feet * self._D / (2.0 * math.sqrt(max(K, 1e-9) * self._M)))
            self._cal_w = (zeta * wn, wn * math.sqrt(1.0 - zeta * zeta))
        s, wd = self._cal_w
        tau = t - self._cal_t0
        e = math.exp(-s * tau)
        a = np.array([1.0, e * math.cos(wd * tau), e * math.sin(wd * tau)])
        self._cal_AtA += np.outer(a, a)
        b = (D[0] - c, D[1] - c)
        self._cal_Atb[:, 0] += a * b[0]
        self._cal_Atb[:, 1] += a * b[1]
        self._cal_sum[0] += b[0]
        self._cal_sum[1] += b[1]
        self._cal_n += 1
        n = self._cal_n
        self.offset = [self._cal_sum[0] / n, self._cal_sum[1] / n]  # until solved

    def _solve_calibration(self) -> None:
        """At the end of the window: c_i the constant of the fit (the mean if singular)."""
        self._cal_done = True
        try:
            x = np.linalg.solve(self._cal_AtA, self._cal_Atb)
        except np.linalg.LinAlgError:
            return
        if np.all(np.isfinite(x[0])):
            self.offset = [float(x[0, 0]), float(x[0, 1])]

    def _accel(self, f, a_cmd: tuple[float, float]) -> None:
        """Accelerometer tilt: learn its offset while lasers are alive, else correct."""
        fx, fy, fz = float(f[0]), float(f[1]), float(f[2])
        if not (fz > 5.0 and math.isfinite(fx) and math.isfinite(fy)):
            return
        tilt = ((a_cmd[0] - fx) / fz, (fy - a_cmd[1]) / fz)
        filters = (self.pitch, self.roll_f)
        if self.n_lasers > 0:
            a = self._acc_a
            for i in (0, 1):
                self._acc_off[i] += a * (tilt[i] - filters[i].theta - self._acc_off[i])
        else:
            for i in (0, 1):
                filters[i].update(tilt[i] - self._acc_off[i], ACCEL_TILT_VAR)
