"""The COG gain sets of Table I: ``robust``, ``paper`` (eq. 29 exactly) and ``gravity-aware``.

Only the x axis carries the reaction-force feedback (21); y and z keep the robust PD gains in
every set (Table I).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from flexbiped.control.resonance_ratio import CogGains, gravity_aware_design, paper_design
from flexbiped.errors import ConfigError
from flexbiped.params import GAIN_SETS, Config


@dataclass(frozen=True)
class GainSet:
    """COG gains of eq. (22).

    Attributes:
        name: ``robust``, ``paper`` or ``gravity-aware``.
        K_gp: diagonal of K_gp [1/s²], shape (3,), x, y, z.
        K_gv: diagonal of K_gv [1/s], shape (3,).
        K_r: reaction-force gain [1/kg] (x axis only).
    """

    name: str
    K_gp: np.ndarray
    K_gv: np.ndarray
    K_r: float

    @property
    def x_gains(self) -> CogGains:
        """The x-axis gains (k_gp, k_gv, K_r) of the resonance-ratio design."""
        return CogGains(k_gp=float(self.K_gp[0]), k_gv=float(self.K_gv[0]), K_r=self.K_r)


def _x_gains(name: str, cfg: Config) -> CogGains | None:
    cog = cfg.belief
    if name == "paper":
        return paper_design(cog.mass, cog.stiffness).gains
    if name == "gravity-aware":
        return gravity_aware_design(cog.mass, cog.stiffness, cog.pendulum_length, cog.gravity)
    return None


def gain_set(name: str, cfg: Config) -> GainSet:
    """The gain set ``name`` for the parameters ``cfg``.

    ``robust``: Table I, K_r = 0, K_gp/K_gv from ``cfg.controller.K_gp_robust/K_gv_robust``.
    ``paper``: x from eq. (29) for cfg.belief's M_g, K_g; y, z robust.
    ``gravity-aware``: x from the gravity-aware design (pendulum length ℓ =
    ``cfg.belief.pendulum_length``); y, z robust.
    ``cfg.controller.K_r``, when not None, overrides the set's K_r.

    Raises:
        ConfigError: unknown ``name``.
    """
    if name not in GAIN_SETS:
        raise ConfigError(f"gain set {name!r} is not one of {', '.join(GAIN_SETS)}")
    K_gp = np.array(cfg.controller.K_gp_robust, dtype=float)
    K_gv = np.array(cfg.controller.K_gv_robust, dtype=float)
    K_r = 0.0
    x = _x_gains(name, cfg)
    if x is not None:
        K_gp[0], K_gv[0], K_r = x.k_gp, x.k_gv, x.K_r
    if cfg.controller.K_r is not None:
        K_r = float(cfg.controller.K_r)
    K_gp.setflags(write=False)
    K_gv.setflags(write=False)
    return GainSet(name=name, K_gp=K_gp, K_gv=K_gv, K_r=K_r)
