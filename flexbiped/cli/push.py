"""``flexbiped push``: the push experiment of Fig. 12."""

from __future__ import annotations

from pathlib import Path

import typer

from flexbiped.cli.common import (
    ConfigOption,
    FaultOption,
    ImuNoiseScaleOption,
    JsonOption,
    LaserDropoutOption,
    LaserNoiseOption,
    OutOption,
    PrintConfigOption,
    SeedOption,
    SensorDelayOption,
    StiffnessScaleOption,
    TerrainOption,
    check_choice,
    emit,
    fault_overrides,
    load,
    out_dir,
    print_config_and_exit,
    sensing_overrides,
)
from flexbiped.params import GAIN_SETS


def register(app: typer.Typer) -> None:
    @app.command()
    def push(
        controller: str = typer.Option("gravity-aware", "--controller",
                                       help="Gain set: robust, paper or gravity-aware."),
        push_force: float = typer.Option(None, "--push-force",
                                         help="Signed x force on the pelvis, world frame [N]."),
        push_duration: float = typer.Option(None, "--push-duration", help="Push length [s]."),
        duration: float = typer.Option(None, "--duration", help="Time logged after release [s]."),
        seed: int = SeedOption,
        laser_noise: float = LaserNoiseOption,
        laser_dropout: float = LaserDropoutOption,
        ankle_stiffness_scale: float = StiffnessScaleOption,
        sensor_delay: float = SensorDelayOption,
        fault: list[str] = FaultOption,
        imu_noise_scale: float = ImuNoiseScaleOption,
        config: Path = ConfigOption,
        out: Path = OutOption,
        as_json: bool = JsonOption,
        print_config: bool = PrintConfigOption,
        terrain: str = TerrainOption,
        mcap: bool = typer.Option(False, "--mcap", help="Also write an MCAP log (Foxglove) "
                                  "next to the CSV in --out (the mcap extra)."),
    ) -> None:
        """Single-leg stance, push the pelvis along x, release: the true COG's response."""
        check_choice("--controller", controller, GAIN_SETS)
        cfg = load(config, {
            "push_force": push_force, "push_duration": push_duration, "push.duration": duration,
            "sim.terrain": terrain,
            **fault_overrides(seed, laser_noise, laser_dropout, ankle_stiffness_scale),
            **sensing_overrides(sensor_delay, fault, imu_noise_scale),
        })
        if print_config:
            print_config_and_exit(cfg)
        folder = out_dir(out)
        from flexbiped.log.mcap_log import mcap_tap

        tap = mcap_tap(mcap, folder)  # None without --mcap
        from flexbiped.cli.progress import progress_bar
        from flexbiped.sim.push import run_push

        with progress_bar(f"push {controller}", enabled=not as_json) as tick:
            cols, summary = run_push(cfg, controller, progress=tick, observer=tap)
        if folder is not None:
            from flexbiped.analysis.plot_push import plot_push
            from flexbiped.log import write_csv, write_json

            write_csv(folder / f"push_{controller}.csv", cols)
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
