"""Sweep specs ``NAME=START:STOP:N`` and their Cartesian grid.

``N`` evenly spaced values from ``START`` to ``STOP`` inclusive (``N = 1``: ``START`` alone).
``NAME`` is any numeric parameter of :class:`~flexbiped.params.Config` by dotted path or unique
bare name (``push_force``, ``ankle_stiffness_scale``, ``K_r`` …). Every value is checked by
applying it to the configuration, so a spec that the simulation would refuse is refused here,
before any run starts.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass

from flexbiped.errors import ConfigError
from flexbiped.params import Config, resolve_name, with_overrides

#: Largest number of values one spec may ask for (a typo guard, not a physical limit).
MAX_VALUES = 10_000


@dataclass(frozen=True)
class ParamSpec:
    """One swept parameter.

    Attributes:
        name: the name as the user wrote it (the CSV column).
        path: its dotted path in the Config (e.g. ``push.push_force``).
        values: the swept values, in grid order (units of the parameter).
        text: the spec as given, for messages.
    """

    name: str
    path: str
    values: tuple[float | int, ...]
    text: str


def _number(text: str, spec: str, what: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise ConfigError(f"bad --param {spec!r}: {what} {text!r} is not a number") from None
    if not math.isfinite(v):
        raise ConfigError(f"bad --param {spec!r}: {what} {text!r} is not finite")
    return v


def _is_int_text(text: str) -> bool:
    try:
        int(text)
    except ValueError:
        return False
    return True


def spaced_values(start: float, stop: float, n: int) -> list[float]:
    """``n`` evenly spaced values from ``start`` to ``stop`` inclusive (``n = 1``: ``start``).

    The end points are exact; interior points are ``start + (stop − start)·i/(n − 1)``.
    """
    if n == 1:
        return [start]
    return [start if i == 0 else stop if i == n - 1 else start + (stop - start) * i / (n - 1)
            for i in range(n)]


def parse_spec(cfg: Config, spec: str) -> ParamSpec:
    """Parse and validate one ``NAME=START:STOP:N`` spec against ``cfg``.

    Integer fields (e.g. ``gait.steps``) take integer START and STOP and must land on integers.

    Raises:
        ConfigError: one line naming the spec and what is wrong with it.
    """
    name, sep, rng = spec.partition("=")
    name = name.strip()
    if not sep or not name:
        raise ConfigError(f"bad --param {spec!r}: expected NAME=START:STOP:N")
    parts = rng.split(":")
    if len(parts) != 3:
        raise ConfigError(f"bad --param {spec!r}: expected NAME=START:STOP:N")
    start_t, stop_t, n_t = (p.strip() for p in parts)
    try:
        n = int(n_t)
    except ValueError:
        raise ConfigError(f"bad --param {spec!r}: N {n_t!r} is not an integer") from None
    if not 1 <= n <= MAX_VALUES:
        raise ConfigError(f"bad --param {spec!r}: N = {n} is not in 1..{MAX_VALUES}")
    start = _number(start_t, spec, "START")
    stop = start if n == 1 else _number(stop_t, spec, "STOP")
    try:
        path = resolve_name(cfg, name)
    except ConfigError as err:
        raise ConfigError(f"bad --param {spec!r}: {err}") from None
    current = _get(cfg, path)
    if isinstance(current, bool) or not isinstance(current, int | float | type(None)):
        raise ConfigError(f"bad --param {spec!r}: '{path}' is not a numeric parameter")
    values: list[float | int] = spaced_values(start, stop, n)
    if isinstance(current, int):
        if not (_is_int_text(start_t) and (n == 1 or _is_int_text(stop_t))):
            raise ConfigError(f"bad --param {spec!r}: '{path}' takes integers")
        if any(v != round(v) for v in values):
            raise ConfigError(f"bad --param {spec!r}: the {n} values of '{path}' are not "
                              "all integers")
        values = [int(round(v)) for v in values]
    for v in values:
        try:
            with_overrides(cfg, {path: v})
        except ConfigError as err:
            raise ConfigError(f"bad --param {spec!r}: {err}") from None
    return ParamSpec(name=name, path=path, values=tuple(values), text=spec)


def _get(cfg: Config, path: str) -> object:
    node: object = cfg
    for key in path.split("."):
        node = getattr(node, key)
    return node


def parse_specs(cfg: Config, specs: Sequence[str]) -> list[ParamSpec]:
    """Parse every spec; at least one, and no parameter twice (by its dotted path)."""
    if not specs:
        raise ConfigError("--param: give at least one NAME=START:STOP:N")
    out: list[ParamSpec] = []
    for text in specs:
        p = parse_spec(cfg, text)
        dup = next((q for q in out if q.path == p.path), None)
        if dup is not None:
            raise ConfigError(f"bad --param {text!r}: '{p.path}' is already swept by "
                              f"{dup.text!r}")
        out.append(p)
    return out


def grid_points(specs: Sequence[ParamSpec]) -> list[dict[str, float | int]]:
    """The Cartesian grid, ``{name: value}`` per point; the last spec varies fastest.

    The combined values are not re-validated here: each spec's values were checked alone,
    and a combination the configuration refuses is recorded as a failed run.
    """
    names = [s.name for s in specs]
    return [dict(zip(names, combo, strict=True))
            for combo in itertools.product(*(s.values for s in specs))]
