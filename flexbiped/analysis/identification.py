"""Identification of the Fig. 4 two-mass COG model from a natural response (Fig. 3 → eq. 5).

After the push is released the load side rings freely, M_g Δẍ + D_g Δẋ + K_g Δx = 0, so

    Δx(t) = c₀ + c₁ τ + A e^{−σ τ} cos(ω_d τ + φ),   τ = t − t_start,

with σ = ζ ω_n, ω_d = ω_n √(1 − ζ²). With the paper's M_g (30 kg): K_g = M_g ω_n² and
D_g = 2 ζ ω_n M_g = 2 σ M_g. The offset c₀ and the trend c₁ absorb a static deflection and a
slow drift (bush creep). The fit is a variable projection: (σ, ω_d) by nonlinear least squares,
the linear coefficients (c₀, c₁, A cos φ, −A sin φ) by linear least squares at each step;
the start value of ω_d comes from the zero crossings, refined on a grid, σ from the decay of
the half-cycle peaks.

Release time (the window's start) when none is given: ``x_∞`` is the median of the last 10 %
of the record; half-cycles are the stretches between crossings of ``x_∞`` (excursions below
10 % of the largest ignored); the window starts at the extremum of the half-cycle that follows
the one holding the largest excursion |x − x_∞|. A push from rest holds the response on one
side of ``x_∞`` (a step response of an underdamped oscillator does not swing back past its
start), so push, overshoot and hold form one half-cycle, and the next one is free whatever the
push's length; skipping to its extremum keeps the release instant out of the fit. Pass
``t_start`` when the record does not start at rest (e.g. a ringing before the push).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy.optimize import least_squares

from flexbiped.errors import ConfigError, FlexbipedError

#: Fewest samples a fit window may hold.
MIN_SAMPLES = 20
#: A fit explaining less of the window's variance than this is "no oscillation" (noise).
MIN_R_SQUARED = 0.5
#: Half-cycle detection ignores excursions below this fraction of the largest one.
_BAND = 0.1


@dataclass(frozen=True)
class FreeResponseFit:
    """A damped-oscillation fit and the two-mass model it implies (eq. 5).

    Attributes:
        mass: M_g [kg] assumed.
        omega_n: natural frequency ω_n [rad/s]; zeta: damping ratio ζ [-];
        omega_d: damped frequency ω_d [rad/s]; sigma: decay rate σ = ζ ω_n [1/s].
        K_g: M_g ω_n² [N/m]; D_g: 2 ζ ω_n M_g [N s/m].
        amplitude: A [unit of x]; phase: φ [rad]; offset: c₀ [unit]; trend: c₁ [unit/s].
        r_squared: 1 − SS_res/SS_tot over the window; rms_residual: RMS of the residual [unit].
        t_start, t_end: the fit window [s] (t_start is the τ = 0 of the curve).
        n_samples: samples in the window.
    """

    mass: float
    omega_n: float
    zeta: float
    omega_d: float
    sigma: float
    K_g: float
    D_g: float
    amplitude: float
    phase: float
    offset: float
    trend: float
    r_squared: float
    rms_residual: float
    t_start: float
    t_end: float
    n_samples: int

    def curve(self, t: np.ndarray) -> np.ndarray:
        """The fitted response at times ``t`` [s] (meaningful inside the window)."""
        tau = np.asarray(t, dtype=float) - self.t_start
        return (self.offset + self.trend * tau + self.amplitude * np.exp(-self.sigma * tau)
                * np.cos(self.omega_d * tau + self.phase))


def _crossings(t: np.ndarray, y: np.ndarray, band: float) -> np.ndarray:
    """Times where y changes sign between excursions beyond ±band (interpolated) [s]."""
    big = np.flatnonzero(np.abs(y) > band)
    if big.size < 2:
        return np.empty(0)
    flips = np.flatnonzero(np.sign(y[big[1:]]) != np.sign(y[big[:-1]]))
    out = []
    for i0, i1 in zip(big[flips], big[flips + 1], strict=True):
        seg = y[i0:i1 + 1]
        k = i0 + np.flatnonzero(np.sign(seg[1:]) != np.sign(seg[:-1]))  # raw sign changes
        tk = t[k] - y[k] * (t[k + 1] - t[k]) / np.where(y[k + 1] != y[k], y[k + 1] - y[k], 1)
        out.append(float(np.mean(tk)))
    return np.array(out)


def _lobe_peaks(t: np.ndarray, y: np.ndarray, cross: np.ndarray) -> list[int]:
    """Index of the largest |y| in each half-cycle between consecutive crossings."""
    edges = np.searchsorted(t, cross)
    return [int(a + np.argmax(np.abs(y[a:b]))) for a, b in zip(edges[:-1], edges[1:],
                                                                strict=True) if b > a]


def release_index(t: np.ndarray, x: np.ndarray) -> int:
    """Start of the free response by the rule of the module docstring (sample index)."""
    y = x - np.median(x[-max(len(x) // 10, 1):])
    i_max = int(np.argmax(np.abs(y)))
    cross = _crossings(t, y, _BAND * abs(y[i_max]))
    after = cross[cross > t[i_max]]
    if after.size == 0:
        raise FlexbipedError(
            f"no oscillation after the largest excursion (t = {t[i_max]:.3f} s): the response "
            "never swings back through its final value"
        )
    a = int(np.searchsorted(t, after[0]))
    b = int(np.searchsorted(t, after[1])) if after.size > 1 else len(t)
    return a + int(np.argmax(np.abs(y[a:b])))


def _basis(tau: np.ndarray, sigma: float, omega: float, trend: bool) -> np.ndarray:
    env = np.exp(-sigma * tau)
    cols = [np.ones_like(tau)] + ([tau] if trend else [])
    return np.column_stack(cols + [env * np.cos(omega * tau), env * np.sin(omega * tau)])


def _solve(tau, x, sigma, omega, trend):
    B = _basis(tau, sigma, omega, trend)
    coef = np.linalg.lstsq(B, x, rcond=None)[0]
    return coef, x - B @ coef


def fit_free_response(t: np.ndarray, x: np.ndarray, mass: float,
                      t_start: float | None = None, t_end: float | None = None,
                      trend: bool = True) -> FreeResponseFit:
    """Fit a damped oscillation to a free response and derive K_g, D_g (Fig. 4, eq. 5).

    Args:
        t: (N,) increasing sample times [s].
        x: (N,) the response, e.g. Δx_g [m] by eq. (4).
        mass: M_g [kg] (the paper's 30 kg).
        t_start: release time [s]; ``None``: chosen by :func:`release_index`.
        t_end: end of the window [s]; ``None``: the last sample.
        trend: fit a linear drift c₁ τ besides the offset.

    Raises:
        FlexbipedError: bad inputs, fewer than ``MIN_SAMPLES`` samples in the window, or no
            oscillation in it (less than one full cycle above the noise, or a fit explaining
            less than ``MIN_R_SQUARED`` of the variance).
    """
    t = np.asarray(t, dtype=float).ravel()
    x = np.asarray(x, dtype=float).ravel()
    if t.shape != x.shape:
        raise FlexbipedError(f"t and x differ in length ({t.size} vs {x.size})")
    if not (np.all(np.isfinite(t)) and np.all(np.isfinite(x))):
        raise FlexbipedError("t and x must be finite (no NaN/inf samples)")
    if t.size < MIN_SAMPLES:
        raise FlexbipedError(f"too few samples: {t.size}, need at least {MIN_SAMPLES}")
    if np.any(np.diff(t) <= 0):
        raise FlexbipedError("t must be strictly increasing")
    if not (mass > 0 and math.isfinite(mass)):
        raise FlexbipedError(f"mass must be a positive number of kg, got {mass!r}")
    i0 = release_index(t, x) if t_start is None else int(np.searchsorted(t, t_start))
    i1 = t.size if t_end is None else int(np.searchsorted(t, t_end, side="right"))
    tw, xw = t[i0:i1], x[i0:i1]
    if tw.size < MIN_SAMPLES:
        raise FlexbipedError(
            f"too few samples in the fit window [{t_start}, {t_end}] s: {tw.size}, need at "
            f"least {MIN_SAMPLES}"
        )
    tau = tw - tw[0]

    # Start values: ω_d from the half-cycle spacing, σ from the peaks' log decrement.
    y = xw - np.polyval(np.polyfit(tau, xw, 1 if trend else 0), tau)
    cross = _crossings(tau, y, _BAND * np.max(np.abs(y)))
    if cross.size < 3:
        raise FlexbipedError(
            f"no oscillation in the fit window: {cross.size} crossing(s) of the mean, need at "
            "least 3 (one full cycle)"
        )
    w0 = math.pi * (cross.size - 1) / (cross[-1] - cross[0])
    peaks = _lobe_peaks(tau, y, cross)
    s0 = 0.1 * w0
    if len(peaks) >= 2:
        s0 = max(-np.polyfit(tau[peaks], np.log(np.abs(y[peaks]) + 1e-300), 1)[0], 0.0)
    grid = np.linspace(0.6 * w0, 1.6 * w0, 41)  # crossings of a noisy signal can mislead
    w0 = float(grid[np.argmin([np.sum(_solve(tau, xw, s0, w, trend)[1] ** 2) for w in grid])])

    sol = least_squares(lambda p: _solve(tau, xw, p[0], p[1], trend)[1], [s0, w0],
                        bounds=([-w0, 0.3 * w0], [5 * w0, 3 * w0]), x_scale=[w0, w0],
                        xtol=1e-12, ftol=1e-12)
    sigma, omega_d = (float(v) for v in sol.x)
    coef, res = _solve(tau, xw, sigma, omega_d, trend)
    a, b = coef[-2], coef[-1]
    omega_n = math.hypot(omega_d, sigma)
    ss_tot = float(np.sum((xw - xw.mean()) ** 2))
    r2 = 1.0 - float(np.sum(res**2)) / ss_tot if ss_tot > 0 else 0.0
    if r2 < MIN_R_SQUARED:
        raise FlexbipedError(
            f"no oscillation in the fit window: a damped oscillation explains only "
            f"R² = {r2:.2f} of it (need {MIN_R_SQUARED})"
        )
    return FreeResponseFit(
        mass=float(mass), omega_n=omega_n, zeta=sigma / omega_n, omega_d=omega_d,
        sigma=sigma, K_g=mass * omega_n**2, D_g=2.0 * sigma * mass,
        amplitude=float(math.hypot(a, b)), phase=float(math.atan2(-b, a)),
        offset=float(coef[0]), trend=float(coef[1]) if trend else 0.0,
        r_squared=r2,
        rms_residual=float(np.sqrt(np.mean(res**2))),
        t_start=float(tw[0]), t_end=float(tw[-1]), n_samples=int(tw.size),
    )


def fit_from_csv(path: str | Path, column: str = "dx_g_est", mass: float = 30.0,
                 t_start: float | None = None, t_end: float | None = None) -> FreeResponseFit:
    """:func:`fit_free_response` on columns ``t`` and ``column`` of a CSV log (``read_csv``).

    Raises:
        ConfigError: the file or a column is missing or not numeric.
    """
    from flexbiped.log.csv_log import read_csv

    p = Path(path)
    if not p.is_file():
        raise ConfigError(f"CSV file not found: {str(p)!r}")
    try:
        cols = read_csv(p)
    except (ValueError, IndexError, UnicodeDecodeError) as err:
        raise ConfigError(f"cannot read {str(p)!r} as CSV: {err}") from None
    for name in ("t", column):
        if name not in cols:
            raise ConfigError(f"{str(p)!r} has no column {name!r}; columns: {sorted(cols)}")
        if cols[name].dtype.kind != "f":
            raise ConfigError(f"column {name!r} of {str(p)!r} is not numeric")
    return fit_free_response(cols["t"], cols[column], mass, t_start, t_end)
