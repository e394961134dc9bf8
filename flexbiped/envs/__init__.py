"""Gymnasium environments of the flexible-ankle biped (issue 17; the ``gym`` extra).

``import flexbiped.envs`` registers:

* ``flexbiped/Stand-v0`` — single-leg stance on the right foot, pushed along x (Fig. 12);
* ``flexbiped/Walk-v0`` — the Fig. 8 walking pattern.

Both take :class:`FlexbipedEnv`'s keyword arguments through ``gymnasium.make`` (e.g.
``action_mode="torque"``, ``randomize=False``). Gymnasium 1.x loads no plugins by entry point:
import this package first, or name it in the id,
``gymnasium.make("flexbiped.envs:flexbiped/Walk-v0")``.
"""

from gymnasium.envs.registration import register, registry

from flexbiped.envs.env import FlexbipedEnv

__all__ = ["FlexbipedEnv", "ENV_IDS"]

ENV_IDS: dict[str, str] = {"flexbiped/Stand-v0": "stand", "flexbiped/Walk-v0": "walk"}

for _id, _scenario in ENV_IDS.items():
    if _id not in registry:
        register(id=_id, entry_point="flexbiped.envs.env:FlexbipedEnv",
                 kwargs={"scenario": _scenario}, disable_env_checker=False)
