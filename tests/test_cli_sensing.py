"""--sensor-delay, --fault (repeatable) and --imu-noise-scale on push, walk and identify."""

import pytest

from tests.test_cli_contracts import run_cli


@pytest.mark.parametrize("command", ["walk", "push", "identify"])
def test_sensing_options_reach_the_config(command):
    r = run_cli(command, "--sensor-delay", "0.002", "--fault", "lasers@5", "--fault",
                "imu@7", "--imu-noise-scale", "2", "--print-config")
    assert r.returncode == 0, r.stderr
    assert "sensor_delay = 0.002" in r.stdout
    assert 'faults = ["lasers@5", "imu@7"]' in r.stdout
    assert "noise_scale = 2.0" in r.stdout


@pytest.mark.parametrize("args, word", [
    (("--fault", "bogus@5"), "bogus"),
    (("--fault", "laser-left@x"), "laser-left@x"),
    (("--sensor-delay", "0.0015"), "sensor_delay"),
    (("--sensor-delay", "-1"), "sensor_delay"),
    (("--imu-noise-scale", "-1"), "noise_scale"),
])
def test_bad_sensing_options_exit_2_with_one_line(args, word):
    r = run_cli("walk", *args, "--print-config")
    assert r.returncode == 2
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and word in lines[0]
