"""MCAP logs (issue 17 item 2): ``walk``/``push --out D --mcap`` write ``D/<name>.mcap``; read
back with the ``mcap`` reader, its channels, message counts and values agree with the CSV the
same run wrote, and the joint channels (not in the CSV) agree with CSV columns derived from the
same state (τ_max, the support hinge angle, the encoder quantisation)."""

import json
import math
import subprocess
import sys

import mujoco
import numpy as np
import pytest

from flexbiped.log.csv_log import read_csv
from flexbiped.log.mcap_log import TOPICS, JointTap, mcap_tap, require_mcap, write_run_mcap
from flexbiped.model.names import ACTUATED_JOINTS, FLEX_JOINTS

mcap_reader = pytest.importorskip("mcap.reader")

SHORT_PUSH = "[push]\nsettle_time = 1.0\npush_duration = 0.3\nduration = 0.5\n"


def _cli(*args):
    return subprocess.run([sys.executable, "-c", "from flexbiped.cli import main; main()",
                           *args], capture_output=True, text=True, timeout=600)


def read_mcap(path):
    """{topic: [(log_time, schema name, decoded JSON)]}, attachments, metadata, summary."""
    out: dict[str, list] = {}
    with open(path, "rb") as f:
        r = mcap_reader.make_reader(f)
        summ = r.get_summary()
        for schema, channel, msg in r.iter_messages():
            out.setdefault(channel.topic, []).append(
                (msg.log_time, schema.name, schema.encoding, channel.message_encoding,
                 json.loads(msg.data)))
        att = {a.name: (a.media_type, a.data) for a in r.iter_attachments()}
        meta = {m.name: m.metadata for m in r.iter_metadata()}
    return out, att, meta, summ


@pytest.fixture(scope="module")
def walk_run(tmp_path_factory):
    d = tmp_path_factory.mktemp("mcap_walk")
    res = _cli("walk", "--steps", "1", "--out", str(d), "--mcap", "--json")
    assert res.returncode == 0, res.stderr
    return d, json.loads(res.stdout)


@pytest.fixture(scope="module")
def push_run(tmp_path_factory):
    d = tmp_path_factory.mktemp("mcap_push")
    cfg = d / "short.toml"
    cfg.write_text(SHORT_PUSH)
    res = _cli("push", "--config", str(cfg), "--out", str(d), "--mcap", "--json")
    assert res.returncode == 0, res.stderr
    return d, json.loads(res.stdout)


def _same(mcap_values, csv_values):
    """JSON null where the CSV has NaN; otherwise the same float (full precision)."""
    a = np.array([np.nan if v is None else float(v) for v in mcap_values])
    b = np.asarray(csv_values, dtype=float)
    assert a.shape == b.shape
    assert np.array_equal(np.isnan(a), np.isnan(b))
    ok = ~np.isnan(b)
    np.testing.assert_array_equal(a[ok], b[ok])


@pytest.mark.parametrize("which", ["walk", "push"])
def test_channels_counts_and_values_match_the_csv(which, walk_run, push_run):
    d, summary = walk_run if which == "walk" else push_run
    name = f"{which}_gravity-aware"
    csv = read_csv(d / f"{name}.csv")
    msgs, att, meta, summ = read_mcap(d / f"{name}.mcap")
    n = len(csv["t"])
    assert n > 500
    assert tuple(msgs) == TOPICS
    counts = {summ.channels[c].topic: k
              for c, k in summ.statistics.channel_message_counts.items()}
    assert counts == dict.fromkeys(TOPICS, n)
    # schemas Foxglove understands: JSON Schema'd JSON; joint channels foxglove.JointStates
    for topic, rows in msgs.items():
        assert rows[0][2:4] == ("jsonschema", "json"), topic
    for topic in ("/joint_states", "/sensors/encoders", "/command"):
        assert msgs[topic][0][1] == "foxglove.JointStates"
    # time stamps: the CSV's t, as log time [ns] and the message's timestamp
    t_ns = np.rint(csv["t"] * 1e9).astype(np.int64)
    for topic, rows in msgs.items():
        np.testing.assert_array_equal([r[0] for r in rows], t_ns, err_msg=topic)
        ts = rows[-1][4]["timestamp"]
        assert ts["sec"] * 10**9 + ts["nsec"] == t_ns[-1]
    est = [r[4] for r in msgs["/estimate"]]
    truth = [r[4] for r in msgs["/truth"]]
    contact = [r[4] for r in msgs["/contact"]]
    for col, rows in (("dx_g_est", est), ("x_g", est), ("x_cmd", est), ("x_com_true", truth),
                      ("dx_g_true", truth), ("pelvis_z", truth), ("x_cop_true", contact),
                      ("cop_margin", contact)):
        _same([r[col] for r in rows], csv[col])
    assert [r["support"] for r in est] == csv["support"].tolist()
    assert [float(r["laser_valid"]) for r in est] == csv["laser_valid"].tolist()
    # attachments: the MJCF compiles to the 12-motor robot; the TOML is the run's config
    assert att["robot.xml"][0] == "application/xml"
    model = mujoco.MjModel.from_xml_string(att["robot.xml"][1].decode())
    assert model.nu == 12
    assert att["config.toml"][0] == "application/toml"
    assert meta["run"]["scenario"] == which and meta["run"]["periods"] == str(n)
    assert json.loads(meta["summary"]["fell"]) is summary["fell"]
    if which == "walk":
        assert "steps = 1" in att["config.toml"][1].decode()
        assert json.loads(meta["summary"]["steps_completed"]) == summary["steps_completed"]


@pytest.mark.parametrize("which", ["walk", "push"])
def test_joint_channels_agree_with_the_csv(which, walk_run, push_run):
    d, _ = walk_run if which == "walk" else push_run
    name = f"{which}_gravity-aware"
    csv = read_csv(d / f"{name}.csv")
    msgs, _, _, _ = read_mcap(d / f"{name}.mcap")
    cmd = [r[4]["joints"] for r in msgs["/command"]]
    assert [j["name"] for j in cmd[0]] == list(ACTUATED_JOINTS)
    tau = np.array([[j["effort"] for j in row] for row in cmd])
    np.testing.assert_array_equal(np.abs(tau).max(axis=1), csv["tau_max"])
    js = [r[4]["joints"] for r in msgs["/joint_states"]]
    assert [j["name"] for j in js[0]] == list(ACTUATED_JOINTS + FLEX_JOINTS)
    q = np.array([[j["position"] for j in row] for row in js])
    # the CSV's flex_true: the support hinge's angle as a forward lean (model sign: back +)
    flex = np.where(csv["support"] == "left", q[:, 13], q[:, 12])
    np.testing.assert_array_equal(-flex, csv["flex_true"])
    # encoders, read at the start of period k = the true angles at the end of period k − 1
    # (/joint_states is the end-of-period state, as the CSV's flex_true), quantised: the
    # error is at most half a count of the default 800 000 counts/rev
    enc = np.array([[j["position"] for j in r[4]["joints"]] for r in msgs["/sensors/encoders"]])
    half_count = math.pi / 800_000
    err = np.abs(enc[1:] - q[:-1, :12])
    assert half_count / 4 < err.max() <= half_count * (1 + 1e-9)
    assert np.abs(enc[1:] - q[1:, :12]).max() > 2 * half_count  # the other alignment fails
    # the controller accepted the lasers only when both readings were valid
    las = [r[4] for r in msgs["/sensors/lasers"]]
    both = np.array([r["valid_left"] and r["valid_right"] for r in las])
    assert np.all(both[csv["laser_valid"] > 0.5])
    d_left = np.array([np.nan if r["d_left"] is None else r["d_left"] for r in las])
    assert np.all(np.isfinite(d_left) == np.array([r["valid_left"] for r in las]))
    assert np.nanmin(d_left) > 0.25 and np.nanmax(d_left) < 0.75  # the laser's range


def test_a_fall_keeps_counts_equal(tmp_path):
    """A run that falls: the observer also saw the last (falling) period."""
    from flexbiped.params import Config, with_overrides
    from flexbiped.sim.push import run_push

    cfg = with_overrides(Config(), {"push_force": -400.0, "push.settle_time": 1.0,
                                    "push_duration": 0.5, "push.duration": 1.0})
    tap = JointTap()
    cols, summary = run_push(cfg, "robust", observer=tap)
    assert summary["fell"]
    assert len(tap) == len(cols["t"])
    path = write_run_mcap(tmp_path / "fall.mcap", cols, summary, cfg, tap, "push")
    _, _, meta, summ = read_mcap(path)
    assert set(summ.statistics.channel_message_counts.values()) == {len(cols["t"])}
    assert json.loads(meta["summary"]["fell"]) is True


def test_mcap_needs_out_and_the_package(tmp_path, monkeypatch):
    from flexbiped.errors import ConfigError

    assert mcap_tap(False, None) is None
    with pytest.raises(ConfigError, match="--out"):
        mcap_tap(True, None)
    assert isinstance(mcap_tap(True, tmp_path), JointTap)
    monkeypatch.setitem(sys.modules, "mcap.writer", None)  # as if not installed
    with pytest.raises(ConfigError, match="pip install"):
        require_mcap()


def test_cli_mcap_without_out_exits_2():
    res = _cli("walk", "--steps", "1", "--mcap")
    assert res.returncode == 2
    assert res.stderr.count("\n") == 1 and "--out" in res.stderr
    assert "Traceback" not in res.stderr


def test_import_flexbiped_does_not_import_mcap():
    code = ("import sys, flexbiped, flexbiped.log, flexbiped.log.mcap_log, flexbiped.cli, "
            "flexbiped.sim.walk; "
            "bad = [m for m in ('mcap', 'gymnasium', 'foxglove') if m in sys.modules]; "
            "assert not bad, bad")
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert res.returncode == 0, res.stderr
