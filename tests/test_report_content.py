"""The report's words: names no reader can misread, verdicts by stated rules, numbers that
keep their digits, the options in force on every run's row, and the HTML's responsive parts.

Built from a hand-made summary (no simulation): what the report must say follows from it.
"""

from __future__ import annotations

import copy
import re

import pytest

from flexbiped.report import html, verdicts
from flexbiped.report.content import build_report, comparison
from flexbiped.report.document import Clip, Figure, Report, Section, Table
from flexbiped.report.format import margin_mm, mm
from flexbiped.report.options import in_force, options_text
from flexbiped.report.sections_paper import fig13

OPTIONS = {"gain_set": "gravity-aware", "lasers_used": True, "pattern_feedforward": True,
           "ankle_spring_feedforward": True, "lateral_tilt_compensation": False,
           "reaction_in_double_support": False}
BELIEF = {"mass": 30.0, "stiffness": 1191.2, "damping": 29.6, "pendulum_length": 0.5,
          "z_g": 0.56, "source": "identify (robust push −15 N)"}


def _push(fell=False, crossings=6):
    r = {"fell": fell, "fall_time": 3.85 if fell else None, "release_time": 1.7,
         "push_start": 1.2, "push_force": -15.0, "push_duration": 0.5,
         "peak_x_com_true_m": 0.03, "cop_range_m": [-0.05, 0.07]}
    if not fell:
        r["metrics_x_com_true"] = {"crossings": crossings, "band_m": 0.001,
                                   "settling_time_s": 3.0, "residual_rms_m": 3.09e-5,
                                   "damping_ratio": 0.08}
    return r


def _walk(fell=False, growth=float("nan")):
    return {"fell": fell, "fall_time": 7.6 if fell else None, "fall_reason": "pelvis low",
            "steps": 8, "steps_completed": 4 if fell else 8, "settle_time": 1.0,
            "travelled_distance": 1.0, "planned_distance": 1.875,
            "metrics": {"dx_g_true_growth": growth, "dx_g_true_band_rms_m": 0.0023,
                        "tracking_rms_true_m": 0.007, "min_cop_margin_m": -5e-17,
                        "cop_on_edge_fraction": 0.16, "band_hz": [0.6, 1.6],
                        "zmp_est_vs_cop_rms_m": 0.02, "dx_g_true_band_rms_per_cycle_m":
                        [0.002, 0.0021, 0.0022, 0.0023, 0.0025]}}


def _summary():
    runs_push = {"robust": _push(), "paper": _push(fell=True), "gravity-aware": _push(crossings=0)}
    runs_walk = {"robust": _walk(growth=1.5), "paper": _walk(fell=True),
                 "gravity-aware": _walk(growth=1.0)}
    for r in (*runs_push.values(), *runs_walk.values()):
        r["options"], r["belief"] = dict(OPTIONS), dict(BELIEF)
    return {
        "design": {"mass": 30.0, "omega_a": 6.3246, "resonance_ratio": 2.2361, "k_gp": 40.0,
                   "k_gv": 25.298, "K_r": 0.13333,
                   "gravity_aware": {"k_gp": 92.65, "k_gv": 25.3, "K_r": 0.0895,
                                     "resonance_ratio": 1.92}},
        "identify": {"K_g": 1191.2, "D_g": 29.56, "true": {"K_g": 1191.2, "D_g": 29.43}},
        "push": runs_push, "walk": runs_walk,
    }


def test_comparison_has_a_verdict_per_row_by_the_rules():
    table = comparison(_summary()).blocks[0]
    assert isinstance(table, Table) and table.header[3] == "verdict"
    by_row = {r[0]: r[3] for r in table.rows}
    assert by_row["K_g [N/m]"] == "reproduced"  # 1191 within 10 % of ≈ 1200
    push = {k.split(", ", 1)[1].split(" ")[0]: v for k, v in by_row.items()
            if k.startswith("push, ")}
    assert push == {"robust": "reproduced", "paper": "not reproduced (fell)",
                    "gravity-aware": "beyond the paper"}
    walk = {k.split(", ", 1)[1].split(" ")[0]: v for k, v in by_row.items()
            if k.startswith("walk, ")}
    assert walk == {"robust": "reproduced", "paper": "not reproduced (fell)",
                    "gravity-aware": "beyond the paper"}
    allowed = ("reproduced", "not reproduced", "beyond the paper", "input", "undecided")
    assert all(v.startswith(allowed) for v in by_row.values())


def test_verdict_rules_at_their_edges():
    runs = {"robust": _push(crossings=2), "paper": _push(crossings=3)}
    assert verdicts.push("robust", runs).startswith("not reproduced")  # < 3 crossings
    assert verdicts.push("paper", runs).startswith("not reproduced")  # not fewer than robust
    assert verdicts.walk("robust", {"robust": _walk(growth=1.05)}).startswith("not reproduced")
    assert verdicts.walk("robust", {"robust": _walk()}).startswith("undecided")  # 2 steps
    assert verdicts.walk("paper", {"paper": _walk()}).startswith("undecided")
    assert verdicts.number(1320.0, 1200.0) == "reproduced"
    assert verdicts.number(1330.0, 1200.0).startswith("not reproduced (1.11×")


def test_the_papers_proposed_controller_is_never_read_as_ours():
    """Every quoted claim that says "proposed" says at once which of our sets that is, and
    the gravity-aware result is labelled as not the paper's."""
    sec = fig13(_summary())
    claim = sec.blocks[0]
    assert "proposed" in claim.text
    assert "`paper` gain set" in claim.reading and "not the paper's" in claim.reading
    bullets = next(b for b in sec.blocks if hasattr(b, "items"))
    ga = next(i for i in bullets.items if i.startswith("gravity-aware"))
    assert "not in the paper" in ga
    page = html.render(Report("t", [sec]))
    quote = re.search(r"<blockquote>(.*?)</blockquote>", page, re.S).group(1)
    assert "<code>paper</code> gain set" in quote


def test_every_run_row_lists_the_options_in_force():
    s = _summary()
    sec = fig13(s)
    table = next(b for b in sec.blocks if isinstance(b, Table))
    assert table.header[-1] == "options in force"
    for row in table.rows:
        assert row[-1].startswith("on: lasers, pattern FF, spring FF; off: tilt comp.")
        assert "K_g 1191 N/m" in row[-1] and "identify (robust push" in row[-1]
    cmp_rows = [r for r in comparison(s).blocks[0].rows if r[0].startswith(("push", "walk"))]
    assert all("on: lasers" in r[4] for r in cmp_rows)
    # a summary from before the options existed: an old walk's pattern_feedforward, or words
    assert options_text({"pattern_feedforward": False}) == "off: pattern FF"
    assert in_force({}) == "not recorded in this summary"


@pytest.mark.parametrize("x,text", [(3.09e-5, "0.031 mm"), (0.0094, "9.4 mm"),
                                    (0.12034, "120.3 mm"), (0.0, "0.0 mm"), (None, "—")])
def test_small_lengths_keep_two_significant_digits(x, text):
    assert mm(x) == text


def test_margin_on_an_edge_reads_zero_not_noise():
    assert margin_mm(-5e-17) == "0.0 mm (on an edge)"
    assert margin_mm(-0.002) == "-2.0 mm" and margin_mm(0.0123) == "12.3 mm"


def test_html_wraps_tables_and_gives_videos_a_poster_and_figures_a_headline():
    rep = Report("t", [Section("a", "A", [
        Table(["a", "verdict"], [["x", "not reproduced (fell)"]]),
        Clip("push_paper.mp4", "push, paper", "push_paper.poster.png"),
        Figure("walk_cycles.png", "caption", "Δx_g grows ×1.5 under robust control"),
    ])])
    page = html.render(rep)
    assert '<div class="table-wrap"><table>' in page and "overflow-x: auto" in page
    assert 'class="verdict-not-reproduced"' in page
    assert 'poster="push_paper.poster.png"' in page
    head = page.index("Δx_g grows ×1.5")
    assert head < page.index('src="walk_cycles.png"')  # the headline comes first


def test_build_report_survives_missing_stages_and_shows_parameters():
    s = copy.deepcopy(_summary())
    s.update({"command": "flexbiped reproduce", "elapsed_s": 1.0, "workers": 1,
              "quick": True, "render": {"available": False, "reason": "no GL"}})
    rep = build_report(s, "[gait]\nsteps = 2\n")
    page = html.render(rep)
    assert "<details><summary>" in page and "steps = 2" in page
    assert "not available" in page  # sections whose stage is missing say so
