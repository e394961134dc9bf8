"""Profile an 8-step walk with pyinstrument: ``python benchmarks/profile_walk.py``."""

from pyinstrument import Profiler

from flexbiped.params import Config
from flexbiped.sim.walk import run_walk

if __name__ == "__main__":
    prof = Profiler()
    prof.start()
    run_walk(Config(), "gravity-aware")
    prof.stop()
    print(prof.output_text(unicode=True, color=False))
