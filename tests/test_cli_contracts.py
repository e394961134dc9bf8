"""CLI contracts of the simulation commands (issues 4, 5, 8; DESIGN.md "Conventions"):
``--json`` prints exactly one JSON object on stdout with the keys the issues require,
``--out`` writes the documented files and CSV columns, a fall is a result (exit 0).

Runs are shortened by a TOML config (1 s of stance, 2–4 s after the release) and each
command runs once per module, as a user would run it (a subprocess).
"""

import json
import math
import subprocess
import sys

import mujoco
import numpy as np
import pytest

from flexbiped.log.csv_log import read_csv

PUSH_COLUMNS = ("t", "support", "x_cmd", "x_g", "dx_g_est", "dx_g_true", "x_com_true")
WALK_COLUMNS = ("t", "support", "x_cmd", "x_g", "dx_g_est", "dx_g_true", "x_com_true",
                "x_zmp_est", "x_cop_true", "y_cop_true", "pelvis_z", "laser_valid")


def run_cli(*args: str) -> subprocess.CompletedProcess:
    """The CLI in a subprocess (conftest's ``cli`` fixture is function-scoped)."""
    return subprocess.run([sys.executable, "-c", "from flexbiped.cli import main; main()",
                           *args], capture_output=True, text=True, timeout=600)


def _toml(path, duration, settle=1.0):
    path.write_text(f"[push]\nduration = {duration}\nsettle_time = {settle}\n")
    return str(path)


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("cli")
    short = _toml(tmp / "short.toml", 2.0)
    ident = _toml(tmp / "ident.toml", 4.0)  # the CSV fit picks its own window: ≥ 2 cycles
    paper = _toml(tmp / "paper.toml", 3.5)  # eq. (29) falls ≈ 2.3 s after the release
    out = {}
    for name, args in {
        "push": ("push", "--controller", "gravity-aware", "--config", short),
        "push_paper": ("push", "--controller", "paper", "--config", paper),
        "walk": ("walk", "--steps", "1"),
        "identify": ("identify", "--config", ident),
        "model": ("model",),
    }.items():
        folder = tmp / name
        out[name] = (run_cli(*args, "--json", "--out", str(folder)), folder)
    out["from_csv"] = (run_cli("identify", "--from-csv", str(tmp / "identify" / "identify.csv"),
                               "--json"), None)
    out["bench"] = (run_cli("bench", "--steps", "1", "--no-process", "--repeat", "1", "--json"),
                    None)
    return out


def _json(res):
    assert res.returncode == 0, res.stderr
    assert res.stdout.lstrip().startswith("{")
    d = json.loads(res.stdout)  # the whole stdout is one object: nothing else is there
    assert isinstance(d, dict)
    assert "Traceback" not in res.stderr
    return d


def _csv(path, columns):
    assert path.is_file(), path
    tab = read_csv(path)
    missing = [c for c in columns if c not in tab]
    assert not missing, missing
    assert tab["t"][0] == 0.0
    np.testing.assert_allclose(np.diff(tab["t"]), 0.001, atol=1e-9)
    assert set(tab["support"]) <= {"right", "left"}
    return tab


def test_push_json_and_files(runs):
    res, folder = runs["push"]
    d = _json(res)
    for k in ("fell", "fall_time", "release_time", "push_force"):
        assert k in d, k
    assert d["fell"] is False and d["fall_time"] is None
    assert d["release_time"] == pytest.approx(1.5)  # settle 1.0 + push 0.5
    assert d["push_force"] == -15.0
    metrics = [k for k in d if k.startswith("metrics")]
    assert metrics
    for k in ("settling_time_s", "crossings", "residual_rms_m", "damping_ratio", "band_m"):
        assert k in d["metrics_x_com_true"], k
    assert sorted(p.name for p in folder.iterdir()) == [
        "push_gravity-aware.csv", "push_gravity-aware.json", "push_gravity-aware.png",
        "push_gravity-aware_state.csv"]  # the state log, for replay
    tab = _csv(folder / "push_gravity-aware.csv", PUSH_COLUMNS)
    assert len(tab["t"]) == round((1.5 + 2.0) / 0.001)
    # full precision: the JSON's numbers are reproduced exactly from the CSV
    assert d["peak_x_com_true_m"] == float(np.max(np.abs(tab["x_com_true"])))
    np.testing.assert_allclose(tab["dx_g_true"], tab["x_com_true"] - tab["x_g"], atol=0.05)
    assert json.loads((folder / "push_gravity-aware.json").read_text()) == d
    assert (folder / "push_gravity-aware.png").stat().st_size > 10_000


def test_fall_is_a_result_with_exit_zero(runs):
    res, folder = runs["push_paper"]
    d = _json(res)
    print(f"\npush paper: fell={d['fell']} at {d['fall_time']} s (release {d['release_time']})")
    assert d["fell"] is True
    assert d["release_time"] < d["fall_time"] <= 5.0
    tab = _csv(folder / "push_paper.csv", PUSH_COLUMNS)
    assert tab["t"][-1] == pytest.approx(d["fall_time"], abs=1.5e-3)  # stopped at the fall


def test_walk_json_and_files(runs):
    res, folder = runs["walk"]
    d = _json(res)
    for k in ("fell", "fall_time", "planned_distance", "travelled_distance", "metrics"):
        assert k in d, k
    m = d["metrics"]
    for k in ("dx_g_true_band_rms_m", "dx_g_true_growth", "tracking_rms_true_m",
              "zmp_est_vs_cop_rms_m", "min_cop_margin_m", "band_hz"):
        assert k in m, k
    assert d["planned_distance"] == pytest.approx(0.0625)  # half the 0.125 m first step
    assert {"walk_gravity-aware.csv", "walk_cog_gravity-aware.png",
            "walk_zmp_gravity-aware.png", "walk_gravity-aware_state.csv"} <= {
        p.name for p in folder.iterdir()}
    tab = _csv(folder / "walk_gravity-aware.csv", WALK_COLUMNS)
    state = read_csv(folder / "walk_gravity-aware_state.csv")
    assert {"t", "root_x", "root_qw"} <= set(state)  # one pose per logged period (replay),
    assert len(state["t"]) == len(tab["t"])  # at the end of the period (MuJoCo's clock)
    np.testing.assert_allclose(state["t"], tab["t"] + 0.001, rtol=0, atol=1e-9)
    assert set(np.unique(tab["laser_valid"])) <= {0.0, 1.0}  # booleans as 1/0
    assert d["travelled_distance"] == float(tab["x_com_true"][-1] - tab["x_com_true"][0])
    assert d["metrics"]["laser_valid_fraction"] == pytest.approx(np.mean(tab["laser_valid"]))
    assert len(tab["t"]) == (round((d["fall_time"]) / 0.001) + 1 if d["fell"]
                             else round((1.0 + d["pattern_duration"] + 1.0) / 0.001))


def test_one_step_walk_does_not_fall(runs):
    d = _json(runs["walk"][0])
    assert d["fell"] is False
    assert d["travelled_distance"] == pytest.approx(d["planned_distance"], rel=0.10)


def test_identify_json_files_and_from_csv(runs):
    res, folder = runs["identify"]
    d = _json(res)
    for k in ("M_g", "K_g", "D_g", "omega_n", "zeta", "release_time", "true"):
        assert k in d, k
    assert d["M_g"] == 30.0 and d["release_time"] == pytest.approx(1.5)
    assert d["K_g"] == pytest.approx(1200, rel=0.1) and d["D_g"] == pytest.approx(30, rel=0.3)
    assert {"K_g", "D_g"} <= set(d["true"])
    assert {"identify.csv", "identify.json", "identify.png"} <= {p.name for p in folder.iterdir()}
    tab = read_csv(folder / "identify.csv")
    assert {"t", "dx_g_est", "dx_g_true"} <= set(tab)
    f = _json(runs["from_csv"][0])
    for k in ("M_g", "K_g", "D_g", "omega_n", "zeta", "release_time"):
        assert k in f, k
    # the fit of the written CSV finds the same plant (its window starts at a later peak)
    assert f["K_g"] == pytest.approx(d["K_g"], rel=0.02)
    assert f["D_g"] == pytest.approx(d["D_g"], rel=0.1)
    assert f["release_time"] >= d["release_time"]


def test_model_json_and_mjcf(runs):
    res, folder = runs["model"]
    d = _json(res)
    assert d["total_mass"] == pytest.approx(35.0)
    assert d["nu"] == 12 and d["laser_beams_see_floor_only"] is True
    xml = folder / "biped.xml"
    model = mujoco.MjModel.from_xml_path(str(xml))  # self-contained MJCF
    assert model.nu == 12 and float(model.body_subtreemass[0]) == pytest.approx(35.0)
    assert model.nkey >= 1


def test_bench_json(runs):
    d = _json(runs["bench"][0])
    for k in ("mj_step_us", "closed_loop_step_us", "controller_step_us", "realtime_factor",
              "walker_step_us", "walker_stabilizer_step_us"):
        assert k in d and math.isfinite(d[k]) and d[k] > 0, k
    assert "walk_process_wall_s" not in d  # --no-process
    assert d["repeat"] == 1 and len(d["closed_loop_us_runs"]) == 1
    assert d["controller_step_numpy_us"] > 0 and d["machine"]["cpu_count"] >= 1
    # the longest step of the walk, its first period included (a measurement, not a limit
    # asserted here: speed targets live in the bench)
    assert d["controller_step_max_us"] >= d["controller_step_p99_us"] > 0
