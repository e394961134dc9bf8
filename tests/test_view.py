"""``flexbiped view`` and ``flexbiped replay`` (issue 17 item 1).

- The live session is the walk: left alone it gives the same true COG and Δx_g estimate as
  ``run_walk`` / ``run_push``, period for period, bit for bit (the viewer only watches).
- The operator's switches do what they say (gain set, laser kill, stop/start, drag force).
- ``view --web --port P --scenario walk --duration 10`` serves MuJoCo Studio's page (HTTP 200)
  while the simulation advances (its stderr status lines), and ends with one JSON object.
- ``replay`` shows the logged poses.
"""

import contextlib
import io
import json
import re
import socket
import subprocess
import sys
import time
import urllib.request

import numpy as np
import pytest

from flexbiped.cli import main
from flexbiped.control.gain_sets import gain_set
from flexbiped.errors import ConfigError
from flexbiped.params import Config, with_overrides
from flexbiped.viewer.session import LiveSession

SHORT_PUSH = {"push.settle_time": 1.0, "push.duration": 1.5}


def run(*args):
    out, err = io.StringIO(), io.StringIO()
    code = None
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            main(list(args))
        except SystemExit as e:
            code = e.code
    return code, out.getvalue(), err.getvalue()


def _drive(session, n):
    x, dx = [], []
    while session.k < n and session.step():
        x.append(session.rig.truth.com(session.data)[0])
        dx.append(session.rig.controller.dx_g)
    return np.array(x), np.array(dx)


def test_live_walk_is_the_walk():
    from flexbiped.sim.walk import run_walk

    cfg = with_overrides(Config(), {"gait.steps": 2})
    cols, summary, _ = run_walk(cfg, "gravity-aware")
    assert not summary["fell"]
    x, dx = _drive(LiveSession(cfg, "walk", "gravity-aware"), len(cols["t"]))
    assert len(x) == len(cols["t"])
    np.testing.assert_array_equal(x, cols["x_com_true"])
    np.testing.assert_array_equal(dx, cols["dx_g_est"])


def test_live_push_is_the_push():
    from flexbiped.sim.push import run_push

    cfg = with_overrides(Config(), SHORT_PUSH)
    cols, summary = run_push(cfg, "robust")
    x, dx = _drive(LiveSession(cfg, "push", "robust"), len(cols["t"]))
    np.testing.assert_array_equal(x, cols["x_com_true"])
    np.testing.assert_array_equal(dx, cols["dx_g_est"])
    assert np.ptp(x) > 1e-3  # the push moved it: the comparison is not of a still robot


def test_stop_holds_in_double_support_and_start_needs_rest():
    s = LiveSession(Config(), "walk", "gravity-aware")
    s.advance(4.0, 10**9)
    assert s.set_walking(False) and not s.walking
    s.advance(5.0, 10**9)
    assert s.clock.held and s.rig.controller.ref.phase == "double"
    x_cmd = float(s.rig.controller.ref.task[3])  # the held row's COG command, world x [m]
    s.advance(7.0, 10**9)
    x7 = s.status().x_com_true
    s.advance(8.0, 10**9)
    assert not s.fell
    x8 = s.status().x_com_true
    assert abs(x8 - x7) < 2e-3 and abs(x8 - x_cmd) < 0.02  # it stands where it stopped
    assert not s.can_start and not s.set_walking(True)  # mid-walk: final until a reset

    st = LiveSession(Config(), "stand", "gravity-aware")
    st.advance(3.0, 10**9)
    assert not st.walking and abs(st.status().x_com_true) < 0.01
    assert st.can_start and st.set_walking(True)
    st.advance(8.0, 10**9)
    assert not st.fell and st.status().x_com_true > 0.2  # it walks off from rest


def test_gain_switch_and_laser_kill():
    s = LiveSession(Config(), "stand", "gravity-aware")
    s.advance(2.0, 10**9)
    assert s.rig.controller.laser_ok
    s.set_gains("robust")
    robust = gain_set("robust", s.cfg)
    assert s.rig.controller.gains.K_r == robust.K_r == 0.0
    s.set_laser(1, False)
    s.advance(2.01, 10**9)
    assert not s.rig.controller.laser_ok and s.lasers_alive() == (True, False)
    s.set_laser(1, True)
    s.advance(2.5, 10**9)
    assert s.rig.controller.laser_ok
    with pytest.raises(ConfigError):
        s.set_gains("proposed")
    s.advance(4.0, 10**9)
    assert not s.fell


def test_drag_force_pushes_the_robot():
    """A 40 N drag on the pelvis for 0.3 s moves the true COG forward (vs. no drag)."""
    still, dragged = (LiveSession(Config(), "stand", "robust") for _ in range(2))
    for s in (still, dragged):
        s.advance(2.0, 10**9)
    f = np.zeros((dragged.model.nbody, 6))
    f[dragged._pelvis, 0] = 40.0
    dragged.set_user_force(f)
    for s in (still, dragged):
        s.advance(2.3, 10**9)
    assert dragged.status().user_force == 40.0
    assert dragged.status().x_com_true - still.status().x_com_true > 2e-3


def _free_port() -> int:
    with socket.socket(socket.AF_INET6, socket.SOCK_STREAM) as s:
        s.bind(("::", 0))
        return s.getsockname()[1]


def test_web_view_serves_while_the_walk_advances():
    port = _free_port()
    proc = subprocess.Popen(
        [sys.executable, "-c", "from flexbiped.cli import main; main()", "view", "--web",
         "--port", str(port), "--scenario", "walk", "--duration", "10", "--json"],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        status, page, deadline = None, "", time.monotonic() + 60
        while status is None and time.monotonic() < deadline and proc.poll() is None:
            try:
                with urllib.request.urlopen(f"http://localhost:{port}/", timeout=2) as r:
                    status, page = r.status, r.read().decode("utf-8", "replace")
            except OSError:
                time.sleep(0.2)
        assert status == 200 and "<html" in page.lower()
        t_at_200 = None
        lines = []
        for line in proc.stderr:  # the status lines once a second of run time
            lines.append(line)
            m = re.search(r"flexbiped view: t = ([0-9.]+) s", line)
            if m and t_at_200 is None:
                t_at_200 = float(m.group(1))
        out, _ = proc.communicate(timeout=60)
    finally:
        proc.kill()
    times = [float(m.group(1)) for m in
             (re.search(r"flexbiped view: t = ([0-9.]+) s", x) for x in lines) if m]
    assert proc.returncode == 0, "".join(lines[-5:])
    assert t_at_200 is not None and t_at_200 < 10.0  # served while it ran
    assert times == sorted(times) and times[-1] >= 10.0 - 1e-6 and len(times) >= 8
    result = json.loads(out)  # stdout: one JSON object (Studio's logs went to stderr)
    assert result["t"] >= 10.0 - 1e-6 and result["fell"] is False
    assert result["viewer"] == "web" and result["belief"] == "paper eq. (5)"


def test_push_out_logs_the_state_and_replay_shows_it(tmp_path):
    from flexbiped.log import read_csv
    from flexbiped.viewer.replay import ReplaySession

    toml = tmp_path / "short.toml"
    toml.write_text("[push]\nsettle_time = 1.0\nduration = 1.0\n", encoding="utf-8")
    code, _, err = run("push", "--controller", "robust", "--config", str(toml),
                       "--out", str(tmp_path), "--json")
    assert code == 0, err
    state = read_csv(tmp_path / "push_robust_state.csv")
    run_csv = read_csv(tmp_path / "push_robust.csv")
    # state row k: the qpos at the end of period k = the start of the CSV's row k + 1
    n = len(run_csv["t"])
    assert len(state["t"]) == n
    np.testing.assert_allclose(state["t"][:-1], run_csv["t"][1:], rtol=0, atol=1e-12)
    cfg = with_overrides(Config(), SHORT_PUSH)
    rp = ReplaySession(cfg, tmp_path / "push_robust.csv")
    from flexbiped.sim.truth import GroundTruth

    truth = GroundTruth(rp.model)
    cols = [c for c in state if c != "t"]
    for k in (0, n // 3, n // 2, n - 2):
        rp.advance(state["t"][k] + 1e-4)
        np.testing.assert_array_equal(rp.data.qpos, [state[c][k] for c in cols])
        # the pose shown is the one whose true COG the run logged
        assert truth.com(rp.data)[0] == pytest.approx(run_csv["x_com_true"][k + 1], abs=1e-12)
    rp.advance(1e9)
    assert rp.finished and rp.time == state["t"][-1]


def test_replay_refuses_a_log_without_state(tmp_path):
    bare = tmp_path / "walk_robust.csv"
    bare.write_text("t,x\n0.0,1.0\n", encoding="utf-8")
    for path in (bare, tmp_path / "none.csv"):
        code, out, err = run("replay", str(path), "--web")
        assert code == 2 and out == "" and err.count("\n") == 1 and "state log" in err


@pytest.mark.parametrize("args, word", [
    (["--scenario", "dance"], "--scenario"),
    (["--web", "--port", "0"], "--port"),
    (["--web", "--port", "70000"], "--port"),
    (["--duration", "-1"], "--duration"),
    (["--duration", "nan"], "--duration"),
    (["--controller", "proposed"], "gravity-aware"),
])
def test_view_refuses_bad_input(args, word):
    code, out, err = run("view", *args)
    assert code == 2 and out == "" and err.count("\n") == 1 and word in err, err


def test_desktop_view_needs_a_display(monkeypatch):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    code, out, err = run("view", "--scenario", "stand")
    assert code == 2 and "--web" in err and err.count("\n") == 1
