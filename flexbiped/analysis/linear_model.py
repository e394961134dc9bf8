"""The Fig. 6 loop simulated on a COG command (Fig. 9): ideal acceleration control, two-mass load.

State s = [x_m, ẋ_m, x_l, ẋ_l] (x_m = x_g, the motor side / encoder COG; x_l = x_com, the load
side / true COG), input r = ẍ_cmd + k_gv ẋ_cmd + k_gp x_cmd (the feed-forward of law 22)::

    ẍ_m = r - (k_gp + K_r K_g) x_m - k_gv ẋ_m + K_r K_g x_l           (22) with (21)
    ẍ_l = [K_g (x_m - x_l) + D_g (ẋ_m - ẋ_l) + c (M_g g/ℓ) x_m] / M_g  (Fig. 4; c = 1: pendulum)

The pendulum term measures x from the flexible ankle axis, a fixed support: it suits standing
(push) studies, not a walk whose support ankle moves; the walk uses the two-mass plant of Fig. 6.

Discretised exactly for an input that is linear between samples (first-order hold, matrix
exponential of the augmented system), so the only approximation is the hold of r between the
1 ms samples of the analytic command.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.linalg import expm

from flexbiped.control.resonance_ratio import GRAVITY, CogGains

#: Amplitude below which a peak of the free response is not used for the ringing fit [m].
RINGING_FLOOR = 1e-6


@dataclass(frozen=True)
class LinearResponse:
    """The loop's response, one row per sample (all shape (n,), SI units).

    Attributes:
        t: time [s], from 0.
        x_cmd, v_cmd, a_cmd: COG command and its derivatives [m, m/s, m/s²].
        x_g: motor side (encoder COG) [m].
        dx_g: x_com - x_g, the spring deflection [m].
        x_com: load side (true COG) [m].
        a_com: ẍ_com from the model state [m/s²].
        x_zmp: eq. (30) on x_com, x_com - (z_g/g) ẍ_com [m].
        x_zmp_cmd: eq. (30) on the command [m] (the pattern's reference ZMP).
        command_end: time after which the command is at rest [s].
        dx_g_rest: the deflection at rest for the final command [m] (0 on the two-mass plant).
    """

    t: np.ndarray
    x_cmd: np.ndarray
    v_cmd: np.ndarray
    a_cmd: np.ndarray
    x_g: np.ndarray
    dx_g: np.ndarray
    x_com: np.ndarray
    a_com: np.ndarray
    x_zmp: np.ndarray
    x_zmp_cmd: np.ndarray
    command_end: float
    dx_g_rest: float


def loop_matrices(gains: CogGains, mass: float, stiffness: float, damping: float,
                  pendulum_length: float | None = None, gravity: float = GRAVITY
                  ) -> tuple[np.ndarray, np.ndarray]:
    """(A (4, 4), B (4,)) of ṡ = A s + B r for the state and input of the module docstring."""
    KrKg = gains.K_r * stiffness
    grav = 0.0 if pendulum_length is None else gravity / pendulum_length
    wa2, d = stiffness / mass, damping / mass
    A = np.array([
        [0.0, 1.0, 0.0, 0.0],
        [-(gains.k_gp + KrKg), -gains.k_gv, KrKg, 0.0],
        [0.0, 0.0, 0.0, 1.0],
        [wa2 + grav, d, -wa2, -d],
    ])
    return A, np.array([0.0, 1.0, 0.0, 0.0])


def _foh(A: np.ndarray, B: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Φ, Γ0, Γ1 with s[k+1] = Φ s[k] + Γ0 r[k] + Γ1 (r[k+1] - r[k]), exact for linear r."""
    n = A.shape[0]
    M = np.zeros((n + 2, n + 2))
    M[:n, :n], M[:n, n] = A * dt, B * dt
    M[n, n + 1] = 1.0
    E = expm(M)
    return E[:n, :n], E[:n, n], E[:n, n + 1]


def simulate(gains: CogGains, mass: float, stiffness: float, damping: float, z_g: float,
             t: np.ndarray, x_cmd: np.ndarray, v_cmd: np.ndarray, a_cmd: np.ndarray,
             pendulum_length: float | None = None, gravity: float = GRAVITY,
             command_end: float | None = None) -> LinearResponse:
    """Run the loop on a sampled command; it starts at rest in equilibrium with x_cmd[0].

    Args:
        gains: x-axis COG gains.
        mass, stiffness, damping: M_g [kg], K_g [N/m], D_g [N s/m].
        z_g: COG height of eq. (30) [m].
        t: equally spaced sample times [s], shape (n,).
        x_cmd, v_cmd, a_cmd: command and its analytic derivatives at t, shape (n,).
        pendulum_length: ℓ [m] for the pendulum plant; ``None``: the two-mass plant of Fig. 6.
        gravity: g [m/s²].
        command_end: when the command comes to rest [s] (default: t[-1]).
    """
    t = np.asarray(t, dtype=float)
    dt = float(t[1] - t[0])
    A, B = loop_matrices(gains, mass, stiffness, damping, pendulum_length, gravity)
    Phi, G0, G1 = _foh(A, B, dt)
    r = np.asarray(a_cmd) + gains.k_gv * np.asarray(v_cmd) + gains.k_gp * np.asarray(x_cmd)
    S = np.empty((len(t), 4))
    S[0] = np.linalg.solve(A, -B * r[0])  # equilibrium (velocities 0)
    for k in range(len(t) - 1):
        S[k + 1] = Phi @ S[k] + G0 * r[k] + G1 * (r[k + 1] - r[k])
    a_com = S @ A[3]
    rest = np.linalg.solve(A, -B * r[-1])
    return LinearResponse(
        t=t, x_cmd=np.asarray(x_cmd, float), v_cmd=np.asarray(v_cmd, float),
        a_cmd=np.asarray(a_cmd, float), x_g=S[:, 0], dx_g=S[:, 2] - S[:, 0], x_com=S[:, 2],
        a_com=a_com, x_zmp=S[:, 2] - z_g / gravity * a_com,
        x_zmp_cmd=np.asarray(x_cmd) - z_g / gravity * np.asarray(a_cmd),
        command_end=float(t[-1] if command_end is None else command_end),
        dx_g_rest=float(rest[2] - rest[0]),
    )


def pattern_command(pattern, dt: float = 0.001, tail: float = 4.0
                    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(t, x, ẋ, ẍ) of a walking pattern's COG x command, held at rest ``tail`` s after its end.

    Args:
        pattern: a :class:`~flexbiped.pattern.walking_pattern.WalkingPattern`.
        dt: sample period [s].
        tail: extra time at rest after the pattern [s] (lets the ringing be measured).
    """
    n = int(round((pattern.duration + tail) / dt)) + 1
    t = np.arange(n) * dt
    x, v, a = np.empty(n), np.empty(n), np.empty(n)
    for k, tk in enumerate(t):
        s = pattern.sample(float(tk))
        x[k], v[k], a[k] = s.com_pos[0], s.com_vel[0], s.com_acc[0]
    return t, x, v, a


def ringing(t: np.ndarray, y: np.ndarray, rest: float = 0.0, floor: float = RINGING_FLOOR
            ) -> dict[str, float] | None:
    """Natural frequency and damping ratio of a free decaying oscillation, by log decrement.

    Uses the successive maxima of y - rest above ``floor`` [m] (refined by a parabola through
    three samples): ω_d = 2π / mean period, δ = ln(y_0/y_n)/n, ζ = δ / sqrt(4π² + δ²),
    ω_n = ω_d / sqrt(1 - ζ²). ``None`` with fewer than three maxima (no ringing).

    Returns:
        ``{"omega_rad_s": ω_n, "omega_d_rad_s": ω_d, "zeta": ζ, "peaks": n + 1}``.
    """
    y = np.asarray(y, float) - rest
    dt = t[1] - t[0]
    i = np.flatnonzero((y[1:-1] > y[:-2]) & (y[1:-1] >= y[2:]) & (y[1:-1] > floor)) + 1
    if len(i) < 3:
        return None
    ym, y0, yp = y[i - 1], y[i], y[i + 1]
    shift = 0.5 * (ym - yp) / (ym - 2 * y0 + yp)
    tp = t[i] + shift * dt
    yp_peak = y0 - 0.25 * (ym - yp) * shift
    n = len(i) - 1
    delta = np.log(yp_peak[0] / yp_peak[-1]) / n
    zeta = delta / np.sqrt(4 * np.pi**2 + delta**2)
    omega_d = 2 * np.pi * n / (tp[-1] - tp[0])
    return {"omega_rad_s": float(omega_d / np.sqrt(1 - zeta**2)), "omega_d_rad_s": float(omega_d),
            "zeta": float(zeta), "peaks": len(i)}


def metrics(resp: LinearResponse) -> dict:
    """Tracking and oscillation metrics of a response (lengths in m).

    - ``tracking_rms``, ``tracking_max``: RMS and max of |x_com - x_cmd| over the run.
    - ``dx_g_max``, ``dx_g_rms``: max and RMS of the spring deflection |dx_g|.
    - ``zmp_error_rms``, ``zmp_error_max``: x_zmp (eq. 30 on x_com) against the pattern's
      reference ZMP (eq. 30 on x_cmd).
    - ``residual_rms``: RMS of dx_g - dx_g_rest after the command has come to rest (the
      vibration and settling left over).
    - ``ringing``: ω_n, ζ of that free response of dx_g by log decrement
      (:func:`ringing`), ``None`` when it does not oscillate above 1 µm.
    """
    e = resp.x_com - resp.x_cmd
    ez = resp.x_zmp - resp.x_zmp_cmd
    tail = resp.t >= resp.command_end
    return {
        "tracking_rms": float(np.sqrt(np.mean(e**2))),
        "tracking_max": float(np.max(np.abs(e))),
        "dx_g_max": float(np.max(np.abs(resp.dx_g))),
        "dx_g_rms": float(np.sqrt(np.mean(resp.dx_g**2))),
        "zmp_error_rms": float(np.sqrt(np.mean(ez**2))),
        "zmp_error_max": float(np.max(np.abs(ez))),
        "residual_rms": (float(np.sqrt(np.mean((resp.dx_g[tail] - resp.dx_g_rest) ** 2)))
                         if tail.any() else None),
        "ringing": (ringing(resp.t[tail], resp.dx_g[tail], resp.dx_g_rest) if tail.sum() > 3
                    else None),
    }
