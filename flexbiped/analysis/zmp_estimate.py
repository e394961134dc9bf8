"""ZMP estimated the way the paper does (Sec. V-B, Fig. 14): eq. (30) on the laser COG.

The paper differentiates x_g + Δx_g twice numerically and applies eq. (30),
x_zmp = x − (z_g/g) ẍ. Double differentiation amplifies the 50 µm laser quantization and
the encoder steps, so the signal is first low-passed. Our filter: zero phase, offline (a
post-processing of a logged run, like the paper's) — the magnitude response of a 4th-order
Butterworth low-pass at ``cutoff_hz`` (default 6 Hz, well above the 1 Hz ankle resonance and
the gait harmonics that matter), squared as a forward-backward pass would give,
1/(1 + (f/f_c)⁸), applied in the frequency domain on the signal extended by odd reflection
at both ends (no start/end transients); then second-order central differences
(``numpy.gradient``).
"""

from __future__ import annotations

import numpy as np


def zero_phase(x: np.ndarray, dt: float, gain) -> np.ndarray:
    """Filter ``x`` by a real, zero-phase gain ``gain(f [Hz]) -> array`` in the frequency
    domain, after extending it by odd reflection at both ends (length up to len(x))."""
    n = len(x)
    pad = min(n - 1, 4096)
    if pad < 2:
        return np.array(x, dtype=float)
    head = 2 * x[0] - x[pad:0:-1]
    tail = 2 * x[-1] - x[-2:-pad - 2:-1]
    ext = np.concatenate((head, x, tail))
    spec = np.fft.rfft(ext)
    spec *= gain(np.fft.rfftfreq(len(ext), dt))
    return np.fft.irfft(spec, len(ext))[pad:pad + n]


def estimate_zmp(t: np.ndarray, x: np.ndarray, z_g: float, gravity: float = 9.81,
                 cutoff_hz: float = 6.0) -> np.ndarray:
    """x_zmp [m] by eq. (30) from a sampled COG x(t) [m] (uniform t [s])."""
    dt = float(t[1] - t[0])
    xf = zero_phase(np.asarray(x, dtype=float), dt,
                    lambda f: 1.0 / (1.0 + (f / cutoff_hz) ** 8)) if len(x) > 30 else x
    acc = np.gradient(np.gradient(xf, dt), dt)
    return xf - (z_g / gravity) * acc
