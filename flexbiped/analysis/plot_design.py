"""Design figure: pole maps and step responses, paper (eq. 29) vs gravity-aware gains, on the
two-mass plant (Fig. 4/6) and the pendulum plant."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from flexbiped.control.resonance_ratio import (
    GRAVITY,
    CogGains,
    closed_loop_poles,
    closed_loop_tf,
)


def plot_design(path: str | Path, paper: CogGains, gravity_aware: CogGains, mass: float,
                stiffness: float, damping: float, pendulum_length: float,
                gravity: float = GRAVITY) -> Path:
    """Write a PNG: (a) closed-loop poles, (b) unit step responses x_com/x_cmd, 0-3 s.

    Four cases: {paper, gravity-aware} gains × {two-mass, pendulum} plant, at D_g = ``damping``.

    Args:
        path: PNG file to write.
        paper, gravity_aware: the two designs' x-axis gains.
        mass, stiffness, damping: M_g [kg], K_g [N/m], D_g [N s/m].
        pendulum_length: ℓ [m] of the pendulum plant.
        gravity: g [m/s²].
    """
    import control

    from flexbiped.analysis.plot_style import pyplot

    plt = pyplot()

    cases = [
        ("paper gains, two-mass plant", paper, None, "C0", "o"),
        ("paper gains, pendulum plant", paper, pendulum_length, "C3", "x"),
        ("gravity-aware gains, two-mass plant", gravity_aware, None, "C2", "s"),
        ("gravity-aware gains, pendulum plant", gravity_aware, pendulum_length, "C1", "^"),
    ]
    fig, (ax_p, ax_s) = plt.subplots(1, 2, figsize=(9.5, 6.6))
    t = np.linspace(0.0, 3.0, 1501)
    top = 1.0
    for label, gains, ell, color, marker in cases:
        poles = closed_loop_poles(gains, mass, stiffness, damping, ell, gravity)
        ax_p.scatter(poles.real, poles.imag, color=color, marker=marker, s=60,
                     facecolors="none" if marker in "os^" else None, label=label)
        tf = closed_loop_tf(gains, mass, stiffness, damping, ell, gravity)
        y = control.step_response(tf, T=t).outputs
        if poles.real.max() < 0:
            top = max(top, float(np.max(y)))
            note = f"static gain {float(np.real(control.dcgain(tf))):.2f}"
        else:
            note = f"unstable, pole at {poles.real.max():+.2f} rad/s"
        ax_s.plot(t, y, color=color, label=f"{label} ({note})")
    wa = np.sqrt(stiffness / mass)
    ax_p.axvline(0.0, color="k", lw=0.8)
    ax_p.axhline(0.0, color="k", lw=0.5)
    ax_p.axvline(-wa, color="0.5", lw=0.8, ls="--", label=f"$-\\omega_a$ = {-wa:.2f} rad/s")
    ax_p.set_xlabel("Re s [rad/s]")
    ax_p.set_ylabel("Im s [rad/s]")
    ax_p.set_title(f"(a) closed-loop poles, $D_g$ = {damping:g} N s/m")
    ax_p.legend(loc="upper center", bbox_to_anchor=(0.5, -0.14), framealpha=0.9)
    ax_p.grid(alpha=0.3)
    ax_s.set_ylim(-0.1 * top, 1.1 * top)
    ax_s.set_xlabel("time [s]")
    ax_s.set_ylabel("$x_{com}$ / unit step of $x_g^{cmd}$ [-]")
    ax_s.set_title("(b) unit step response of the true COG $x_{com}$")
    ax_s.legend(loc="upper center", bbox_to_anchor=(0.5, -0.14), framealpha=0.9)
    ax_s.grid(alpha=0.3)
    fig.suptitle(f"Resonance-ratio design, eq. (29) vs gravity-aware: $M_g$ = {mass:g} kg, "
                 f"$K_g$ = {stiffness:g} N/m, ℓ = {pendulum_length:g} m\n"
                 "(pendulum plant: x measured from the flexible ankle axis)")
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
