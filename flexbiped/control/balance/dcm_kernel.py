"""The compiled twin (numba) of :meth:`DcmStabilizer.update <.dcm_stabilizer.DcmStabilizer>`:
one period of both axes in one call, nothing allocated.

The same arithmetic as the Python reference, line for line (``tests/test_dcm.py`` runs both
on the same inputs and asserts equality to 1e-12). It exists for speed only: the reference
takes ≈ 4 µs a period per stabilizer in CPython, this ≈ 0.4 µs (the walker runs two: the
feedback and the load's DCM estimator).

State layout (the stabilizer's arrays, updated in place):
``f`` (2, 3): the three filter stages per axis [m];
``s`` (8, 2): rows offset, offset_vel, offset_acc, offset_jerk, offset_snap, dcm_error,
zmp_offset, clamped (1.0/0.0), columns x, y.
"""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True)
def dcm_update(f: np.ndarray, s: np.ndarray, e_x: float, e_y: float, p_x: float, p_y: float,
               box: np.ndarray, on_x: bool, on_y: bool, w: float, wf: float, a: float,
               dt: float, cp: float, k: float, max_offset: float
               ) -> None:  # pragma: no cover - compiled
    """One period; arguments as ``DcmStabilizer.update`` (deviation e, plan ZMP p, support
    box (x_lo, x_hi, y_lo, y_hi) [m], feedback on per axis) plus its constants."""
    w2 = w * w
    for i in range(2):
        e = e_x if i == 0 else e_y
        p_ref = p_x if i == 0 else p_y
        on = on_x if i == 0 else on_y
        f[i, 0] += a * (e - f[i, 0])
        f[i, 1] += a * (f[i, 0] - f[i, 1])
        f[i, 2] += a * (f[i, 1] - f[i, 2])
        f1, f2, f3 = f[i, 0], f[i, 1], f[i, 2]
        d1_1, d1_2, d1_3 = wf * (e - f1), wf * (f1 - f2), wf * (f2 - f3)
        d2_2, d2_3 = wf * (d1_1 - d1_2), wf * (d1_2 - d1_3)
        d3_3 = wf * (d2_2 - d2_3)
        eb, e1, e2, e3 = f3, d1_3, d2_3, d3_3
        xi = eb + e1 / w
        s[5, i] = xi
        lo, hi = box[2 * i] - p_ref, box[2 * i + 1] - p_ref
        dp = cp * xi
        clamped = False
        if lo > hi:
            dp, clamped = 0.0, True
        elif dp < lo or dp > hi:
            dp, clamped = min(max(dp, lo), hi), True
        s[6, i] = dp
        s[7, i] = 1.0 if clamped else 0.0
        c, v = s[0, i], s[1, i]
        if on:
            acc = w2 * (eb - dp)
            if clamped:
                jerk, snap = w2 * e1, w2 * e2
            else:
                jerk = -k * w * e1 - (w + k) * e2
                snap = -k * w * e2 - (w + k) * e3
        else:
            acc, jerk, snap = -4.0 * c - 4.0 * v, 0.0, 0.0
        v += acc * dt
        c += v * dt
        if c > max_offset or c < -max_offset:
            c = max_offset if c > 0 else -max_offset
            v = 0.0
        s[0, i], s[1, i], s[2, i], s[3, i], s[4, i] = c, v, acc, jerk, snap


@njit(cache=True)
def fill_reference(buf: np.ndarray, row: np.ndarray, s: np.ndarray
                   ) -> None:  # pragma: no cover - compiled
    """The walker's reference buffer (``LiveSample``: task 0–17, support sole 18–20, COG
    jerk 21–22, snap 23–24) from a plan row (``WalkingPattern.sample_many``: 0–20 as the
    buffer, ZMP 21–22, jerk 23–24, snap 25–26) plus the stabilizer's offsets ``s`` (rows
    offset … snap, columns x, y): COG position 3–4, velocity 9–10, acceleration 15–16."""
    for j in range(21):
        buf[j] = row[j]
    for j in range(4):
        buf[21 + j] = row[23 + j]
    for i in range(2):
        buf[3 + i] += s[0, i]
        buf[9 + i] += s[1, i]
        buf[15 + i] += s[2, i]
        buf[21 + i] += s[3, i]
        buf[23 + i] += s[4, i]


@njit(cache=True)
def dcm_pair(f_fb: np.ndarray, s_fb: np.ndarray, f_est: np.ndarray, s_est: np.ndarray,
             dev_x: float, dev_y: float, load_x: float, load_y: float, p_x: float,
             p_y: float, box: np.ndarray, on_x: bool, on_y: bool, c: np.ndarray
             ) -> None:  # pragma: no cover - compiled
    """The walker's period in one call: the feedback stabilizer on ``dev`` (feedback on per
    axis) and the load's DCM estimator on ``load`` (never active), both with the constants
    ``c`` = (ω, ω_f, a, dt, 1 + k/ω, k, max_offset) (``DcmStabilizer.constants``)."""
    dcm_update(f_fb, s_fb, dev_x, dev_y, p_x, p_y, box, on_x, on_y, c[0], c[1], c[2], c[3],
               c[4], c[5], c[6])
    dcm_update(f_est, s_est, load_x, load_y, p_x, p_y, box, False, False, c[0], c[1], c[2],
               c[3], c[4], c[5], c[6])
