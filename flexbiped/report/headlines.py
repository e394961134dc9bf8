"""One line per figure saying what it shows, from the run's numbers (never a fixed sentence
that a different run could contradict)."""

from __future__ import annotations

from typing import Any

from flexbiped.params import GAIN_SETS
from flexbiped.report.format import finite, get, mm

#: Lateral tracking RMS [m] below which the headline says the COG "follows" the command.
LATERAL_FOLLOWS = 0.010


def _push_part(name: str, r: dict[str, Any]) -> str:
    if r.get("error"):
        return f"{name}: run failed"
    if r.get("fell"):
        return f"{name} falls {r['fall_time'] - r['release_time']:.1f} s after the release"
    m = r.get("metrics_x_com_true") or {}
    return (f"{name} settles in {m.get('settling_time_s', float('nan')):.1f} s "
            f"({m.get('crossings', '?')} crossings of ±1 mm)")


def fig3(i: dict[str, Any]) -> str:
    return (f"Under robust control Δx_g rings at ω_n = {i['omega_n']:.2f} rad/s after the push; "
            f"the fit gives K_g = {i['K_g']:.0f} N/m, D_g = {i['D_g']:.1f} N s/m (eq. 5: "
            "≈ 1200, ≈ 30).")


def design(d: dict[str, Any]) -> str:
    top = d.get("paper_pendulum_max_real_pole")
    if finite(top) and top > 0:
        return (f"The eq. (29) gains are critically damped on the two-mass plant but have a "
                f"pole at {top:+.2f} rad/s once gravity is modelled; the gravity-aware gains "
                "put all four poles at −ω_a on that plant.")
    return "Eq. (29) and the gravity-aware gains: poles and step responses on both plants."


def fig8(p: dict[str, Any]) -> str:
    return (f"The LIPM pattern: {p['steps']} steps over {p['planned_distance']:.2f} m in "
            f"{p['duration']:.1f} s; the ZMP steps from foot to foot while the COG moves "
            "smoothly.")


def fig9(lin: dict[str, Any]) -> str:
    parts = [f"{n} {mm(get(lin, n, 'tracking_rms'))}" for n in GAIN_SETS if n in lin]
    return ("On the linear model of Fig. 6 (no gravity) every gain set tracks the command; "
            "tracking RMS " + ", ".join(parts) + ".")


def fig12(runs: dict[str, dict[str, Any]]) -> str:
    return "After the push: " + "; ".join(_push_part(n, runs[n]) for n in GAIN_SETS) + "."


def _walk_part(name: str, r: dict[str, Any]) -> str:
    if r.get("error"):
        return f"{name}: run failed"
    if r.get("fell"):
        return (f"{name} falls after {r['steps_completed']} of {r['steps']} steps "
                f"({r['fall_time'] - r.get('settle_time', 0.0):.1f} s)")
    return f"{name} walks all {r['steps']} steps"


def fig13(runs: dict[str, dict[str, Any]]) -> str:
    return "While walking: " + "; ".join(_walk_part(n, runs[n]) for n in GAIN_SETS) + "."


def cycles(runs: dict[str, dict[str, Any]]) -> str:
    parts = []
    for n in GAIN_SETS:
        per = get(runs, n, "metrics", "dx_g_true_band_rms_per_cycle_m") or []
        if len(per) >= 2:
            parts.append(f"{n} {per[0] * 1e3:.1f} → {per[-1] * 1e3:.1f} mm")
        elif per:
            parts.append(f"{n} {per[0] * 1e3:.1f} mm (one cycle)")
    if not parts:
        return "Too few step cycles to show the Δx_g growth."
    return ("Δx_g band RMS from the first step cycle to the last: " + ", ".join(parts) + ".")


def lateral(runs: dict[str, dict[str, Any]]) -> str:
    rms = {n: get(runs, n, "metrics", "lateral_tracking_rms_true_m") for n in GAIN_SETS}
    rms = {n: v for n, v in rms.items() if finite(v)}
    if not rms:
        return "Lateral COG and ZMP while walking."
    verb = ("follows the cosh command within" if max(rms.values()) < LATERAL_FOLLOWS
            else "against the cosh command:")
    return (f"The lateral COG {verb} " + ", ".join(f"{n} {mm(v)}" for n, v in rms.items())
            + " RMS (true − command); the true COP moves from foot to foot at each support "
            "exchange.")


def fig14(runs: dict[str, dict[str, Any]]) -> str:
    parts = [f"{n} {mm(get(runs, n, 'metrics', 'zmp_est_vs_cop_rms_m'), 0)}"
             for n in GAIN_SETS]
    return "RMS of the eq. (30) ZMP estimate against the true COP (x): " + ", ".join(parts) + "."


def robustness(r: dict[str, Any]) -> str:
    fell = r.get("fell_by_controller") or {}
    cells = len(r.get("push_forces", [])) * len(r.get("stiffness_scales", []))
    parts = [f"{c} fell in {sum(bool(v) for v in fell.get(c, {}).values())}"
             for c in r.get("controllers", [])]
    return f"Over {cells} push × stiffness cells: " + ", ".join(parts) + "."
