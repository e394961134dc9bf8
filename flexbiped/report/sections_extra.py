"""The report's sections beyond the paper's figures: the gravity coupling, and how to rerun."""

from __future__ import annotations

from typing import Any

from flexbiped.log import columns
from flexbiped.params import GAIN_SETS
from flexbiped.report import headlines
from flexbiped.report.document import (
    Bullets,
    Code,
    Details,
    Figure,
    Links,
    Paragraph,
    Section,
    Table,
)
from flexbiped.report.format import fixed, get, mm, poles
from flexbiped.report.options import options_of
from flexbiped.report.outcomes import push_outcome, push_sentence, walk_outcome, walk_sentence

_STAGE_ORDER = ["design", "linear", "pattern", "model", "identify", "push", "walk", "sensing"]


def beyond(s: dict[str, Any]) -> Section:
    """The gravity coupling: why eq. (29) is unstable here, and the gravity-aware design."""
    d = s["design"]
    sec = Section("beyond", "Beyond the paper: the gravity coupling")
    if d.get("error"):
        sec.blocks.append(Paragraph(f"The design stage failed: {d['error']}.", note=True))
        return sec
    ga = d["gravity_aware"]
    const, top = d["paper_pendulum_constant_term"], d["paper_pendulum_max_real_pole"]
    stable = top < 0
    sec.blocks += [
        Paragraph(
            "The two-mass model of Fig. 4 leaves gravity out. On its flexible ankle the body is "
            f"an inverted pendulum of height ℓ = {d['pendulum_length']:g} m: M_g ẍ_l = "
            "K_g (x_m − x_l) + (M_g g/ℓ) x_m, with x measured from the ankle axis. With the "
            "eq. (29) gains the closed loop's characteristic polynomial then has the constant "
            f"term k_gp ω_a² − K_r K_g g/ℓ = {const:.1f} s⁻⁴"
            + (", negative, so one real pole lies in the right half-plane: "
               f"{top:+.3f} rad/s. The paper's gains are unstable on this plant."
               if not stable else f"; every pole is in the left half-plane (largest real "
                                  f"part {top:+.3f} rad/s)."), note=not stable),
        Bullets([
            f"Eq. (29) gains, pendulum plant, D_g = 0: poles {poles(d['paper_poles_pendulum'])} "
            "rad/s.",
            f"What the simulated robot did with them — push: {push_outcome(s['push']['paper'])}"
            f"; walk: {walk_outcome(s['walk']['paper'])}.",
        ]),
        Paragraph(
            "The gravity-aware design (the `gravity-aware` gain set) keeps the paper's "
            "structure and its target — all four poles at −ω_a — but matches the pendulum plant's "
            f"polynomial: k_gp = {ga['k_gp']:.3f} 1/s², k_gv = {ga['k_gv']:.3f} 1/s, "
            f"K_r = {ga['K_r']:.5f} 1/kg (resonance ratio {ga['resonance_ratio']:.3f})."),
        Bullets([
            f"Poles on the pendulum plant, D_g = 0: {poles(ga['poles'])} rad/s; with "
            f"D_g = {d['damping']:g} N s/m: {poles(ga['poles_damped'])} rad/s.",
            f"The same gains on the two-mass plant: {poles(ga['poles_two_mass'])} rad/s.",
            _static_gain(ga, options_of(get(s, "walk", "gravity-aware") or {}).get(
                "pattern_feedforward")),
        ]),
        Figure("design.png", "Pole map and step responses of the eq. (29) and the "
               "gravity-aware gains on the two-mass and the pendulum plant.",
               headlines.design(d)),
        Paragraph("What the runs showed with each gain set:"),
        Bullets([f"push — {push_sentence(n, s['push'][n]).rstrip('.')}"
                 + _residual_ratio(s, n) + "." for n in GAIN_SETS]
                + [f"walk — {walk_sentence(n, s['walk'][n])}" for n in GAIN_SETS]),
    ]
    return sec


def robustness(s: dict[str, Any]) -> Section:
    """The robustness map: fell / residual vibration over push force × ankle stiffness."""
    r = s["robustness"]
    sec = Section("robustness", "Robustness map: push force × ankle stiffness (beyond the "
                                "paper)")
    if r.get("error"):
        sec.blocks.append(Paragraph(f"The robustness map failed: {r['error']}.", note=True))
        return sec
    sec.blocks.append(Paragraph(
        "Each cell is a push experiment (single stance, push held 0.5 s, shortened to 5 s "
        "after the release) with the simulated ankle's k_θ scaled; the controller keeps "
        "its belief (the one its gains were designed from). Colour: RMS of the true COG "
        "about its final value from 1 s after the release; ×: the robot fell."))
    sec.blocks.append(Figure(r["figure"], "Residual vibration after a push vs push force and "
                             "ankle-stiffness scale, robust vs gravity-aware gains.",
                             headlines.robustness(r)))
    header = ["push [N]", "k_θ scale"] + [f"{c}: residual RMS" for c in r["controllers"]]
    rows = []
    for f in r["push_forces"]:
        for k in r["stiffness_scales"]:
            key = f"{f!r},{k!r}"
            row = [f"{f:g}", f"{k:g}"]
            for c in r["controllers"]:
                if r["fell_by_controller"][c].get(key):
                    row.append("FELL")
                else:
                    v = r["residual_rms_m_by_controller"][c].get(key)
                    row.append(mm(v) if v is not None else "—")
            rows.append(row)
    sec.blocks.append(Table(header, rows, f"{r['runs']} runs, {r['failed']} failed, "
                                          f"{r['wall_s']:.0f} s; data in {r['csv']}."))
    return sec


def _static_gain(ga: dict[str, Any], feedforward: Any) -> str:
    """What the gravity-aware gains' DC gain on the pendulum plant means for a held command."""
    dc = ga["dc_gain_pendulum"]
    side = "beyond" if dc > 1 else "short of"
    return (f"Static gain x_com/x_cmd of these gains on the pendulum plant: {dc:.3f} (on the "
            f"two-mass plant: {ga['dc_gain_two_mass']:.3f}). Held still, a COG command c "
            f"from the ankle axis leaves the true COG at {dc:.2f} c, {side} it: gravity "
            "loads the spring, and the reaction-force feedback moves the motor side toward "
            "the deflection against a soft position gain. The walk therefore feeds the "
            "pattern forward through the inverse pendulum (`pattern_feedforward` = "
            f"{feedforward} in this run).")


def _residual_ratio(s: dict[str, Any], name: str) -> str:
    """``"; 0.16× robust's residual RMS"`` when both stood."""
    mine = get(s, "push", name, "metrics_x_com_true", "residual_rms_m")
    robust = get(s, "push", "robust", "metrics_x_com_true", "residual_rms_m")
    if name == "robust" or mine is None or not robust:
        return ""
    return f"; {mine / robust:.2f}× robust's residual RMS"


def rerun(s: dict[str, Any]) -> Section:
    """The files to rerun the run, the robot, the versions, the stage times."""
    sec = Section("rerun", "Rerunning this report")
    sec.blocks += [
        Paragraph(f"This report was made by `{s['command']}` "
                  f"({s['elapsed_s']:.0f} s on {s['workers']} worker processes, finished "
                  f"{s['finished']}). `params.toml` holds the run's exact parameters"
                  + (" (with the --quick shortenings applied)" if s["quick"] else "")
                  + "; `biped.xml` is the simulated robot as MJCF. To rerun:"),
        Code("flexbiped reproduce --config params.toml --out results-again"
             + (" --quick" if s["quick"] else "")),
        Links([("params.toml", "params.toml"), ("biped.xml", "biped.xml"),
               ("summary.json", "summary.json"), ("report.md", "report.md"),
               ("columns.md", "columns.md")]),
    ]
    m = s.get("model", {})
    if not m.get("error"):
        sec.blocks.append(Bullets([
            f"Robot: {m['total_mass']:.2f} kg ({m['mass_above_hinge']:.2f} kg above a support "
            f"hinge), {m['nu']} actuated joints and two passive ankle hinges; hip height "
            f"upright {m['hip_height_upright']:.3f} m; nominal COG height "
            f"{m['cog_height_nominal']:.3f} m, {m['cog_above_hinge']:.3f} m above the hinge.",
            f"Ankle hinge {mm(m['hinge_height'])} above the sole, k_θ = "
            f"{m['ankle_stiffness']:.1f} N m/rad, c_θ = {m['ankle_damping']:.2f} N m s/rad; "
            f"foot {m['foot_length']:.3f} m long.",
            f"Lasers {m['laser_height']:.3f} m above the floor, L = {m['laser_spacing']:.3f} m "
            f"apart, lever l = {m['lever_l']:.3f} m ahead of the hinge (paper: 0.69 m, "
            "L = 0.41 m).",
        ]))
    files = [(f, f) for stage in ("identify", "pattern", "linear") for f in
             get(s, stage, "files") or [] if f.endswith(".csv")]
    files += [(f, f) for sc in ("push", "walk") for n in GAIN_SETS
              for f in get(s, sc, n, "files") or [] if f.endswith(".csv")]
    sec.blocks += [
        Paragraph("Logs (CSV, one row per 1 ms control period; every column's unit and "
                  "meaning in `columns.md`):"),
        Links(files),
        Details("Column dictionary (units of every CSV column)", columns.markdown()),
        Table(["package", "version"], [[k, v] for k, v in s["versions"].items()],
              "Package versions of this run."),
        Table(["stage", "time"], [[k, fixed(v, 1, "s")] for k, v in sorted(
            s["stage_seconds"].items(), key=lambda kv: _STAGE_ORDER.index(kv[0].split(".")[0]))],
              "Wall time of each stage in its worker (clips included)."),
    ]
    return sec
