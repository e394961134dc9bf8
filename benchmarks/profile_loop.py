"""Where one closed-loop control period goes, piece by piece (medians over an 8-step walk):
``python benchmarks/profile_loop.py``. The pieces are timed with perf_counter around the
same calls the walk makes (ClosedLoop.step split open), so their sum is the period."""

import time

import mujoco
import numpy as np

from flexbiped.params import Config
from flexbiped.pattern.walking_pattern import WalkingPattern
from flexbiped.sim.recorder import Recorder
from flexbiped.sim.setup import build_rig
from flexbiped.sim.walk import SETTLE, walk_reference

PIECES = ("mj_step1", "sensors", "controller", "mj_step2", "blow-up check", "contact sums",
          "recorder", "fall checks")

if __name__ == "__main__":
    cfg = Config()
    dt = cfg.sim.control_period
    pattern = WalkingPattern(cfg.gait, cfg.belief.gravity)
    n = int(round((SETTLE + pattern.duration + 1.0) / dt))
    rig = build_rig(cfg, "gravity-aware", walk_reference(pattern, dt, n), None,
                    calibrate=(0.3, SETTLE - 0.1))
    rec = Recorder(n, rig)
    m, d, loop, truth = rig.model, rig.data, rig.loop, rig.truth
    update_contacts = truth.update_contacts
    pc = time.perf_counter
    rows = np.zeros((n, len(PIECES)))
    for k in range(n):
        t0 = pc()
        mujoco.mj_step1(m, d)
        t1 = pc()
        meas = loop.sensors.measure(d)
        t2 = pc()
        d.ctrl[:] = rig.controller.step(meas).tau
        t3 = pc()
        mujoco.mj_step2(m, d)
        t4 = pc()
        loop.blown_up()
        t5 = pc()
        update_contacts(d)
        t6 = pc()
        truth.update_contacts = lambda d: None  # done above: time the rest of record()
        rec.record(rig, 0.0)
        del truth.update_contacts
        t7 = pc()
        _ = truth.pelvis_height(d) < cfg.walk.fall_height or truth.other_contact
        t8 = pc()
        rows[k] = np.diff([t0, t1, t2, t3, t4, t5, t6, t7, t8])
    med = np.median(rows[100:], axis=0) * 1e6
    for name, v in zip(PIECES, med, strict=True):
        print(f"{name:14s} {v:6.2f} us")
    print(f"{'sum':14s} {med.sum():6.2f} us   (median period "
          f"{np.median(rows[100:].sum(axis=1)) * 1e6:.2f} us)")
