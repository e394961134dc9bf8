"""Sweeps: grid specs, seeds from parameter values, failed runs recorded, and the same CSV on
the local process pool and on a local Ray cluster."""

import hashlib
import math
import subprocess
import sys

import pytest

from flexbiped.cli import main
from flexbiped.errors import ConfigError
from flexbiped.log.csv_log import read_csv
from flexbiped.params import Config, with_overrides
from flexbiped.sweep.grid import grid_points, parse_spec, parse_specs, spaced_values
from flexbiped.sweep.run_one import Task, derive_seed, run_one, task_seed

SHORT_PUSH = "[push]\nduration = 1.0\nsettle_time = 0.6\n"


def test_spec_values_inclusive_and_named_by_config():
    cfg = Config()
    p = parse_spec(cfg, "push_force=-10:-30:5")
    assert p.path == "push.push_force" and p.name == "push_force"
    assert p.values == (-10.0, -15.0, -20.0, -25.0, -30.0)
    assert parse_spec(cfg, "ankle_stiffness_scale=0.5:1.5:3").path == \
        "robot.ankle_stiffness_scale"
    assert parse_spec(cfg, "K_r=0:0.2:3").values == pytest.approx((0.0, 0.1, 0.2))
    assert parse_spec(cfg, "K_r=0:0.2:3").path == "controller.K_r"
    # end points exact even where linspace arithmetic is not
    v = spaced_values(0.1, 0.7, 7)
    assert v[0] == 0.1 and v[-1] == 0.7 and len(v) == 7


def test_n_one_means_start_and_integer_fields():
    cfg = Config()
    assert parse_spec(cfg, "push_force=-12:99:1").values == (-12.0,)
    p = parse_spec(cfg, "seed=0:10:3")
    assert p.values == (0, 5, 10) and all(type(v) is int for v in p.values)


def test_grid_is_cartesian_last_spec_fastest():
    specs = parse_specs(Config(), ["push_force=-10:-20:2", "ankle_stiffness_scale=1:2:3"])
    pts = grid_points(specs)
    assert len(pts) == 6
    assert pts[0] == {"push_force": -10.0, "ankle_stiffness_scale": 1.0}
    assert pts[1] == {"push_force": -10.0, "ankle_stiffness_scale": 1.5}
    assert pts[5] == {"push_force": -20.0, "ankle_stiffness_scale": 2.0}


@pytest.mark.parametrize("spec, words", [
    ("push_force", "NAME=START:STOP:N"),
    ("push_force=1:2", "NAME=START:STOP:N"),
    ("nonsense=1:2:3", "unknown parameter 'nonsense'"),
    ("push_force=a:2:3", "START 'a'"),
    ("push_force=1:2:0", "N = 0"),
    ("push_force=1:2:2.5", "N '2.5'"),
    ("ankle_stiffness_scale=-1:1:3", "robot.ankle_stiffness_scale"),
    ("seed=0:1:3", "integers"),
    ("first_support=1:2:2", "not a numeric parameter"),
    ("pattern_feedforward=0:1:2", "not a numeric parameter"),
    ("K_fp=1:2:2", "not a numeric parameter"),
])
def test_bad_specs_exit_2_with_one_line(spec, words, capsys):
    with pytest.raises(SystemExit) as ex:
        main(["sweep", "--param", spec, "--json"])
    assert ex.value.code == 2
    err = capsys.readouterr()
    assert err.out == ""
    lines = err.err.strip().splitlines()
    assert len(lines) == 1 and spec in lines[0] and words in lines[0], err.err


def test_bad_options_exit_2(capsys):
    for argv, words in ((["--scenario", "run"], "--scenario"),
                        (["--executor", "slurm"], "--executor"),
                        (["--metric", "beauty"], "--metric"),
                        (["--workers", "0"], "--workers"),
                        (["--address", "auto"], "--address"),
                        ([], "--param")):
        base = [] if "--param" in words else ["--param", "push_force=-10:-20:2"]
        with pytest.raises(SystemExit) as ex:
            main(["sweep", *base, *argv])
        assert ex.value.code == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and words in err[0], err


def test_duplicate_parameter_refused():
    with pytest.raises(ConfigError, match="already swept"):
        parse_specs(Config(), ["K_r=0:1:2", "controller.K_r=0:1:2"])


def test_seed_is_stable_and_order_independent():
    a = {"push.push_force": -15.0, "robot.ankle_stiffness_scale": 0.8}
    b = {"robot.ankle_stiffness_scale": 0.8, "push.push_force": -15.0}
    canon = repr((0, [("push.push_force", -15.0), ("robot.ankle_stiffness_scale", 0.8)]))
    expected = int.from_bytes(hashlib.sha256(canon.encode()).digest()[:8], "big") >> 11
    assert derive_seed(a) == derive_seed(b) == expected
    # the same in a fresh interpreter with another hash seed (no use of Python's hash())
    code = ("from flexbiped.sweep.run_one import derive_seed; "
            "print(derive_seed({'robot.ankle_stiffness_scale': 0.8, 'push.push_force': -15.0}))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         env={"PYTHONHASHSEED": "12345", "PATH": "/usr/bin:/bin"}, check=True)
    assert int(out.stdout) == expected
    assert derive_seed({**a, "push.push_force": -15.5}) != expected
    assert derive_seed(a, base_seed=1) != expected
    assert derive_seed({"push.push_force": -15}) == derive_seed({"push.push_force": -15.0})
    cfg = Config()
    # bare name and dotted path give the same seed; a swept seed is used as it is
    assert task_seed(Task(cfg, "push", "robust", {"K_r": 0.1})) == \
        task_seed(Task(cfg, "push", "robust", {"controller.K_r": 0.1}))
    assert task_seed(Task(cfg, "push", "robust", {"seed": 7, "K_r": 0.1})) == 7


def test_exception_inside_a_run_is_recorded(monkeypatch):
    import flexbiped.sim.push as push

    def boom(cfg, controller, progress=None):
        raise RuntimeError(f"solver blew up\nat push {cfg.push.push_force}")

    monkeypatch.setattr(push, "run_push", boom)
    row = run_one(Task(Config(), "push", "robust", {"push_force": -12.0}))
    assert row["status"] == "failed" and row["push_force"] == -12.0
    assert row["error"] == "RuntimeError: solver blew up at push -12.0"
    assert row["seed"] == task_seed(Task(Config(), "push", "robust", {"push_force": -12.0}))
    assert math.isnan(row["fell"])


def test_failing_point_does_not_abort_the_sweep(cli, tmp_path):
    # Each value is valid alone, but timestep 2 ms with control period 3 ms is not an integer
    # ratio: that one point fails inside its run, the three others complete.
    (tmp_path / "c.toml").write_text(SHORT_PUSH + "[sim]\ncontrol_period = 0.002\n")
    res = cli("sweep", "--scenario", "push", "--controller", "robust",
              "--param", "timestep=0.001:0.002:2", "--param", "control_period=0.002:0.003:2",
              "--config", str(tmp_path / "c.toml"), "--workers", "2",
              "--out", str(tmp_path), "--json")
    assert res.returncode == 0, res.stderr
    import json

    d = json.loads(res.stdout)
    assert (d["runs"], d["failed"]) == (4, 1)
    assert {"executor", "runs", "failed", "wall_s", "runs_per_s"} <= set(d)
    c = read_csv(tmp_path / "sweep.csv")
    assert list(c["timestep"]) == [0.001, 0.001, 0.002, 0.002]
    assert list(c["control_period"]) == [0.002, 0.003, 0.002, 0.003]
    assert list(c["status"]) == ["ok", "ok", "ok", "failed"]
    assert "integer multiple" in c["error"][3] and c["error"][0] == ""
    assert (tmp_path / "sweep.png").stat().st_size > 10_000


def test_local_and_ray_give_identical_csvs(cli, tmp_path):
    try:
        import ray  # noqa: F401
    except ImportError:
        pytest.skip("ray is not installed (pip install 'flexbiped[ray]')")
    (tmp_path / "short.toml").write_text(SHORT_PUSH)
    args = ["sweep", "--scenario", "push", "--controller", "gravity-aware",
            "--param", "push_force=-10:-20:2", "--param", "ankle_stiffness_scale=0.9:0.9:1",
            "--config", str(tmp_path / "short.toml"), "--workers", "2", "--json"]
    import json

    out = {}
    for ex in ("local", "ray"):
        res = cli(*args, "--executor", ex, "--out", str(tmp_path / ex))
        assert res.returncode == 0, res.stderr
        d = json.loads(res.stdout)
        assert d["executor"] == ex and (d["runs"], d["failed"]) == (2, 0), d
        out[ex] = (tmp_path / ex / "sweep.csv").read_text()
    assert out["local"] == out["ray"]
    c = read_csv(tmp_path / "local" / "sweep.csv")
    assert list(c["push_force"]) == [-10.0, -20.0]
    assert len(set(c["seed"])) == 2
    assert list(c["seed"]) == [float(task_seed(Task(Config(), "push", "gravity-aware", {
        "push_force": f, "ankle_stiffness_scale": 0.9}))) for f in (-10.0, -20.0)]
    # the harder push moves the true COG further: the rows are real, distinct runs
    assert c["peak_x_com_true_m"][1] > c["peak_x_com_true_m"][0] > 0


def test_missing_ray_is_one_line(monkeypatch):
    from flexbiped.sweep.executors import import_ray

    monkeypatch.setitem(sys.modules, "ray", None)
    with pytest.raises(ConfigError, match=r"pip install 'flexbiped\[ray\]'"):
        import_ray()


def test_overrides_combination_seeded_like_run(monkeypatch):
    """run_one applies the point and the derived seed to the config it runs."""
    import flexbiped.sim.push as push

    seen = {}

    def fake(cfg, controller, progress=None):
        seen["cfg"] = cfg
        return {}, {"fell": True, "fall_time": 1.25}

    monkeypatch.setattr(push, "run_push", fake)
    base = with_overrides(Config(), {"sim.seed": 3})
    row = run_one(Task(base, "push", "paper", {"push_force": -18.0, "K_r": 0.05}))
    cfg = seen["cfg"]
    assert cfg.push.push_force == -18.0 and cfg.controller.K_r == 0.05
    assert cfg.sim.seed == row["seed"] == derive_seed(
        {"push.push_force": -18.0, "controller.K_r": 0.05}, 3)
    assert row["status"] == "ok" and row["fell"] is True and row["fall_time"] == 1.25


def test_unreachable_ray_address_is_refused_quickly(capsys):
    pytest.importorskip("ray", reason="ray is not installed (pip install 'flexbiped[ray]')")
    import time

    t0 = time.perf_counter()
    with pytest.raises(SystemExit) as ex:
        main(["sweep", "--param", "push_force=-10:-20:2", "--executor", "ray",
              "--address", "127.0.0.1:1"])
    assert ex.value.code == 2 and time.perf_counter() - t0 < 10
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "cannot reach the Ray cluster at '127.0.0.1:1'" in err[0]


def test_robustness_map_rows_and_figure(tmp_path):
    from flexbiped.sweep.robustness import robustness_map

    r = robustness_map(controllers=("robust", "gravity-aware"), push_forces=(-12.0,),
                       stiffness_scales=(0.9, 1.1), workers=2, out=tmp_path,
                       run_length={"push.settle_time": 0.6, "push.duration": 1.5})
    assert (r["runs"], r["failed"]) == (4, 0)
    assert [(x["controller"], x["ankle_stiffness_scale"]) for x in r["rows"]] == [
        ("robust", 0.9), ("robust", 1.1), ("gravity-aware", 0.9), ("gravity-aware", 1.1)]
    assert set(r["fell_by_controller"]) == {"robust", "gravity-aware"}
    assert set(r["residual_rms_m_by_controller"]["robust"]) == {"-12.0,0.9", "-12.0,1.1"}
    # same point, same seed for both gain sets (common noise), different results
    seeds = {(x["push_force"], x["ankle_stiffness_scale"]): set() for x in r["rows"]}
    for x in r["rows"]:
        seeds[(x["push_force"], x["ankle_stiffness_scale"])].add(x["seed"])
    assert all(len(s) == 1 for s in seeds.values())
    assert r["rows"][0]["peak_x_com_true_m"] != r["rows"][2]["peak_x_com_true_m"]
    assert (tmp_path / "robustness.png").stat().st_size > 20_000
    assert read_csv(tmp_path / "robustness.csv")["controller"].tolist() == [
        "robust", "robust", "gravity-aware", "gravity-aware"]
