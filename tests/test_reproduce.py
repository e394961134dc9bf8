"""End to end: ``flexbiped reproduce --quick`` writes a complete report; ``render`` works or
says clearly why it cannot."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

from tests.conftest import run_cli

SECTIONS = ("compare", "fig3", "design", "fig8", "fig9", "fig12", "fig13", "fig14", "beyond",
            "sensing", "rerun")
STAGES = ("design", "linear", "pattern", "identify", "push", "walk")
CONTROLLERS = ("robust", "paper", "gravity-aware")


@pytest.fixture(scope="module")
def quick_run(tmp_path_factory) -> tuple[Path, object]:
    out = tmp_path_factory.mktemp("reproduce")
    res = run_cli("reproduce", "--quick", "--out", str(out), "--json", timeout=240)
    return out, res


def test_reproduce_quick_exits_cleanly_with_json(quick_run):
    out, res = quick_run
    assert res.returncode == 0, res.stderr[-2000:]
    result = json.loads(res.stdout)  # stdout is one JSON object, progress went to stderr
    assert result["quick"] is True and result["errors"] == {}
    assert Path(result["report"]) == out / "report.html"


def test_report_files_and_images_exist(quick_run):
    out, _ = quick_run
    page = (out / "report.html").read_text(encoding="utf-8")
    assert (out / "report.md").is_file()
    assert (out / "params.toml").is_file() and (out / "biped.xml").is_file()
    srcs = re.findall(r'<(?:img|video)[^>]*\ssrc="([^"]+)"', page)
    assert len(srcs) >= 7  # design, identify, pattern, linear, push, walk COG, walk ZMP
    for src in srcs:
        assert not src.startswith(("/", "http")), src  # relative: the folder is portable
        assert (out / src).is_file(), f"missing {src}"
    for href in re.findall(r'<a href="([^"#]+)"', page):
        assert (out / href).is_file(), f"broken link {href}"


def test_report_has_a_section_per_paper_figure(quick_run):
    out, _ = quick_run
    page = (out / "report.html").read_text(encoding="utf-8")
    md = (out / "report.md").read_text(encoding="utf-8")
    for sid in SECTIONS:
        assert f'<section id="{sid}">' in page
        assert f'<a id="{sid}"></a>' in md
    for fig in ("Fig. 3", "Fig. 8", "Fig. 9", "Fig. 12", "Fig. 13", "Fig. 14", "eq. (29)"):
        assert fig in page and fig in md
    assert "Paper vs flexbiped" in page and "Beyond the paper" in page
    assert "QUICK RUN" in page and "QUICK RUN" in md  # a quick run says so
    assert page.count("<b>The paper:</b>") >= 7  # the paper's claim quoted per figure
    # what a reader of the paper wants: verdicts, parameters, columns, the walk per cycle
    assert "<th>verdict</th>" in page and "<details>" in page
    assert (out / "columns.md").is_file() and "`cop_margin`" in (out / "columns.md").read_text(
        encoding="utf-8")
    for png in ("walk_cycles.png", "walk_lateral.png"):
        assert f'src="{png}"' in page and (out / png).is_file()
    assert '<div class="table-wrap"><table>' in page  # narrow screens scroll the table


def test_summary_json_schema(quick_run):
    out, _ = quick_run
    s = json.loads((out / "summary.json").read_text(encoding="utf-8"))
    assert isinstance(s["schema_version"], int)
    assert s["quick"] is True
    for key in STAGES:
        assert key in s, key
    # the sensing rows (issue 14), two with --quick: the walks at 0 and 2 ms, with the fusion
    assert set(s["sensing"]) == {"delay_0", "delay_2"}
    for row in s["sensing"].values():
        assert not row["fell"] and row["final_mode"] == "two-lasers", row
        assert 0.0 < row["estimate_error_rms_m"] < 0.005
    for key in ("linear", "push", "walk"):
        for c in CONTROLLERS:
            assert c in s[key], (key, c)
    for c in CONTROLLERS:
        assert isinstance(s["push"][c]["fell"], bool)
        assert isinstance(s["walk"][c]["fell"], bool)
    # Designed from the identified belief, as the paper did (eq. 29: k_gp = ω_a² = K_g/M_g
    # with the identified K_g, no longer the paper's 1200 N/m exactly).
    assert s["belief"]["origin"] == "identified"
    assert s["belief"]["stiffness"] == pytest.approx(s["identify"]["K_g"])
    assert s["design"]["stiffness"] == pytest.approx(s["identify"]["K_g"])
    assert s["design"]["k_gp"] == pytest.approx(s["identify"]["K_g"] / 30.0)
    assert s["design"]["k_gp"] == pytest.approx(40.0, rel=0.03)
    for c in CONTROLLERS:
        assert s["walk"][c]["belief"]["stiffness"] == pytest.approx(s["identify"]["K_g"])
        assert s["walk"][c]["options"]["gain_set"] == c
    params = (out / "params.toml").read_text(encoding="utf-8")
    assert "[belief]" in params and "identify:" in params
    assert set(s["versions"]) >= {"python", "flexbiped", "mujoco", "numpy", "scipy",
                                  "control", "matplotlib"}
    # A fall is stated in the report, in words.
    page = (out / "report.html").read_text(encoding="utf-8")
    for c in CONTROLLERS:
        if s["push"][c]["fell"] or s["walk"][c]["fell"]:
            assert f"With the {c} gains the robot fell" in page


def test_clips_present_or_explained(quick_run):
    out, _ = quick_run
    s = json.loads((out / "summary.json").read_text(encoding="utf-8"))
    page = (out / "report.html").read_text(encoding="utf-8")
    for c in CONTROLLERS:
        clip = s["push"][c].get("clip")
        if clip:
            assert (out / clip["file"]).stat().st_size > 1000
            if clip["file"].endswith(".mp4"):  # a poster frame beside it, shown before playback
                assert (out / clip["poster"]).stat().st_size > 1000
                assert f'poster="{clip["poster"]}"' in page
        else:
            assert f"push, {c}: no clip" in page


def test_render_writes_a_video_or_says_why(tmp_path):
    res = run_cli("render", "push", "--controller", "robust", "--seconds", "0.5",
                  "--width", "160", "--height", "96", "--out", str(tmp_path), "--json",
                  "--config", str(_short_push(tmp_path)), timeout=120)
    if res.returncode == 0:
        clip = json.loads(res.stdout)
        assert Path(clip["file"]).is_file() and Path(clip["file"]).stat().st_size > 500
        assert clip["frames"] >= 10
    else:
        assert res.returncode == 2
        lines = [ln for ln in res.stderr.splitlines() if ln.strip()]
        assert len(lines) == 1 and lines[0].startswith("flexbiped: error:"), res.stderr
        assert "Traceback" not in res.stderr


def test_render_refuses_an_unknown_scenario():
    res = run_cli("render", "dance")
    assert res.returncode == 2 and "push, walk" in res.stderr


def _short_push(folder: Path) -> Path:
    cfg = folder / "short.toml"
    cfg.write_text("[push]\nduration = 0.5\nsettle_time = 1.0\n", encoding="utf-8")
    return cfg
