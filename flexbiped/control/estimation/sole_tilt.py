"""The support sole's pitch and roll to gravity, from the pelvis gyro, the encoders and the
support ankle's load torque (issue 16: terrain the controller is not told).

Why: the controller's support frame is the support sole's (DESIGN.md). On a ramp, or on a
sole that rests on a ramp's start or a bump, that frame is tilted: the COG law holds the COG
along the sole's normal, z_g tan ψ [m] behind the gravity line through the ankle for a sole
pitched toe-up by ψ; gravity then pulls the body back, the stabilizer moves the ZMP to the
heel, the sole turns further heel-down and the frame with it (measured on ``slope:5@0.4``:
the straddling second landing went from 0.02 to 0.16 rad toe-up in 1.1 s, the robot fell
backward at 7.1 s). Nothing in the rigid model sees ψ; the gyro does.

Model (pitch; forward lean +, about the pelvis y axis; roll about x the same way):

    θ_pelvis = θ_r + Δθ − ψ            (ψ: the sole's toe-up pitch to the world)
    θ_pelvis(t) = θ_pelvis(t₀) + ∫_{t₀}^{t} (ω_y − b_y) dt

θ_r: the pelvis pitch the rigid kinematics give relative to the sole (the beam direction
u, ``SupportKinematics.vectors`` row 4: θ_r = atan2(−u_x, −u_z), as
``estimation.fusion``); Δθ: the passive hinge, from the support ankle's spring torque
τ (its DOB load torque plus the spring feed-forward) times κ = 1/k_θ (the ground estimator's
learnt one where it runs, else the belief's) — not the lasers': on terrain the beams see
ground off the sole's plane. The roll has no hinge: φ_pelvis = φ_r + φ_sole (roll left side
up +; φ_r = atan2(u_y, −u_z)).

The gyro bias b is the mean reading over the standing window (``window``, the same the laser
zero is taken in: the robot stands still on level ground — the one assumption: the walk
starts on a level floor), and θ_pelvis(t₀) = θ_r + Δθ at the window's end. Not the fusion
filter's bias: on a ramp its laser innovations turn one-signed and its bias-step detector
re-learns a wrong bias (measured on ``slope:5@0.4``: the pelvis pitch 0.04 rad off within
0.3 s of the first landing on the ramp). With the window's bias the pelvis pitch stayed
within 3 mrad of the truth over a 13 s level walk and the ramp walk up to its fall; ψ within
±5 mrad in single support, ±13 mrad in double support (where the two hinges share the
load and one torque does not give Δθ; gravity-aware, 8 steps, ``--stabilizer
--ground-estimator torque --set balance.terrain_swing=true``).

The estimate is low-passed (``cutoff``) and bounded (``limit``); :attr:`pitch` and
:attr:`roll` are 0 until the window has ended; while the gyro is invalid the integral holds
(a gap of the gyro leaves ψ as it was). In the closed loop (``tests/test_terrain_lean.py``,
single support from 0.1 s after each root switch, 1 ms delay, with ``terrain_lean``): level
walk 4.5 / 10.9 mrad pitch RMS / max, roll 2.5 mrad RMS; −5° ramp 6.7 / 16.9 mrad where the
truth reaches 0.09–0.12 rad; +5° from 0.77 m until 0.5 s before its fall 9.3 / 55 mrad (the
low-pass lags a sole turning over its heel at 0.3 rad/s).

:attr:`static` (what the walker's lean uses) follows (pitch, roll) only while their rates
stay below ``rate_gate``: a sole turning over its edge is no slope of the ground, and
leaning the COG after it is a positive feedback — the foot turns because the ankle asks
more than the sole's edge can give (the COP at the heel), and the lean asks more still.
Measured with the ungated lean: the −5° ramp fell at 12.9 s in the final stance (it walks
with the gate), the +5° ramp from 0.77 m at 7.7 s with the lean at its 80 mm bound as the
rear sole turned toe-up in double support.
"""

from __future__ import annotations

import math

import numpy as np


class SoleTilt:
    """ψ (toe-up pitch) and the roll of the support sole to gravity [rad].

    Args:
        dt: control period [s].
        window: (start, end) of the standing window [s] (bias, and the level reference).
        cutoff: low-pass of the estimates [rad/s].
        limit: bound of the estimates [rad].
    """

    def __init__(self, dt: float, window: tuple[float, float] = (0.3, 1.0),
                 cutoff: float = 20.0, limit: float = 0.2, rate_gate: float = 0.05,
                 static_cutoff: float = 5.0):
        self.dt = dt
        self.window = window
        self.limit = limit
        self.rate_gate = rate_gate
        self._a = 1.0 - math.exp(-cutoff * dt)
        self._a_rate = 1.0 - math.exp(-10.0 * dt)
        self._a_static = 1.0 - math.exp(-static_cutoff * dt)
        self.rate = np.zeros(2)  # d/dt of (pitch, roll), low-passed [rad/s]
        #: (pitch, roll) of a sole at rest on its ground [rad]: follows (:attr:`pitch`,
        #: :attr:`roll`) by ``static_cutoff`` only while their rates stay below
        #: ``rate_gate``, else holds (a sole turning over its edge is no ground's slope)
        self.static = np.zeros(2)
        self._sum = np.zeros(2)  # gyro (ω_x, ω_y) summed over the window [rad/s]
        self._n = 0
        self.bias = np.zeros(2)
        self.ready = False
        self.theta = 0.0  # pelvis pitch to the world [rad] (forward lean +)
        self.phi = 0.0  # pelvis roll to the world [rad]
        self.pitch = 0.0  # ψ, the support sole's toe-up pitch [rad], low-passed
        self.roll = 0.0  # the support sole's roll (left side up +) [rad], low-passed
        self.raw_pitch = 0.0
        self.raw_roll = 0.0

    def update(self, t: float, gyro: np.ndarray, gyro_ok: bool, u: np.ndarray,
               dtheta: float) -> None:
        """One period: t [s], the pelvis gyro (3,) [rad/s] and its validity, the rigid beam
        direction u (3,) in the support frame, the hinge deflection Δθ [rad] from the ankle
        torque (forward lean +)."""
        ok = gyro_ok and math.isfinite(float(gyro[0])) and math.isfinite(float(gyro[1]))
        ux, uy, uz = float(u[0]), float(u[1]), float(u[2])
        th_r = math.atan2(-ux, -uz)
        ph_r = math.atan2(uy, -uz)
        t0, t1 = self.window
        if not self.ready:
            if ok and t0 <= t < t1:
                self._sum[0] += float(gyro[0])
                self._sum[1] += float(gyro[1])
                self._n += 1
            if t >= t1 and self._n > 0:
                self.bias = self._sum / self._n
                self.theta, self.phi = th_r + dtheta, ph_r
                self.ready = True
            return
        if ok:
            self.theta += self.dt * (float(gyro[1]) - self.bias[1])
            self.phi += self.dt * (float(gyro[0]) - self.bias[0])
        lim = self.limit
        self.raw_pitch = min(max(th_r + dtheta - self.theta, -lim), lim)
        self.raw_roll = min(max(self.phi - ph_r, -lim), lim)
        a = self._a
        p0, r0 = self.pitch, self.roll
        self.pitch += a * (self.raw_pitch - self.pitch)
        self.roll += a * (self.raw_roll - self.roll)
        ar, st = self._a_rate, self.static
        self.rate[0] += ar * ((self.pitch - p0) / self.dt - self.rate[0])
        self.rate[1] += ar * ((self.roll - r0) / self.dt - self.rate[1])
        if abs(self.rate[0]) < self.rate_gate:
            st[0] += self._a_static * (self.pitch - st[0])
        if abs(self.rate[1]) < self.rate_gate:
            st[1] += self._a_static * (self.roll - st[1])
