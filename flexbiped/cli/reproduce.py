"""``flexbiped reproduce``: every result of the paper in one run, as a report."""

from __future__ import annotations

import shlex
import sys
from pathlib import Path

import typer

from flexbiped.cli.common import emit, out_dir, print_config_and_exit
from flexbiped.cli.options import (
    AsJson,
    BeliefFile,
    ConfigFile,
    HingeDampingScale,
    LaserDropout,
    LaserMountError,
    LaserNoise,
    Payload,
    PrintConfig,
    Seed,
    StiffnessScale,
    build,
    fault_overrides,
    world_overrides,
)


def _display(as_json: bool):
    """Progress callbacks: a rich bar per stage on a terminal, else one line per stage;
    always on stderr (stdout is reserved for ``--json``)."""
    if sys.stderr.isatty():
        from rich.console import Console
        from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

        prog = Progress(TextColumn("{task.description:<16}"), BarColumn(),
                        TextColumn("{task.percentage:>3.0f}%"), TimeElapsedColumn(),
                        console=Console(stderr=True))
        ids: dict[str, int] = {}

        def on_plan(tasks) -> None:
            prog.start()
            for t in tasks:
                ids[t.key] = prog.add_task(t.key.replace(".", " "), total=1.0)

        def on_progress(key: str, f: float) -> None:
            prog.update(ids[key], completed=f)

        def on_done(key: str, secs: float, err: str | None) -> None:
            prog.update(ids[key], completed=1.0,
                        description=key.replace(".", " ") + (" FAILED" if err else ""))
            if all(prog.tasks[i].finished for i in ids.values()):
                prog.stop()

        return on_plan, on_progress, on_done

    def on_done_line(key: str, secs: float, err: str | None) -> None:
        state = f"FAILED: {err}" if err else f"done in {secs:.1f} s"
        print(f"reproduce: {key.replace('.', ' ')} {state}", file=sys.stderr, flush=True)

    return (lambda tasks: None), (lambda k, f: None), on_done_line


def register(app: typer.Typer) -> None:
    """Add the ``reproduce`` command to ``app``."""

    @app.command("reproduce")
    def reproduce(
        out: Path = typer.Option(Path("results"), "--out", file_okay=False,
                                 help="Folder for the report, figures, logs (default results/)."),
        quick: bool = typer.Option(False, "--quick",
                                   help="Short runs (for tests): not the reproduction."),
        workers: int = typer.Option(None, "--workers", min=1,
                                    help="Worker processes (default: one per core)."),
        seed: Seed = None,
        laser_noise: LaserNoise = None,
        laser_dropout: LaserDropout = None,
        ankle_stiffness_scale: StiffnessScale = None,
        hinge_damping_scale: HingeDampingScale = None,
        payload: Payload = None,
        laser_mount_error: LaserMountError = None,
        belief: BeliefFile = None,
        config: ConfigFile = None,
        print_config: PrintConfig = False,
        as_json: AsJson = False,
    ) -> None:
        """Run every stage (design, linear, pattern, model, identify, push ×3, walk ×3, clips)
        in parallel; write report.html, report.md and summary.json."""
        cfg = build(config, {
            **fault_overrides(seed, laser_noise, laser_dropout),
            **world_overrides(ankle_stiffness_scale, hinge_damping_scale, payload,
                              laser_mount_error)}, belief)
        if print_config:
            print_config_and_exit(cfg)
        folder = out_dir(out)
        from flexbiped.errors import FlexbipedError
        from flexbiped.report.reproduce import reproduce as run

        command = "flexbiped " + shlex.join(["reproduce", *sys.argv[2:]]) \
            if len(sys.argv) > 1 and sys.argv[1] == "reproduce" else "flexbiped reproduce"
        on_plan, on_progress, on_done = _display(as_json)
        summary = run(cfg, folder, quick, workers, command, on_progress, on_done, on_plan)
        result = {"report": str(folder / "report.html"), "markdown": str(folder / "report.md"),
                  "summary": str(folder / "summary.json"), "elapsed_s": summary["elapsed_s"],
                  "quick": quick, "errors": summary["errors"]}
        emit(result, as_json, f"wrote {result['report']}, {result['markdown']} and "
                              f"{result['summary']} in {summary['elapsed_s']:.0f} s")
        if summary["errors"]:
            raise FlexbipedError("stages failed: " + ", ".join(summary["errors"])
                                 + f" (the report in {folder} says why)")
