"""``flexbiped sweep``: a Cartesian parameter sweep of the push or walk scenario."""

from __future__ import annotations

import typer

from flexbiped.cli.common import emit, out_dir, print_config_and_exit
from flexbiped.cli.options import (
    AsJson,
    BeliefFile,
    ConfigFile,
    Controller,
    HingeDampingScale,
    LaserMountError,
    OutDir,
    Payload,
    PrintConfig,
    StiffnessScale,
    build,
    check_choice,
    check_controller,
    world_overrides,
)

#: Default metric coloured in the heat map, per scenario.
DEFAULT_METRIC = {"push": "residual_rms_m", "walk": "dx_g_true_band_rms_m"}


def register(app: typer.Typer) -> None:
    @app.command()
    def sweep(
        scenario: str = typer.Option("push", "--scenario", help="push or walk."),
        controller: Controller = "gravity-aware",
        param: list[str] = typer.Option(
            None, "--param", help="NAME=START:STOP:N: N evenly spaced values, inclusive "
            "(N = 1: START); repeat for a Cartesian grid. NAME: any config name, e.g. "
            "push_force, ankle_stiffness_scale, K_r."),
        executor: str = typer.Option("local", "--executor",
                                     help="local (process pool) or ray (a Ray cluster)."),
        address: str = typer.Option(None, "--address",
                                    help="Existing Ray cluster (e.g. auto, ray://host:10001); "
                                    "default: start a local one."),
        workers: int = typer.Option(None, "--workers",
                                    help="Processes (local) or CPUs of the local Ray cluster; "
                                    "default: all cores."),
        metric: str = typer.Option(None, "--metric",
                                   help="Metric coloured in the heat map (default: "
                                   "residual_rms_m for push, dx_g_true_band_rms_m for walk)."),
        ankle_stiffness_scale: StiffnessScale = None,
        hinge_damping_scale: HingeDampingScale = None,
        payload: Payload = None,
        laser_mount_error: LaserMountError = None,
        belief: BeliefFile = None,
        config: ConfigFile = None,
        print_config: PrintConfig = False,
        out: OutDir = None,
        as_json: AsJson = False,
    ) -> None:
        """One run per grid point (seeded from its values): DIR/sweep.csv, DIR/sweep.png."""
        from flexbiped.sweep.executors import EXECUTORS
        from flexbiped.sweep.grid import grid_points, parse_specs
        from flexbiped.sweep.run_one import SCENARIOS, metric_names

        check_choice("--scenario", scenario, SCENARIOS)
        check_controller(controller)
        check_choice("--executor", executor, EXECUTORS)
        if address and executor != "ray":
            from flexbiped.errors import ConfigError

            raise ConfigError("--address is for --executor ray")
        if workers is not None and workers < 1:
            from flexbiped.errors import ConfigError

            raise ConfigError(f"--workers {workers} must be at least 1")
        cfg = build(config, world_overrides(ankle_stiffness_scale, hinge_damping_scale, payload,
                                            laser_mount_error), belief)
        if print_config:
            print_config_and_exit(cfg)
        specs = parse_specs(cfg, param or [])
        metric = metric or DEFAULT_METRIC[scenario]
        check_choice("--metric", metric, tuple(metric_names(scenario)))
        if executor == "ray":
            from flexbiped.sweep.executors import import_ray

            import_ray()
        folder = out_dir(out)

        from flexbiped.cli.progress import progress_bar
        from flexbiped.sweep.runner import run_sweep, to_columns

        n = len(grid_points(specs))
        with progress_bar(f"sweep {scenario} {controller}: {n} runs on {executor}") as tick:
            res = run_sweep(cfg, scenario, controller, specs, executor, workers, address, tick)
        result = res.summary()
        result.update({"scenario": scenario, "controller": controller,
                       "params": {s.name: list(s.values) for s in specs}, "metric": metric})
        if folder is not None:
            from flexbiped.log import write_csv, write_json

            result["csv"] = str(write_csv(folder / "sweep.csv",
                                          to_columns(res.rows, res.param_names)))
            if len(specs) == 2:
                from flexbiped.analysis.plot_sweep import plot_heatmaps

                x, y = specs[0].name, specs[1].name
                result["png"] = str(plot_heatmaps(
                    {f"{scenario}, {controller}": res.rows}, x, y, metric,
                    folder / "sweep.png", cfg))
            write_json(folder / "sweep.json", result)
        errors = sorted({r["error"] for r in res.rows if r["status"] != "ok"})
        result["errors"] = errors
        human = (f"sweep {scenario} {controller} on {executor}: {res.runs} runs, "
                 f"{res.fell} fell, {res.failed} failed, {res.wall_s:.1f} s "
                 f"({result['runs_per_s']:.2f} runs/s)"
                 + "".join(f"\n  failed: {e}" for e in errors))
        emit(result, as_json, human)
