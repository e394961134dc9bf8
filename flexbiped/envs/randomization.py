"""Per-episode randomisation: the flexible ankle's stiffness and the laser faults.

At every ``reset`` the environment draws, from its seeded ``np_random``, one value per
randomised parameter uniformly in its range and applies them with
``flexbiped.params.with_overrides`` to the base config (so the world changes, never the
controller's belief, as everywhere in flexbiped). A value given in ``reset(options=…)``
replaces the draw. The sensor noise stream gets its own seed drawn the same way
(``sim.seed``), so ``reset(seed=s)`` reproduces an episode exactly.

Parameters (option key → config key, default range):

* ``ankle_stiffness_scale`` → ``robot.ankle_stiffness_scale``: (0.7, 1.3), the simulated
  k_θ only (model mismatch of ±30 %);
* ``laser_noise`` → ``sensors.laser.noise``: (0, 1e-4) m, Gaussian σ per reading (twice the
  LK-500's 50 µm resolution at most);
* ``laser_dropout`` → ``sensors.laser.dropout``: (0, 0.05), probability that a reading is lost.

``ranges=None`` (or ``randomize=False`` in the env) keeps the base config's values.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from flexbiped.errors import ConfigError
from flexbiped.params import Config, with_overrides

#: option key → dotted config key
KEYS: dict[str, str] = {
    "ankle_stiffness_scale": "robot.ankle_stiffness_scale",
    "laser_noise": "sensors.laser.noise",
    "laser_dropout": "sensors.laser.dropout",
}
DEFAULT_RANGES: dict[str, tuple[float, float]] = {
    "ankle_stiffness_scale": (0.7, 1.3),
    "laser_noise": (0.0, 1e-4),
    "laser_dropout": (0.0, 0.05),
}


def check_ranges(ranges: Mapping[str, tuple[float, float]]) -> dict[str, tuple[float, float]]:
    """Refuse unknown keys and empty ranges (one line naming them)."""
    out = {}
    for k, r in ranges.items():
        if k not in KEYS:
            raise ConfigError(f"cannot randomise {k!r}: one of {', '.join(KEYS)}")
        lo, hi = (float(v) for v in r)
        if not lo <= hi:
            raise ConfigError(f"range of {k!r} must have low ≤ high, got {r!r}")
        out[k] = (lo, hi)
    return out


def episode_config(base: Config, rng: np.random.Generator,
                   ranges: Mapping[str, tuple[float, float]] | None,
                   options: Mapping | None) -> tuple[Config, dict[str, float]]:
    """The episode's config and the values it drew or was given (``info`` at reset).

    Draw order is fixed (the keys of :data:`KEYS`, then the sensor seed), so one seed gives
    one episode whatever the options replace.
    """
    options = dict(options or {})
    unknown = set(options) - set(KEYS)
    if unknown:
        raise ConfigError(f"unknown reset option(s) {sorted(unknown)}: use {', '.join(KEYS)}")
    values: dict[str, float] = {}
    for k in KEYS:
        draw = None
        if ranges and k in ranges:
            lo, hi = ranges[k]
            draw = float(rng.uniform(lo, hi))
        v = options.get(k, draw)
        if v is not None:
            values[k] = float(v)
    seed = int(rng.integers(0, 2**31 - 1))
    cfg = with_overrides(base, {**{KEYS[k]: v for k, v in values.items()}, "sim.seed": seed})
    values["sensor_seed"] = seed
    return cfg, values
