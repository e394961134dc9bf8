"""``flexbiped bench``: speed of the controller, the physics and the closed loop."""

from __future__ import annotations

import resource
import statistics
import subprocess
import sys
import time

import typer

from flexbiped.cli.common import emit, print_config_and_exit
from flexbiped.cli.options import AsJson, ConfigFile, Controller, PrintConfig, build


def register(app: typer.Typer) -> None:
    @app.command()
    def bench(
        controller: Controller = "gravity-aware",
        steps: int = typer.Option(None, "--steps", help="Steps of the timed walk (default 8)."),
        process: bool = typer.Option(True, "--process/--no-process",
                                     help="Also time `flexbiped walk` from process start."),
        repeat: int = typer.Option(3, "--repeat", help="Runs of each timing (pooled)."),
        config: ConfigFile = None,
        print_config: PrintConfig = False,
        as_json: AsJson = False,
    ) -> None:
        """Controller step (median, p99), bare mj_step, closed loop, real-time factor, env
        steps per second (flexbiped/Walk-v0; skipped without gymnasium)."""
        from flexbiped.cli.options import check_controller
        from flexbiped.errors import ConfigError

        check_controller(controller)
        if repeat < 1:
            raise ConfigError(f"--repeat must be ≥ 1, got {repeat}")
        cfg = build(config, {"gait.steps": steps})
        if print_config:
            print_config_and_exit(cfg)
        from flexbiped.bench.timing import run_all

        result = run_all(cfg, controller, repeat)
        if process:
            args = [sys.executable, "-m", "flexbiped", "walk", "--controller", controller,
                    "--steps", str(cfg.gait.steps)]
            if config is not None:
                args += ["--config", str(config)]
            walls = []
            for _ in range(repeat):
                t0 = time.perf_counter()
                subprocess.run(args, check=True, capture_output=True)
                walls.append(time.perf_counter() - t0)
            wall = statistics.median(walls)
            result["walk_process_wall_s"] = wall
            result["walk_process_realtime_factor"] = result["walk_sim_s"] / wall
            result["walk_process_wall_s_runs"] = [round(w, 3) for w in walls]
            # peak resident memory of the largest child so far (Linux: kB)
            rss = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
            result["walk_process_max_rss_mb"] = rss / 1024
        human = "\n".join(f"{k}: {v:.3f}" if isinstance(v, float) else f"{k}: {v}"
                          for k, v in result.items())
        emit(result, as_json, human)
