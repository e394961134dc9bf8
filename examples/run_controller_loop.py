"""Run the flexbiped controller in a hand-written 1 kHz loop, without ``flexbiped.sim``.

This is what a robot driver does: every millisecond it reads the 12 joint encoders and the two
laser distance sensors, packs them into a ``Measurement``, calls ``Controller.step`` and sends
the returned torques to the motors. Here MuJoCo stands in for the robot: the "driver" reads
``MjData`` directly (encoder angles from ``qpos``, beam lengths from the rangefinders in
``sensordata``) and writes ``Command.tau`` to ``data.ctrl``.

The robot stands on its right foot in the identification posture (Fig. 2(a)) under the
``gravity-aware`` gains. Usage::

    python examples/run_controller_loop.py [--duration SECONDS]
"""

from __future__ import annotations

import argparse
import math

import mujoco
import numpy as np

from flexbiped.control.controller import Controller
from flexbiped.control.gain_sets import gain_set
from flexbiped.control.measurement import Measurement
from flexbiped.control.reference import StanceReference
from flexbiped.model.biped import build_model
from flexbiped.model.names import ACTUATED_JOINTS, LASER_SITES, PELVIS
from flexbiped.model.posture import single_stance_qpos
from flexbiped.params import Config


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=3.0, help="seconds to run")
    args = parser.parse_args()

    cfg = Config()
    z_g, w, lift = cfg.belief.z_g, cfg.robot.hip_width, cfg.push.swing_lift

    # The "robot": MuJoCo's flexible model, standing on the right foot.
    _, model = build_model(cfg.robot, cfg.sensors.laser, z_g, cfg.sim.timestep)
    data = mujoco.MjData(model)
    sole = np.array([0.0, -w / 2, 0.0])
    data.qpos[:] = single_stance_qpos(model, "right", z_g, lift, sole, w)
    mujoco.mj_forward(model, data)

    # The controller: its own rigid model copy (built from cfg), the gravity-aware gains, and a
    # reference that holds the COG over the right sole and the left sole beside it.
    reference = StanceReference("right", sole, [0.0, -w / 2, z_g], [0.0, w / 2, lift])
    controller = Controller(cfg, gain_set("gravity-aware", cfg), reference)

    # What the driver reads: encoder joints and rangefinder addresses.
    qadr = np.array([model.joint(n).qposadr[0] for n in ACTUATED_JOINTS])
    laser_adr = np.array([model.sensor_adr[model.sensor(n).id] for n in LASER_SITES])
    enc_step = 2 * math.pi / cfg.sensors.encoder.counts_per_rev
    las = cfg.sensors.laser
    pelvis = model.body(PELVIS).id
    dt = cfg.sim.control_period
    substeps = cfg.sim.substeps

    print("    t [s]   x_g [mm]   z_g [mm]  dx_g est [mm]  |tau|max [N m]  pelvis z [m]")
    n = int(round(args.duration / dt))
    for k in range(n):
        mujoco.mj_step1(model, data)  # positions and rangefinders of this instant
        # --- the driver: encoders (quantized) and lasers (50 µm, range-checked) ---
        q = np.round(data.qpos[qadr] / enc_step) * enc_step
        beams = np.round(data.sensordata[laser_adr] / las.resolution) * las.resolution
        valid = (beams >= las.range_min) & (beams <= las.range_max)
        m = Measurement(t=k * dt, q=q, laser=np.where(valid, beams, np.nan), laser_valid=valid)
        cmd = controller.step(m)
        data.ctrl[:] = cmd.tau  # --- to the motors ---
        mujoco.mj_step2(model, data)
        for _ in range(substeps - 1):
            mujoco.mj_step(model, data)

        if k % 250 == 0 or k == n - 1:
            p = controller.p_g
            print(f"{m.t:9.3f} {p[0] * 1e3:10.3f} {p[2] * 1e3:10.2f} {controller.dx_g * 1e3:14.4f}"
                  f" {np.max(np.abs(cmd.tau)):15.2f} {data.xpos[pelvis][2]:13.4f}")
        if data.xpos[pelvis][2] < cfg.walk.fall_height:
            print(f"fell at t = {m.t:.3f} s")
            raise SystemExit(1)
    print("done: the robot is standing")


if __name__ == "__main__":
    main()
