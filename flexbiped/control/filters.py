"""Discrete first-order filters used at the control period (exact zero-order-hold forms)."""

from __future__ import annotations

import math

import numpy as np


class LowPass:
    """y' = g (u − y), discretised exactly for a held input: y += (1 − e^{−g dt}) (u − y).

    Args:
        cutoff: g [rad/s], one for all channels or one per channel (shape ``shape``).
        dt: period [s]. shape: shape of the signal.
    """

    def __init__(self, cutoff: float | np.ndarray, dt: float,
                 shape: tuple[int, ...] | int = ()):
        a = -np.expm1(-np.asarray(cutoff, dtype=float) * dt)
        self.alpha = float(a) if a.ndim == 0 else a
        self.y = np.zeros(shape)

    def reset(self, value) -> None:
        self.y[...] = value

    def __call__(self, u):
        self.y += self.alpha * (u - self.y)
        return self.y


class ScalarLowPass:
    """:class:`LowPass` for one Python float (no array overhead in the 1 kHz step)."""

    def __init__(self, cutoff: float, dt: float, y0: float = 0.0):
        self.alpha = 1.0 - math.exp(-cutoff * dt)
        self.y = y0

    def __call__(self, u: float) -> float:
        self.y += self.alpha * (u - self.y)
        return self.y


class PseudoDifferentiator:
    """Velocity from a position signal: g s/(s + g), the encoder's filtered derivative.

    Implemented as v = (α/dt) (x − x_f), x_f the low-passed position before its update and
    α = 1 − e^{−g dt} the low-pass step: then a ramp reads its exact slope (with g in place of
    α/dt it would read g dt/α times it: 1.27× at 500 rad/s and 1 ms). α/dt → g as dt → 0.

    A vector signal's velocity is written into one buffer, ``v``, which the next call
    overwrites (no allocation at 1 kHz); a scalar signal gets a new value each call.
    """

    def __init__(self, cutoff: float, dt: float, shape: tuple[int, ...] | int = ()):
        self.g = cutoff
        self._lp = LowPass(cutoff, dt, shape)
        self._gain = self._lp.alpha / dt
        self.v = np.zeros(shape)
        self._step = np.zeros(shape)

    def reset(self, x) -> None:
        self._lp.reset(x)
        if np.ndim(self.v) == 0:
            self.v = 0.0
        else:
            self.v[...] = 0.0

    def __call__(self, x):
        # Output before the state update: the filtered derivative of the held signal.
        y, v = self._lp.y, self.v
        if np.ndim(v) == 0:
            self.v = self._gain * (x - y)
            self._lp(x)
            return self.v
        np.subtract(x, y, out=v)
        np.multiply(v, self._lp.alpha, out=self._step)
        y += self._step
        v *= self._gain
        return v
