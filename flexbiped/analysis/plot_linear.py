"""Figure of the Fig. 6 loop's response, like the paper's Fig. 9 (a) COG and (b) ZMP."""

from __future__ import annotations

from pathlib import Path

from flexbiped.analysis.linear_model import LinearResponse


def plot_linear(path: str | Path, resp: LinearResponse, controller: str) -> Path:
    """Write a PNG: (a) command, true COG x_com and motor side x_g; (b) ZMP by eq. (30).

    Args:
        path: PNG file to write.
        resp: the simulated response.
        controller: gain-set name for the titles.
    """
    from flexbiped.analysis.plot_style import pyplot

    plt = pyplot()

    fig, (ax_c, ax_z) = plt.subplots(2, 1, figsize=(9.5, 7.5), sharex=True)
    t = resp.t
    ax_c.plot(t, resp.x_cmd, "k--", lw=1.2, label="command $x_g^{cmd}$")
    ax_c.plot(t, resp.x_com, color="C0", label="true COG $x_{com} = x_g + \\Delta x_g$")
    ax_c.plot(t, resp.x_g, color="C1", lw=0.9, alpha=0.8, label="motor side $x_g$")
    ax_c.set_ylabel("COG x [m]")
    ax_c.set_title(f"Fig. 9 (a) COG response — {controller} gains")
    ax_z.plot(t, resp.x_zmp_cmd, "k--", lw=1.2, label="pattern ZMP (eq. 30 on the command)")
    ax_z.plot(t, resp.x_zmp, color="C0", label="ZMP of the true COG (eq. 30)")
    ax_z.set_ylabel("ZMP x [m]")
    ax_z.set_xlabel("time [s]")
    ax_z.set_title(f"Fig. 9 (b) ZMP response — {controller} gains")
    for ax in (ax_c, ax_z):
        ax.axvline(resp.command_end, color="0.5", lw=0.8, ls=":", label="command at rest")
        ax.grid(alpha=0.3)
        ax.legend(loc="upper left")
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
