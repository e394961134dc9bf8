"""Metrics of a walk (Figs. 13–14), computed from its log.

* vibration: Δx_g (true, and the laser estimate) band-passed around the ankle resonance —
  zero-phase 4th-order Butterworth band-pass (:func:`band_pass`), ``BAND_HZ`` = 0.6–1.6 Hz
  around ω_a/2π = 1.0 Hz
  (the step rate, 0.83 Hz, lies in it too: what is measured is the motion at the gait's
  fundamental and the resonance together) — its RMS over the walk, and per step cycle (from
  one single-support start to the next), with the growth = mean RMS of the last two cycles /
  mean RMS of the third and fourth, the first cycles of the regular gait (the first two
  follow the start-up: the half step, then a swing of 0.375 m; NaN with fewer than 5
  cycles — e.g. after a fall), and a linear slope per cycle;
* tracking: RMS of the true COG minus the command x_cmd, and of the encoder COG x_g minus it;
  laterally, of the true y COG minus y_cmd;
* ZMP: the estimate of Sec. V-B (eq. 30 on x_g + Δx_g, ``zmp_estimate``) against the true COP
  of the bush contact forces, RMS over the walk (where a foot touches);
* COP margin: the smallest signed distance of the true COP inside the support polygon (the
  hull of the bushes of the feet on the floor, ``analysis.support_polygon``: 0 on an edge,
  negative outside) over the walk, and the share of the periods with contact in which the COP
  sat on an edge (within 1 mm: the foot rests on two bushes, i.e. it is tipping or about to);
* lasers: the share of valid periods, and the periods in which a beam met something other
  than the floor.
"""

from __future__ import annotations

import numpy as np

from flexbiped.analysis.support_polygon import on_edge
from flexbiped.analysis.zmp_estimate import estimate_zmp, zero_phase

BAND_HZ = (0.6, 1.6)


def band_pass(t: np.ndarray, x: np.ndarray, band=BAND_HZ) -> np.ndarray:
    """Zero-phase band-pass: the squared magnitude of a 4th-order Butterworth band-pass
    (analog prototype: 1/(1 + ((f² − f₀²)/(f B))⁸), f₀ = √(f₁f₂), B = f₂ − f₁), applied in
    the frequency domain (``zmp_estimate.zero_phase``) — what a forward-backward pass gives."""
    if len(x) <= 100:
        return np.zeros_like(x)
    f1, f2 = band
    f0sq, B = f1 * f2, f2 - f1

    def gain(f):
        with np.errstate(divide="ignore"):
            u = np.where(f > 0, (f * f - f0sq) / (np.maximum(f, 1e-12) * B), np.inf)
        return 1.0 / (1.0 + u**8)

    return zero_phase(np.asarray(x, dtype=float), float(t[1] - t[0]), gain)


def _rms(x: np.ndarray) -> float:
    return float(np.sqrt(np.mean(x**2))) if len(x) else float("nan")


def _cycle_starts(t: np.ndarray, phase: np.ndarray) -> np.ndarray:
    """Times at which a single support begins."""
    single = phase == "single"
    return t[1:][single[1:] & ~single[:-1]]


def walk_metrics(cols: dict, t_start: float, t_end: float, z_g: float,
                 gravity: float = 9.81) -> dict:
    """Metrics of one walk log; the pattern runs from ``t_start`` to ``t_end`` [s]."""
    t = cols["t"]
    walking = (t >= t_start) & (t <= t_end)
    out: dict = {"band_hz": list(BAND_HZ)}
    if len(t) < 200:
        return out
    for key in ("dx_g_true", "dx_g_est"):
        bp = band_pass(t, cols[key])
        out[f"{key}_band_rms_m"] = _rms(bp[walking])
        out[f"{key}_max_abs_m"] = float(np.max(np.abs(cols[key][walking])))
        if key == "dx_g_true":
            starts = _cycle_starts(t, np.asarray(cols["phase"]))
            cycles = [_rms(bp[(t >= a) & (t < b)]) for a, b in zip(starts[:-1], starts[1:],
                                                                      strict=True)]
            out["dx_g_true_band_rms_per_cycle_m"] = cycles
            out["cycle_start_times_s"] = [float(a) for a in starts[:-1]]
            out["dx_g_true_growth"] = (float(np.mean(cycles[-2:]) / np.mean(cycles[2:4]))
                                       if len(cycles) >= 5 else float("nan"))
            out["dx_g_true_slope_m_per_cycle"] = (
                float(np.polyfit(np.arange(len(cycles)), cycles, 1)[0]) if len(cycles) >= 3
                else float("nan"))
    out["tracking_rms_true_m"] = _rms((cols["x_com_true"] - cols["x_cmd"])[walking])
    out["tracking_rms_encoder_m"] = _rms((cols["x_g"] - cols["x_cmd"])[walking])
    if "y_com_true" in cols and "y_cmd" in cols:
        out["lateral_tracking_rms_true_m"] = _rms((cols["y_com_true"] - cols["y_cmd"])[walking])
    x_zmp = estimate_zmp(t, cols["x_g"] + cols["dx_g_est"], z_g, gravity)
    cols["x_zmp_est"] = x_zmp
    cols["y_zmp_est"] = estimate_zmp(t, cols["y_g"], z_g, gravity)
    ok = walking & np.isfinite(cols["x_cop_true"])
    out["zmp_est_vs_cop_rms_m"] = _rms((x_zmp - cols["x_cop_true"])[ok])
    out["zmp_est_vs_cop_rms_y_m"] = _rms((cols["y_zmp_est"] - cols["y_cop_true"])[ok])
    margin = cols["cop_margin"][walking]
    touching = np.isfinite(margin)
    out["min_cop_margin_m"] = float(np.nanmin(margin)) if np.any(touching) else None
    out["cop_on_edge_fraction"] = (float(np.mean(on_edge(margin[touching])))
                                   if np.any(touching) else None)
    out["laser_valid_fraction"] = float(np.mean(cols["laser_valid"]))
    if "beam_hit_other" in cols:
        out["beam_hit_other_periods"] = int(np.sum(cols["beam_hit_other"]))
    return out
