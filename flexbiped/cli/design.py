"""``flexbiped design``: resonance-ratio gains (eq. 29), the gravity-aware ones, their poles."""

from __future__ import annotations

import typer

from flexbiped.cli.common import emit, out_dir, print_config_and_exit
from flexbiped.cli.options import AsJson, BeliefFile, ConfigFile, OutDir, PrintConfig, build


def _pairs(poles) -> list[list[float]]:
    return [[float(p.real), float(p.imag)] for p in poles]


def register(app: typer.Typer) -> None:
    """Add the ``design`` command to ``app``."""

    @app.command("design")
    def design(
        mass: float = typer.Option(None, "--mass", help="M_g \\[kg] (default: eq. 5, 30)."),
        stiffness: float = typer.Option(None, "--stiffness",
                                        help="K_g \\[N/m] (default: eq. 5, 1200)."),
        damping: float = typer.Option(
            None, "--damping",
            help="D_g \\[N s/m] for the poles (default 0: the design condition of eq. 24)."),
        pendulum_length: float = typer.Option(
            None, "--pendulum-length",
            help="ℓ, COG height above the flexible ankle axis \\[m] (default 0.5)."),
        belief: BeliefFile = None,
        as_json: AsJson = False,
        out: OutDir = None,
        config: ConfigFile = None,
        print_config: PrintConfig = False,
    ) -> None:
        """Gains k_gp, k_gv, K_r of eq. (29) and of the gravity-aware design, and their poles."""
        cfg = build(config, {"belief.mass": mass, "belief.stiffness": stiffness,
                             "belief.damping": damping, "belief.pendulum_length": pendulum_length},
                    belief)
        if print_config:
            print_config_and_exit(cfg)
        folder = out_dir(out)
        from flexbiped.control.resonance_ratio import (
            closed_loop_poles,
            gravity_aware_design,
            paper_design,
        )

        cog = cfg.belief
        M, K, ell, g = cog.mass, cog.stiffness, cog.pendulum_length, cog.gravity
        D = 0.0 if damping is None else cog.damping
        paper = paper_design(M, K)
        ga = gravity_aware_design(M, K, ell, g)
        p_two = closed_loop_poles(paper.gains, M, K, D)
        p_pend = closed_loop_poles(paper.gains, M, K, D, ell, g)
        ga_pend = closed_loop_poles(ga, M, K, D, ell, g)
        ga_two = closed_loop_poles(ga, M, K, D)
        result = {
            "mass": M, "stiffness": K, "damping": D, "pendulum_length": ell, "gravity": g,
            "omega_a": paper.omega_a, "omega_m": paper.omega_m,
            "resonance_ratio": paper.resonance_ratio,
            "k_gp": paper.gains.k_gp, "k_gv": paper.gains.k_gv, "K_r": paper.gains.K_r,
            "poles": _pairs(p_two),
            "paper_poles_pendulum": _pairs(p_pend),
            "paper_pendulum_max_real_pole": float(p_pend.real.max()),
            "gravity_aware": {"k_gp": ga.k_gp, "k_gv": ga.k_gv, "K_r": ga.K_r,
                              "poles": _pairs(ga_pend), "poles_two_mass": _pairs(ga_two)},
        }
        if folder is not None:
            from flexbiped.analysis.plot_design import plot_design

            result["files"] = [str(plot_design(folder / "design.png", paper.gains, ga, M, K, D,
                                               ell, g))]

        def fmt(poles) -> str:
            return ", ".join(f"{p.real:.3f}{p.imag:+.3f}j" for p in poles)

        human = "\n".join([
            f"M_g = {M:g} kg, K_g = {K:g} N/m, D_g = {D:g} N s/m, ℓ = {ell:g} m",
            f"omega_a = {paper.omega_a:.4f} rad/s, omega_m = {paper.omega_m:.4f} rad/s, "
            f"K = {paper.resonance_ratio:.4f}",
            f"paper (eq. 29): k_gp = {paper.gains.k_gp:.4f}, k_gv = {paper.gains.k_gv:.4f}, "
            f"K_r = {paper.gains.K_r:.5f}",
            f"  poles, two-mass plant: {fmt(p_two)}",
            f"  poles, pendulum plant: {fmt(p_pend)}",
            f"gravity-aware: k_gp = {ga.k_gp:.4f}, k_gv = {ga.k_gv:.4f}, K_r = {ga.K_r:.5f}",
            f"  poles, pendulum plant: {fmt(ga_pend)}",
            f"  poles, two-mass plant: {fmt(ga_two)}",
            *(f"wrote {f}" for f in result.get("files", [])),
        ])
        emit(result, as_json, human)
