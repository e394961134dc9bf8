"""``flexbiped push``: the push experiment of Fig. 12."""

from __future__ import annotations

import typer

from flexbiped.cli.common import chain_observers, emit, out_dir, print_config_and_exit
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
    Mcap,
    OutDir,
    Payload,
    PrintConfig,
    Seed,
    SensorDelay,
    StiffnessScale,
    build,
    check_controller,
    fault_overrides,
    sensing_overrides,
    world_overrides,
)


def register(app: typer.Typer) -> None:
    @app.command()
    def push(
        controller: Controller = "gravity-aware",
        push_force: float = typer.Option(
            None, "--push-force", help="Signed x force on the pelvis, world frame \\[N]."),
        push_duration: float = typer.Option(None, "--push-duration",
                                            help="Push length \\[s]."),
        duration: float = typer.Option(None, "--duration",
                                       help="Time logged after release \\[s]."),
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
        out: OutDir = None,
        as_json: AsJson = False,
        print_config: PrintConfig = False,
        mcap: Mcap = False,
    ) -> None:
        """Single-leg stance, push the pelvis along x, release: the true COG's response."""
        check_controller(controller)
        cfg = build(config, {
            "push.push_force": push_force, "push.push_duration": push_duration,
            "push.duration": duration,
            **fault_overrides(seed, laser_noise, laser_dropout),
            **world_overrides(ankle_stiffness_scale, hinge_damping_scale, payload,
                              laser_mount_error),
            **sensing_overrides(sensor_delay, fault, imu_noise_scale),
        }, belief)
        if print_config:
            print_config_and_exit(cfg)
        folder = out_dir(out)
        from flexbiped.cli.progress import progress_bar
        from flexbiped.log.mcap_log import mcap_tap
        from flexbiped.log.state_log import StateLog
        from flexbiped.sim.push import run_push

        state = StateLog(cfg.sim.control_period) if folder is not None else None
        tap = mcap_tap(mcap, folder)  # None without --mcap
        with progress_bar(f"push {controller}", enabled=not as_json) as tick:
            cols, summary = run_push(cfg, controller, progress=tick,
                                     observer=chain_observers(state, tap))
        if folder is not None:
            from flexbiped.analysis.plot_push import plot_push
            from flexbiped.log import write_csv, write_json

            write_csv(folder / f"push_{controller}.csv", cols)
            write_csv(folder / f"push_{controller}_state.csv", state.columns())
            plot_push({controller: (cols, summary)}, folder / f"push_{controller}.png")
            write_json(folder / f"push_{controller}.json", summary)
            if tap is not None:
                tap.write(folder / f"push_{controller}.mcap", cols, summary, cfg, "push")
        m = summary.get("metrics_x_com_true", {})
        human = (f"push {controller}: fell={summary['fell']}"
                 + (f" at {summary['fall_time']:.3f} s" if summary["fell"] else
                    f", settling {m['settling_time_s']:.2f} s (±{m['band_m'] * 1e3:.0f} mm), "
                    f"{m['crossings']} crossings, residual RMS {m['residual_rms_m'] * 1e3:.2f} mm"))
        emit(summary, as_json, human)
