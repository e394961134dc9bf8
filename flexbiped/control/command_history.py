"""The torque each motor really applied, from the controller's own delayed command history.

A joint disturbance observer compares the torque that acted on a joint over the last period
with the acceleration it produced: d̂ = Q(s) (τ_applied − J_n s q̇), Q = g/(s + g). On a robot
whose torques reach the motors d periods after the measurement they were computed from
(``sim.sensor_delay``; a real driver: d ≥ 1), the torque that acted over [t_{k−1}, t_k) is the
command of period k − 1 − d, not the latest one.

Why it matters (the cause of the falls at 2–3 ms, measured on the walk): feeding the latest
command instead gives d̂ = Q (1 − e^{−sT}) τ_cmd/J_n + Q d, and with τ_cmd = J_n q̈_ref + J_n d̂
the observer closes a loop on itself with gain L(s) = Q(s)(1 − e^{−sT}), T = d·dt. At high
frequency |1 − e^{−jωT}| reaches 2 and for ωT ≪ 1 it is ≈ ωT, so |L| ≈ g T ω/√(g² + ω²) → g T:
with g = 600 rad/s the loop gain is 0.6 at 1 ms, 1.2 at 2 ms, 1.8 at 3 ms — the observer
itself goes unstable (Nyquist: |L| > 1 where its phase crosses −180°). With the applied
torque from this history the loop cancels exactly for J = J_n (a Smith-predictor structure):
τ_applied − J_n s q̇ = d, so d̂ = Q d and the delay only makes the compensation late (the
residual disturbance is (1 − Q e^{−sT}) d). ``tests/test_delay.py`` shows both on one joint
(PD 2500/100, 500 rad/s velocity filter, g = 600 rad/s): fed the latest command it is unstable
at 3 ms, fed this history it is stable for 1–5 ms. The controller keeps one history for the 12
joint torques and one for the 6 workspace-observer inputs (their task accelerations).

Not enough on the whole robot alone (measured on the gravity-aware 8-step walk: with this
history and main's diagonal nominal inertias the walk fell at 1, 2 and 4 ms); with the delay
design of ``control.delay_design`` (coupled nominal inertia, workspace-observer cut-offs and
the vertical-COG gain bound for the stated delay) it walks at 0–4 ms.

Usage per period: :meth:`exchange` on the observer's input buffer before the observer update.
With d = 0 it is the identity.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from flexbiped.control.fast_call import single_entry_point


@njit(cache=True)
def _exchange(ring, i, buf):  # pragma: no cover - compiled
    """Store ``buf`` in row i of the ring, advance i, load ``buf`` from the new row (the
    command of d periods before); returns the new i. One compiled call instead of three
    NumPy operations (≈ 0.3 µs against 1.3 µs per history per period, issue 14)."""
    n = buf.shape[0]
    for k in range(n):
        ring[i, k] = buf[k]
    i = (i + 1) % ring.shape[0]
    for k in range(n):
        buf[k] = ring[i, k]
    return i


@njit(cache=True)
def _exchange2(ring_a, buf_a, ring_b, buf_b, i):  # pragma: no cover - compiled
    """:func:`_exchange` on two rings of the same depth in one call."""
    _exchange(ring_b, i, buf_b)
    return _exchange(ring_a, i, buf_a)


def exchange_pair(a: AppliedTorqueHistory, buf_a: np.ndarray, b: AppliedTorqueHistory,
                  buf_b: np.ndarray) -> None:
    """``a.exchange(buf_a); b.exchange(buf_b)`` in one compiled call (the joint torques and
    the workspace-observer inputs of one controller: the same delay, exchanged every
    period, so their ring positions move together)."""
    if a.delay != b.delay or a._i != b._i:
        a.exchange(buf_a)
        b.exchange(buf_b)
    elif a.delay:
        a._i = b._i = _PAIR[0](a._ring, buf_a, b._ring, buf_b, a._i)


#: ``_exchange2`` as called: its single compiled version's entry point once the warm-up has
#: loaded it (``control.fast_call``), else the dispatcher.
_PAIR: list = [None]


class AppliedTorqueHistory:
    """Ring buffer of the last d + 1 commands (torque the observer sees, N m, actuator order).

    Args:
        delay: d [control periods], ≥ 0. n: channels (12).

    Before the first command the motors applied zero torque (as ``sim.loop``).
    """

    def __init__(self, delay: int, n: int = 12):
        if delay < 0:
            raise ValueError(f"delay must be >= 0 periods, got {delay}")
        self.delay = delay
        self._ring = np.zeros((delay + 1, n))
        self._i = 0
        if delay:  # load (or compile) the kernels now, not inside a 1 kHz period
            ring, buf = np.zeros((delay + 1, n)), np.zeros(n)
            _exchange(ring, 0, buf)
            _exchange2(ring, buf, ring.copy(), buf.copy(), 0)
            _PAIR[0] = single_entry_point(_exchange2)

    def clear(self, channels: slice, latest: np.ndarray) -> None:
        """Forget those channels' history, e.g. when their observer restarts from rest:
        zero them in the ring and in ``latest`` (the buffer :meth:`exchange` will store
        next). With d = 0 nothing is stored, and nothing changes."""
        if self.delay:
            self._ring[:, channels] = 0.0
            latest[channels] = 0.0

    def exchange(self, tau_in: np.ndarray) -> None:
        """``tau_in`` holds the command of the last period; store it and overwrite it, in
        place, with the torque that really acted over the last period (the command of d
        periods before it)."""
        if self.delay:
            self._i = _exchange(self._ring, self._i, tau_in)
