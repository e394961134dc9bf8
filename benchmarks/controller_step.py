"""Time the controller step alone over a recorded walk's measurements."""

from flexbiped.bench.timing import closed_loop, controller_step
from flexbiped.params import Config

if __name__ == "__main__":
    cfg = Config()
    meas = closed_loop(cfg)["_measurements"]
    print(controller_step(cfg, meas))
