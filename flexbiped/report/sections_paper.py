"""The report's sections that follow the paper: Fig. 3/eq. 5, eqs. 24–29, Figs. 8, 9, 12–14.

Each section: our figure, the paper's claim (quoted as the paper's), our measured numbers.
Every number comes from the run's summary.
"""

from __future__ import annotations

from typing import Any

from flexbiped.params import GAIN_SETS
from flexbiped.report import headlines
from flexbiped.report import paper_values as paper
from flexbiped.report.document import Bullets, Claim, Figure, Paragraph, Section, Table
from flexbiped.report.format import (
    DASH,
    finite,
    fixed,
    get,
    margin_mm,
    mm,
    num,
    percent,
    poles,
    seconds,
)
from flexbiped.report.options import in_force
from flexbiped.report.outcomes import (
    PROPOSED_READING,
    clips,
    label,
    push_outcome,
    push_sentence,
    walk_outcome,
    walk_sentence,
)


def fig3(s: dict[str, Any]) -> Section:
    """Identification of the Fig. 4 model from the free response (Fig. 3 → eq. 5)."""
    i = s["identify"]
    sec = Section("fig3", "Fig. 3 and eq. (5): identifying the ankle flexibility",
                  [Claim(paper.CLAIMS["fig3"])])
    if i.get("error") or i.get("fell"):
        sec.blocks.append(Paragraph(f"The identification run did not give a fit: "
                                    f"{i.get('error') or 'the robot fell'}.", note=True))
        return sec
    sec.blocks += [
        Figure("identify.png", "Δx_g by eq. (4) from the simulated lasers after a "
               f"{i['push_force']:+.0f} N, {i['push_duration']} s push of the pelvis under "
               "robust control, the simulator's true deviation, and the fitted Fig. 4 model.",
               headlines.fig3(i)),
        Bullets([
            f"Fit of the laser estimate with M_g = {i['M_g']:g} kg: K_g = {i['K_g']:.1f} N/m, "
            f"D_g = {i['D_g']:.2f} N s/m (paper: ≈ {paper.K_G:g} N/m, ≈ {paper.D_G:g} N s/m); "
            f"ω_n = {i['omega_n']:.3f} rad/s, ζ = {i['zeta']:.4f}, R² = {i['r_squared']:.5f} "
            f"over {i['fit_window'][0]:.2f}–{i['fit_window'][1]:.2f} s.",
            f"The same fit of the true deviation: K_g = {get(i, 'true', 'K_g'):.1f} N/m, "
            f"D_g = {get(i, 'true', 'D_g'):.2f} N s/m — the laser estimate recovers what "
            "the simulator does.",
            f"The simulated ankle hinge has k_θ = {i['ankle_stiffness']:g} N m/rad, "
            f"c_θ = {i['ankle_damping']:g} N m s/rad: chosen so that this experiment gives "
            "eq. (5). The agreement with the paper is therefore by construction; what the "
            "stage checks is that sensing (eq. 4) and fit recover the model.",
        ]),
    ]
    return sec


def design(s: dict[str, Any]) -> Section:
    """The resonance-ratio design (eqs. 24–29)."""
    d = s["design"]
    sec = Section("design", "Eqs. (24)–(29): the resonance-ratio design",
                  [Claim(paper.CLAIMS["design"], PROPOSED_READING)])
    if d.get("error"):
        sec.blocks.append(Paragraph(f"The design stage failed: {d['error']}.", note=True))
        return sec
    sec.blocks += [
        Figure("design.png", "(a) Closed-loop poles and (b) step responses of the true COG, "
               "for the eq. (29) gains and the gravity-aware gains on the two-mass plant of "
               "Fig. 4/6 and on the pendulum plant (see “Beyond the paper”).",
               headlines.design(d)),
        Bullets([
            f"From M_g = {d['mass']:g} kg, K_g = {d['stiffness']:g} N/m (the belief the "
            f"design uses: {_belief_origin(s)}): ω_a = {d['omega_a']:.4f} rad/s, "
            f"ω_m = {d['omega_m']:.4f} rad/s, "
            f"resonance ratio K = {d['resonance_ratio']:.4f} (= √5).",
            f"Eq. (29): k_gp = {d['k_gp']:.4f} 1/s², k_gv = {d['k_gv']:.4f} 1/s, "
            f"K_r = {d['K_r']:.5f} 1/kg — Table I prints 40, 25, 0.13 (rounded).",
            f"Closed-loop poles on the two-mass plant, D_g = 0 (the design condition): "
            f"{poles(d['poles'])} rad/s — the quadruple pole at −ω_a, as designed; with "
            f"D_g = {d['damping']:g} N s/m: {poles(d['poles_damped'])} rad/s.",
        ]),
    ]
    return sec


def fig8(s: dict[str, Any]) -> Section:
    """The LIPM walking pattern."""
    p = s["pattern"]
    sec = Section("fig8", "Fig. 8: the walking pattern", [Claim(paper.CLAIMS["fig8"])])
    if p.get("error"):
        sec.blocks.append(Paragraph(f"The pattern stage failed: {p['error']}.", note=True))
        return sec
    sec.blocks += [
        Figure("pattern.png", "COG and ZMP commands in x and y, and the swing foot's x and "
               "height, of the pattern every walk below follows (grey: double support, as in "
               "every figure).", headlines.fig8(p)),
        Bullets([
            f"{p['steps']} steps in {p['duration']:.2f} s; steps of {p['step_time']:.2f} s "
            f"({p['single_support']:.2f} s single + {p['double_support']:.2f} s double "
            f"support), the first {p['first_step_time']:.2f} s; step length "
            f"{p['step_length']:.3f} m, the first {p['first_step_length']:.3f} m; swing-foot "
            f"peak {mm(p['foot_height'])}; planned distance {p['planned_distance']:.3f} m.",
            f"LIPM: z_g = {p['z_g']:.2f} m, ω = √(g/z_g) = {p['omega']:.3f} rad/s; lateral COG "
            f"excursion up to {mm(p['max_lateral_excursion'])} (the paper gives no value).",
        ]),
    ]
    return sec


def fig9(s: dict[str, Any]) -> Section:
    """The Fig. 6 loop simulated on the pattern (Fig. 9), every gain set."""
    lin = s["linear"]
    sec = Section("fig9", "Fig. 9: the linear loop of Fig. 6 on the walking command",
                  [Claim(paper.CLAIMS["fig9"])])
    if lin.get("error"):
        sec.blocks.append(Paragraph(f"The linear stage failed: {lin['error']}.", note=True))
        return sec
    rows = []
    for name in GAIN_SETS:
        m = lin[name]
        ring = m.get("ringing")
        rows.append([name, f"{m['k_gp']:.2f} / {m['k_gv']:.2f} / {m['K_r']:.4f}",
                     mm(m["tracking_rms"]), mm(m["tracking_max"]), mm(m["dx_g_max"]),
                     mm(m["residual_rms"], 3),
                     "none" if ring is None else
                     f"ω {ring['omega_rad_s']:.2f} rad/s, ζ {ring['zeta']:.3f}",
                     mm(m["zmp_error_rms"])])
    sec.blocks += [
        Figure("linear.png", "The Fig. 6 loop (ideal acceleration control, two-mass COG, "
               f"D_g = {lin['damping']:g} N s/m) driven by the pattern's x command: every gain "
               "set overlaid.", headlines.fig9(lin)),
        Table(["gain set", "k_gp / k_gv / K_r", "tracking RMS", "tracking max", "max |Δx_g|",
               "residual RMS after", "ringing after", "ZMP error RMS"], rows,
              "Tracking is x_com − x_cmd; ‘after’ is the 4 s at rest after the pattern ends; "
              "the ZMP error is eq. (30) on x_com against eq. (30) on the command."),
        Bullets([_ringing_sentence(n, lin[n]) for n in GAIN_SETS]),
    ]
    return sec


def _ringing_sentence(name: str, m: dict[str, Any]) -> str:
    ring = m.get("ringing")
    tail = ("no ringing after the walk (fewer than three peaks above 1 µm)" if ring is None
            else f"rings after the walk at ω = {ring['omega_rad_s']:.2f} rad/s with "
                 f"ζ = {ring['zeta']:.3f}")
    return (f"{name}: true COG within {mm(m['tracking_max'])} of the command (RMS "
            f"{mm(m['tracking_rms'])}); {tail}; residual RMS {mm(m['residual_rms'], 3)}.")


def fig12(s: dict[str, Any]) -> Section:
    """The push experiment (Fig. 12), all controllers overlaid, clips."""
    sec = Section("fig12", "Fig. 12: the COG after a push",
                  [Claim(paper.CLAIMS["fig12"], PROPOSED_READING)])
    runs = s["push"]
    first = next((r for r in runs.values() if not r.get("error")), {})
    rows = []
    for name in GAIN_SETS:
        r = runs[name]
        m = r.get("metrics_x_com_true") or {}
        rows.append([label(name), push_outcome(r), str(m.get("crossings", DASH)),
                     seconds(m.get("settling_time_s")), mm(m.get("residual_rms_m"), 2),
                     num(m.get("damping_ratio"), 3), mm(r.get("peak_x_com_true_m")),
                     " … ".join(mm(x) for x in r.get("cop_range_m") or []) or DASH,
                     in_force(r)])
    sec.blocks += [
        Figure("push.png", "x_g + Δx_g from the lasers (as the paper plots it) and the true COG "
               "for each controller; below, the deflection Δx_g true and by eq. (4). Push "
               "interval light orange.", headlines.fig12(runs)),
        Paragraph(f"Single-leg stance on the right foot; a {first.get('push_force', 0):+.0f} N "
                  f"push of the pelvis along x for {first.get('push_duration', DASH)} s, "
                  f"released at {first.get('release_time', 0):.2f} s."),
        Bullets([push_sentence(n, runs[n]) for n in GAIN_SETS]),
        Table(["controller", "outcome", "crossings ±1 mm", "settling ±1 mm", "residual RMS",
               "ζ", "peak |x_com|", "true COP x range", "options in force"], rows,
              "Metrics of the true COG after the release, about its final value; a robot that "
              "fell has none."),
        *clips(s, "push"),
    ]
    fell = [n for n in GAIN_SETS if runs[n].get("fell")]
    if fell:
        sec.blocks.append(Paragraph(" ".join(
            f"With the {n} gains the robot fell after the push, at {runs[n]['fall_time']:.2f} s "
            f"({runs[n]['fall_time'] - runs[n]['release_time']:.2f} s after the release)."
            for n in fell), note=True))
    return sec


def fig13(s: dict[str, Any]) -> Section:
    """The walk (Fig. 13), all controllers overlaid, clips."""
    sec = Section("fig13", "Fig. 13: the COG while walking",
                  [Claim(paper.CLAIMS["fig13"], PROPOSED_READING)])
    runs = s["walk"]
    rows = []
    for name in GAIN_SETS:
        r = runs[name]
        if r.get("error"):
            rows.append([label(name), walk_outcome(r)] + [DASH] * 7 + [in_force(r)])
            continue
        m = r.get("metrics", {})
        growth = m.get("dx_g_true_growth")
        rows.append([label(name), walk_outcome(r), f"{r['steps_completed']} / {r['steps']}",
                     f"{r['travelled_distance']:.3f} / {r['planned_distance']:.3f} m",
                     mm(m.get("dx_g_true_band_rms_m")),
                     DASH if not finite(growth) else f"×{growth:.2f}",
                     mm(m.get("tracking_rms_true_m")), margin_mm(m.get("min_cop_margin_m")),
                     percent(m.get("cop_on_edge_fraction")), in_force(r)])
    band = get(next(iter(runs.values())), "metrics", "band_hz") or [None, None]
    settle = next((r.get("settle_time") for r in runs.values() if "settle_time" in r), 1.0)
    sec.blocks += [
        Figure("walk_cog.png", "x_g + Δx_g from the lasers (as the paper plots it), the true "
               "COG and the command; below, Δx_g true and by eq. (4). Grey: double support. "
               f"Time axis: pattern time, the log's t minus the {settle:g} s the robot stands "
               "before the pattern starts — the same axis as Fig. 8.", headlines.fig13(runs)),
        Bullets([walk_sentence(label(n), runs[n]) for n in GAIN_SETS]),
        Figure("walk_cycles.png", "The true Δx_g band-passed around the ankle resonance, RMS "
               "per step cycle (one single-support start to the next), per controller: the "
               "paper's “gradually raised up” as numbers. Cycles 1–2 follow the start-up (the "
               "half step); growth compares the last two with cycles 3–4.",
               headlines.cycles(runs)),
        Figure("walk_lateral.png", "Lateral motion while walking: the true y COG against the "
               "command (cosh functions, Fig. 8) and the true y COP with the eq. (30) estimate "
               "on the encoder y_g; pattern time, grey: double support.",
               headlines.lateral(runs)),
        Table(["controller", "outcome", "steps", "travelled / planned", "Δx_g band RMS",
               "growth", "tracking RMS", "min COP margin", "COP on an edge",
               "options in force"], rows,
              f"Δx_g band: the true deflection band-passed {band[0]}–{band[1]} Hz (around the "
              "ankle resonance; the step rate is inside the band too), RMS over the walk; "
              "growth: RMS of the last two step cycles over the first two (needs 4 cycles); "
              "tracking: true COG − command; COP margin: the smallest signed distance of the "
              "true COP to the edge of the support polygon, the convex hull of the bush "
              "contact points of the feet on the floor (positive inside, 0 on an edge, "
              "negative outside; no contact: not counted); COP on an edge: share of the "
              "periods with contact in which it was within 1 mm of an edge (the foot on two "
              "bushes, tipping or about to). The COP of contact forces cannot leave that hull, "
              "so a tipping foot reads 0, not less."),
        *clips(s, "walk"),
    ]
    fell = [n for n in GAIN_SETS if runs[n].get("fell")]
    if fell:
        sec.blocks.append(Paragraph(" ".join(
            f"With the {n} gains the robot fell while walking, at {runs[n]['fall_time']:.2f} s "
            f"after {runs[n]['steps_completed']} of {runs[n]['steps']} steps "
            f"({runs[n]['fall_reason']})." for n in fell), note=True))
    return sec


def fig14(s: dict[str, Any]) -> Section:
    """The ZMP estimate of Sec. V-B against the true COP (Fig. 14)."""
    sec = Section("fig14", "Fig. 14: the estimated ZMP while walking",
                  [Claim(paper.CLAIMS["fig14"], PROPOSED_READING)])
    runs = s["walk"]
    rows = [[label(n), walk_outcome(runs[n]),
             mm(get(runs[n], "metrics", "zmp_est_vs_cop_rms_m")),
             mm(get(runs[n], "metrics", "zmp_est_vs_cop_rms_y_m")),
             fixed(get(runs[n], "metrics", "laser_valid_fraction"), 3), in_force(runs[n])]
            for n in GAIN_SETS]
    sec.blocks += [
        Figure("walk_zmp.png", "The ZMP estimated as the paper does (eq. 30 on the twice-"
               "differentiated x_g + Δx_g) beside the true centre of pressure of the simulated "
               "contact forces, one panel per controller; pattern time (as Fig. 8 and 13), "
               "grey: double support.", headlines.fig14(runs)),
        Table(["controller", "outcome", "RMS(ZMP estimate − true COP) x",
               "same, y", "valid laser share", "options in force"], rows,
              "Over the walk (until a fall), where a foot touches the floor."),
        Paragraph("The simulator gives what the paper's robot could not measure: the true "
                  "COP. The estimate's error against it is the number behind the paper's "
                  "“large unreliable fluctuations”."),
    ]
    return sec


def _belief_origin(s: dict[str, Any]) -> str:
    """Where the design's belief came from: the identification, the user, or eq. (5)."""
    src = get(s, "belief", "source") or get(s, "walk", "gravity-aware", "belief", "source")
    return str(src).split(";")[0] if src else "eq. (5)"
