"""The controller never sees the simulator: no import of ``flexbiped.sim`` (statically and at
run time), ``step`` takes only a ``Measurement``, and it runs in a hand-written loop (a robot
driver's) on Measurements made straight from MuJoCo without ``flexbiped.sim``."""

import ast
import inspect
import json
import math
import subprocess
import sys
import typing
from pathlib import Path

import mujoco
import numpy as np
import pytest

import flexbiped.control
from flexbiped.control.controller import Controller
from flexbiped.control.gain_sets import gain_set
from flexbiped.control.measurement import Command, Measurement
from flexbiped.control.reference import StanceReference
from flexbiped.model.biped import build_model
from flexbiped.model.names import ACTUATED_JOINTS, FLOOR, LASER_SITES, LEG_JOINTS, PELVIS
from flexbiped.model.posture import single_stance_qpos
from flexbiped.params import Config

CONTROL_DIR = Path(flexbiped.control.__file__).parent
REPO = CONTROL_DIR.parents[1]
EXAMPLE = REPO / "examples" / "run_controller_loop.py"


def _imports(tree: ast.AST, module: str) -> list[str]:
    """Absolute names of every module imported in ``tree`` (relative imports resolved
    against ``module``, e.g. flexbiped.control.controller)."""
    pkg = module.rsplit(".", 1)[0].split(".")
    out = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out += [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                parent = pkg[: len(pkg) - node.level + 1]
                base = ".".join(parent + ([base] if base else []))
            out.append(base)
            out += [f"{base}.{a.name}" for a in node.names]  # "from flexbiped import sim"
        elif isinstance(node, ast.Call) and getattr(node.func, "attr", getattr(
                node.func, "id", "")) in ("import_module", "__import__"):
            out += [a.value for a in node.args if isinstance(a, ast.Constant)
                    and isinstance(a.value, str)]
    return out


def test_control_modules_never_import_sim_statically():
    files = sorted(CONTROL_DIR.rglob("*.py"))
    assert len(files) >= 10  # the walk really found the package
    offenders = {}
    for f in files:
        rel = f.relative_to(REPO).with_suffix("")
        module = ".".join(rel.parts)
        names = _imports(ast.parse(f.read_text(encoding="utf-8"), str(f)), module)
        bad = [n for n in names if n == "flexbiped.sim" or n.startswith("flexbiped.sim.")]
        if bad:
            offenders[module] = bad
    assert not offenders, offenders


def test_import_scan_would_catch_a_sim_import():
    """The scanner itself: absolute, from-, relative and dynamic imports are all seen."""
    for src in ("import flexbiped.sim.loop", "from flexbiped.sim import loop",
                "from flexbiped import sim", "from ..sim.truth import GroundTruth",
                "importlib.import_module('flexbiped.sim')"):
        names = _imports(ast.parse(src), "flexbiped.control.controller")
        assert any(n.startswith("flexbiped.sim") for n in names), src


def test_control_modules_never_import_sim_at_run_time():
    code = (
        "import importlib, pkgutil, sys\n"
        "import flexbiped.control as c\n"
        "import flexbiped.control.controller\n"
        "mods = [m.name for m in pkgutil.walk_packages(c.__path__, 'flexbiped.control.')]\n"
        "for m in mods: importlib.import_module(m)\n"
        "bad = [m for m in sys.modules if m == 'flexbiped.sim' or "
        "m.startswith('flexbiped.sim.')]\n"
        "assert len(mods) >= 10, mods\n"
        "assert not bad, bad\n"
        "print(len(mods))\n"
    )
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         timeout=120)
    assert res.returncode == 0, res.stderr
    assert int(res.stdout.strip()) >= 10


def test_step_takes_only_a_measurement_and_returns_a_command():
    sig = inspect.signature(Controller.step)
    params = list(sig.parameters)
    assert params[0] == "self" and len(params) == 2
    hints = typing.get_type_hints(Controller.step)
    assert hints[params[1]] is Measurement
    assert hints["return"] is Command
    fields = set(Measurement.__dataclass_fields__)
    # encoders, lasers, the IMU and the foot gyros (beyond the paper), nothing else
    assert fields == {"t", "q", "laser", "laser_valid", "gyro", "accel", "gyro_valid",
                      "accel_valid", "foot_gyro", "foot_gyro_valid"}


@pytest.fixture(scope="module")
def hand_loop():
    """0.5 s of a hand-written driver loop: the robot on its right foot, gravity-aware gains."""
    cfg = Config()
    z_g, w, lift = cfg.belief.z_g, cfg.robot.hip_width, cfg.push.swing_lift
    _, model = build_model(cfg.robot, cfg.sensors.laser, z_g, cfg.sim.timestep)
    data = mujoco.MjData(model)
    sole = np.array([0.0, -w / 2, 0.0])
    data.qpos[:] = single_stance_qpos(model, "right", z_g, lift, sole, w)
    mujoco.mj_forward(model, data)
    ref = StanceReference("right", sole, [0.0, -w / 2, z_g], [0.0, w / 2, lift])
    ctrl = Controller(cfg, gain_set("gravity-aware", cfg), ref)
    qadr = np.array([model.joint(n).qposadr[0] for n in ACTUATED_JOINTS])
    ladr = np.array([model.sensor_adr[model.sensor(n).id] for n in LASER_SITES])
    step = 2 * math.pi / cfg.sensors.encoder.counts_per_rev
    pelvis = model.body(PELVIS).id
    com0 = data.subtree_com[pelvis].copy()
    foot_bodies = {model.body("right_foot").id, model.body("left_foot").id}
    floor = model.geom(FLOOR).id
    taus, heights, coms, bad_contact = [], [], [], False
    for k in range(500):
        mujoco.mj_step1(model, data)
        beams = data.sensordata[ladr].copy()
        valid = (beams >= 0.25) & (beams <= 0.75)
        m = Measurement(t=k * 1e-3, q=np.round(data.qpos[qadr] / step) * step,
                        laser=np.where(valid, beams, np.nan), laser_valid=valid)
        cmd = ctrl.step(m)
        assert isinstance(cmd, Command)
        taus.append(np.array(cmd.tau, dtype=float))
        data.ctrl[:] = cmd.tau
        mujoco.mj_step2(model, data)
        heights.append(data.xpos[pelvis][2])
        coms.append(data.subtree_com[pelvis].copy())
        for i in range(data.ncon):
            g = data.contact[i].geom
            if floor in g and model.geom_bodyid[g[0] + g[1] - floor] not in foot_bodies:
                bad_contact = True
    r = cfg.robot
    limit = np.array([getattr(r, f"torque_limit_{j}") for j in LEG_JOINTS] * 2)
    return dict(tau=np.array(taus), z=np.array(heights), com=np.array(coms), com0=com0,
                limit=limit, bad_contact=bad_contact, ctrl=ctrl, model=model, data=data)


def test_hand_written_loop_gives_finite_torques_within_limits(hand_loop):
    tau = hand_loop["tau"]
    assert tau.shape == (500, 12)
    assert np.all(np.isfinite(tau))
    assert np.all(np.abs(tau) <= hand_loop["limit"] + 1e-9)
    assert np.max(np.abs(tau)) > 1.0  # it really holds the robot up


def test_hand_written_loop_keeps_the_robot_up(hand_loop):
    z, com, com0 = hand_loop["z"], hand_loop["com"], hand_loop["com0"]
    assert np.min(z) > z[0] - 0.01  # pelvis within 1 cm of its start
    assert np.max(np.abs(com[:, 0] - com0[0])) < 0.01  # COG within 1 cm in x, y
    assert np.max(np.abs(com[:, 1] - com0[1])) < 0.01
    assert not hand_loop["bad_contact"]  # only the feet touch the floor


def test_controller_holds_no_reference_to_the_robot_state(hand_loop):
    """Its kinematics run on its own model copy and MjData, never the robot's."""
    ctrl, model, data = hand_loop["ctrl"], hand_loop["model"], hand_loop["data"]
    owned = [v for v in vars(ctrl).values() if isinstance(v, mujoco.MjData | mujoco.MjModel)]
    owned += [v for v in vars(ctrl.kin).values()
              if isinstance(v, mujoco.MjData | mujoco.MjModel)]
    assert all(v is not model and v is not data for v in owned)


def test_example_walks_on_the_exported_mjcf_with_an_identified_belief(tmp_path):
    """The driver outside flexbiped.sim: plain MuJoCo on ``flexbiped model``'s MJCF, a
    belief file, the paper's 8-step walk, torques one period late."""
    from conftest import run_cli

    from flexbiped.params import BeliefParams, belief_to_toml

    assert run_cli("model", "--out", str(tmp_path)).returncode == 0
    belief = tmp_path / "belief.toml"
    belief.write_text(belief_to_toml(BeliefParams(stiffness=1190.0, damping=29.5,
                                                  source="a test")), encoding="utf-8")
    res = subprocess.run([sys.executable, str(EXAMPLE), "--scenario", "walk", "--mjcf",
                          str(tmp_path / "biped.xml"), "--belief", str(belief), "--delay", "1",
                          "--json"], capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stdout[-500:] + res.stderr
    summary = json.loads(res.stdout)
    assert "belief: a test" in summary["setup"]
    assert not summary["fell"]
    assert summary["planned_distance_m"] == pytest.approx(1.75)
    assert summary["travel_x_m"] > 0.9 * 1.75
    assert summary["mode_timeline"] == [[0.0, "two-lasers"]]  # the driver's IMU is valid


@pytest.mark.parametrize("argv, message", [
    (["--fault", "laser-leftt@5"], "laser-leftt"),
    (["--fault", "lasers@soon"], "lasers@soon"),
    (["--delay", "-1"], "--delay"),
    (["--terrain", "slope:99@0.4"], "--terrain"),
    (["--set", "controller.nonsense=1"], "nonsense"),
    (["--stiffness-scale", "0"], "--stiffness-scale"),
])
def test_example_rejects_bad_input_in_one_line(argv, message):
    res = subprocess.run([sys.executable, str(EXAMPLE), "--scenario", "walk", *argv],
                         capture_output=True, text=True, timeout=120)
    assert res.returncode == 2, res.stdout[-300:] + res.stderr
    assert message in res.stderr and len(res.stderr.strip().splitlines()) == 1, res.stderr


def test_example_runs_without_sim():
    code = (
        "import runpy, sys\n"
        f"sys.argv = [{str(EXAMPLE)!r}, '--duration', '0.3']\n"
        f"runpy.run_path({str(EXAMPLE)!r}, run_name='__main__')\n"
        "bad = [m for m in sys.modules if m.startswith('flexbiped.sim')]\n"
        "assert not bad, bad\n"
    )
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         timeout=120)
    assert res.returncode == 0, res.stderr
    assert "done: standing at the end" in res.stdout
    assert len(res.stdout.splitlines()) >= 3
    res2 = subprocess.run([sys.executable, str(EXAMPLE), "--duration", "0.05"],
                          capture_output=True, text=True, timeout=120)
    assert res2.returncode == 0, res2.stderr
