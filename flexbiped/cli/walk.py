"""``flexbiped walk``: the walking experiment of Figs. 13 and 14."""

from __future__ import annotations

import typer

from flexbiped.cli.common import chain_observers, emit, out_dir, print_config_and_exit
from flexbiped.cli.options import (
    AsJson,
    BeliefFile,
    ConfigFile,
    Controller,
    Faults,
    GroundEstimator,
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
    Terrain,
    build,
    check_choice,
    check_controller,
    fault_overrides,
    sensing_overrides,
    world_overrides,
)
from flexbiped.log.layouts import WALK_COLUMNS


def register(app: typer.Typer) -> None:
    @app.command()
    def walk(
        controller: Controller = "gravity-aware",
        steps: int = typer.Option(None, "--steps", help="Number of steps (default 8)."),
        seed: Seed = None,
        push_at: float = typer.Option(None, "--push-at", help="Time of a push \\[s]."),
        push_force: float = typer.Option(
            None, "--push-force", help="Its force \\[N] along --push-direction: + forward (x) "
            "or to the left (y), − backward or to the right."),
        laser_noise: LaserNoise = None,
        laser_dropout: LaserDropout = None,
        ankle_stiffness_scale: StiffnessScale = None,
        hinge_damping_scale: HingeDampingScale = None,
        payload: Payload = None,
        laser_mount_error: LaserMountError = None,
        sensor_delay: SensorDelay = None,
        fault: Faults = None,
        imu_noise_scale: ImuNoiseScale = None,
        feedforward: bool = typer.Option(
            None, "--feedforward/--no-feedforward",
            help="Pendulum-inverse feed-forward of the gravity-aware/paper sets (default on)."),
        step_length: float = typer.Option(None, "--step-length", help="Step length \\[m]."),
        single_support: float = typer.Option(None, "--single-support",
                                             help="Single-support time \\[s]."),
        double_support: float = typer.Option(None, "--double-support",
                                             help="Double-support time \\[s]."),
        push_duration: float = typer.Option(None, "--push-duration",
                                            help="Duration of the push \\[s]."),
        push_direction: str = typer.Option(None, "--push-direction",
                                           help="Direction of the push: x or y (world)."),
        stabilizer: bool = typer.Option(None, "--stabilizer/--no-stabilizer",
                                        help="DCM stabilizer (balance.dcm_feedback; default "
                                        "off; step adaptation: balance.step_adaptation)."),
        belief: BeliefFile = None,
        config: ConfigFile = None,
        out: OutDir = None,
        as_json: AsJson = False,
        print_config: PrintConfig = False,
        mcap: Mcap = False,
        terrain: Terrain = None,
        ground_estimator: GroundEstimator = None,
        terrain_swing: bool = typer.Option(
            None, "--terrain-swing/--no-terrain-swing",
            help="Touchdown-ended swings on unknown ground (balance.terrain_swing; default off)."),
        plan: str = typer.Option(None, "--plan", help="Footstep plan TOML (see "
                                 "examples/plans/); its name goes into the summary."),
        turn: float = typer.Option(None, "--turn", help="Turn in place by DEG (+ left) over "
                                   "--steps steps."),
        arc_radius: float = typer.Option(None, "--arc-radius", help="Walk along a circle of "
                                         "radius R \\[m] (+ left, |R| >= 0.3)."),
        side_step: float = typer.Option(None, "--side-step", help="Side steps of M \\[m] per "
                                        "step (+ left)."),
        pause: float = typer.Option(None, "--pause", help="Straight walk with a standing "
                                    "pause of S \\[s] after the middle step."),
        odometry: str = typer.Option(None, "--odometry", help="Support-foot heading the "
                                     "controller turns the plan with: auto (default: imu "
                                     "for a footstep plan, off for the paper's gait), plan, "
                                     "encoders or imu (controller.odometry)."),
    ) -> None:
        """Walk the Fig. 8 pattern; Δx_g vibration, tracking, ZMP estimate vs true COP."""
        check_controller(controller)
        if push_direction is not None:
            check_choice("--push-direction", push_direction, ("x", "y"))
        if odometry is not None:
            check_choice("--odometry", odometry, ("auto", "plan", "encoders", "imu"))
        cfg = build(config, {
            "gait.step_length": step_length, "gait.single_support": single_support,
            "gait.double_support": double_support, "walk.walk_push_duration": push_duration,
            "walk.walk_push_direction": push_direction, "dcm_feedback": stabilizer,
            "gait.steps": steps, "walk.push_at": push_at, "walk.walk_push_force": push_force,
            "controller.pattern_feedforward": feedforward,
            **fault_overrides(seed, laser_noise, laser_dropout),
            **world_overrides(ankle_stiffness_scale, hinge_damping_scale, payload,
                              laser_mount_error),
            **sensing_overrides(sensor_delay, fault, imu_noise_scale),
            "sim.terrain": terrain, "controller.ground_estimator": ground_estimator,
            "balance.terrain_swing": terrain_swing, "controller.odometry": odometry,
        }, belief)
        from flexbiped.pattern.footsteps import plan_from_options

        steps_plan = plan_from_options(cfg.gait, plan, turn, arc_radius, side_step, pause,
                                       double_support, cfg.robot)
        if steps_plan is not None and not steps_plan.is_straight and cfg.balance.terrain_swing:
            from flexbiped.errors import ConfigError

            # control.swing holds and re-plans landings in the support frame's axes unturned
            raise ConfigError("--terrain-swing does not support a plan that turns yet "
                              "(balance.terrain_swing with --plan/--turn/--arc-radius)")
        if print_config:
            print_config_and_exit(cfg)
        folder = out_dir(out)
        from flexbiped.cli.progress import progress_bar
        from flexbiped.log.mcap_log import mcap_tap
        from flexbiped.log.state_log import StateLog
        from flexbiped.sim.walk import run_walk

        state = StateLog(cfg.sim.control_period) if folder is not None else None
        tap = mcap_tap(mcap, folder)  # None without --mcap
        with progress_bar(f"walk {controller}", enabled=not as_json) as tick:
            cols, summary, pattern = run_walk(cfg, controller, progress=tick,
                                              observer=chain_observers(state, tap),
                                              plan=steps_plan)
        if folder is not None:
            from flexbiped.analysis.plot_walk import plot_walk_cog, plot_walk_zmp
            from flexbiped.log import write_csv, write_json

            write_csv(folder / f"walk_{controller}.csv", {k: cols[k] for k in WALK_COLUMNS})
            write_csv(folder / f"walk_{controller}_state.csv", state.columns())
            plot_walk_cog({controller: (cols, summary)}, folder / f"walk_cog_{controller}.png")
            plot_walk_zmp({controller: (cols, summary)}, folder / f"walk_zmp_{controller}.png")
            from flexbiped.analysis.plot_plan import plot_plan

            plot_plan(cols, summary, pattern, folder / f"walk_plan_{controller}.png")
            write_json(folder / f"walk_{controller}.json", summary)
            if tap is not None:
                tap.write(folder / f"walk_{controller}.mcap", cols, summary, cfg, "walk")
        m = summary["metrics"]
        human = (f"walk {controller} on {summary['terrain']}: fell={summary['fell']}"
                 + (f" at {summary['fall_time']:.2f} s ({summary['fall_reason']})"
                    if summary["fell"] else "")
                 + f", {summary['steps_completed']}/{summary['steps']} steps, travelled "
                 f"{summary['travelled_distance']:.3f} of {summary['planned_distance']:.3f} m, "
                 f"Δx_g band RMS {m.get('dx_g_true_band_rms_m', float('nan')) * 1e3:.1f} mm"
                 f"; plan {summary['plan']}: heading error "
                 f"{summary.get('heading_error_deg', float('nan')):.2f} deg, lateral "
                 f"{summary.get('lateral_error_m', float('nan')):.3f} m")
        emit(summary, as_json, human)
