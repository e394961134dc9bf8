"""The controller's loops with the sensing-to-actuation delay in them: one axis, exact discrete.

This module is the analysis the delay-tolerant design (issue 14) is derived from, and the
design itself (formula 5, :func:`design_for_delay`, run by ``Controller`` at construction). It
models one axis of the whole-body controller as the 1 kHz code runs it, with nothing
approximated except the mechanics:

- plant: a double integrator q̈ = a, a held over each period (zero-order hold), whose true
  inertia is J = J_n/μ (μ: the nominal inertia of the joint DOB over the inertia the motor
  really sees in that direction — a coupled robot has a spectrum of μ, see
  :func:`flexbiped.control.nominal_inertia.coupling_spectrum`);
- encoder velocity: ``filters.PseudoDifferentiator`` (cut-off w_v, filter F(s) = w_v/(s + w_v));
- joint DOB: ``observers.VelocityDisturbanceObserver`` (cut-off g, Q(s) = g/(s + g)) fed from
  ``command_history.AppliedTorqueHistory`` (the command of d periods earlier);
- workspace observer (cut-off g_w) on the same axis, fed the applied task acceleration;
- task PD K_p, K_v on the measured position and the filtered velocity (eq. 22/23 with the
  robust gains), optionally on the state predicted over the delay (``predict``);
- the delay: the command computed from the measurement of period k acts over
  [t_{k+d}, t_{k+d+1}) (``sim.loop``).

:func:`closed_loop_matrix` builds the state-transition matrix of that loop exactly (by
applying one period of the loop to the unit vectors of its state: the loop is linear);
:func:`worst_mode` returns the least damped closed-loop mode. ``tests/test_delay_design.py``
checks the matrix against the controller's own classes run in a loop, and the continuous
formulas below against python-control with a Padé delay.

Formulas (continuous; T = (d + ½) periods, the delay plus half a period of hold,
:func:`loop_delay`):

1. **Joint DOB self-loop.** With the applied torque from the history, the observer closes a
   loop on its own estimate with gain L(s) = Q(s) (1 − μ F(s)) e^{−sT} (see
   ``command_history``). For 0 < μ ≤ 1, |1 − μF(jω)| ≤ 1 and |Q| < 1 for ω > 0, so |L| < 1:
   **stable for any delay** (small gain). For μ > 1, L(0) = 1 − μ and the phase of F and the
   delay rotate it: with μ ≈ 3 (the diagonal nominal inertias on the hip pairs, measured:
   spectrum of diag(J_n)(M⁻¹)_aa from 0.47 to 2.99) the loop oscillates at ~50–60 Hz at 4 ms
   (the walk: hip roll and pitch at 58.7 Hz, ±250 N m, in the first second of standing).
   Design rule: J_n ≤ the inertia the motor sees in every direction (μ ≤ 1).
2. **The DOB-closed joint is an acceleration source only below ω_a = μ g / (1 + g T).**
   P_a(s) = μ e^{−sT} / (1 − L(s)); for small s and small μ, 1 − Q e^{−sT} ≈ s (1 + gT)/(s + g),
   so P_a ≈ μ (s + g) e^{−sT} / (s (1 + g T)): an integrator of gain ω_a below g. Raising g
   does not help beyond μ/T. On the single support, the coupled inertia the support knee sees
   with the sole on the floor is 6.5× what it sees free (μ = 0.155 for the free inertia;
   0.015 for the ankle roll): ω_a ≈ 93/(1 + 600 T) rad/s — 69 rad/s at d = 0, 49 at 1 ms,
   25 at 4 ms, against a task crossover of ≈ 100 rad/s. This is **the 4–14 Hz ringing** of the
   knee and hip pitch at 4 ms: the exact discrete model gives 11 Hz (ζ < 0) for μ = 0.155,
   d = 4 with Table I gains; the walk rang at ≈ 10 Hz in the support knee, growing
   e-fold every ≈ 0.13 s from the first single support.
3. **Task PD with delay and the velocity filter.** L_pd(s) = (K_p + K_v s F(s)) e^{−sT}/s²;
   with K_p = ω_n², K_v = 2ω_n the crossover is ω_c ≈ 2.1 ω_n (105 rad/s for 2500/100) and
   the phase margin PM = atan(K_v ω_c/K_p) − ω_c T − atan(ω_c/w_v) (:func:`pd_margin`):
   ≈ 64° − 6.0°/ms·T → 45° needs T < ≈ 3.4 ms even on an ideal acceleration source.
4. **Workspace observer.** On top of a non-ideal P_a it is a second disturbance loop on the
   same axis; with the delay it is the least damped element of the exact model at g_w = 100
   (at 4 ms, μ = 1: ζ = −0.02 with it, 0.10 at g_w = 30).

5. **The design (what the controller runs, :func:`design_for_delay`).** Three choices, each
   stated for the design delay d (``controller.design_delay``, else the loop's
   ``sim.sensor_delay``):

   a. *Nominal inertia* J_n = ((M⁻¹)_aa)⁻¹, the coupled 12×12 inertia of the free-floating
      rigid model (``nominal_inertia.coupled_inertia``). Every contact only adds inertia, so
      μ ≤ 1 in every direction in every contact state (flat foot, a foot rocking on an
      edge, a foot in the air): by formula 1 the joint DOBs are stable for any delay. A
      floor-aware nominal (the sole's translation held) raises μ in the knee direction to
      ≈ 1 but reaches μ = 1.6 (a lateral edge) to 4.7 (the heel line) when the foot rocks —
      which the feet of this walk do, on two bushes for much of each step — and rang at
      60–80 Hz at 4 ms; a frequency-split nominal (floor inertia below 30 rad/s, free above)
      rang at 30 Hz in the first double stance. Measured, not adopted.
   b. *Per task direction i* (swing x, y, z; COG x, y, z) the coupling
      μ_i = (J Λ J_n J⁺)_ii (``nominal_inertia.task_coupling``: the task acceleration the robot
      makes per commanded one, sole translation held, the smaller of the two supports):
      swing 0.86, 0.59, 0.97; COG 1.00, 1.00, **0.16** — only the vertical COG task meets
      the heavy support knee. The loop of direction i is the axis loop above with
      μ ∈ [μ_i, 1] (1: the foot rocking or lifting, the truth tends to the free inertia).
   c. *Workspace-observer cut-off* g_w,i (:func:`workspace_observer_design`): the largest in
      [30, 100] rad/s (Table I's g_g down to formula 4's best at 4 ms) at which Table I's
      gains (ω_n = 50) keep every mode of the exact discrete axis loop damped by ζ ≥ 0.02
      for μ ∈ [μ_i, 1]; where none does, 30 rad/s. *Gain bound* ω_i
      (:func:`stance_gain_bound`): the largest ω_n ≤ 50 rad/s with ζ ≥ 0.02 on that loop;
      the direction's PD gains are capped elementwise at K_p ≤ ω_i², K_v ≤ 2ω_i
      (:func:`cap_pd_gains`: the soft x gains of ``paper`` and ``gravity-aware`` stay as
      designed). The null-space posture gains are not bounded (measured: not needed).

   The numbers (g from formula 6: 600 rad/s except 1500 at d = 1; w_v = 500 rad/s;
   ``tests/test_delay_design.py`` recomputes them):

   ====  ===============  ==============  ===========================
   d     g_w  x, y (swing)  g_w  COG z       ω bound COG z (K_p, K_v)
   ====  ===============  ==============  ===========================
   0     100              72              50 (Table I: 2500, 100)
   1     100              36              50 (Table I; g = 1500, formula 6)
   2     100              30              27.9 (779, 56)
   3     88               30              20.2 (408, 40)
   4     64               30              15.6 (243, 31)
   ====  ===============  ==============  ===========================

   (With g = 600 at d = 1, as before formula 6: 30 rad/s and 42.6 (1816, 85).)
   Every other direction keeps Table I's gains at 0–4 ms. Measured on the gravity-aware
   8-step walk (``flexbiped walk --controller gravity-aware --sensor-delay D``): no fall, no
   saturated period, travel 1.710 / 1.710 / 1.714 / 1.725 m of 1.75 m, Δx_g band RMS
   5.45 / 5.37 / 4.36 / 4.36 mm for D = 0 / 1 / 2 / 4 ms (1 ms: with formula 6); main
   before this design: 1.703 m, 5.52 mm at 0, a fall at 1 (8.1 s), 2 (3.6 s) and 4 ms
   (3.0 s). The
   one-axis model is conservative by ≈ 1.3× in ω (the 4 ms walk also walked with ω = 17,
   and ω = 20 before the pattern's lateral amplitude changed), and not a guarantee: at 4 ms
   the walk no longer tolerates ankle stiffness ×0.8 or ×1.2, and 5 ms falls; the final
   double stance sways at ≈ 4 Hz, less damped with a delay — the closed chain through the
   floor (the front foot's y, z task couplings are 0 there) is outside this one-axis model;
   formula 6 is what restores most of its damping at 1 ms.

6. **The joint-DOB cut-off for the delay** (:func:`joint_dob_design`). By formula 2 the
   DOB-closed joint is an acceleration source only below ω_a = μ g/(1 + g T) = μ/(1/g + T):
   the delay adds to the observer's own lag 1/g. The zero-delay design (g_0 = 600 rad/s,
   ``controller.joint_dob_cutoff``) has the lag 1/g_0 + ½ dt; with d periods of delay the
   same lag needs 1/g = 1/g_0 − d·dt, i.e. **g = 1/(1/g_0 − d dt)**: 1500 rad/s at d = 1
   (1 kHz). That is done where it is reachable with a discrete first-order observer that
   still behaves as its continuous Q(s) — g ≤ ω_N/2 = π/(2 dt) = 1571 rad/s; beyond (d ≥ 2
   at 1 kHz: d·dt ≥ 1/g_0) no cut-off restores the lag, and g_0 is kept (measured: 1500 at
   4 ms fell at 6.4 s of the walk). With μ ≤ 1 (5a) the DOBs stay stable for any g
   (formula 1). What it bought at d = 1 (``flexbiped walk --controller gravity-aware``,
   1 ms; g = 600 → 1500): the final double stance's COP range over the last 1 s 84 →
   31 mm (16 mm at 0 delay) and its COG sway 1.86 → 0.61 mm peak to peak, both decaying
   within ≈ 1 s; after the ladder's safe stop (``--fault lasers@5 --fault imu@7``) the COG
   8.4 → 0.32 mm peak to peak (0.29 at 0 delay); the 20 N push at k_θ × 0.9 (1 s after the
   release) fell at 2.0 s, now stands.

   *The cause it removes* (the final double stance, feet 0.25 m apart): the body pitches on
   both hinges at ≈ 4 Hz and the load swings between the feet (±21 N). The loop: the rigid
   model sees the front sole rise by x_f Δθ_L (x_f = 0.25 m; measured 0.224 mm against
   0.25 × 0.87 mrad, in phase), the front foot's z law (23) with its workspace observer
   pushes it down — on a foot the floor holds, that observer integrates the blocked
   command into force — which pitches the body back. The front foot's z direction in double
   support is a direction of small μ (the floor holds it; measured: 10–20 % of an injected
   z acceleration is realised at 4 Hz), so by formula 2 its acceleration bandwidth is cut by
   the delay: measured by injecting a sine into that z command in the final stance, its
   loop gain at the −180° crossing (≈ 4.3 Hz) is 0.90 at d = 0 and 0.95 at d = 1 (gain
   margin 1.12 → 1.06), 85 % of it the workspace observer's; the sensitivity peak ≈ 9–10.
   Lower front-foot z damping in double support (K_v 14.1 → 3–7) also quiets it at
   0–2 ms but falls at 4 ms (4.4–4.8 s): not adopted.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class AxisLoop:
    """One axis of the controller (module docstring).

    Attributes:
        delay: d [control periods]. mu: J_n / J (nominal over true inertia).
        joint_dob_cutoff: g [rad/s]. velocity_filter_cutoff: w_v [rad/s].
        workspace_observer_cutoff: g_w [rad/s] (0: no workspace observer).
        Kp, Kv: task PD gains [1/s², 1/s]. dt: control period [s].
        predict: the PD acts on the state predicted d periods ahead from the in-flight task
            accelerations (a Smith predictor of the outer loop).
    """

    delay: int = 0
    mu: float = 1.0
    joint_dob_cutoff: float = 600.0
    velocity_filter_cutoff: float = 500.0
    workspace_observer_cutoff: float = 100.0
    Kp: float = 2500.0
    Kv: float = 100.0
    dt: float = 0.001
    predict: bool = False


def _observer_constants(g: float, dt: float) -> tuple[float, float]:
    """(α, c) of ``VelocityDisturbanceObserver``: α = 1 − e^{−g dt}, c = (e^{g dt} − 1)/dt."""
    return -math.expm1(-g * dt), math.expm1(g * dt) / dt


def state_size(loop: AxisLoop) -> int:
    """[q, q̇, velocity-filter state, DOB state, WOB state, d + 1 past commands, d + 1 past
    task accelerations]."""
    return 5 + 2 * (loop.delay + 1)


def period(loop: AxisLoop, s: np.ndarray) -> np.ndarray:
    """One control period of the loop from state ``s`` (reference zero); the next state.

    Order as ``Controller.step``: encoder → velocity filter → observers fed the history →
    PD (+ WOB estimate) → command (+ DOB estimate) → motors (d periods late) → physics."""
    d, dt, mu = loop.delay, loop.dt, loop.mu
    av = -math.expm1(-loop.velocity_filter_cutoff * dt)
    ag, cg = _observer_constants(loop.joint_dob_cutoff, dt)
    gw = loop.workspace_observer_cutoff
    aw, cw = _observer_constants(gw, dt) if gw > 0 else (0.0, 0.0)
    nb = d + 1
    q, v, yv, yd, yw = s[:5]
    cmd = list(s[5:5 + nb])  # commands of periods k−1 … k−1−d (accel units, τ/J_n)
    acc = list(s[5 + nb:5 + 2 * nb])  # task accelerations of the same periods
    vh = av / dt * (q - yv)
    yv = yv + av * (q - yv)
    yd = yd + ag * (cmd[d] + cg * vh - yd)  # the command that acted over the last period
    d_joint = yd - cg * vh
    if gw > 0:
        yw = yw + aw * (acc[d] + cw * vh - yw)
        d_task = yw - cw * vh
    else:
        d_task = 0.0
    qp, vp = q, vh
    if loop.predict and d:
        qp = q + d * dt * vh + dt * dt * sum((j + 0.5) * acc[j] for j in range(d))
        vp = vh + dt * sum(acc[:d])
    a_task = -loop.Kp * qp - loop.Kv * vp + d_task
    c = a_task + d_joint
    cmd = [c] + cmd[:-1]
    acc = [a_task] + acc[:-1]
    a = mu * cmd[d]  # the command of period k − d, on the true inertia
    q, v = q + v * dt + 0.5 * a * dt * dt, v + a * dt
    return np.array([q, v, yv, yd, yw, *cmd, *acc])


def closed_loop_matrix(loop: AxisLoop) -> np.ndarray:
    """The loop's state-transition matrix (exact: the loop is linear in its state)."""
    n = state_size(loop)
    return np.column_stack([period(loop, e) for e in np.eye(n)])


def worst_mode(loop: AxisLoop) -> tuple[float, float, float]:
    """(spectral radius, damping ratio, frequency [Hz]) of the least damped closed-loop mode
    (modes at the origin, pure delays, are left out). ζ < 0: unstable."""
    ev = np.linalg.eigvals(closed_loop_matrix(loop))
    ev = ev[np.abs(ev) > 1e-6]
    s = np.log(ev.astype(complex)) / loop.dt
    mag = np.abs(s)
    zeta = np.where(mag > 0, -s.real / np.where(mag > 0, mag, 1.0), 0.0)  # z = 1: marginal
    i = int(np.argmin(zeta))
    return float(np.abs(ev).max()), float(zeta[i]), float(abs(s[i].imag) / (2 * math.pi))


def loop_delay(delay_periods: int, dt: float) -> float:
    """T [s] of the formulas: d periods and ½ period of zero-order hold."""
    return (delay_periods + 0.5) * dt


def dob_loop_gain(omega: np.ndarray, mu: float, g: float, w_v: float, T: float) -> np.ndarray:
    """L(jω) = Q (1 − μ F) e^{−jωT} of formula 1 (continuous)."""
    s = 1j * np.asarray(omega, dtype=float)
    return g / (s + g) * (1.0 - mu * w_v / (s + w_v)) * np.exp(-s * T)


def acceleration_source_bandwidth(mu: float, g: float, T: float) -> float:
    """ω_a = μ g / (1 + g T) [rad/s] of formula 2."""
    return mu * g / (1.0 + g * T)


def pd_margin(Kp: float, Kv: float, T: float, w_v: float) -> tuple[float, float]:
    """(crossover ω_c [rad/s], phase margin [deg]) of L = (K_p + K_v s F) e^{−sT}/s² with
    F = w_v/(s + w_v) (formula 3). The crossover by bisection on |L| = 1 (|L| falls
    monotonically for these PD gains)."""
    def mag(w: float) -> float:
        s = 1j * w
        return abs((Kp + Kv * s * w_v / (s + w_v)) / s ** 2)

    lo, hi = 1e-3, 1e5
    for _ in range(200):
        mid = math.sqrt(lo * hi)
        lo, hi = (mid, hi) if mag(mid) > 1.0 else (lo, mid)
    w = math.sqrt(lo * hi)
    s = 1j * w
    phase = np.angle((Kp + Kv * s * w_v / (s + w_v)) / s ** 2) - w * T
    return w, math.degrees(phase) + 180.0


#: Natural frequency [rad/s] of Table I's task PD gains (K_p = 2500, K_v = 100 = 2·50).
TABLE_I_OMEGA = 50.0


def coupling_grid(mu_min: float, n: int = 7) -> np.ndarray:
    """μ from ``mu_min`` to 1, geometric: the directions a stance task may load (formula 5)."""
    return np.geomspace(mu_min, 1.0, n)


def stance_damping(omega_n: float, delay: int, mu_min: float, joint_dob_cutoff: float,
                   velocity_filter_cutoff: float, workspace_observer_cutoff: float,
                   dt: float = 0.001) -> float:
    """Worst damping ratio of the exact discrete axis loop (:func:`worst_mode`) with the PD
    K_p = ω_n², K_v = 2ω_n, over μ ∈ [μ_min, 1] (:func:`coupling_grid`)."""
    return min(worst_mode(AxisLoop(
        delay=delay, mu=float(mu), joint_dob_cutoff=joint_dob_cutoff,
        velocity_filter_cutoff=velocity_filter_cutoff,
        workspace_observer_cutoff=workspace_observer_cutoff, Kp=omega_n ** 2,
        Kv=2.0 * omega_n, dt=dt))[1] for mu in coupling_grid(mu_min))


def stance_gain_bound(delay: int, mu_min: float, joint_dob_cutoff: float,
                      velocity_filter_cutoff: float, workspace_observer_cutoff: float,
                      dt: float = 0.001, zeta_min: float = 0.02,
                      omega_max: float = TABLE_I_OMEGA) -> float:
    """The largest ω_n ≤ ``omega_max`` [rad/s] whose PD (K_p = ω_n², K_v = 2ω_n) keeps every
    mode of the exact discrete axis loop damped by at least ``zeta_min`` for all μ in
    [μ_min, 1] at ``delay`` periods (formula 5); bisection, the damping falls with ω_n."""
    args = (delay, mu_min, joint_dob_cutoff, velocity_filter_cutoff,
            workspace_observer_cutoff, dt)
    if stance_damping(omega_max, *args) >= zeta_min:
        return omega_max
    lo, hi = 1.0, omega_max
    if stance_damping(lo, *args) < zeta_min:
        return lo
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if stance_damping(mid, *args) >= zeta_min else (lo, mid)
    return lo


#: Range of the designed workspace-observer cut-off [rad/s]: Table I's g_g down to the value
#: formula 4 found best damped at 4 ms.
WORKSPACE_OBSERVER_RANGE = (30.0, 100.0)


def workspace_observer_design(delay: int, mu_min: float, joint_dob_cutoff: float,
                              velocity_filter_cutoff: float, dt: float = 0.001,
                              zeta_min: float = 0.02) -> float:
    """g_w [rad/s] (formula 5): the largest cut-off in :data:`WORKSPACE_OBSERVER_RANGE` at
    which Table I's task gains (ω_n = 50) keep every mode of the axis loop damped by
    ``zeta_min`` for μ in [μ_min, 1]; where no cut-off in the range does (a delay), the
    lowest, which leaves the most room for the task gains (the damping falls with g_w)."""
    lo, hi = WORKSPACE_OBSERVER_RANGE

    def ok(g_w: float) -> bool:
        return stance_damping(TABLE_I_OMEGA, delay, mu_min, joint_dob_cutoff,
                              velocity_filter_cutoff, g_w, dt) >= zeta_min

    if ok(hi):
        return hi
    if not ok(lo):
        return lo
    for _ in range(30):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if ok(mid) else (lo, mid)
    return lo


def cap_pd_gains(K_p: np.ndarray, K_v: np.ndarray, omega_n: float
                 ) -> tuple[np.ndarray, np.ndarray]:
    """Elementwise K_p ≤ ω_n², K_v ≤ 2ω_n (formula 5): gains already below the bound (the
    soft x gains of the paper and gravity-aware sets) are kept as designed."""
    return (np.minimum(np.asarray(K_p, dtype=float), omega_n ** 2),
            np.minimum(np.asarray(K_v, dtype=float), 2.0 * omega_n))


#: The zero-delay joint-DOB cut-off of formula 6 [rad/s] when the Config gives none.
JOINT_DOB_ZERO_DELAY = 600.0


def joint_dob_design(delay: int, dt: float, g0: float) -> float:
    """Formula 6: the joint-DOB cut-off g [rad/s] whose lag 1/g plus the d-period delay
    equals the zero-delay design's 1/g_0, g = 1/(1/g_0 − d dt), where that is at most
    π/(2 dt) (a discrete first-order observer still close to Q(s)); else g_0."""
    rest = 1.0 / g0 - delay * dt
    if delay <= 0 or rest <= 0.0:
        return g0
    g = 1.0 / rest
    return g if g <= math.pi / (2.0 * dt) else g0


@dataclass(frozen=True)
class DelayDesign:
    """What the controller was designed for and what the design gave (formula 5), per task
    direction [swing x, y, z; COG x, y, z].

    Attributes:
        delay: d [control periods] the design is for (``controller.design_delay``, else the
            loop's ``sim.sensor_delay``). loop_delay: T = (d + ½) dt [s].
        mu: (6,) the task couplings μ_i (``nominal_inertia.task_coupling``, the smaller of
            the two supports, at most 1).
        workspace_observer_cutoff: (6,) g_w,i [rad/s]: ``controller.workspace_observer_cutoff``
            or, when that is None, :func:`workspace_observer_design`.
        omega_n: (6,) the task-gain bounds [rad/s] (:func:`stance_gain_bound`).
        zeta: (6,) the axis loop's worst damping ratio at ``omega_n``.
        acceleration_bandwidth: (6,) ω_a = μ g/(1 + gT) [rad/s] (formula 2).
        joint_dob_cutoff: g [rad/s] of the 12 joint DOBs (formula 6, or
            ``controller.joint_dob_cutoff`` as given with ``delay_aware_dob`` off).
    """

    delay: int
    loop_delay: float
    mu: np.ndarray
    workspace_observer_cutoff: np.ndarray
    omega_n: np.ndarray
    zeta: np.ndarray
    acceleration_bandwidth: np.ndarray
    joint_dob_cutoff: float = JOINT_DOB_ZERO_DELAY

    def as_dict(self) -> dict:
        return {k: (v.tolist() if isinstance(v, np.ndarray) else v)
                for k, v in self.__dict__.items()}


def design_for_delay(cfg, model, q: np.ndarray, J_n: np.ndarray) -> DelayDesign:
    """The delay design of ``cfg.controller`` on the controller's own rigid ``model``.

    Args:
        cfg: the Config (controller cut-offs and weights, ``design_delay`` or
            ``sim.sensor_delay``).
        model, q: the controller's rigid model and its design posture (actuator order) [rad].
        J_n: (12, 12) or (12,) the joint DOBs' nominal inertia [kg m²].

    Raises:
        ConfigError: a design delay that is not a whole number of control periods.
    """
    from flexbiped.control.nominal_inertia import task_coupling
    from flexbiped.errors import ConfigError

    c, dt = cfg.controller, cfg.sim.control_period
    delay_s = cfg.sim.delay_seconds if c.design_delay is None else c.design_delay
    d = int(round(delay_s / dt))
    if abs(delay_s / dt - d) > 1e-9:
        raise ConfigError(f"controller.design_delay ({delay_s}) must be a multiple of the "
                          f"control period ({dt})")
    w_inv = 1.0 / np.asarray(c.weights, dtype=float)
    mu = np.minimum(1.0, np.minimum(*(task_coupling(model, q, J_n, w_inv, side)
                                      for side in ("right", "left"))))
    mu = np.maximum(mu, 1e-3)
    g = joint_dob_design(d, dt, c.joint_dob_cutoff) if c.delay_aware_dob else \
        c.joint_dob_cutoff
    w_v = c.velocity_filter_cutoff
    if c.workspace_observer_cutoff is None:
        g_w = np.array([workspace_observer_design(d, float(m), g, w_v, dt) for m in mu])
    else:
        g_w = np.full(6, float(c.workspace_observer_cutoff))
    omega = np.array([stance_gain_bound(d, float(m), g, w_v, float(gw), dt)
                      for m, gw in zip(mu, g_w, strict=True)])
    zeta = np.array([stance_damping(float(o), d, float(m), g, w_v, float(gw), dt)
                     for o, m, gw in zip(omega, mu, g_w, strict=True)])
    T = loop_delay(d, dt)
    return DelayDesign(d, T, mu, g_w, omega, zeta,
                       np.array([acceleration_source_bandwidth(float(m), g, T) for m in mu]),
                       float(g))
