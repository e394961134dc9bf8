"""Where one closed-loop control period of ``flexbiped walk`` goes, piece by piece (medians
over an 8-step walk with the Walker, as ``sim.walk.run_walk`` and the bench's closed loop):
``python benchmarks/profile_loop.py``. The pieces are timed with perf_counter around the
same calls the walk makes (``ClosedLoop.step`` and the walk's loop split open), so their
sum is the period. The machine is shared: compare runs made in the same minute."""

import time

import mujoco
import numpy as np

from flexbiped.control.walker import Walker
from flexbiped.params import Config
from flexbiped.sim.recorder import Recorder
from flexbiped.sim.setup import build_rig
from flexbiped.sim.walk import SETTLE

PIECES = ("push", "mj_step1", "sensors", "walker", "ctrl (delay)", "mj_step2", "walker row",
          "blow-up check", "contact sums", "recorder", "fall checks")

if __name__ == "__main__":
    cfg = Config()
    dt = cfg.sim.control_period
    box = {}

    def make(cfg_, gains, model):
        box["w"] = Walker(cfg_, gains, cfg_.gait, start=SETTLE, model=model)
        return box["w"]

    rig = build_rig(cfg, "gravity-aware", None, None, walker=make)
    walker = box["w"]
    n = int(round((SETTLE + walker.pattern.duration + 1.0) / dt))
    rec = Recorder(n, rig)
    extra = np.zeros((n, 8))
    m, d, loop, truth = rig.model, rig.data, rig.loop, rig.truth
    update_contacts = truth.update_contacts
    pc = time.perf_counter
    rows = np.zeros((n, len(PIECES)))
    for k in range(n):
        t0 = pc()
        loop.set_push(0.0, 0)
        t1 = pc()
        mujoco.mj_step1(m, d)
        t2 = pc()
        meas = loop.sensors.measure(d)
        t3 = pc()
        cmd = walker.step(meas)
        t4 = pc()
        if loop.delay:
            loop._pipe.append(cmd.tau)
            d.ctrl[:] = loop._pipe.popleft()
        else:
            d.ctrl[:] = cmd.tau
        t5 = pc()
        mujoco.mj_step2(m, d)
        t6 = pc()
        st = walker.stabilizer
        extra[k] = (*walker.dcm, *walker.dcm_ref, *walker.zmp_cmd, *st.offset.tolist())
        t7 = pc()
        loop.blown_up()
        t8 = pc()
        update_contacts(d)
        t9 = pc()
        truth.update_contacts = lambda d: None  # done above: time the rest of record()
        rec.record(rig, 0.0)
        del truth.update_contacts
        t10 = pc()
        _ = truth.pelvis_height(d) < cfg.walk.fall_height or truth.other_contact
        t11 = pc()
        rows[k] = np.diff([t0, t1, t2, t3, t4, t5, t6, t7, t8, t9, t10, t11])
    med = np.median(rows[100:], axis=0) * 1e6
    for name, v in zip(PIECES, med, strict=True):
        print(f"{name:14s} {v:6.2f} us")
    print(f"{'sum':14s} {med.sum():6.2f} us   (median period "
          f"{np.median(rows[100:].sum(axis=1)) * 1e6:.2f} us)")
