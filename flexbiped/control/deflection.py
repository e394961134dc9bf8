"""Laser-based deflection sensing, eqs. (1)–(4) of Sec. II.

Sign conventions (DESIGN.md): Δq_ankle > 0 and Δx_g > 0 when the body leans forward on the
flexible ankle (the true COG ahead of the encoder COG). The lever l is signed,
l = x_sensor − x_axis along the support foot's x. A forward lean by Δq lowers a beam source
that is ahead of the axis (l > 0) by l·Δq, so

    Δq_ankle = atan((d_mid^des − d_mid) / l)          (eq. 3, with this sign convention)
    Δx_g     = ℓ tan Δq_ankle = ℓ (d_mid^des − d_mid) / l   (eq. 4, ℓ above the flexible axis)

The paper writes (d_mid − d_mid^des)/l; its angle is positive the other way. d_mid^des is
what the two beams would read on the rigid robot (encoder kinematics), passed through the
same eqs. (1)–(2) as the measurement, so that the rigid model's own hip tilt cancels.

Calibration (Sec. II): a zero reference — the mean of d_mid^des − d_mid while standing still
with the spring unloaded — absorbs the static sag of the rubber bushes and model offsets.

Eqs. (1)–(4) assume the floor under the beams is the support sole's plane (flat and level);
a floor h above that plane reads as Δq ≈ h/l, Δx_g ≈ ℓ h/l. What goes wrong on ramps, at step
edges and on rough ground, and the fix (``controller.ground_estimator``): the docstring of
``control.estimation.ground``.
"""

from __future__ import annotations

import math

import numpy as np


def hip_roll_angle(d_l: float, d_r: float, L: float) -> float:
    """θ_hip = atan((d_l − d_r)/L) [rad] (eq. 1); L: sensor interval [m]."""
    return math.atan((d_l - d_r) / L)


def mid_distance(d_l: float, d_r: float, L: float) -> float:
    """d_mid = (d_l + d_r)/2 · cos θ_hip [m] (eq. 2)."""
    return 0.5 * (d_l + d_r) * math.cos(hip_roll_angle(d_l, d_r, L))


def ankle_deflection(d_mid: float, d_mid_des: float, lever: float) -> float:
    """Δq_ankle [rad] (eq. 3), positive = forward lean; ``lever`` l [m], signed."""
    return math.atan((d_mid_des - d_mid) / lever)


def cog_deviation(dq_ankle: float, ell: float) -> float:
    """Δx_g = ℓ tan Δq_ankle [m] (eq. 4), ℓ the COG height above the flexible axis."""
    return ell * math.tan(dq_ankle)


def predicted_beams(laser_pos: np.ndarray, laser_dir: np.ndarray) -> tuple[float, float]:
    """Beam lengths the rigid model predicts to the floor plane z = 0 of the support frame.

    Args:
        laser_pos: (2, 3) beam sources [left, right] in the support-foot frame [m].
        laser_dir: (2, 3) unit beam directions.
    """
    pz, dz = laser_pos[:, 2].tolist(), laser_dir[:, 2].tolist()
    return (-pz[0] / dz[0], -pz[1] / dz[1])


class DeflectionEstimator:
    """Δq_ankle and Δx_g from the two lasers and the rigid kinematics, with calibration.

    Args:
        spacing: L [m]. ell: ℓ [m]. min_lever: |l| below this is refused as ill-conditioned.
    """

    def __init__(self, spacing: float, ell: float, min_lever: float = 0.05):
        self.L = spacing
        self.ell = ell
        self.min_lever = min_lever
        self.offset = 0.0
        self.roll = 0.0
        self.roll_offset = 0.0
        self._roll_sum = 0.0
        self._cal_sum = 0.0
        self._cal_n = 0
        self.lever = float("nan")
        self.d_mid = float("nan")
        self.d_mid_des = float("nan")

    def raw_difference(self, laser: np.ndarray, laser_pos: np.ndarray,
                       laser_dir: np.ndarray, predicted: tuple[float, float] | None = None
                       ) -> float:
        """d_mid^des − d_mid [m] before calibration; also sets lever, d_mid, d_mid_des.
        ``predicted``: :func:`predicted_beams` of the same geometry, if already computed."""
        dl_des, dr_des = predicted if predicted is not None else \
            predicted_beams(laser_pos, laser_dir)
        dl, dr = laser.tolist()
        return self.difference(dl, dr, dl_des, dr_des,
                               0.5 * float(laser_pos[0, 0] + laser_pos[1, 0]))

    def difference(self, dl: float, dr: float, dl_des: float, dr_des: float, lever: float
                   ) -> float:
        """:meth:`raw_difference` on floats: measured beams (dl, dr), the rigid prediction
        (dl_des, dr_des) [m] and the lever l [m] (mean x of the beam sources)."""
        L = self.L
        th_des, th = math.atan((dl_des - dr_des) / L), math.atan((dl - dr) / L)  # eq. (1)
        self.d_mid_des = 0.5 * (dl_des + dr_des) * math.cos(th_des)  # eq. (2)
        self.d_mid = 0.5 * (dl + dr) * math.cos(th)
        self.lever = lever
        # Eq. (1) on the measurement and on the rigid prediction: their difference is the
        # whole body's roll about the floor, which the encoders cannot see.
        self.roll = th - th_des
        return self.d_mid_des - self.d_mid

    def add_calibration_sample(self, diff: float) -> None:
        """Accumulate one zero-reference sample (robot standing still, spring unloaded); the
        roll of the last :meth:`raw_difference` gets its zero reference too."""
        self._cal_sum += diff
        self._roll_sum += self.roll
        self._cal_n += 1
        self.offset = self._cal_sum / self._cal_n
        self.roll_offset = self._roll_sum / self._cal_n

    def lateral_deviation(self, z_g: float) -> float:
        """Δy_g [m]: the COG's lateral shift by the whole-body roll about the floor,
        −z_g tan(ρ − ρ₀) (ρ the roll from eq. 1 relative to the rigid prediction; a positive
        roll lifts the left side and moves the COG toward −y)."""
        return -z_g * math.tan(self.roll - self.roll_offset)

    def estimate(self, diff: float) -> tuple[float, float]:
        """(Δq_ankle [rad], Δx_g [m]) from a raw difference, after the zero reference."""
        if abs(self.lever) < self.min_lever:
            return float("nan"), float("nan")
        dq = math.atan((diff - self.offset) / self.lever)
        return dq, cog_deviation(dq, self.ell)


class LaserGate:
    """Plausibility check of each beam before it reaches eqs. (1)–(4).

    * Jumps: the hip plate moves slowly (its height changes by ≲ 0.2 mm per millisecond),
      while a beam that meets a foot, a spike or a glitch jumps by centimetres. A reading is
      accepted when it lies within ``gate`` + ``v_max`` · (time since the last accepted
      reading) of the last accepted reading of the same beam; after an outage the allowance
      grows, so the gate re-opens even if the robot moved meanwhile.
    * Stuck sensors: a reading that has not changed for ``stuck_time`` while the rigid
      prediction of that beam moved by more than ``stuck_motion`` is refused until it changes.
      (Standing still, a healthy 50 µm sensor may repeat itself — its prediction does not
      move then either.)

    Args:
        gate: allowed jump [m]. v_max: largest plausible beam rate [m/s].
        stuck_time: [s]. stuck_motion: [m].
    """

    def __init__(self, gate: float, v_max: float = 0.2, stuck_time: float = 0.15,
                 stuck_motion: float = 1e-3):
        self.gate = gate
        self.v_max = v_max
        self.stuck_time = stuck_time
        self.stuck_motion = stuck_motion
        self._last = [math.nan, math.nan]
        self._t = [-math.inf, -math.inf]
        self._same = [math.nan, math.nan]  # the repeated reading and when/where it began
        self._same_t = [0.0, 0.0]
        self._same_pred = [0.0, 0.0]
        self._stuck = [False, False]  # latched until the reading changes

    def accept(self, t: float, laser: np.ndarray, predicted=None) -> bool:
        """True when both beams are plausible; remembers the accepted ones. ``laser``: the
        (d_l, d_r) readings [m] (array or sequence); ``predicted``: the rigid model's
        (d_l, d_r) [m], for the stuck-sensor check."""
        ok = True
        last, tl = self._last, self._t
        for i, d in enumerate(laser.tolist() if isinstance(laser, np.ndarray) else laser):
            if d != self._same[i]:
                self._same[i], self._same_t[i], self._stuck[i] = d, t, False
                self._same_pred[i] = predicted[i] if predicted is not None else 0.0
            elif self._stuck[i] or (
                    predicted is not None and t - self._same_t[i] >= self.stuck_time
                    and abs(predicted[i] - self._same_pred[i]) > self.stuck_motion):
                self._stuck[i] = True  # frozen while the robot moved
                ok = False
                continue
            if last[i] == last[i] and abs(d - last[i]) > self.gate + self.v_max * (t - tl[i]):
                ok = False  # (last[i] == last[i]: not NaN, i.e. a reading was accepted)
            else:
                last[i], tl[i] = d, t
        return ok
