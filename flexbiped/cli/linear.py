"""``flexbiped linear``: the Fig. 6 loop driven by the walking pattern's x command (Fig. 9)."""

from __future__ import annotations

import typer

from flexbiped.cli.common import emit, out_dir, print_config_and_exit
from flexbiped.cli.options import (
    AsJson,
    BeliefFile,
    ConfigFile,
    Controller,
    OutDir,
    PrintConfig,
    build,
    check_controller,
)


def register(app: typer.Typer) -> None:
    """Add the ``linear`` command to ``app``."""

    @app.command("linear")
    def linear(
        controller: Controller = "paper",
        damping: float = typer.Option(
            None, "--damping", help="D_g \\[N s/m] (default: eq. 5, 30; 0 gives eq. 24)."),
        belief: BeliefFile = None,
        config: ConfigFile = None,
        out: OutDir = None,
        as_json: AsJson = False,
        print_config: PrintConfig = False,
    ) -> None:
        """Simulate Fig. 6 (ideal acceleration control, two-mass COG) on the pattern; Fig. 9."""
        check_controller(controller)
        cfg = build(config, {"belief.damping": damping}, belief)
        if print_config:
            print_config_and_exit(cfg)
        folder = out_dir(out)
        import numpy as np

        from flexbiped.analysis.linear_model import (
            loop_matrices,
            metrics,
            pattern_command,
            simulate,
        )
        from flexbiped.control.gain_sets import gain_set
        from flexbiped.pattern.walking_pattern import WalkingPattern

        cog = cfg.belief
        gains = gain_set(controller, cfg).x_gains
        pattern = WalkingPattern(cfg.gait, gravity=cog.gravity)
        t, x, v, a = pattern_command(pattern)
        resp = simulate(gains, cog.mass, cog.stiffness, cog.damping, cog.z_g, t, x, v, a,
                        gravity=cog.gravity, command_end=pattern.duration)
        poles = np.linalg.eigvals(loop_matrices(gains, cog.mass, cog.stiffness, cog.damping)[0])
        poles = sorted(poles, key=lambda p: (p.real, p.imag))
        m = metrics(resp)
        result = {
            "controller": controller, "plant": "two-mass",
            "mass": cog.mass, "stiffness": cog.stiffness, "damping": cog.damping,
            "z_g": cog.z_g, "gravity": cog.gravity,
            "k_gp": gains.k_gp, "k_gv": gains.k_gv, "K_r": gains.K_r,
            "poles": [[float(p.real), float(p.imag)] for p in poles],
            "pattern_duration": pattern.duration, "duration": float(t[-1]),
            **m,
        }
        if folder is not None:
            from flexbiped.analysis.plot_linear import plot_linear
            from flexbiped.log.csv_log import write_csv

            csv = write_csv(folder / f"linear_{controller}.csv", {
                "t": resp.t, "x_cmd": resp.x_cmd, "x_g": resp.x_g, "dx_g": resp.dx_g,
                "x_com": resp.x_com, "x_zmp": resp.x_zmp, "x_zmp_cmd": resp.x_zmp_cmd,
                "a_com": resp.a_com,
            })
            png = plot_linear(folder / f"linear_{controller}.png", resp, controller)
            result["files"] = [str(csv), str(png)]
        ring = m["ringing"]
        human = "\n".join([
            f"{controller} gains: k_gp = {gains.k_gp:.4g}, k_gv = {gains.k_gv:.4g}, "
            f"K_r = {gains.K_r:.4g}; D_g = {cog.damping:g} N s/m",
            f"tracking x_com - x_cmd: RMS {1000 * m['tracking_rms']:.2f} mm, "
            f"max {1000 * m['tracking_max']:.2f} mm",
            f"deflection dx_g: max {1000 * m['dx_g_max']:.2f} mm; after the walk: RMS "
            f"{1000 * m['residual_rms']:.3f} mm",
            f"ZMP vs pattern ZMP: RMS {1000 * m['zmp_error_rms']:.1f} mm, "
            f"max {1000 * m['zmp_error_max']:.1f} mm",
            ("ringing after the walk: none" if ring is None else
             f"ringing after the walk: omega = {ring['omega_rad_s']:.3f} rad/s, "
             f"zeta = {ring['zeta']:.4f}"),
            *(f"wrote {f}" for f in result.get("files", [])),
        ])
        emit(result, as_json, human)
