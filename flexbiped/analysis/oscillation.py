"""Oscillation metrics of a response after a release (push experiments, Figs. 3 and 12).

All take a time vector t [s], a signal x, and the release time t0 [s]. The final value x_f is
the mean of x over the last second of the record. Definitions:

* settling time: time after t0 of the last sample outside x_f ± band (0 if none);
* crossings: sign changes of x − x_f after t0, counted with a hysteresis of ``band`` (a
  crossing is counted when the signal goes from beyond −band to beyond +band or back);
* overshoots: extrema of x − x_f beyond ``band`` on the far side of the first excursion;
* residual RMS: RMS of x − x_f over [t0 + 1, t0 + 5] s;
* damping ratio: from the logarithmic decrement of successive same-sign peaks of x − x_f
  that exceed ``band`` (NaN with fewer than 3 such peaks), ζ = δ/√(4π² + δ²).
"""

from __future__ import annotations

import math

import numpy as np


def final_value(t: np.ndarray, x: np.ndarray) -> float:
    return float(np.mean(x[t >= t[-1] - 1.0]))


def settling_time(t, x, t0: float, band: float, xf: float | None = None) -> float:
    xf = final_value(t, x) if xf is None else xf
    m = t >= t0
    out = np.nonzero(np.abs(x[m] - xf) > band)[0]
    return 0.0 if len(out) == 0 else float(t[m][out[-1]] - t0)


def crossings(t, x, t0: float, band: float, xf: float | None = None) -> int:
    xf = final_value(t, x) if xf is None else xf
    e = x[t >= t0] - xf
    state, n = 0, 0
    for v in e:
        s = 1 if v > band else (-1 if v < -band else 0)
        if s != 0 and s != state:
            if state != 0:
                n += 1
            state = s
    return n


def _peaks(e: np.ndarray, band: float) -> list[tuple[int, float]]:
    """Extrema of e between hysteresis crossings: one (index, value) per lobe beyond band."""
    out: list[tuple[int, float]] = []
    state, best_i, best_v = 0, -1, 0.0
    for i, v in enumerate(e):
        s = 1 if v > band else (-1 if v < -band else 0)
        if s != 0 and s != state:
            if state != 0:
                out.append((best_i, best_v))
            state, best_i, best_v = s, i, v
        elif s == state and s != 0 and abs(v) > abs(best_v):
            best_i, best_v = i, v
    if state != 0:
        out.append((best_i, best_v))
    return out


def overshoots(t, x, t0: float, band: float, xf: float | None = None) -> int:
    xf = final_value(t, x) if xf is None else xf
    lobes = _peaks(x[t >= t0] - xf, band)
    return sum(1 for _, v in lobes[1:] if np.sign(v) != np.sign(lobes[0][1])) if lobes else 0


def residual_rms(t, x, t0: float, xf: float | None = None, window=(1.0, 5.0)) -> float:
    xf = final_value(t, x) if xf is None else xf
    m = (t >= t0 + window[0]) & (t <= t0 + window[1])
    return float(np.sqrt(np.mean((x[m] - xf) ** 2))) if np.any(m) else float("nan")


def damping_ratio(t, x, t0: float, band: float, xf: float | None = None) -> tuple[float, float]:
    """(ζ, ω_d [rad/s]) from same-sign peaks; NaNs with fewer than 3 lobes."""
    xf = final_value(t, x) if xf is None else xf
    m = t >= t0
    lobes = _peaks(x[m] - xf, band)
    if len(lobes) < 3:
        return float("nan"), float("nan")
    tm = t[m]
    v = np.array([abs(b) for _, b in lobes])
    ti = np.array([tm[i] for i, _ in lobes])
    delta = float(np.mean(np.log(v[:-2] / v[2:])))  # same-sign peaks are two lobes apart
    period = float(np.mean(ti[2:] - ti[:-2]))
    return delta / math.sqrt(4 * math.pi**2 + delta**2), 2 * math.pi / period


def push_metrics(t, x, t0: float, band: float = 1e-3) -> dict[str, float]:
    """The metrics above for the push experiment, with the band [m] they used."""
    xf = final_value(t, x)
    zeta, wd = damping_ratio(t, x, t0, band, xf)
    after = t >= t0
    return {
        "band_m": band,
        "final_value_m": xf,
        "peak_excursion_m": float(np.max(np.abs(x[after] - xf))),
        "settling_time_s": settling_time(t, x, t0, band, xf),
        "crossings": crossings(t, x, t0, band, xf),
        "overshoots": overshoots(t, x, t0, band, xf),
        "residual_rms_m": residual_rms(t, x, t0, xf),
        "damping_ratio": zeta,
        "damped_frequency_rad_s": wd,
    }
