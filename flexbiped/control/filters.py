"""Discrete first-order filters used at the control period (exact zero-order-hold forms)."""

from __future__ import annotations

import math

import numpy as np


class LowPass:
    """y' = g (u − y), discretised exactly for a held input: y += (1 − e^{−g dt}) (u − y).

    Args:
        cutoff: g [rad/s]. dt: period [s]. shape: shape of the signal.
    """

    def __init__(self, cutoff: float, dt: float, shape: tuple[int, ...] | int = ()):
        self.alpha = 1.0 - math.exp(-cutoff * dt)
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
    """

    def __init__(self, cutoff: float, dt: float, shape: tuple[int, ...] | int = ()):
        self.g = cutoff
        self._lp = LowPass(cutoff, dt, shape)
        self._gain = self._lp.alpha / dt
        self.v = np.zeros(shape)

    def reset(self, x) -> None:
        self._lp.reset(x)
        self.v[...] = 0.0

    def __call__(self, x):
        # Output before the state update: the filtered derivative of the held signal.
        self.v = self._gain * (x - self._lp.y)
        self._lp(x)
        return self.v
