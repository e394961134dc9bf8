"""The whole report from a run's summary: introduction, "paper vs flexbiped", the sections."""

from __future__ import annotations

from typing import Any

from flexbiped.params import GAIN_SETS
from flexbiped.report import paper_values as paper
from flexbiped.report import sections_extra, sections_paper, sections_sensing, verdicts
from flexbiped.report.document import Bullets, Details, Paragraph, Report, Section, Table
from flexbiped.report.format import DASH, finite, get, mm, num
from flexbiped.report.options import in_force
from flexbiped.report.outcomes import label, push_outcome, walk_outcome

TITLE = ("flexbiped: Oda & Ito, “Motion Stabilization using Laser Distance Sensor for Biped "
         "Robots with Flexible Joint”, reproduced on a simulated robot")


def build_report(s: dict[str, Any], params_toml: str | None = None) -> Report:
    """The report of the run whose summary is ``s`` (as written to ``summary.json``);
    ``params_toml``: the run's effective parameters, shown collapsed on the page."""
    sections = [intro(s, params_toml), comparison(s)]
    for build in (sections_paper.fig3, sections_paper.design, sections_paper.fig8,
                  sections_paper.fig9, sections_paper.fig12, sections_paper.fig13,
                  sections_paper.fig14, sections_extra.beyond, sections_extra.robustness,
                  sections_sensing.sensing, sections_extra.rerun):
        try:
            sections.append(build(s))
        except (KeyError, TypeError) as err:  # a stage's result is missing: say so, go on
            sections.append(Section(build.__name__, f"{build.__name__}: not available", [
                Paragraph(f"This section could not be written ({type(err).__name__}: {err}); "
                          "see the errors above.", note=True)]))
    return Report(TITLE, sections)


def intro(s: dict[str, Any], params_toml: str | None = None) -> Section:
    """What this is, how it was made, the headline results, the parameters (collapsed)."""
    sec = Section("intro", "About this run", [Paragraph(
        "flexbiped rebuilds the paper's robot in MuJoCo — 12 actuated joints, a passive "
        "spring-damper hinge in each ankle, two downward laser distance sensors on the hip — "
        "and runs the paper's controller on it (encoders and lasers only). Every figure and "
        f"number below comes from one run of `{s['command']}`, which took "
        f"{s['elapsed_s']:.0f} s on {s['workers']} worker processes. The paper's values are "
        "quoted as the paper's; where the simulation differs from them, the text says so.")])
    if s["quick"]:
        sec.blocks.append(Paragraph(
            "QUICK RUN (--quick): the push is logged for 3 s after the release, the stance "
            "settles 1.2 s, the walk has 2 steps and the clips are short or missing. This "
            "checks that everything runs; it is not the reproduction — run without --quick "
            "for that.", note=True))
    if s.get("errors"):
        sec.blocks.append(Paragraph("Stages that failed: " + "; ".join(
            f"{k}: {v}" for k, v in s["errors"].items()) + ".", note=True))
    if not s["render"]["available"]:
        sec.blocks.append(Paragraph("No video clips: " + s["render"]["reason"] + ".",
                                    note=True))
    items = []
    i = s["identify"]
    if not i.get("error") and not i.get("fell"):
        items.append(f"Identification (Fig. 3 → eq. 5): K_g = {i['K_g']:.0f} N/m, "
                     f"D_g = {i['D_g']:.1f} N s/m (paper ≈ {paper.K_G:g}, ≈ {paper.D_G:g}).")
    paper_sets = [n for n in GAIN_SETS if n != "gravity-aware"]
    items += [f"Push (Fig. 12), {label(n)}: {push_outcome(s['push'][n])}"
              + _push_brief(s["push"][n]) for n in paper_sets]
    items += [f"Walk (Fig. 13), {label(n)}: {walk_outcome(s['walk'][n])}." for n in paper_sets]
    top = get(s, "design", "paper_pendulum_max_real_pole")
    if top is not None:
        items.append(f"The eq. (29) gains put a pole at {top:+.3f} rad/s on the pendulum plant "
                     "(the two-mass model without gravity hides it).")
    if "gravity-aware" in GAIN_SETS:
        ga = "gravity-aware"
        items.append(f"Beyond the paper — flexbiped's `{ga}` redesign: push "
                     f"{push_outcome(s['push'][ga])}{_push_brief(s['push'][ga]).rstrip('.')}; "
                     f"walk {walk_outcome(s['walk'][ga])}. Not the paper's controller: see "
                     "“Beyond the paper”.")
    sec.blocks += [Paragraph("This run at a glance:"), Bullets(items)]
    if params_toml:
        sec.blocks.append(Details("The run's parameters: the effective configuration "
                                  "(`params.toml`, every default included)", params_toml))
    return sec


def _push_brief(r: dict[str, Any]) -> str:
    m = r.get("metrics_x_com_true")
    if not m:
        return "."
    return (f" — {m['crossings']} crossings of ±{mm(m['band_m'], 0, 1)}, settled in "
            f"{m['settling_time_s']:.2f} s, residual RMS {mm(m['residual_rms_m'], 2)}.")


def comparison(s: dict[str, Any]) -> Section:
    """The table "paper vs flexbiped", with a verdict per row (``report.verdicts``)."""
    d, i = s["design"], s["identify"]
    ga = d.get("gravity_aware", {})
    rows: list[list[str]] = []

    def row(q: str, p: str, ours: str, verdict: str, note: str = "") -> None:
        rows.append([q, p, ours, verdict, note])

    def paper_set(key: str, digits: int) -> str:
        return (f"paper set {num(d.get(key), digits)}; gravity-aware "
                f"{num(ga.get(key), digits)}")

    row("M_g [kg]", f"{paper.M_G:g} (eq. 5)", num(d.get("mass")), verdicts.INPUT,
        "design input (the belief)")
    row("K_g [N/m]", f"≈ {paper.K_G:g} (eq. 5)", num(i.get("K_g"), 5),
        verdicts.number(i.get("K_g"), paper.K_G),
        "identified from the lasers (true deviation: "
        f"{num(get(i, 'true', 'K_g'), 5)}); the simulated ankle was tuned to give eq. (5)")
    row("D_g [N s/m]", f"≈ {paper.D_G:g} (eq. 5)", num(i.get("D_g"), 4),
        verdicts.number(i.get("D_g"), paper.D_G, 0.3),
        f"identified (true deviation: {num(get(i, 'true', 'D_g'), 4)}); ±30 % counts as ≈")
    row("ω_a [rad/s]", f"{paper.OMEGA_A:.3f} (derived, eq. 25)", num(d.get("omega_a"), 5),
        verdicts.number(d.get("omega_a"), paper.OMEGA_A),
        "from the design inputs M_g, K_g")
    row("resonance ratio K", f"{paper.RESONANCE_RATIO:.3f} (√5, eq. 27)",
        paper_set("resonance_ratio", 4),
        verdicts.number(d.get("resonance_ratio"), paper.RESONANCE_RATIO),
        "K = √(1 + K_r M_g); the verdict is the paper set's")
    row("k_gp [1/s²]", f"≈ {paper.K_GP:g} (eq. 29)", paper_set("k_gp", 5),
        verdicts.number(d.get("k_gp"), paper.K_GP), "robust: 2500 (Table I)")
    row("k_gv [1/s]", f"≈ {paper.K_GV:g} (eq. 29)", paper_set("k_gv", 5),
        verdicts.number(d.get("k_gv"), paper.K_GV), "robust: 100 (Table I)")
    row("K_r [1/kg]", f"≈ {paper.K_R:g} (eq. 29)", paper_set("K_r", 4),
        verdicts.number(d.get("K_r"), paper.K_R), "robust: 0")
    for n in GAIN_SETS:
        r = s["push"][n]
        m = r.get("metrics_x_com_true") or {}
        ours = push_outcome(r) if not m else (
            f"{push_outcome(r)}; {m['crossings']} crossings, settles "
            f"{m['settling_time_s']:.2f} s, residual {mm(m['residual_rms_m'], 2)}, "
            f"ζ {num(m.get('damping_ratio'), 3)}")
        p = {"robust": "oscillates (Fig. 12)", "paper": "vibration suppressed (Fig. 12)",
             "gravity-aware": "— (not in the paper)"}[n]
        row(f"push, {label(n)}", p, ours, verdicts.push(n, s["push"]),
            "true COG after the release, band ±1 mm. In force: " + in_force(r))
    for n in GAIN_SETS:
        r = s["walk"][n]
        m = r.get("metrics", {})
        growth = m.get("dx_g_true_growth")
        ours = (f"{walk_outcome(r)}; {r.get('travelled_distance', 0):.2f} of "
                f"{r.get('planned_distance', 0):.2f} m; Δx_g band RMS "
                f"{mm(m.get('dx_g_true_band_rms_m'))}"
                + (f", growth ×{growth:.2f}" if finite(growth) else ""))
        p = {"robust": "oscillation gradually raised (Fig. 13)",
             "paper": "keeps stable (Fig. 13)", "gravity-aware": "— (not in the paper)"}[n]
        row(f"walk, {label(n)}", p, ours if not r.get("error") else walk_outcome(r),
            verdicts.walk(n, s["walk"]), "In force: " + in_force(r))
    for n in GAIN_SETS:
        rms = get(s, "walk", n, "metrics", "zmp_est_vs_cop_rms_m")
        p = {"robust": "vibrated (Fig. 14a)", "paper": "smaller vibration, large "
             "unreliable fluctuations (Fig. 14b)", "gravity-aware": DASH}[n]
        row(f"ZMP estimate − true COP RMS, {n}", p, mm(rms), verdicts.BEYOND,
            "x; the paper had no true COP to compare with")
    return Section("compare", "Paper vs flexbiped", [Table(
        ["quantity", "paper", "flexbiped (this run)", "verdict", "note; options in force"],
        rows,
        "The paper's “proposed” controller is our `paper` gain set (eq. 29 exactly); our "
        "`gravity-aware` set is flexbiped's redesign, not in the paper. Paper values as "
        "printed. Verdicts (rules in `flexbiped/report/verdicts.py`): a printed number is "
        "reproduced within ±10 % (the paper's “≈”; ±30 % for D_g); a push claim when "
        "the robot stood and (robust) crossed the ±1 mm band ≥ 3 times or (paper) fewer "
        "times than robust; a walk claim when (robust) the Δx_g band RMS grew > ×1.1 without "
        "a fall or (paper) every step was walked without growth; what the paper could not "
        "measure or did not have is beyond the paper.")])
