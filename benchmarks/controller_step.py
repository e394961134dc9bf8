"""Time the controller step alone over a recorded walk's measurements, compiled and NumPy:
``python benchmarks/controller_step.py``."""

import numpy as np

from flexbiped.bench.timing import closed_loop, controller_step, measurements
from flexbiped.params import Config

if __name__ == "__main__":
    cfg = Config()
    meas = measurements(closed_loop(cfg)["_readings"])
    for compiled in (True, False):
        t = np.asarray(controller_step(cfg, meas, compiled=compiled)[100:]) * 1e6
        print(f"{'compiled' if compiled else 'numpy   '}: median {np.median(t):.1f} us, "
              f"p99 {np.percentile(t, 99):.1f} us over {len(t)} steps")
