"""The shared options (issue 13 items 7 and "A belief, separate from the simulated robot";
issue 17 item 4): defined once in ``cli/options.py``, they mean the same on every command.

In-process (``flexbiped.cli.main``), mostly through ``--print-config``: the effective
parameters are the truth an option must change, read back with the TOML loader. Bad input
exits 2 with one line on stderr naming the option and, for a name, the valid choices.
"""

import contextlib
import io
import math
import tomllib

import pytest

from flexbiped.cli import main
from flexbiped.params import GAIN_SETS, BeliefParams, belief_to_toml


def run(*args):
    out, err = io.StringIO(), io.StringIO()
    code = None
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            main(list(args))
        except SystemExit as e:
            code = e.code
    return code, out.getvalue(), err.getvalue()


def refused(*args) -> str:
    code, out, err = run(*args)
    assert code == 2, (args, code, out, err)
    assert out == "" and err.count("\n") == 1 and "Traceback" not in err, (out, err)
    return err


def effective(*args) -> dict:
    code, out, err = run(*args, "--print-config")
    assert code == 0, (args, err)
    return tomllib.loads(out)


@pytest.mark.parametrize("command", ["push", "walk", "sweep", "bench", "linear", "view",
                                     "render walk"])
def test_unknown_gain_set_names_the_three(command):
    err = refused(*command.split(), "--controller", "proposed")
    assert "'proposed'" in err and all(name in err for name in GAIN_SETS), err
    assert GAIN_SETS == ("robust", "paper", "gravity-aware")


@pytest.mark.parametrize("command", ["push", "walk", "identify", "sweep", "reproduce", "view"])
def test_world_mismatch_options(command):
    cfg = effective(command, "--payload", "2.5", "--laser-mount-error", "3",
                    "--hinge-damping-scale", "1.7", "--ankle-stiffness-scale", "1.3")
    r = cfg["robot"]
    assert r["payload_mass"] == 2.5
    assert r["laser_mount_pitch_error"] == pytest.approx(3 * math.pi / 180, rel=1e-15)
    assert r["ankle_damping_scale"] == 1.7
    assert r["ankle_stiffness_scale"] == 1.3
    # the world moved, the belief did not: the paper's eq. (5) values
    assert cfg["belief"]["stiffness"] == 1200.0 and cfg["belief"]["damping"] == 30.0


@pytest.mark.parametrize("value", ["12", "-12", "nan"])
def test_laser_mount_error_is_checked_in_degrees(value):
    err = refused("walk", "--laser-mount-error", value, "--print-config")
    assert "--laser-mount-error" in err and "deg" in err


def test_payload_range_names_the_key():
    err = refused("push", "--payload", "-1", "--print-config")
    assert "payload_mass" in err


@pytest.fixture
def belief_file(tmp_path):
    b = BeliefParams(stiffness=1666.0, damping=41.0, source="identify, test")
    path = tmp_path / "belief.toml"
    path.write_text(belief_to_toml(b, "test"), encoding="utf-8")
    return path


@pytest.mark.parametrize("command", ["push", "walk", "sweep", "reproduce", "render walk",
                                     "view", "design", "linear"])
def test_belief_file_becomes_the_belief(command, belief_file):
    cfg = effective(*command.split(), "--belief", str(belief_file))
    assert cfg["belief"]["stiffness"] == 1666.0 and cfg["belief"]["damping"] == 41.0
    assert cfg["belief"]["source"] == "identify, test"
    assert cfg["robot"]["ankle_stiffness"] == 650.0  # the world is the world


def test_flags_override_the_belief_file(belief_file):
    cfg = effective("design", "--belief", str(belief_file), "--stiffness", "900")
    assert cfg["belief"]["stiffness"] == 900.0 and cfg["belief"]["damping"] == 41.0


def test_bad_belief_files_exit_2(tmp_path):
    assert "not found" in refused("walk", "--belief", str(tmp_path / "none.toml"))
    no_table = tmp_path / "empty.toml"
    no_table.write_text("[robot]\npayload_mass = 1.0\n", encoding="utf-8")
    assert "[belief]" in refused("push", "--belief", str(no_table))
    bad = tmp_path / "bad.toml"
    bad.write_text("[belief]\nstiffness = -5.0\n", encoding="utf-8")
    assert "belief.stiffness" in refused("walk", "--belief", str(bad))
    unknown = tmp_path / "unknown.toml"
    unknown.write_text("[belief]\nk_theta = 5.0\n", encoding="utf-8")
    assert "belief.k_theta" in refused("sweep", "--belief", str(unknown))


def test_identify_takes_the_world_options():
    cfg = effective("identify", "--ankle-stiffness-scale", "1.3")
    assert cfg["robot"]["ankle_stiffness_scale"] == 1.3
