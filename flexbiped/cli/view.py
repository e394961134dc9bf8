"""``flexbiped view`` (the closed loop live in MuJoCo's viewer) and ``flexbiped replay``."""

from __future__ import annotations

import contextlib
import math
import os
import socket
import sys
from pathlib import Path

import typer

from flexbiped.cli.common import emit, print_config_and_exit
from flexbiped.cli.options import (
    AsJson,
    BeliefFile,
    ConfigFile,
    Controller,
    Faults,
    HingeDampingScale,
    ImuNoiseScale,
    LaserDropout,
    LaserMountError,
    LaserNoise,
    Payload,
    PrintConfig,
    Seed,
    SensorDelay,
    StiffnessScale,
    build,
    check_choice,
    check_controller,
    fault_overrides,
    sensing_overrides,
    world_overrides,
)
from flexbiped.errors import ConfigError

Web = typer.Option(False, "--web", help="MuJoCo Studio's web viewer (headless-safe) instead "
                                        "of the desktop window.")
Port = typer.Option(8080, "--port", help="Port of the web viewer (http://localhost:PORT/).")


def _check_port(port: int) -> None:
    """A usable, free TCP port (Studio binds all interfaces, so test that)."""
    if not 1 <= port <= 65535:
        raise ConfigError(f"--port {port} is not in 1-65535")
    with socket.socket(socket.AF_INET6, socket.SOCK_STREAM) as s:
        try:
            s.bind(("::", port))
        except OSError as err:
            raise ConfigError(f"--port {port} cannot be used: {err.strerror}") from None


def _check_display(web: bool) -> None:
    if not web and sys.platform.startswith("linux") and not (
            os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
        raise ConfigError("no display for the desktop viewer (DISPLAY is not set); "
                          "use --web [--port P] and open http://localhost:P/")


def _check_duration(duration: float | None) -> None:
    if duration is not None and not (math.isfinite(duration) and duration > 0):
        raise ConfigError(f"--duration {duration!r} must be a positive number of seconds")


@contextlib.contextmanager
def _stdout_to_stderr():
    """Studio prints its banner (Python) and its log (C++, straight to file descriptor 1) on
    stdout, which ``--json`` keeps for one JSON object: send both to stderr meanwhile."""
    sys.stdout.flush()
    saved = os.dup(1)
    try:
        os.dup2(2, 1)
        with contextlib.redirect_stdout(sys.stderr):
            yield
    finally:
        sys.stdout.flush()
        os.dup2(saved, 1)
        os.close(saved)


def _show(make_driver, web: bool, port: int, duration: float | None):
    """Run the viewer (stdout kept clean for ``--json``)."""
    if web:
        from flexbiped.viewer.studio import serve_web

        with _stdout_to_stderr():
            return serve_web(make_driver, port, duration)
    from flexbiped.viewer.desktop import run_desktop

    return run_desktop(make_driver, duration)


def register(app: typer.Typer) -> None:
    """Add ``view`` and ``replay`` to ``app``."""

    @app.command("view")
    def view(
        scenario: str = typer.Option("walk", "--scenario", help="stand, push or walk."),
        controller: Controller = "gravity-aware",
        duration: float = typer.Option(
            None, "--duration", help="Stop after this much run time \\[s] (default: until "
                                     "the window closes / Ctrl+C)."),
        web: bool = Web,
        port: int = Port,
        steps: int = typer.Option(None, "--steps", help="Number of steps (default 8)."),
        push_at: float = typer.Option(None, "--push-at", help="Time of a walk push \\[s]."),
        push_force: float = typer.Option(None, "--push-force",
                                         help="Its x force \\[N] (walk)."),
        seed: Seed = None,
        laser_noise: LaserNoise = None,
        laser_dropout: LaserDropout = None,
        ankle_stiffness_scale: StiffnessScale = None,
        hinge_damping_scale: HingeDampingScale = None,
        payload: Payload = None,
        laser_mount_error: LaserMountError = None,
        sensor_delay: SensorDelay = None,
        fault: Faults = None,
        imu_noise_scale: ImuNoiseScale = None,
        belief: BeliefFile = None,
        config: ConfigFile = None,
        as_json: AsJson = False,
        print_config: PrintConfig = False,
    ) -> None:
        """Watch the closed loop live at real time (the walk's controller, period and
        reference); drag the robot to push it; the panel switches the gain set, kills a
        laser, starts/stops walking and plots Δx_g and the COG."""
        from flexbiped.viewer.session import SCENARIOS

        check_choice("--scenario", scenario, SCENARIOS)
        check_controller(controller)
        _check_duration(duration)
        cfg = build(config, {
            "gait.steps": steps, "walk.push_at": push_at, "walk.walk_push_force": push_force,
            **fault_overrides(seed, laser_noise, laser_dropout),
            **world_overrides(ankle_stiffness_scale, hinge_damping_scale, payload,
                              laser_mount_error),
            **sensing_overrides(sensor_delay, fault, imu_noise_scale),
        }, belief)
        if print_config:
            print_config_and_exit(cfg)
        _check_display(web)
        if web:
            _check_port(port)
        from flexbiped.viewer.session import LiveSession

        d = _show(lambda: LiveSession(cfg, scenario, controller), web, port, duration)
        s = d.status()
        result = {"scenario": scenario, "controller": s.controller, "t": s.t,
                  "fell": s.fell, "fall_reason": s.fall_reason,
                  "belief": cfg.belief.source, "viewer": "web" if web else "desktop"}
        emit(result, as_json, f"view: {d.status_line()}")

    @app.command("replay")
    def replay(
        log: Path = typer.Argument(..., dir_okay=False,
                                   help="A run's CSV (walk_C.csv, push_C.csv) or its "
                                        "_state.csv, as walk/push --out write them."),
        duration: float = typer.Option(None, "--duration",
                                       help="Stop after this much log time \\[s]."),
        web: bool = Web,
        port: int = Port,
        config: ConfigFile = None,
        as_json: AsJson = False,
    ) -> None:
        """Play a recorded run in the viewer at real time (poses as logged, no simulation)."""
        _check_duration(duration)
        cfg = build(config)
        from flexbiped.viewer.replay import ReplaySession

        ReplaySession(cfg, log)  # refuse a bad log before a window opens
        _check_display(web)
        if web:
            _check_port(port)
        d = _show(lambda: ReplaySession(cfg, log), web, port, duration)
        emit({"log": str(log), "t": d.time, "t_end": d.t_end}, as_json,
             f"replay: {d.status_line()}")
