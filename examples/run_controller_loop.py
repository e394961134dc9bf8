"""Run the flexbiped controller in a hand-written 1 kHz loop, without ``flexbiped.sim``.

This is what a robot driver does: every millisecond it reads the 12 joint encoders and the two
laser distance sensors, packs them into a ``Measurement``, calls ``step`` (a ``Walker`` to walk,
a ``Controller`` on a stance reference to stand) and sends
the returned torques to the motors. Here plain MuJoCo on an MJCF file stands in for the robot
(``flexbiped model --out D`` exports one as ``D/biped.xml``; without ``--mjcf`` the default
robot is built): the "driver" reads ``MjData`` directly (encoder angles from ``qpos``, beam
lengths from the rangefinders in ``sensordata``) and writes ``Command.tau`` to ``data.ctrl``,
optionally ``--delay`` periods late. The controller knows only its belief (``--belief
belief.toml`` from ``flexbiped identify --out D``, else the paper's eq. 5) and its own rigid
copy of the robot built from the design parameters — never the MJCF it is driving.

Scenarios: ``stand`` on the right foot in the identification posture (Fig. 2(a)), or ``walk``
the paper's 8-step pattern (1 s standing first, as ``flexbiped walk``). Usage::

    python examples/run_controller_loop.py [--scenario walk] [--mjcf D/biped.xml]
        [--belief D/belief.toml] [--controller gravity-aware] [--delay 1] [--duration S]
"""

from __future__ import annotations

import argparse
import gc
import math
import sys

import mujoco
import numpy as np

from flexbiped.control.controller import Controller
from flexbiped.control.gain_sets import gain_set
from flexbiped.control.measurement import Measurement
from flexbiped.control.reference import StanceReference
from flexbiped.control.walker import Walker
from flexbiped.model.biped import build_model
from flexbiped.model.names import ACTUATED_JOINTS, LASER_SITES, PELVIS
from flexbiped.model.posture import single_stance_qpos
from flexbiped.params import Config, load_belief
from flexbiped.pattern.walking_pattern import WalkingPattern

SETTLE = 1.0  # standing before the pattern starts [s] (the laser zero is taken then)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenario", choices=("stand", "walk"), default="stand")
    parser.add_argument("--mjcf", help="the robot as MJCF (default: build the default robot)")
    parser.add_argument("--belief", help="belief.toml (default: the paper's eq. 5)")
    parser.add_argument("--controller", default="gravity-aware",
                        choices=("robust", "paper", "gravity-aware"))
    parser.add_argument("--delay", type=int, default=1,
                        help="periods between a measurement and its torques reaching motors "
                             "(default 1: read, compute, write on the next tick)")
    parser.add_argument("--duration", type=float, default=None, help="seconds to run")
    args = parser.parse_args()

    cfg = Config()
    if args.belief:
        cfg = cfg.model_copy(update={"belief": load_belief(args.belief)})
    z_g, w, lift = cfg.belief.z_g, cfg.robot.hip_width, cfg.push.swing_lift
    dt = cfg.sim.control_period
    # The controller is told the driver's delay: its observers' command history and its
    # delay design (control.delay_design) are made for it.
    cfg = cfg.model_copy(update={"sim": cfg.sim.model_copy(
        update={"sensor_delay": args.delay * dt})})

    # The "robot": MuJoCo's flexible model, from the MJCF file or built.
    if args.mjcf:
        model = mujoco.MjModel.from_xml_path(args.mjcf)
    else:
        _, model = build_model(cfg.robot, cfg.sensors.laser, z_g, cfg.sim.timestep)
    data = mujoco.MjData(model)
    substeps = max(1, int(round(dt / model.opt.timestep)))

    if args.scenario == "stand":
        sole = np.array([0.0, -w / 2, 0.0])
        data.qpos[:] = single_stance_qpos(model, "right", z_g, lift, sole, w)
        reference = StanceReference("right", sole, [0.0, -w / 2, z_g], [0.0, w / 2, lift])
        duration = args.duration or 3.0
        calibrate = (0.3, 1.0)
    else:
        mujoco.mj_resetDataKeyframe(model, data, 0)  # the nominal double stance
        duration = args.duration or SETTLE + WalkingPattern(cfg.gait).duration + 1.0
    mujoco.mj_forward(model, data)
    # The controller: its own rigid model copy (from the design parameters), the gains
    # designed from its belief. Walking: one Walker from the Config, the belief and the plan
    # (cfg.gait) — pattern, stabilizer (cfg.balance) and step adaptation live inside it.
    gains = gain_set(args.controller, cfg)
    if args.scenario == "stand":
        driven = controller = Controller(cfg, gains, reference, calibrate=calibrate)
    else:
        driven = Walker(cfg, gains, cfg.gait, start=SETTLE)
        controller = driven.controller

    # What the driver reads: encoder joints and rangefinder addresses.
    qadr = np.array([model.joint(n).qposadr[0] for n in ACTUATED_JOINTS])
    laser_adr = np.array([model.sensor_adr[model.sensor(n).id] for n in LASER_SITES])
    enc_step = 2 * math.pi / cfg.sensors.encoder.counts_per_rev
    las = cfg.sensors.laser
    pelvis = model.body(PELVIS).id
    pending = [np.zeros(model.nu)] * args.delay  # torques on their way to the motors

    # Real-time hygiene: nothing allocated during set-up is ever traversed by the garbage
    # collector inside a period (a full collection can take milliseconds).
    gc.collect()
    gc.freeze()
    print(f"{args.scenario}, {args.controller} gains, belief: {cfg.belief.source}, "
          f"delay {args.delay} period(s)")
    print("    t [s]   x_com [m]  dx_g est [mm]  |tau|max [N m]  pelvis z [m]")
    n = int(round(duration / dt))
    x0 = float(data.subtree_com[0][0])
    for k in range(n):
        mujoco.mj_step1(model, data)  # positions and rangefinders of this instant
        # --- the driver: encoders (quantized) and lasers (50 µm, range-checked) ---
        q = np.round(data.qpos[qadr] / enc_step) * enc_step
        beams = np.round(data.sensordata[laser_adr] / las.resolution) * las.resolution
        valid = (beams >= las.range_min) & (beams <= las.range_max)
        m = Measurement(t=k * dt, q=q, laser=np.where(valid, beams, np.nan), laser_valid=valid)
        pending.append(driven.step(m).tau)
        data.ctrl[:] = pending.pop(0)  # --- to the motors (late by --delay periods) ---
        mujoco.mj_step2(model, data)
        for _ in range(substeps - 1):
            mujoco.mj_step(model, data)

        if k % 500 == 0 or k == n - 1:
            print(f"{m.t:9.3f} {data.subtree_com[0][0]:11.4f} {controller.dx_g * 1e3:14.4f}"
                  f" {np.max(np.abs(data.ctrl)):15.2f} {data.xpos[pelvis][2]:13.4f}")
        if data.xpos[pelvis][2] < cfg.walk.fall_height:
            print(f"fell at t = {m.t:.3f} s")
            sys.exit(1)
    travel = float(data.subtree_com[0][0]) - x0
    print(f"done: standing at the end; the COG travelled {travel:.3f} m")


if __name__ == "__main__":
    main()
