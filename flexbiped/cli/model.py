"""``flexbiped model``: build the robot, export MJCF, print its masses, heights and sensors.

Every number is measured on the compiled model (body masses, joint stiffness, site poses
after forward kinematics), not echoed from the parameters, so it checks what MuJoCo will
simulate.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import typer

from flexbiped.cli.common import emit, out_dir, print_config_and_exit
from flexbiped.cli.options import AsJson, ConfigFile, OutDir, PrintConfig, build


def _human(s: dict[str, Any], xml: Path | None) -> str:
    lines = [
        f"flexbiped robot: {s['total_mass']:.2f} kg ({s['mass_above_hinge']:.2f} kg above a "
        f"support hinge), {s['nu']} actuated joints + 2 passive ankle hinges",
        f"  hip height upright {s['hip_height_upright']:.3f} m, nominal COG height "
        f"{s['cog_height_nominal']:.3f} m (l = {s['cog_above_hinge']:.3f} m above the hinge)",
        f"  ankle hinge {s['hinge_height']:.3f} m up: k = {s['ankle_stiffness']:.1f} N m/rad, "
        f"c = {s['ankle_damping']:.2f} N m s/rad; foot {s['foot_length']:.3f} m long",
        f"  lasers {s['laser_height']:.3f} m high, L = {s['laser_spacing']:.3f} m, lever l = "
        f"{s['lever_l']:.3f} m, beams hit {s['laser_beam_hits']}",
    ]
    if xml is not None:
        lines.append(f"  wrote {xml}  (view: python -m mujoco.viewer --mjcf {xml})")
    return "\n".join(lines)


def register(app: typer.Typer) -> None:
    """Add the ``model`` command to the CLI."""

    @app.command("model")
    def model_cmd(
        config: ConfigFile = None,
        out: OutDir = None,
        as_json: AsJson = False,
        print_config: PrintConfig = False,
    ) -> None:
        """Build the robot; --out writes biped.xml (MJCF with the 'nominal' keyframe)."""
        from flexbiped.model.biped import build_model
        from flexbiped.sim.model_summary import model_summary

        cfg = build(config)
        if print_config:
            print_config_and_exit(cfg)
        spec, model = build_model(cfg.robot, cfg.sensors.laser, cfg.belief.z_g,
                                  cfg.sim.timestep)
        folder = out_dir(out)
        xml = None
        if folder is not None:
            xml = folder / "biped.xml"
            xml.write_text(spec.to_xml(), encoding="utf-8")
        summary = model_summary(model)
        if xml is not None:
            summary["mjcf"] = str(xml)
        emit(summary, as_json, _human(summary, xml))
