"""Run the flexbiped controller in a hand-written 1 kHz loop, without ``flexbiped.sim``.

This is what a robot driver does: every millisecond it reads the 12 joint encoders, the two
laser distance sensors and the pelvis IMU, packs them into a ``Measurement``, calls ``step``
(a ``Walker`` to walk, a ``Controller`` on a stance reference to stand) and sends the returned
torques to the motors. Here plain MuJoCo stands in for the robot: an MJCF file (``flexbiped
model --out D`` exports one as ``D/biped.xml``) or, without ``--mjcf``, the default robot
built on the ``--terrain`` given. The "driver" reads ``MjData`` directly (encoder angles from
``qpos``, beam lengths from the rangefinders, gyro and accelerometer from ``sensordata``),
adds its own sensor errors (below), and writes ``Command.tau`` to ``data.ctrl``, ``--delay``
periods late. Everything the simulator offers beyond that is done here by hand: pushes
(``xfrc_applied``), sensor faults, a robot that differs from the belief, fall detection.

The controller knows only its Config (``--config``, ``--set``), its belief (``--belief
belief.toml`` from ``flexbiped identify --out D``, else the paper's eq. 5), its footstep plan
and its own rigid copy of the robot built from the design parameters — never the MJCF it is
driving, the terrain, the pushes or the faults.

Sensor errors added by this driver (its own models, independent of ``flexbiped.sim``):

* encoders: quantised to ``sensors.encoder.counts_per_rev``;
* lasers: white noise ``--laser-noise`` [m] σ, then the 50 µm resolution, invalid outside
  0.25–0.75 m, when MuJoCo's rangefinder hits nothing (−1), or lost (``--laser-dropout P``:
  each reading independently with probability P);
* IMU (a BMI088-class MEMS part, Bosch BST-BMI088-DS001 Table 2/3): gyro noise density
  0.014 °/s/√Hz, a zero-rate offset drawn with σ = 1 °/s per axis; accelerometer noise density
  160 µg/√Hz, a zero-g offset drawn with σ = 20 mg; both × ``--imu-noise-scale``. MuJoCo's
  accelerometer is an acceleration-stage sensor: after ``mj_step1`` it holds the previous
  period's value, so the reading is 1 ms old, as a real bus read would be;
* foot gyros (``--foot-gyros``; beyond the paper, ``sensors.foot_gyros``): MuJoCo's gyros
  ``right_foot_gyro``/``left_foot_gyro`` of the MJCF (every exported model carries them), the
  same BMI088 gyro errors, each foot its own offset; the controller is told it has them.

Faults (``--fault NAME@T``, T seconds from the start of the run, repeatable):
``laser-left``, ``laser-right``, ``lasers`` (readings lost), ``laser-stuck-left`` (repeats its
last reading), ``imu`` (both IMU readings lost), ``imu-bias`` (+1 °/s on every gyro axis).

Scenarios: ``stand`` on the right foot in the identification posture (Fig. 2(a)), or ``walk``
the gait of the Config (the paper's 8 steps by default, 1 s standing first, as ``flexbiped
walk``) or a footstep plan. Usage::

    python examples/run_controller_loop.py [--scenario walk] [--mjcf D/biped.xml]
        [--belief D/belief.toml] [--config F.toml] [--set KEY=VALUE ...]
        [--controller gravity-aware] [--delay 1] [--duration S] [--stabilizer]
        [--steps N --step-length L --single-support S --double-support S]
        [--plan F | --turn DEG | --arc-radius R | --side-step M | --pause S]
        [--terrain SPEC] [--push-at T --push-force N --push-duration S --push-direction x|y]
        [--fault NAME@T ...] [--laser-noise M] [--laser-dropout P] [--imu-noise-scale X]
        [--no-imu] [--foot-gyros]
        [--stiffness-scale X] [--mass-scale X] [--seed N] [--json]

Exit status: 0 standing at the end, 1 the robot fell, 2 bad input (one line on stderr).
"""

from __future__ import annotations

import argparse
import gc
import json
import math
import sys

import mujoco
import numpy as np

from flexbiped.control.controller import Controller
from flexbiped.control.gain_sets import gain_set
from flexbiped.control.measurement import Measurement
from flexbiped.control.reference import StanceReference
from flexbiped.control.walker import Walker
from flexbiped.errors import ConfigError
from flexbiped.model.biped import build_model
from flexbiped.model.imu import ACCEL, FOOT_GYROS, GYRO
from flexbiped.model.names import ACTUATED_JOINTS, FLEX_JOINTS, FOOT_BODIES, LASER_SITES, PELVIS
from flexbiped.model.posture import single_stance_qpos
from flexbiped.params import Config, load_belief
from flexbiped.params.config import load_config, with_overrides
from flexbiped.params.terrain import parse_terrain
from flexbiped.pattern.footsteps import plan_from_options

SETTLE = 1.0  # standing before the pattern starts [s] (the laser zero is taken then)
FAULTS = ("laser-left", "laser-right", "lasers", "laser-stuck-left", "imu", "imu-bias")
DEG = math.pi / 180.0
# BMI088 data sheet (BST-BMI088-DS001): noise densities and offsets (see the module note).
GYRO_DENSITY, GYRO_OFFSET = 0.014 * DEG, 1.0 * DEG  # rad/s/√Hz, rad/s
ACCEL_DENSITY, ACCEL_OFFSET = 160e-6 * 9.81, 0.020 * 9.81  # m/s²/√Hz, m/s²
BIAS_STEP = 1.0 * DEG  # the imu-bias fault [rad/s]


def _fail(msg: str) -> None:
    print(f"error: {msg}", file=sys.stderr)
    sys.exit(2)


def _parse_fault(spec: str) -> tuple[str, float]:
    name, _, at = spec.partition("@")
    if name not in FAULTS:
        _fail(f"--fault {spec!r}: unknown fault {name!r} (one of {', '.join(FAULTS)})")
    try:
        t = float(at)
    except ValueError:
        t = float("nan")
    if not math.isfinite(t) or t < 0:
        _fail(f"--fault {spec!r}: the time after '@' must be a number of seconds >= 0")
    return name, t


def _parse_set(items: list[str]) -> dict:
    out = {}
    for item in items:
        key, eq, value = item.partition("=")
        if not eq:
            _fail(f"--set {item!r}: expected KEY=VALUE")
        try:
            out[key] = json.loads(value)
        except json.JSONDecodeError:
            out[key] = value  # a bare word: a string option
    return out


def _arguments() -> argparse.Namespace:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    a = p.add_argument
    a("--scenario", choices=("stand", "walk"), default="stand")
    a("--mjcf", help="the robot as MJCF (default: build the default robot on --terrain)")
    a("--belief", help="belief.toml (default: the paper's eq. 5)")
    a("--config", help="a flexbiped TOML config (e.g. examples/configs/agile_walking.toml)")
    a("--set", action="append", default=[], metavar="KEY=VALUE",
      help="a config override, e.g. balance.terrain_swing=true (repeatable)")
    a("--controller", default="gravity-aware", choices=("robust", "paper", "gravity-aware"))
    a("--delay", type=int, default=1, help="periods between a measurement and its torques "
      "reaching the motors (default 1: read, compute, write on the next tick)")
    a("--duration", type=float, help="seconds to run")
    a("--stabilizer", action="store_true", help="the DCM stabilizer (balance.dcm_feedback)")
    a("--steps", type=int)
    a("--step-length", type=float)
    a("--single-support", type=float)
    a("--double-support", type=float)
    a("--plan", help="footstep plan TOML")
    a("--turn", type=float, help="turn in place by DEG")
    a("--arc-radius", type=float)
    a("--side-step", type=float)
    a("--pause", type=float)
    a("--terrain", default="flat", help="flat | slope:DEG@X | step:H@X | rough:A@X (the "
      "world only; without --mjcf)")
    a("--push-at", type=float, help="push start [s from the start of the run]")
    a("--push-force", type=float, default=50.0, help="[N], negative: backward / right")
    a("--push-duration", type=float, default=0.2, help="[s]")
    a("--push-direction", choices=("x", "y"), default="x")
    a("--fault", action="append", default=[], metavar="NAME@T")
    a("--laser-noise", type=float, default=0.0, help="laser white noise σ [m]")
    a("--laser-dropout", type=float, default=0.0,
      help="probability that a laser reading is lost in a period")
    a("--imu-noise-scale", type=float, default=1.0)
    a("--no-imu", action="store_true", help="a driver without an IMU (the paper's sensing)")
    a("--foot-gyros", action="store_true", help="read a gyro on each foot (sensors.foot_gyros)")
    a("--stiffness-scale", type=float, default=1.0,
      help="the robot's ankle springs against the belief's (the controller is not told)")
    a("--mass-scale", type=float, default=1.0,
      help="every body's mass and inertia against the design (the controller is not told)")
    a("--seed", type=int, default=0)
    a("--json", action="store_true", help="one JSON summary on stdout instead of the table")
    args = p.parse_args()
    for name in ("delay", "duration", "laser_noise", "imu_noise_scale", "push_duration"):
        v = getattr(args, name)
        if v is not None and not (math.isfinite(v) and v >= 0):
            _fail(f"--{name.replace('_', '-')} {v!r}: must be a finite number >= 0")
    if not 0.0 <= args.laser_dropout <= 1.0:
        _fail(f"--laser-dropout {args.laser_dropout!r}: must be a probability in [0, 1]")
    for name in ("stiffness_scale", "mass_scale"):
        v = getattr(args, name)
        if not (math.isfinite(v) and v > 0):
            _fail(f"--{name.replace('_', '-')} {v!r}: must be a finite number > 0")
    return args


def _config(args: argparse.Namespace) -> Config:
    try:
        cfg = load_config(args.config) if args.config else Config()
        if args.belief:
            cfg = cfg.model_copy(update={"belief": load_belief(args.belief)})
        over = {k: v for k, v in (("gait.steps", args.steps),
                                  ("gait.step_length", args.step_length),
                                  ("gait.single_support", args.single_support),
                                  ("gait.double_support", args.double_support)) if v is not None}
        if args.stabilizer:
            over["balance.dcm_feedback"] = True
        # The controller is told the driver's delay: its observers' command history and its
        # delay design (control.delay_design) are made for it.
        over["sim.sensor_delay"] = args.delay * cfg.sim.control_period
        if args.foot_gyros:
            over["sensors.foot_gyros"] = True  # the robot has them: the fusion reads them
        return with_overrides(cfg, {**over, **_parse_set(args.set)})
    except (ConfigError, ValueError, OSError) as e:
        _fail(str(e).splitlines()[0])


def _robot(args: argparse.Namespace, cfg: Config) -> mujoco.MjModel:
    """The plant: MJCF or built, then made to differ from the design as asked."""
    if args.mjcf:
        try:
            model = mujoco.MjModel.from_xml_path(args.mjcf)
        except ValueError as e:
            _fail(f"--mjcf {args.mjcf!r}: {str(e).splitlines()[0]}")
    else:
        try:
            terrain = parse_terrain(args.terrain)
        except ValueError as e:
            _fail(f"--terrain {args.terrain!r}: {str(e).splitlines()[0]}")
        _, model = build_model(cfg.robot, cfg.sensors.laser, cfg.belief.z_g, cfg.sim.timestep,
                               terrain=terrain, seed=args.seed)
    for name in FLEX_JOINTS:
        model.jnt_stiffness[model.joint(name).id] *= args.stiffness_scale
    model.body_mass[1:] *= args.mass_scale
    model.body_inertia[1:] *= args.mass_scale
    return model


class Imu:
    """The driver's IMU read-out: MuJoCo's ideal gyro/accelerometer plus BMI088-class errors."""

    def __init__(self, model: mujoco.MjModel, dt: float, scale: float, rng):
        self.gyro = model.sensor_adr[model.sensor(GYRO).id] + np.arange(3)
        self.accel = model.sensor_adr[model.sensor(ACCEL).id] + np.arange(3)
        per_sample = scale / math.sqrt(dt)  # white noise of density N: σ = N / √dt
        self.sg, self.sa = GYRO_DENSITY * per_sample, ACCEL_DENSITY * per_sample
        self.bg = rng.normal(0.0, scale * GYRO_OFFSET, 3)
        self.ba = rng.normal(0.0, scale * ACCEL_OFFSET, 3)
        self.rng = rng

    def read(self, data: mujoco.MjData) -> tuple[np.ndarray, np.ndarray]:
        r = self.rng
        return (data.sensordata[self.gyro] + self.bg + r.normal(0.0, self.sg, 3),
                data.sensordata[self.accel] + self.ba + r.normal(0.0, self.sa, 3))


class FootGyros:
    """The driver's foot-gyro read-out (``FOOT_GYROS`` of the MJCF, [right, left]): MuJoCo's
    ideal gyros plus the pelvis gyro's BMI088-class errors, an offset per foot and axis."""

    def __init__(self, model: mujoco.MjModel, dt: float, scale: float, rng):
        ids = [mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SENSOR, n) for n in FOOT_GYROS]
        if min(ids) < 0:
            _fail(f"--foot-gyros: the model has no sensors {FOOT_GYROS} (export it again)")
        self.adr = np.array([[model.sensor_adr[i] + j for j in range(3)] for i in ids])
        self.sg = GYRO_DENSITY * scale / math.sqrt(dt)
        self.bg = rng.normal(0.0, scale * GYRO_OFFSET, (2, 3))
        self.rng = rng

    def read(self, data: mujoco.MjData) -> np.ndarray:
        return data.sensordata[self.adr] + self.bg + self.rng.normal(0.0, self.sg, (2, 3))


def _other_contact(model: mujoco.MjModel, data: mujoco.MjData, feet: set[int]) -> bool:
    """A body that is not a foot (or a foot's child: the bushes) touches the ground."""
    for c in data.contact[: data.ncon]:
        b1, b2 = model.geom_bodyid[c.geom1], model.geom_bodyid[c.geom2]
        if (b1 == 0) != (b2 == 0) and max(b1, b2) not in feet:
            return True
    return False


def main() -> None:
    args = _arguments()
    cfg = _config(args)
    faults = sorted(_parse_fault(f) for f in args.fault)
    dt = cfg.sim.control_period
    rng = np.random.default_rng(args.seed)
    try:
        plan = plan_from_options(cfg.gait, args.plan, args.turn, args.arc_radius,
                                 args.side_step, args.pause, args.double_support, cfg.robot)
    except (ConfigError, ValueError, OSError) as e:
        _fail(str(e).splitlines()[0])
    model = _robot(args, cfg)
    data = mujoco.MjData(model)
    substeps = max(1, int(round(dt / model.opt.timestep)))
    z_g, w, lift = cfg.belief.z_g, cfg.robot.hip_width, cfg.push.swing_lift

    gains = gain_set(args.controller, cfg)
    if args.scenario == "stand":
        sole = np.array([0.0, -w / 2, 0.0])
        data.qpos[:] = single_stance_qpos(model, "right", z_g, lift, sole, w)
        reference = StanceReference("right", sole, [0.0, -w / 2, z_g], [0.0, w / 2, lift])
        driven = controller = Controller(cfg, gains, reference, calibrate=(0.3, 1.0))
        duration, planned = args.duration or 3.0, 0.0
    else:
        mujoco.mj_resetDataKeyframe(model, data, 0)  # the nominal double stance
        # One Walker from the Config, the belief and the plan: pattern, stabilizer
        # (cfg.balance) and step adaptation live inside it.
        driven = Walker(cfg, gains, plan if plan is not None else cfg.gait, start=SETTLE)
        controller = driven.controller
        duration = args.duration or SETTLE + driven.pattern.duration + 1.0
        planned = driven.pattern.planned_distance
    mujoco.mj_forward(model, data)

    # What the driver reads: encoder joints, rangefinder addresses, the IMU.
    qadr = np.array([model.joint(n).qposadr[0] for n in ACTUATED_JOINTS])
    laser_adr = np.array([model.sensor_adr[model.sensor(n).id] for n in LASER_SITES])
    enc_step = 2 * math.pi / cfg.sensors.encoder.counts_per_rev
    las = cfg.sensors.laser
    imu = None if args.no_imu else Imu(model, dt, args.imu_noise_scale, rng)
    foot_gyros = (FootGyros(model, dt, args.imu_noise_scale, np.random.default_rng([args.seed, 2]))
                  if args.foot_gyros else None)
    pelvis = model.body(PELVIS).id
    feet = {model.body(b).id for b in FOOT_BODIES}
    feet |= {b for b in range(model.nbody) if model.body_parentid[b] in feet}
    pending = [np.zeros(model.nu)] * args.delay  # torques on their way to the motors
    push_axis = 0 if args.push_direction == "x" else 1
    stuck = None
    modes: list[tuple[float, str]] = []

    # Real-time hygiene: nothing allocated during set-up is ever traversed by the garbage
    # collector inside a period (a full collection can take milliseconds).
    gc.collect()
    gc.freeze()
    head = (f"{args.scenario}, {args.controller} gains, belief: {cfg.belief.source}, delay "
            f"{args.delay} period(s), terrain {args.terrain}, faults {args.fault or 'none'}")
    if not args.json:
        print(head)
        print("    t [s]   x_com [m]  dx_g est [mm]  |tau|max [N m]  pelvis z [m]  mode")
    n = int(round(duration / dt))
    x0 = data.subtree_com[0][:2].copy()
    fell = None
    for k in range(n):
        t = k * dt
        active = {f for f, at in faults if at <= t}
        mujoco.mj_step1(model, data)  # positions, rangefinders, gyro of this instant
        # --- the driver: encoders (quantized), lasers (noisy, 50 µm, range-checked), IMU ---
        q = np.round(data.qpos[qadr] / enc_step) * enc_step
        raw = data.sensordata[laser_adr] + rng.normal(0.0, args.laser_noise, 2)
        beams = np.round(raw / las.resolution) * las.resolution
        valid = (data.sensordata[laser_adr] >= 0) & (beams >= las.range_min) & \
            (beams <= las.range_max)
        if "laser-stuck-left" in active:
            stuck = (beams[0], valid[0]) if stuck is None else stuck
            beams[0], valid[0] = stuck
        for side, i in (("laser-left", 0), ("laser-right", 1)):
            if side in active or "lasers" in active:
                valid[i] = False
        if args.laser_dropout > 0:
            valid &= rng.random(2) >= args.laser_dropout
        m = Measurement(t=t, q=q, laser=np.where(valid, beams, np.nan), laser_valid=valid)
        if imu is not None and "imu" not in active:
            m.gyro, m.accel = imu.read(data)
            if "imu-bias" in active:
                m.gyro = m.gyro + BIAS_STEP
            m.gyro_valid = m.accel_valid = True
        if foot_gyros is not None:
            m.foot_gyro, m.foot_gyro_valid = foot_gyros.read(data), np.ones(2, dtype=bool)
        cmd = driven.step(m)
        if not modes or modes[-1][1] != cmd.mode:
            modes.append((t, cmd.mode))
        pending.append(cmd.tau)
        data.ctrl[:] = pending.pop(0)  # --- to the motors (late by --delay periods) ---
        pushing = args.push_at is not None and args.push_at <= t < args.push_at + \
            args.push_duration
        data.xfrc_applied[pelvis, push_axis] = args.push_force if pushing else 0.0
        mujoco.mj_step2(model, data)
        for _ in range(substeps - 1):
            mujoco.mj_step(model, data)

        if not args.json and (k % 500 == 0 or k == n - 1):
            print(f"{t:9.3f} {data.subtree_com[0][0]:11.4f} {controller.dx_g * 1e3:14.4f}"
                  f" {np.max(np.abs(data.ctrl)):15.2f} {data.xpos[pelvis][2]:13.4f}  {cmd.mode}")
        if data.xpos[pelvis][2] < cfg.walk.fall_height or _other_contact(model, data, feet):
            fell = t
            break
    moved = data.subtree_com[0][:2] - x0
    summary = {"setup": head, "fell": fell is not None, "fall_time": fell,
               "travel_x_m": float(moved[0]), "travel_y_m": float(moved[1]),
               "planned_distance_m": planned,
               "travel_fraction": float(moved[0] / planned) if planned else None,
               "mode_timeline": modes,
               "options": driven.options() if hasattr(driven, "options") else {}}
    if args.json:
        print(json.dumps(summary))
    elif fell is not None:
        print(f"fell at t = {fell:.3f} s")
    else:
        frac = f" ({moved[0] / planned:.0%} of the plan's {planned:.3f} m)" if planned else ""
        print(f"done: standing at the end; the COG travelled {moved[0]:.3f} m{frac}; "
              f"modes {modes}")
    if fell is not None:
        sys.exit(1)


if __name__ == "__main__":
    main()
