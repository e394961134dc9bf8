"""``flexbiped render``: a video of the push or walk run, laser beams drawn in."""

from __future__ import annotations

from pathlib import Path

import typer

from flexbiped.cli.common import emit, out_dir, print_config_and_exit
from flexbiped.cli.options import (
    AsJson,
    BeliefFile,
    ConfigFile,
    Controller,
    OutDir,
    PrintConfig,
    build,
    check_choice,
    check_controller,
)

SCENARIOS = ("push", "walk")


def register(app: typer.Typer) -> None:
    """Add the ``render`` command to ``app``."""

    @app.command("render")
    def render(
        scenario: str = typer.Argument(..., help="push or walk."),
        controller: Controller = "gravity-aware",
        seconds: float = typer.Option(None, "--seconds",
                                      help="Record only the first SECONDS of the run \\[s]."),
        width: int = typer.Option(640, "--width", min=64, max=1280, help="Frame width \\[px]."),
        height: int = typer.Option(360, "--height", min=64, max=720,
                                   help="Frame height \\[px]."),
        belief: BeliefFile = None,
        config: ConfigFile = None,
        print_config: PrintConfig = False,
        out: OutDir = None,
        as_json: AsJson = False,
    ) -> None:
        """MP4 (GIF without ffmpeg) of a run from a side camera tracking the pelvis."""
        check_choice("scenario", scenario, SCENARIOS)
        check_controller(controller)
        cfg = build(config, None, belief)
        if print_config:
            print_config_and_exit(cfg)
        folder = out_dir(out if out is not None else Path("results"))
        # The GL backend must be chosen before mujoco is first imported.
        from flexbiped.sim.gl_backend import select_gl_backend

        select_gl_backend()
        from flexbiped.cli.progress import progress_bar
        from flexbiped.sim.render import record_run

        with progress_bar(f"render {scenario} {controller}", enabled=not as_json) as tick:
            _, summary, clip = record_run(cfg, scenario, controller,
                                          folder / f"{scenario}_{controller}.mp4", tick,
                                          seconds, width, height)
        result = {"scenario": scenario, "controller": controller, **clip,
                  "fell": summary["fell"], "fall_time": summary["fall_time"]}
        fell = f"; the robot fell at {summary['fall_time']:.2f} s" if summary["fell"] else ""
        emit(result, as_json, f"wrote {clip['file']} ({clip['frames']} frames, "
                              f"{clip['fps']:.1f} fps, {clip['backend']}){fell}")
