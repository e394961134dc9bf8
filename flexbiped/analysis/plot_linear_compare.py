"""Fig. 9 with the gain sets overlaid: the Fig. 6 loop's COG, deflection and ZMP responses."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

from flexbiped.analysis.linear_model import LinearResponse

COLORS = {"robust": "tab:blue", "paper": "tab:red", "gravity-aware": "tab:green"}


def plot_linear_compare(path: str | Path, responses: Mapping[str, LinearResponse],
                        title: str = "") -> Path:
    """Write a PNG: (a) true COG x_com per gain set over the command, (b) the deflection
    Δx_g = x_com − x_g [mm], (c) the ZMP of eq. (30) on x_com over the pattern's ZMP.

    Args:
        path: PNG file to write.
        responses: ``{gain-set name: response}`` of ``linear_model.simulate`` on one command.
        title: extra text for the figure title.
    """
    from flexbiped.analysis.plot_style import pyplot

    plt = pyplot()

    fig, (ax_c, ax_d, ax_z) = plt.subplots(3, 1, figsize=(9.5, 9), sharex=True,
                                           gridspec_kw={"height_ratios": [3, 2, 3]})
    first = next(iter(responses.values()))
    ax_c.plot(first.t, first.x_cmd, "k--", lw=1.2, label="command $x_g^{cmd}$ (Fig. 8)")
    ax_z.plot(first.t, first.x_zmp_cmd, "k--", lw=1.0, label="pattern ZMP (eq. 30 on the command)")
    for name, r in responses.items():
        c = COLORS.get(name)
        ax_c.plot(r.t, r.x_com, color=c, lw=1.1, label=f"{name}: true COG $x_{{com}}$")
        ax_d.plot(r.t, r.dx_g * 1e3, color=c, lw=1.0, label=f"{name}")
        ax_z.plot(r.t, r.x_zmp, color=c, lw=0.9, alpha=0.85, label=f"{name}: ZMP of $x_{{com}}$")
    for ax in (ax_c, ax_d, ax_z):
        ax.axvline(first.command_end, color="0.5", lw=0.8, ls=":")
        ax.grid(alpha=0.3)
    ax_c.set_ylabel("COG x [m]")
    ax_c.set_title("(a) COG response" + (f" — {title}" if title else ""))
    ax_c.legend(loc="upper left")
    ax_d.set_ylabel("Δx_g [mm]")
    ax_d.set_title("(b) ankle deflection Δx_g = x_com − x_g (dotted line: command at rest)")
    ax_d.legend(loc="upper left", ncol=3)
    ax_z.set_ylabel("ZMP x [m]")
    ax_z.set_xlabel("time [s]")
    ax_z.set_title("(c) ZMP response, eq. (30) on the true COG")
    ax_z.legend(loc="upper left")
    fig.suptitle("Fig. 9: the Fig. 6 loop (ideal acceleration control, two-mass COG) "
                 "on the walking command")
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
