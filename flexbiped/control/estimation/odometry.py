"""Odometry (issue 16): where the robot is and where it faces, from the encoders and the gyro.

The controller works in the support-foot frame (DESIGN.md); the world pose of that frame —
the root sole's (x, y) and yaw ψ — is what this estimator keeps. Each period:

* **Encoders.** The rigid kinematics (``control.kinematics``) give the pelvis's yaw in the
  support frame, ψ_rel = yaw(R_sᵀ) (pelvis at the identity in the model), and at the
  touchdown chain the landed sole's position p_f and yaw ψ_f in the old support frame:
  origin ← origin + R(ψ) p_f, ψ ← ψ + ψ_f (dead reckoning through the feet).
* **Gyro** (``mode = "imu"``, beyond the paper's sensing; issue 11's IMU). The feet do not
  hold their yaw: on their four rubber bushes they turn under the swing leg's yaw moment
  (measured 2026-12-15, 16 steps, gravity-aware: both feet turn together by ±1.5° within
  a stride and −0.5° per stride net, −8.5° after 16 steps and the final stance) — invisible to
  the encoders. The pelvis's world yaw ψ_p is integrated from the gyro's z rate (pelvis
  nearly level: the body rates' tilt coupling ω_x sin θ is second order), and the support
  foot's yaw follows as ψ = ψ_p − ψ_rel.
* **Gyro bias.** The BMI088's zero-rate offset (±1 °/s, ``params.sensors``) would turn the
  heading by 1° a second. It is the mean z rate while the robot stands on its first support:
  from the start of the calibration window until the first single support (in the walk
  0.3–2.2 s, 1 900 samples), the pelvis held still by the posture law. White noise
  σ = 7.7e-3 rad/s per sample leaves σ_b = σ/√N ≈ 1.8e-4 rad/s: 1.3° of heading over a
  100-step walk (124 s), the largest term of the error budget. Measured (seeds 0–2, 1-step
  walks): the pelvis turns by 0.009° in that window (8e-5 rad/s if read as bias), while the
  encoders' ψ_rel turns by 0.037° — the support foot creeps by −0.028° on its bushes while
  the weight shifts — so b = (∫ω_z dt − Δψ_rel)/T was worse (bias errors −3.1e-4 to −4.4e-4
  rad/s, 2° over the walk).
* **Loss.** An invalid gyro reading is never integrated: ψ holds (the encoder chain carries
  the heading through the touchdowns) and ψ_p re-anchors on it when the gyro returns.

``mode = "plan"`` (the paper's path, the default): ψ is the plan's yaw of the root footprint
(0 on a straight plan: nothing here touches the paper's controller); ``"encoders"``: the
encoder chain alone.
"""

from __future__ import annotations

import math

MODES = ("plan", "encoders", "imu")  # ``auto`` is resolved by ``control.heading``


class Odometry:
    """The root sole's world pose (x, y, ψ) and the pelvis's world yaw.

    Args:
        dt: control period [s]. mode: one of :data:`MODES`.

    Attributes:
        x, y: root sole point, world frame [m]. yaw: root foot's yaw ψ [rad].
        pelvis_yaw: the pelvis's world yaw [rad] (ψ + ψ_rel; the gyro's with ``imu``).
        gyro_bias: the z-rate bias in force [rad/s]. bias_samples: samples it came from.
        gyro_periods: periods the gyro was integrated.
    """

    def __init__(self, dt: float, mode: str = "plan"):
        if mode not in MODES:
            raise ValueError(f"odometry mode must be one of {MODES}, got {mode!r}")
        self.dt, self.mode = dt, mode
        self.x = self.y = self.yaw = 0.0
        self.pelvis_yaw = 0.0
        self.gyro_bias = 0.0
        self.bias_samples = 0
        self.gyro_periods = 0
        self._rel = 0.0  # the pelvis's yaw in the support frame (encoders)
        self._sum = 0.0  # ∫ω_z dt over the bias window
        self._bias_open = True  # the bias window has not closed yet
        self._anchored = False  # ψ_p anchored on the encoders (first period, gyro back)

    def start(self, x: float, y: float, yaw: float) -> None:
        """The root's pose at the first period (the plan's first support footprint)."""
        self.x, self.y, self.yaw = x, y, yaw

    def update(self, t: float, pelvis_rel_yaw: float, gyro_z: float, gyro_valid: bool,
               calibrating: bool, standing: bool) -> float:
        """One period; returns the root's yaw ψ [rad].

        Args:
            t: time [s]. pelvis_rel_yaw: ψ_rel, the pelvis's yaw in the support frame [rad]
                (encoders). gyro_z: the gyro's z rate [rad/s]; gyro_valid: its flag.
            calibrating: inside the controller's calibration window or after it while
                ``standing`` (the bias window, module docstring). standing: the robot is still
                on its first support, in the initial double support.
        """
        self._rel = pelvis_rel_yaw
        if self.mode != "imu":
            self.pelvis_yaw = self.yaw + pelvis_rel_yaw
            return self.yaw
        ok = gyro_valid and math.isfinite(gyro_z)
        if self._bias_open:
            if calibrating and standing and ok:
                self._sum += gyro_z * self.dt
                self.bias_samples += 1
            elif self.bias_samples and not standing:
                self.gyro_bias = self._sum / (self.bias_samples * self.dt)
                self._bias_open = False
        if not ok or self._bias_open:  # no reading, or no bias yet: the encoder chain
            self.pelvis_yaw = self.yaw + pelvis_rel_yaw
            self._anchored = False
            return self.yaw
        if not self._anchored:
            self.pelvis_yaw = self.yaw + pelvis_rel_yaw
            self._anchored = True
        self.pelvis_yaw += (gyro_z - self.gyro_bias) * self.dt
        self.gyro_periods += 1
        self.yaw = self.pelvis_yaw - pelvis_rel_yaw
        return self.yaw

    def reroot(self, p_f: tuple[float, float], swing_rel_yaw: float,
               planned_yaw: float) -> tuple[float, float, float]:
        """The root switches to the landed foot: its pose from the old root's.

        Args:
            p_f: the landed sole point (x, y) in the old support frame [m].
            swing_rel_yaw: its yaw in the old support frame [rad].
            planned_yaw: the plan's yaw of the new root's footprint [rad] (``plan`` mode).
        Returns:
            (x, y, ψ) of the new root, world frame.
        """
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        self.x += c * p_f[0] - s * p_f[1]
        self.y += s * p_f[0] + c * p_f[1]
        if self.mode == "plan":
            self.yaw = planned_yaw
        else:  # encoders (and imu: the gyro takes over from there next period)
            self.yaw += swing_rel_yaw
        return self.x, self.y, self.yaw
