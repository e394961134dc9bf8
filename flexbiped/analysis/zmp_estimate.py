"""ZMP estimated the way the paper does (Sec. V-B, Fig. 14): eq. (30) on the laser COG.

The paper differentiates x_g + Δx_g twice numerically and applies eq. (30),
x_zmp = x − (z_g/g) ẍ. Double differentiation amplifies the 50 µm laser quantization and
the encoder steps, so the signal is first low-passed. Our filter: a 4th-order Butterworth
low-pass at ``cutoff_hz`` (default 6 Hz, well above the 1 Hz ankle resonance and the gait's
harmonics that matter) applied forward and backward (``scipy.signal.sosfiltfilt``: zero
phase, offline — as a post-processing of a logged run, like the paper's), then second-order
central differences (``numpy.gradient``).
"""

from __future__ import annotations

import numpy as np


def estimate_zmp(t: np.ndarray, x: np.ndarray, z_g: float, gravity: float = 9.81,
                 cutoff_hz: float = 6.0) -> np.ndarray:
    """x_zmp [m] by eq. (30) from a sampled COG x(t) [m] (uniform t [s])."""
    from scipy.signal import butter, sosfiltfilt

    dt = float(t[1] - t[0])
    sos = butter(4, cutoff_hz, fs=1.0 / dt, output="sos")
    xf = sosfiltfilt(sos, x) if len(x) > 30 else x
    acc = np.gradient(np.gradient(xf, dt), dt)
    return xf - (z_g / gravity) * acc
