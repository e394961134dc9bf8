"""Terrain specs: ``--terrain`` / ``sim.terrain`` strings → a typed :class:`TerrainSpec`.

The world's ground, unknown to the controller (DESIGN.md "The real world"); ``model.terrain``
builds it. Forms (lengths in metres, angles in degrees, ``@X`` optional):

==========================  ===============================================================
``flat``                    the level floor (the default; the paper's experiments)
``slope:DEG@X``             a ramp of DEG degrees (+ up, − down) from x = X on (default 0.4)
``step:HEIGHT@X``           a step of HEIGHT (+ up, − down) at x = X (default 0.4)
``rough:AMPLITUDE@X``       a heightfield of ± AMPLITUDE from x = X (default 0.4) over
                            ``ROUGH_LENGTH``, seeded by ``sim.seed``
==========================  ===============================================================

X is measured from the world origin (midway between the initial ankles); it must lie ahead of
the initial toes (``MIN_START``) so the robot starts on the level floor.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

#: Default start of the terrain ahead of the feet [m] (issue 16: "0.4 m ahead of the feet").
DEFAULT_START = 0.4
#: Nearest allowed start [m]: the initial toes reach 0.13 m, their bushes 0.138 m.
MIN_START = 0.15
#: Farthest allowed start [m] (the floor's half size is 105 m).
MAX_START = 50.0
#: Limits of the forms: |slope| [deg], |step| [m], rough amplitude [m].
MAX_SLOPE_DEG = 20.0
MAX_STEP = 0.10
MAX_ROUGH = 0.05
KINDS = ("flat", "slope", "step", "rough")


@dataclass(frozen=True)
class TerrainSpec:
    """One terrain: ``kind`` (one of :data:`KINDS`), ``value`` (slope [deg], step height [m]
    or rough amplitude [m]; 0 for flat) and ``start`` x [m]."""

    kind: str
    value: float = 0.0
    start: float = DEFAULT_START

    @property
    def name(self) -> str:
        """The canonical spec string (what the JSON summary names)."""
        if self.kind == "flat":
            return "flat"
        return f"{self.kind}:{self.value:g}@{self.start:g}"


def parse_terrain(spec: str) -> TerrainSpec:
    """``"flat" | "slope:DEG@X" | "step:HEIGHT@X" | "rough:AMPLITUDE@X"`` → TerrainSpec.

    Raises:
        ValueError: a malformed spec or a value out of range (the message names the spec and
            the valid forms; pydantic and the CLI turn it into a one-line config error).
    """
    forms = "flat, slope:DEG@X, step:HEIGHT@X or rough:AMPLITUDE@X"
    text = spec.strip()
    if text == "flat":
        return TerrainSpec("flat")
    kind, sep, rest = text.partition(":")
    if not sep or kind not in KINDS[1:]:
        raise ValueError(f"terrain {spec!r} is not {forms}")
    value_text, at, start_text = rest.partition("@")
    try:
        value = float(value_text)
        start = float(start_text) if at else DEFAULT_START
    except ValueError:
        raise ValueError(f"terrain {spec!r}: not numbers (expected {forms})") from None
    if not (math.isfinite(value) and math.isfinite(start)):
        raise ValueError(f"terrain {spec!r}: values must be finite")
    if not MIN_START <= start <= MAX_START:
        raise ValueError(f"terrain {spec!r}: start X must lie in [{MIN_START}, {MAX_START}] m")
    limit, unit = {"slope": (MAX_SLOPE_DEG, "deg"), "step": (MAX_STEP, "m"),
                   "rough": (MAX_ROUGH, "m")}[kind]
    if abs(value) > limit:
        raise ValueError(f"terrain {spec!r}: |{kind}| must be <= {limit} {unit}")
    if kind == "rough" and value <= 0:
        raise ValueError(f"terrain {spec!r}: the rough amplitude must be > 0 m")
    if value == 0:
        return TerrainSpec("flat")
    return TerrainSpec(kind, value, start)
