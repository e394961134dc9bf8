"""Yaw in the whole-body controller (issue 16): the plan turned into the support frame, and the
swing-foot and pelvis yaw tracked through the hip-yaw joints.

The paper walks straight: its support-foot frame differs from the world by a translation only,
and eq. (20) holds both hip yaws at zero (q_yaw = 0). For a plan that turns, three things:

1. **The frame.** The root sole's world pose (x, y, ψ) comes from the odometry
   (``estimation.odometry``); the plan's world positions, velocities and accelerations
   (both task points of eq. 18) go into the support frame as R(−ψ)(p − origin), R(−ψ) v,
   R(−ψ) a (the support foot is still: no frame-rate terms; with ``imu`` ψ moves by the
   foot's slip, ≈ 0.03 rad/s, whose terms ψ̇ × p ≈ 3 mm/s are left out).
2. **The yaw rows.** Eq. (18)'s task stays the six rows (swing sole, COG) — its 6×6 solve is
   compiled — and the yaws go where the paper puts q_yaw: the two hip-yaw rows of the
   null-space posture law (19)–(20), now a PD with feed-forward on the yaw errors measured by
   the rigid kinematics (``SupportKinematics.yaws``):

   * pelvis: e_p = ψ_rel − (ψ_pel^ref − ψ) (raising the support hip yaw turns the pelvis the
     other way), φ̈₀ = K_p,0 e_p + K_v,0 (−ψ̇_pel^ref − q̇₀) − ψ̈_pel^ref;
   * swing foot: e_f = (ψ_sw^ref − ψ) − ψ_f, φ̈₆ = K_p,6 e_f + K_v,6 (ψ̇_sw^ref − ψ̇_pel^ref − q̇₆)
     + ψ̈_sw^ref − ψ̈_pel^ref;

   the projection (I − J⁺J) keeps them off the sole and COG tasks. In double support the
   floor holds both feet and the pelvis yaw is fixed by them: any yaw servo there twists the
   closed chain until a foot slips. Measured: with the paper's zero hip yaws in double
   support a 3 s standing pause turned the robot by −9°; with the front foot servoed to the
   plan's yaw, or the pelvis to midway between the feet, the landed foot turned back by
   3–6° in each double support of the 1 m arc (final yaw −7.3°). There both rows hold
   (e = 0, rates zero: damping only), and the front hip yaw's weight in eq. (18)'s W is
   raised (:data:`DS_YAW_WEIGHT`) so that the pseudo-inverse does not move it either (the
   feet splayed by 3.4° in each double support without it, 0.2° with it). Only the
   standing start, feet side by side, holds the pelvis midway between them (e_p = ψ_rel −
   ψ_f/2): the odometry takes the gyro's bias while the pelvis is still (left free there,
   the 100-step walk's heading ended 4.4° off, the odometry's 4.9°).

   The rows reach the compiled posture law through the angles it reads: in eq. (20)'s matrix
   the hip-yaw columns 0 and 6 appear in their own rows only, and φ̈ᵢ = −K_p,i qᵢ − K_v,i q̇ᵢ
   there, so handing it qᵢ' = −(eᵢ + (K_v,i ṙᵢ + r̈ᵢ)/K_p,i) in place of qᵢ gives exactly the
   law above (the posture law is the only reader of those angles in the step).
3. **The paper's straight gait** with the default odometry ``auto`` (or ``plan``): ψ = 0 and
   no yaw reference: nothing above runs, the controller is the paper's bit for bit. A
   footstep plan (``auto``: with the gyro's heading) runs all of it from the first period.
   Measured (gravity-aware, 90° turn in 8 steps): with the plan's yaws as the frame
   (``plan``) the robot fell at step 4 — each support foot turns by ±2° on its bushes within
   a step (``estimation.odometry``), so the frame was that much off; with ``imu`` it ends
   7 mm and −0.1° from the plan.
"""

from __future__ import annotations

import math

import numpy as np

from flexbiped.control.estimation.odometry import Odometry


def _wrap(a: float) -> float:
    return math.atan2(math.sin(a), math.cos(a))


class HeadingTask:
    """The support frame's world yaw and the hip-yaw rows (module docstring).

    Args:
        dt: control period [s]. mode: the odometry's (``plan``, ``encoders``, ``imu``), or
            ``auto``: ``imu`` for a footstep plan (a reference with yaw), ``plan`` for the
            paper's straight gait (no yaw in its reference: the paper's controller).
        null_Kp, null_Kv: (12,) the posture gains K_p^null, K_v^null (support first).

    Attributes:
        odometry: the :class:`~flexbiped.control.estimation.odometry.Odometry`.
        active: the yaw rows and the frame rotation act this period.
        yaw_error: (pelvis, swing) yaw errors e_p, e_f of the last period [rad].
    """

    def __init__(self, dt: float, mode: str, null_Kp: np.ndarray, null_Kv: np.ndarray):
        self.mode = mode
        self.odometry = Odometry(dt, "plan" if mode == "auto" else mode)
        self._kp = (float(null_Kp[0]), float(null_Kp[6]))
        self._kv = (float(null_Kv[0]), float(null_Kv[6]))
        self.active = False
        self.yaw_error = (0.0, 0.0)
        #: single support: the pelvis yaw held relative to the support foot (its plan's yaw)
        #: instead of the world's (``balance.heading_pelvis_on_support``, set by the walker)
        self.pelvis_on_support = False
        self._q = np.zeros(12)
        self._w = np.zeros(12)
        self._walking = False  # the reference has entered its first single support
        self._ever = mode not in ("plan", "auto")  # else from the first yaw on

    @property
    def yaw(self) -> float:
        """The root foot's world yaw ψ [rad]."""
        return self.odometry.yaw

    def start(self, support_pos: np.ndarray, ref) -> None:
        """The first root: the plan's footprint (its yaw from the reference, if it has one)."""
        yaw = _ref_yaw(ref)
        if self.mode == "auto" and yaw is not None:  # a footstep plan: the gyro's heading
            self.odometry.mode = "imu"
            self._ever = True
        self.odometry.start(float(support_pos[0]), float(support_pos[1]),
                            0.0 if yaw is None else float(yaw[0]))

    def reroot(self, kin, ref) -> np.ndarray:
        """The new root's world position (3,) at a support switch (the old root's kinematics,
        ``kin``, still loaded)."""
        yaw = _ref_yaw(ref)
        _, swing_rel = kin.yaws()
        x, y, _ = self.odometry.reroot((float(kin.p_f[0]), float(kin.p_f[1])), swing_rel,
                                       0.0 if yaw is None else float(yaw[0]))
        return np.array([x, y, 0.0])

    def follow(self, origin: np.ndarray) -> None:
        """While idle: the root's position as the controller re-rooted it (yaw 0)."""
        self.odometry.x, self.odometry.y = float(origin[0]), float(origin[1])

    def update(self, t: float, kin, m, ref, after_t0: bool) -> None:
        """The odometry's period, after the kinematics of this period (``after_t0``: the
        controller's calibration window has begun: the gyro bias window opens)."""
        yaw = _ref_yaw(ref)
        if not self._ever and yaw is not None and (yaw[0] != 0.0 or yaw[1] != 0.0):
            self._ever = True
        self.active = self._ever
        if ref.phase == "single":
            self._walking = True
        if not self.active:
            return
        pel_rel, _ = kin.yaws()
        gz = float(m.gyro[2]) if len(m.gyro) == 3 else math.nan
        self.odometry.update(t, pel_rel, gz, bool(m.gyro_valid), after_t0, not self._walking)

    def rotate(self, task: np.ndarray) -> None:
        """The task (18,) [pos6; vel6; acc6], world axes relative to the origin, into the
        support frame's axes, in place (R(−ψ) on each point's x, y)."""
        if not self.active:
            return
        c, s = math.cos(self.odometry.yaw), math.sin(self.odometry.yaw)
        for i in (0, 3, 6, 9, 12, 15):
            x, y = task.item(i), task.item(i + 1)
            task[i] = c * x + s * y
            task[i + 1] = -s * x + c * y

    def weights(self, w_inv: np.ndarray, ref) -> np.ndarray:
        """W⁻¹ (12,) of eq. (18) this period: in double support with the rows active the
        front hip yaw's weight times :data:`DS_YAW_WEIGHT`."""
        if not self.active or ref.phase == "single":
            return w_inv
        w = self._w
        w[:] = w_inv
        w[6] = w_inv[6] / DS_YAW_WEIGHT
        return w

    def to_support(self, x: float, y: float) -> tuple[float, float]:
        """A world-axes horizontal vector (x, y) in the support foot's axes (itself when
        idle)."""
        if not self.active:
            return x, y
        c, s = math.cos(self.odometry.yaw), math.sin(self.odometry.yaw)
        return c * x + s * y, -s * x + c * y

    def along_x(self, jerk: np.ndarray, snap: np.ndarray) -> tuple[float, float]:
        """The COG command's jerk and snap (world (x, y) [m/s³, m/s⁴]) along the support
        foot's x axis — the axis of the pendulum-inverse feed-forward (``feedforward``); the
        world x ones when idle."""
        jx, sx = jerk.item(0), snap.item(0)
        if not self.active:
            return jx, sx
        c, s = math.cos(self.odometry.yaw), math.sin(self.odometry.yaw)
        return c * jx + s * jerk.item(1), c * sx + s * snap.item(1)

    def posture_angles(self, q_act: np.ndarray, qd_act: np.ndarray, perm: np.ndarray,
                       kin, ref) -> np.ndarray:
        """The angles the posture law reads: ``q_act`` itself, or a copy with the two hip
        yaws replaced (module docstring, item 2)."""
        yaw = _ref_yaw(ref)
        if not self.active:
            return q_act
        if yaw is None:
            yaw = _ZERO_YAW
        psi = self.odometry.yaw
        pel_rel, sw_rel = kin.yaws()
        sup_yaw, sw_yaw, sw_rate, sw_acc, pel_yaw, pel_rate, pel_acc = (float(v) for v in yaw)
        if ref.phase == "single":
            # pelvis_on_support: held to the support foot's planned yaw, not the world's
            ref_rel = pel_yaw - (sup_yaw if self.pelvis_on_support else psi)
            e_p = _wrap(pel_rel - ref_rel)
            e_f = _wrap((sw_yaw - psi) - sw_rel)
        elif not self._walking:  # the standing start: the pelvis held midway (the gyro's
            e_p, e_f = _wrap(pel_rel - 0.5 * sw_rel), 0.0  # bias is taken while it is still)
            sw_rate = sw_acc = pel_rate = pel_acc = 0.0
        else:  # both feet down: no twist against the floor (module docstring, item 2)
            e_p = e_f = 0.0
            sw_rate = sw_acc = pel_rate = pel_acc = 0.0
        self.yaw_error = (e_p, e_f)
        q = self._q
        q[:] = q_act
        (kp0, kp6), (kv0, kv6) = self._kp, self._kv
        i0, i6 = int(perm[0]), int(perm[6])
        if kp0 > 0.0:
            q[i0] = -(e_p + (kv0 * -pel_rate - pel_acc) / kp0)
        if kp6 > 0.0:
            q[i6] = -(e_f + (kv6 * (sw_rate - pel_rate) + sw_acc - pel_acc) / kp6)
        return q


_ZERO_YAW = np.zeros(7)
#: Weight factor of the front hip yaw in double support (see :meth:`HeadingTask.weights`).
DS_YAW_WEIGHT = 100.0


def _ref_yaw(ref):
    """The reference's yaw block (7,) (``pattern.plan_pattern.YAW_COLUMNS``) or None."""
    return getattr(ref, "yaw", None)


def yawed_support_box(double: bool, origin: tuple[float, float], yaw: float, kin,
                      heel: float, toe: float, half_width: float, margin: float,
                      frame: float = 0.0) -> tuple[float, float, float, float]:
    """The stabilizer's box (``balance.support_polygon.support_box``) for yawed soles: the
    axis-aligned box (x_lo, x_hi, y_lo, y_hi) [m] around the rotated sole rectangles (the root
    sole at ``origin`` with yaw ``yaw``; in double support also the other sole, at the
    kinematics' p_f and ψ_f in the root frame), shrunk by ``margin``. Larger than the soles'
    hull (safe side only for small yaws; the margin covers the gaits' turns of ≤ 30°).
    ``frame``: the box in axes turned by this yaw [rad] instead of the world's (x, y)."""
    c, s = math.cos(yaw), math.sin(yaw)
    soles = [(origin[0], origin[1], yaw)]
    if double:
        fx, fy = float(kin.p_f[0]), float(kin.p_f[1])
        soles.append((origin[0] + c * fx - s * fy, origin[1] + s * fx + c * fy,
                      yaw + kin.yaws()[1]))
    xs, ys = [], []
    cf, sf = math.cos(frame), math.sin(frame)
    for x0, y0, a in soles:
        ca, sa = math.cos(a), math.sin(a)
        for u, v in ((-heel, -half_width), (-heel, half_width), (toe, -half_width),
                     (toe, half_width)):
            x, y = x0 + ca * u - sa * v, y0 + sa * u + ca * v
            xs.append(cf * x + sf * y)
            ys.append(-sf * x + cf * y)
    return min(xs) + margin, max(xs) - margin, min(ys) + margin, max(ys) - margin
