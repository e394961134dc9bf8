"""``flexbiped identify``: eq. (5) from the natural response of Fig. 3 (or a user's CSV)."""

from __future__ import annotations

from dataclasses import asdict
from pathlib import Path

import typer

from flexbiped.cli.common import emit, out_dir, print_config_and_exit
from flexbiped.cli.options import (
    AsJson,
    ConfigFile,
    Faults,
    HingeDampingScale,
    ImuNoiseScale,
    LaserDropout,
    LaserMountError,
    LaserNoise,
    OutDir,
    Payload,
    PrintConfig,
    Seed,
    SensorDelay,
    StiffnessScale,
    build,
    fault_overrides,
    sensing_overrides,
    world_overrides,
)
from flexbiped.log.layouts import IDENTIFY_COLUMNS


def register(app: typer.Typer) -> None:
    @app.command()
    def identify(
        from_csv: Path = typer.Option(None, "--from-csv", dir_okay=False,
                                      help="Fit a logged free response instead of simulating."),
        column: str = typer.Option("dx_g_est", "--column", help="Column of --from-csv."),
        mass: float = typer.Option(None, "--mass", help="M_g \\[kg] of the fit (default 30)."),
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
        config: ConfigFile = None,
        out: OutDir = None,
        as_json: AsJson = False,
        print_config: PrintConfig = False,
    ) -> None:
        """Push under robust control, fit the Fig. 4 model to Δx_g: K_g, D_g (eq. 5);
        --out also writes belief.toml (read it back with --belief)."""
        cfg = build(config, {
            "belief.mass": mass, **fault_overrides(seed, laser_noise, laser_dropout),
            **world_overrides(ankle_stiffness_scale, hinge_damping_scale, payload,
                              laser_mount_error),
            **sensing_overrides(sensor_delay, fault, imu_noise_scale)})
        if print_config:
            print_config_and_exit(cfg)
        if from_csv is not None:
            from flexbiped.analysis.identification import fit_from_csv

            fit = fit_from_csv(from_csv, column, cfg.belief.mass)
            result = {"M_g": fit.mass, "K_g": fit.K_g, "D_g": fit.D_g,
                      "omega_n": fit.omega_n, "zeta": fit.zeta, "release_time": fit.t_start,
                      "source": str(from_csv), "column": column, "fit": asdict(fit)}
            emit(result, as_json, f"K_g = {fit.K_g:.1f} N/m, D_g = {fit.D_g:.2f} N s/m "
                                  f"(ω_n = {fit.omega_n:.3f} rad/s, ζ = {fit.zeta:.4f})")
            return
        folder = out_dir(out)
        from flexbiped.cli.progress import progress_bar
        from flexbiped.sim.identify import run_identification

        with progress_bar("identify", enabled=not as_json) as tick:
            cols, summary, fits = run_identification(cfg, tick)
        if folder is not None:
            from flexbiped.analysis.plot_identify import plot_identify
            from flexbiped.log import write_csv, write_json

            write_csv(folder / "identify.csv", {k: cols[k] for k in IDENTIFY_COLUMNS})
            if fits:
                plot_identify(cols, summary, fits, folder / "identify.png")
            write_json(folder / "identify.json", summary)
            from flexbiped.params import belief_to_toml
            from flexbiped.sim.identify import identified_belief

            belief = identified_belief(cfg, summary)
            if belief is not None:
                (folder / "belief.toml").write_text(belief_to_toml(
                    belief, "written by flexbiped identify; read with --belief FILE"),
                    encoding="utf-8")
        human = ("the robot fell; no identification" if summary["fell"] else
                 f"K_g = {summary['K_g']:.1f} N/m, D_g = {summary['D_g']:.2f} N s/m "
                 f"(M_g = {summary['M_g']:.0f} kg, ω_n = {summary['omega_n']:.3f} rad/s, "
                 f"ζ = {summary['zeta']:.4f}); true deviation: K_g = "
                 f"{summary['true']['K_g']:.1f}, D_g = {summary['true']['D_g']:.2f}")
        emit(summary, as_json, human)
