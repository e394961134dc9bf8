"""The design, linear and pattern commands: JSON keys, CSV columns, one-line errors (exit 2)."""

import json

import numpy as np
import pytest

from flexbiped.log.csv_log import read_csv


def ok_json(res):
    assert res.returncode == 0, res.stderr
    return json.loads(res.stdout)


def test_design_json_and_png(cli, tmp_path):
    d = ok_json(cli("design", "--mass", "30", "--stiffness", "1200", "--json", "--out",
                    str(tmp_path)))
    for k in ("k_gp", "k_gv", "K_r", "omega_a", "omega_m", "resonance_ratio", "poles",
              "paper_poles_pendulum", "gravity_aware"):
        assert k in d
    assert d["k_gp"] == pytest.approx(40.0) and d["K_r"] == pytest.approx(4 / 30)
    assert d["k_gv"] == pytest.approx(25.298, abs=1e-3)
    assert all(len(p) == 2 for p in d["poles"]) and len(d["poles"]) == 4
    assert all(abs(re + d["omega_a"]) < 0.01 for re, _ in d["poles"])
    assert max(re for re, _ in d["paper_poles_pendulum"]) > 0.5
    ga = d["gravity_aware"]
    assert {"k_gp", "k_gv", "K_r", "poles"} <= set(ga)
    assert all(abs(re + d["omega_a"]) < 0.01 for re, _ in ga["poles"])
    assert (tmp_path / "design.png").stat().st_size > 10_000


def test_design_damping_and_other_plant(cli):
    d = ok_json(cli("design", "--mass", "12", "--stiffness", "3000", "--damping", "40",
                    "--pendulum-length", "0.8", "--json"))
    assert (d["mass"], d["stiffness"], d["damping"], d["pendulum_length"]) == (12, 3000, 40, 0.8)
    assert d["omega_a"] == pytest.approx(np.sqrt(250.0))
    # D_g > 0: poles off -ω_a, their sum is -(k_gv + D_g/M_g) (Vieta)
    assert sum(re for re, _ in d["poles"]) == pytest.approx(-(d["k_gv"] + 40 / 12), rel=1e-9)


def test_linear_json_and_csv(cli, tmp_path):
    d = ok_json(cli("linear", "--controller", "robust", "--json", "--out", str(tmp_path)))
    for k in ("mass", "stiffness", "damping", "z_g", "k_gp", "k_gv", "K_r", "tracking_rms",
              "tracking_max", "dx_g_max", "residual_rms", "ringing", "zmp_error_rms"):
        assert k in d
    assert (d["damping"], d["k_gp"], d["K_r"]) == (30.0, 2500.0, 0.0)
    assert d["ringing"]["zeta"] == pytest.approx(0.079, abs=0.003)
    tab = read_csv(tmp_path / "linear_robust.csv")
    assert list(tab)[:6] == ["t", "x_cmd", "x_g", "dx_g", "x_com", "x_zmp"]
    assert tab["t"][0] == 0.0
    np.testing.assert_allclose(np.diff(tab["t"]), 0.001, atol=1e-9)
    np.testing.assert_allclose(tab["x_com"], tab["x_g"] + tab["dx_g"], atol=1e-12)
    assert (tmp_path / "linear_robust.png").stat().st_size > 10_000


def test_linear_damping_zero_and_print_config(cli):
    d = ok_json(cli("linear", "--controller", "paper", "--damping", "0", "--json"))
    assert d["damping"] == 0.0 and d["K_r"] == pytest.approx(4 / 30)
    res = cli("linear", "--damping", "7.5", "--print-config")
    assert res.returncode == 0 and "damping = 7.5" in res.stdout


def test_pattern_json_and_csv(cli, tmp_path):
    d = ok_json(cli("pattern", "--steps", "4", "--json", "--out", str(tmp_path)))
    assert d["planned_distance"] == pytest.approx((0.625 + 0.875) / 2)  # last two footprints
    assert d["duration"] == pytest.approx(1.2 + 4 * 0.8 + 3 * 0.4 + 1.2)
    tab = read_csv(tmp_path / "pattern.csv")
    assert list(tab)[:11] == ["t", "x_g", "y_g", "z_g", "x_f", "y_f", "z_f", "x_zmp", "y_zmp",
                              "support", "phase"]
    assert len(tab["t"]) == round(d["duration"] / 0.001) + 1 and tab["t"][0] == 0.0
    assert set(tab["support"]) == {"right", "left"} and set(tab["phase"]) == {"single", "double"}
    assert (tmp_path / "pattern.png").stat().st_size > 10_000
    res = cli("pattern", "--steps", "3", "--print-config")
    assert res.returncode == 0 and "steps = 3" in res.stdout


def test_human_summaries(cli):
    res = cli("pattern")
    assert res.returncode == 0 and "planned distance 1.7500 m" in res.stdout


@pytest.mark.parametrize("args, needle", [
    (("design", "--mass", "-1"), "mass"),
    (("design", "--stiffness", "nan"), "stiffness"),
    (("design", "--damping", "-3"), "damping"),
    (("linear", "--controller", "stiff"), "stiff"),
    (("linear", "--damping", "abc"), "--damping"),
    (("pattern", "--steps", "0"), "steps"),
    (("pattern", "--bogus"), "bogus"),
])
def test_bad_arguments_exit_2_one_line(cli, args, needle):
    res = cli(*args)
    assert res.returncode == 2
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and needle in lines[0] and "Traceback" not in res.stderr
    assert res.stdout == ""


@pytest.mark.parametrize("text, needle", [
    ("[belief]\nmass = -2.0\n", "mass"),
    ("[belief]\nmas = 2.0\n", "mas"),
    ("[gait\nsteps = 3\n", "malformed"),
])
@pytest.mark.parametrize("command", ["design", "linear", "pattern"])
def test_bad_toml_exit_2_one_line(cli, tmp_path, text, needle, command):
    f = tmp_path / "bad.toml"
    f.write_text(text)
    res = cli(command, "--config", str(f))
    assert res.returncode == 2
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and needle in lines[0] and "Traceback" not in res.stderr


def test_toml_is_used_and_flags_override(cli, tmp_path):
    f = tmp_path / "c.toml"
    f.write_text("[belief]\nmass = 20.0\nstiffness = 2000.0\n")
    d = ok_json(cli("design", "--config", str(f), "--stiffness", "500", "--json"))
    assert (d["mass"], d["stiffness"]) == (20.0, 500.0)
    assert d["K_r"] == pytest.approx(4 / 20)
