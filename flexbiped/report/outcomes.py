"""Plain sentences about what happened in a push or walk run: fell or not, how far, clips."""

from __future__ import annotations

from typing import Any

from flexbiped.params import GAIN_SETS
from flexbiped.report.document import Clip
from flexbiped.report.format import finite, get, mm, seconds

#: How a gain set is named to a reader: which is the paper's and which is ours.
LABELS = {
    "robust": "robust (Table I)",
    "paper": "paper (eq. 29 exactly: the paper's “proposed” controller)",
    "gravity-aware": "gravity-aware (flexbiped's redesign, not in the paper)",
}
#: The paper's word "proposed" read in our names, for every quoted claim that uses it.
PROPOSED_READING = ("Reading the paper's names: its “proposed” controller is our `paper` gain "
                    "set (eq. 29 exactly). Our `gravity-aware` set is flexbiped's redesign, not "
                    "the paper's; its results are beyond the paper.")


def label(name: str) -> str:
    """A gain set's name with what it is (``"paper (eq. 29 exactly: …)"``)."""
    return LABELS.get(name, name)


def push_outcome(s: dict[str, Any]) -> str:
    """``"fell at 5.20 s (2.70 s after the release)"`` or ``"stood"``."""
    if s.get("error"):
        return f"run failed: {s['error']}"
    if s["fell"]:
        after = s["fall_time"] - s["release_time"]
        when = "after the release" if after >= 0 else "before the release"
        return f"FELL at {s['fall_time']:.2f} s ({abs(after):.2f} s {when})"
    return "stood"


def walk_outcome(s: dict[str, Any]) -> str:
    """``"FELL at 6.84 s after 4 of 8 steps (…)"`` or ``"walked all 8 steps"``."""
    if s.get("error"):
        return f"run failed: {s['error']}"
    if s["fell"]:
        return (f"FELL at {s['fall_time']:.2f} s after {s['steps_completed']} of {s['steps']} "
                f"steps ({s['fall_reason']})")
    return f"walked all {s['steps']} steps"


def push_sentence(name: str, s: dict[str, Any]) -> str:
    """One sentence per controller for the push."""
    if s.get("error") or s["fell"]:
        return f"{name}: {push_outcome(s)}."
    m = s["metrics_x_com_true"]
    band = mm(m["band_m"], 0, 1)
    return (f"{name}: stood; the true COG crossed its final value ±{band} {m['crossings']} "
            f"times and settled within ±{band} {seconds(m['settling_time_s'])} after the "
            f"release; residual RMS {mm(m['residual_rms_m'], 2)}, peak "
            f"{mm(s.get('peak_x_com_true_m'))}.")


def walk_sentence(name: str, s: dict[str, Any]) -> str:
    """One sentence per controller for the walk."""
    if s.get("error"):
        return f"{name}: {walk_outcome(s)}."
    band = get(s, "metrics", "dx_g_true_band_rms_m")
    growth = get(s, "metrics", "dx_g_true_growth")
    tail = (f"; Δx_g band RMS {mm(band)}" if band is not None else "") + (
        f", growth ×{growth:.2f} from the first two step cycles to the last two"
        if finite(growth) else "")
    return (f"{name}: {walk_outcome(s)}, travelled {s['travelled_distance']:.3f} m of "
            f"{s['planned_distance']:.3f} m planned{tail}.")


def clips(summary: dict[str, Any], scenario: str) -> list[Clip]:
    """The video block of every controller, or why it is missing."""
    out = []
    render = summary.get("render", {})
    for name in GAIN_SETS:
        s = summary.get(scenario, {}).get(name, {})
        clip = s.get("clip")
        if clip:
            fell = (f"; the robot falls at {s['fall_time']:.2f} s"
                    if s.get("fell") else "")
            span = ("the whole run" if clip.get("limit_s") is None
                    else "the first") + f" {clip['seconds']:.1f} s"
            out.append(Clip(clip["file"], f"{scenario}, {name}: {span}, "
                                          f"{clip['fps']:.0f} fps, {clip['width']}×"
                                          f"{clip['height']} ({clip['backend']}){fell}",
                            clip.get("poster")))
            continue
        if s.get("clip_missing"):
            why = s["clip_missing"]
        elif not render.get("available", False):
            why = render.get("reason", "rendering unavailable")
        elif summary.get("quick"):
            why = "a quick run films the pushes only"
        else:
            why = "not recorded"
        out.append(Clip(None, f"{scenario}, {name}: no clip — {why}"))
    return out
