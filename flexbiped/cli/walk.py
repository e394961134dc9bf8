"""``flexbiped walk``: the walking experiment of Figs. 13 and 14."""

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
    check_choice,
    emit,
    fault_overrides,
    load,
    out_dir,
    print_config_and_exit,
    sensing_overrides,
)
from flexbiped.params import GAIN_SETS

WALK_COLUMNS = (
    "t", "support", "phase", "x_cmd", "x_g", "dx_g_est", "dx_g_true", "x_com_true",
    "x_zmp_est", "x_cop_true", "y_cop_true", "pelvis_z", "y_cmd", "y_g", "y_com_true",
    "y_zmp_est", "z_com_true", "dq_ankle_est", "flex_true", "cop_margin", "laser_valid",
    "beam_hit_other", "push_force", "tau_max", "x_swing_cmd", "z_swing_cmd", "x_swing",
    "z_swing", "ax_cmd", "ax_ref",
)


def register(app: typer.Typer) -> None:
    @app.command()
    def walk(
        controller: str = typer.Option("gravity-aware", "--controller",
                                       help="Gain set: robust, paper or gravity-aware."),
        steps: int = typer.Option(None, "--steps", help="Number of steps (default 8)."),
        seed: int = SeedOption,
        push_at: float = typer.Option(None, "--push-at", help="Time of a push [s]."),
        push_force: float = typer.Option(None, "--push-force", help="Its x force [N]."),
        laser_noise: float = LaserNoiseOption,
        laser_dropout: float = LaserDropoutOption,
        ankle_stiffness_scale: float = StiffnessScaleOption,
        sensor_delay: float = SensorDelayOption,
        fault: list[str] = FaultOption,
        imu_noise_scale: float = ImuNoiseScaleOption,
        feedforward: bool = typer.Option(
            None, "--feedforward/--no-feedforward",
            help="Pendulum-inverse feed-forward of the gravity-aware/paper sets (default on)."),
        config: Path = ConfigOption,
        out: Path = OutOption,
        as_json: bool = JsonOption,
        print_config: bool = PrintConfigOption,
        step_length: float = typer.Option(None, "--step-length", help="Step length (m)."),
        single_support: float = typer.Option(None, "--single-support",
                                             help="Single-support time (s)."),
        double_support: float = typer.Option(None, "--double-support",
                                             help="Double-support time (s)."),
        push_duration: float = typer.Option(None, "--push-duration",
                                            help="Duration of the push (s)."),
        push_direction: str = typer.Option(None, "--push-direction",
                                           help="Direction of the push: x or y (world)."),
        stabilizer: bool = typer.Option(None, "--stabilizer/--no-stabilizer",
                                        help="DCM stabilizer and step adaptation (default "
                                        "off: see params.balance)."),
        mcap: bool = typer.Option(False, "--mcap", help="Also write an MCAP log (Foxglove) "
                                  "next to the CSV in --out (the mcap extra)."),
    ) -> None:
        """Walk the Fig. 8 pattern; Δx_g vibration, tracking, ZMP estimate vs true COP."""
        check_choice("--controller", controller, GAIN_SETS)
        if push_direction is not None:
            check_choice("--push-direction", push_direction, ("x", "y"))
        cfg = load(config, {
            "gait.step_length": step_length, "single_support": single_support,
            "double_support": double_support, "walk_push_duration": push_duration,
            "walk_push_direction": push_direction, "dcm_feedback": stabilizer,
            "gait.steps": steps, "push_at": push_at, "walk_push_force": push_force,
            "pattern_feedforward": feedforward,
            **fault_overrides(seed, laser_noise, laser_dropout, ankle_stiffness_scale),
            **sensing_overrides(sensor_delay, fault, imu_noise_scale),
        })
        if print_config:
            print_config_and_exit(cfg)
        folder = out_dir(out)
        from flexbiped.log.mcap_log import mcap_tap

        tap = mcap_tap(mcap, folder)  # None without --mcap
        from flexbiped.cli.progress import progress_bar
        from flexbiped.sim.walk import run_walk

        with progress_bar(f"walk {controller}", enabled=not as_json) as tick:
            cols, summary, _ = run_walk(cfg, controller, progress=tick, observer=tap)
        if folder is not None:
            from flexbiped.analysis.plot_walk import plot_walk_cog, plot_walk_zmp
            from flexbiped.log import write_csv, write_json

            write_csv(folder / f"walk_{controller}.csv", {k: cols[k] for k in WALK_COLUMNS})
            plot_walk_cog({controller: (cols, summary)}, folder / f"walk_cog_{controller}.png")
            plot_walk_zmp({controller: (cols, summary)}, folder / f"walk_zmp_{controller}.png")
            write_json(folder / f"walk_{controller}.json", summary)
            if tap is not None:
                tap.write(folder / f"walk_{controller}.mcap", cols, summary, cfg, "walk")
        m = summary["metrics"]
        human = (f"walk {controller}: fell={summary['fell']}"
                 + (f" at {summary['fall_time']:.2f} s ({summary['fall_reason']})"
                    if summary["fell"] else "")
                 + f", {summary['steps_completed']}/{summary['steps']} steps, travelled "
                 f"{summary['travelled_distance']:.3f} of {summary['planned_distance']:.3f} m, "
                 f"Δx_g band RMS {m.get('dx_g_true_band_rms_m', float('nan')) * 1e3:.1f} mm")
        emit(summary, as_json, human)
