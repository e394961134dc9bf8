"""The options in force for a run and the belief it used, as one short line of a report row.

Every push/walk JSON summary carries ``"options"`` (the gain set and each beyond-the-paper
switch: ``pattern_feedforward``, ``ankle_spring_feedforward``, ``lateral_tilt_compensation``,
``reaction_in_double_support``, ``lasers_used`` …) and ``"belief"`` (``mass``, ``stiffness``,
``damping``, ``pendulum_length``, ``z_g``, ``source``). Both are read with ``.get()``: a summary
written before they existed gives what it has (an old walk summary's ``pattern_feedforward``)
or a dash.
"""

from __future__ import annotations

from typing import Any

from flexbiped.report.format import DASH, finite

#: Switches shown by a short name, in this order (others follow by their own name).
_SHORT = {
    "lasers_used": "lasers",
    "pattern_feedforward": "pattern FF",
    "ankle_spring_feedforward": "spring FF",
    "lateral_tilt_compensation": "tilt comp.",
    "reaction_in_double_support": "K_r in double support",
    "compliant_double_support": "compliant double support",
    "laser_terms_for_robust": "laser terms for robust",
}
_NOT_SWITCHES = ("gain_set", "controller")


def options_of(run: dict[str, Any]) -> dict[str, Any]:
    """The run's options dict (``{}`` if the summary predates it), with the old top-level
    ``pattern_feedforward`` of a walk summary folded in."""
    opts = dict(run.get("options") or {})
    if "pattern_feedforward" not in opts and "pattern_feedforward" in run:
        opts["pattern_feedforward"] = run["pattern_feedforward"]
    return opts


def options_text(run: dict[str, Any]) -> str:
    """``"on: lasers, pattern FF; off: spring FF, tilt comp."`` — the switches of a run."""
    opts = options_of(run)
    keys = [k for k in _SHORT if k in opts] + sorted(
        k for k in opts if k not in _SHORT and k not in _NOT_SWITCHES
        and isinstance(opts[k], bool))
    on = [_SHORT.get(k, k) for k in keys if opts[k]]
    off = [_SHORT.get(k, k) for k in keys if not opts[k]]
    if not on and not off:
        return "not recorded in this summary"
    return "; ".join(p for p in (("on: " + ", ".join(on)) if on else "",
                                 ("off: " + ", ".join(off)) if off else "") if p)


def belief_text(run: dict[str, Any]) -> str:
    """``"K_g 1200 N/m, D_g 30 N s/m, M_g 30 kg (paper eq. (5))"`` or a dash."""
    b = run.get("belief") or {}
    if not b:
        return DASH
    parts = []
    for key, sym, unit in (("stiffness", "K_g", "N/m"), ("damping", "D_g", "N s/m"),
                           ("mass", "M_g", "kg"), ("pendulum_length", "ℓ", "m")):
        v = b.get(key)
        if finite(v):
            parts.append(f"{sym} {v:.4g} {unit}")
    src = str(b.get("source") or "").split(";")[0]  # the origin; the world's details follow
    return ", ".join(parts) + (f" ({src})" if src else "")


def in_force(run: dict[str, Any]) -> str:
    """Options and belief in one cell: ``"on: …; off: …. Belief: …"``."""
    b = belief_text(run)
    return options_text(run) + ("" if b == DASH else f". Belief: {b}")
