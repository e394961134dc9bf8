"""Parameters: defaults are the paper's, TOML round-trips, bad values are refused by name."""

import tomllib

import pytest

from flexbiped.errors import ConfigError
from flexbiped.params import (
    Config,
    build_config,
    load_config,
    resolve_name,
    to_toml,
    with_overrides,
)


def test_defaults_are_the_papers():
    c = Config()
    assert (c.belief.mass, c.belief.damping, c.belief.stiffness) == (30, 30, 1200)
    assert c.belief.z_g == 0.56
    assert c.gait.single_support == 0.8 and c.gait.double_support == 0.4
    assert c.gait.step_length == 0.25 and c.gait.first_step_length == 0.125
    assert c.controller.weights[-1] == 1.0 and len(c.controller.weights) == 12
    assert c.sensors.laser.spacing == 0.41 and c.sensors.laser.height == 0.69
    assert abs(c.robot.total_mass - 35.0) < 1e-9
    assert abs(c.robot.hip_height_upright - 0.895) < 1e-9


def test_toml_round_trip(tmp_path):
    c = with_overrides(Config(), {"K_r": 0.05, "push_force": -12.5})
    text = to_toml(c)
    assert build_config(tomllib.loads(text)) == c
    f = tmp_path / "c.toml"
    f.write_text(text)
    assert load_config(f) == c


@pytest.mark.parametrize(
    "data, needle",
    [
        ({"belief": {"mass": 0}}, "belief.mass"),
        ({"belief": {"stiffness": -5}}, "belief.stiffness"),
        ({"belief": {"damping": float("nan")}}, "belief.damping"),
        ({"robot": {"nonsense": 1}}, "robot.nonsense"),
        ({"gait": {"steps": "many"}}, "gait.steps"),
        ({"sim": {"timestep": 0.001, "control_period": 0.0015}}, "control_period"),
    ],
)
def test_bad_values_name_the_key(data, needle):
    with pytest.raises(ConfigError) as e:
        build_config(data)
    assert needle in str(e.value) and "\n" not in str(e.value)


def test_names_resolve():
    c = Config()
    assert resolve_name(c, "K_r") == "controller.K_r"
    assert resolve_name(c, "push_force") == "push.push_force"
    assert resolve_name(c, "ankle_stiffness_scale") == "robot.ankle_stiffness_scale"
    with pytest.raises(ConfigError):
        resolve_name(c, "no_such_thing")


def test_malformed_and_missing_toml(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("[robot\nx=1")
    with pytest.raises(ConfigError, match="malformed TOML"):
        load_config(bad)
    with pytest.raises(ConfigError, match="not found"):
        load_config(tmp_path / "missing.toml")
    # a lone CR is not a TOML newline (tomllib refuses it); reading the file in text mode
    # would have turned it into LF and accepted an empty config (found by test_fuzz_cli)
    bad.write_bytes(b"\r")
    with pytest.raises(ConfigError, match="malformed TOML"):
        load_config(bad)
    bad.write_bytes(b"[robot]\r\nfoot_width = 0.12\r\n")  # CRLF is a TOML newline
    assert load_config(bad).robot.foot_width == 0.12
