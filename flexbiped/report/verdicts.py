"""The verdict of each row of "paper vs flexbiped": reproduced, not reproduced, or beyond.

A verdict is decided from the run's numbers by a rule stated here (and in the table's caption),
never by hand:

* a number the paper prints (K_g, D_g of eq. 5; the gains of eq. 29): **reproduced** when ours
  lies within the paper's own rounding or "≈" (``NUMBER_TOLERANCE`` relative);
* the robust push "oscillates": reproduced when the robot stood and the true COG crossed its
  final value ±1 mm at least ``OSCILLATION_CROSSINGS`` times;
* the `paper` (the paper's proposed controller) push "vibration suppressed": reproduced when it
  stood with fewer crossings than robust;
* the robust walk "gradually raised up": reproduced when the Δx_g band RMS grew
  (``GROWTH_RAISED``) over the walk; a fall or no growth is not what the paper saw;
* the `paper` walk "keeps stable": reproduced when it walked every step with no growth;
* a walk too short to measure growth (fewer than 5 step cycles, e.g. ``--quick``):
  **undecided** — unless the robot fell;
* anything of the `gravity-aware` set, and every comparison with the true COP (which the paper
  could not measure): **beyond the paper**.
"""

from __future__ import annotations

from typing import Any

from flexbiped.report.format import finite, get

REPRODUCED = "reproduced"
NOT_REPRODUCED = "not reproduced"
BEYOND = "beyond the paper"
INPUT = "input (not a result)"
UNDECIDED = "undecided"  # the run cannot tell (a quick run's two steps give no growth)

#: Relative agreement that counts as "≈" for a printed number.
NUMBER_TOLERANCE = 0.10
#: Crossings of the ±1 mm band after the release that count as "oscillates".
OSCILLATION_CROSSINGS = 3
#: Growth of the Δx_g band RMS (last two cycles over the 3rd–4th) that counts as "raised up".
GROWTH_RAISED = 1.1


def number(ours: Any, printed: float, tolerance: float = NUMBER_TOLERANCE) -> str:
    """A printed number: reproduced within ``tolerance`` (relative)."""
    if not finite(ours):
        return NOT_REPRODUCED + " (no value)"
    ok = abs(ours - printed) <= tolerance * abs(printed)
    return REPRODUCED if ok else f"{NOT_REPRODUCED} ({ours / printed:.2f}× the paper)"


def push(name: str, runs: dict[str, dict[str, Any]]) -> str:
    """The Fig. 12 claim for gain set ``name``."""
    if name == "gravity-aware":
        return BEYOND
    r = runs.get(name, {})
    if r.get("error"):
        return NOT_REPRODUCED + " (run failed)"
    if r.get("fell"):
        return NOT_REPRODUCED + " (fell)"
    n = get(r, "metrics_x_com_true", "crossings")
    if n is None:
        return NOT_REPRODUCED + " (no metrics)"
    if name == "robust":
        return REPRODUCED if n >= OSCILLATION_CROSSINGS else \
            f"{NOT_REPRODUCED} ({n} crossings: hardly oscillates)"
    robust_n = get(runs, "robust", "metrics_x_com_true", "crossings")
    if robust_n is None:
        return NOT_REPRODUCED + " (no robust run to compare)"
    return REPRODUCED if n < robust_n else f"{NOT_REPRODUCED} ({n} vs robust {robust_n})"


def walk(name: str, runs: dict[str, dict[str, Any]]) -> str:
    """The Fig. 13 claim for gain set ``name``."""
    if name == "gravity-aware":
        return BEYOND
    r = runs.get(name, {})
    if r.get("error"):
        return NOT_REPRODUCED + " (run failed)"
    growth = get(r, "metrics", "dx_g_true_growth")
    if name == "robust":
        if r.get("fell"):
            return NOT_REPRODUCED + " (fell; the paper's robot walked on)"
        if not finite(growth):
            return UNDECIDED + " (too few step cycles to tell growth)"
        return REPRODUCED if growth > GROWTH_RAISED else \
            f"{NOT_REPRODUCED} (growth ×{growth:.2f})"
    if r.get("fell"):
        return NOT_REPRODUCED + " (fell)"
    if not finite(growth):
        return UNDECIDED + " (walked every step; too few step cycles to tell growth)"
    if growth > GROWTH_RAISED:
        return f"{NOT_REPRODUCED} (growth ×{growth:.2f})"
    return REPRODUCED
