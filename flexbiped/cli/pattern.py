"""``flexbiped pattern``: the LIPM walking pattern (Fig. 8)."""

from __future__ import annotations

import typer

from flexbiped.cli.common import emit, out_dir, print_config_and_exit
from flexbiped.cli.options import AsJson, ConfigFile, OutDir, PrintConfig, build


def register(app: typer.Typer) -> None:
    """Add the ``pattern`` command to ``app``."""

    @app.command("pattern")
    def pattern(
        steps: int = typer.Option(None, "--steps", help="Number of steps (default 8)."),
        config: ConfigFile = None,
        out: OutDir = None,
        as_json: AsJson = False,
        print_config: PrintConfig = False,
    ) -> None:
        """COG, ZMP and swing-foot commands of the walk; pattern.csv and pattern.png (Fig. 8)."""
        cfg = build(config, {"gait.steps": steps})
        if print_config:
            print_config_and_exit(cfg)
        folder = out_dir(out)
        import numpy as np

        from flexbiped.pattern.walking_pattern import WalkingPattern

        wp = WalkingPattern(cfg.gait, gravity=cfg.belief.gravity)
        table = wp.table()
        single = table["phase"] == "single"
        result = {
            "planned_distance": wp.planned_distance, "duration": wp.duration,
            "steps": cfg.gait.steps, "omega": wp.omega,
            "footprints": [{"side": s, "x": x, "y": y} for s, x, y in wp.footprints],
            "max_com_speed": float(np.max(np.hypot(table["vx_g"], table["vy_g"]))),
            "max_lateral_excursion": float(np.max(np.abs(table["y_g"]))),
            "max_swing_height": float(np.max(table["z_f"])),
            "single_support_zmp_to_ankle_max": float(np.max(np.hypot(
                table["x_zmp"][single] - table["x_s"][single],
                table["y_zmp"][single] - table["y_s"][single]))) if single.any() else 0.0,
        }
        if folder is not None:
            from flexbiped.analysis.plot_pattern import plot_pattern
            from flexbiped.log.csv_log import write_csv

            csv = write_csv(folder / "pattern.csv", table)
            png = plot_pattern(folder / "pattern.png", table, f"{cfg.gait.steps} steps")
            result["files"] = [str(csv), str(png)]
        human = "\n".join([
            f"{cfg.gait.steps} steps, duration {wp.duration:.3f} s, "
            f"planned distance {wp.planned_distance:.4f} m",
            "footprints: " + ", ".join(f"{s[0].upper()}({x:.3f}, {y:+.3f})"
                                       for s, x, y in wp.footprints),
            *(f"wrote {f}" for f in result.get("files", [])),
        ])
        emit(result, as_json, human)
