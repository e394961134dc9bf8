"""Issue 15, cadence: the lateral state of a walk at every lift-off, from its CSV log.

Reads the log that ``flexbiped walk --out DIR`` writes and prints, at each lift-off (single
support start) and touchdown (double support start): the lateral COG of the plan (``y_cmd``),
the encoder COG (``y_g``) and the true COG (``y_com_true``), their velocities, the true COP
and the true COG's lateral DCM error ξ_e = (y − y_cmd) + (ẏ − ẏ_cmd)/ω (ω = sqrt(g/z_g)).
With an output PNG it plots y_cmd, y_g, y_com_true and the COP against time.

    flexbiped walk --controller gravity-aware --steps 10 --step-length 0.25 \
        --single-support 0.6 --double-support 0.2 --out /tmp/fast
    PYTHONPATH=. python examples/cadence_diagnose.py /tmp/fast/walk_gravity-aware.csv [out.png]
"""

import csv
import math
import sys

import numpy as np

OMEGA = math.sqrt(9.81 / 0.56)


def load(path: str) -> dict:
    """The log's columns: numbers as float arrays, the rest (phase, support) as strings."""
    with open(path) as f:
        rows = list(csv.DictReader(f))
    out = {}
    for k in rows[0]:
        col = [r[k] for r in rows]
        try:
            out[k] = np.array([float(v) for v in col])
        except ValueError:
            out[k] = np.array(col)
    return out


def events(d: dict) -> list[tuple[int, str]]:
    out = []
    for i in range(1, len(d["t"])):
        if d["phase"][i] != d["phase"][i - 1]:
            out.append((i, "lift-off" if d["phase"][i] == "single" else "touchdown"))
    return out


def main(path: str, png: str | None = None) -> None:
    d = load(path)
    t = d["t"]
    v = {k: np.gradient(d[k], t) for k in ("y_cmd", "y_g", "y_com_true")}
    print("   t     event     y_cmd   y_g  y_true | vy_cmd  vy_g vy_true | cop_y  xi_e [m, m/s]")
    for i, ev in events(d):
        j = i + 5 if ev == "lift-off" else i  # encoder y_g jumps at the root switch
        xi = (d["y_com_true"][i] - d["y_cmd"][i]) + (v["y_com_true"][i - 5] - v["y_cmd"][i - 5]) \
            / OMEGA
        print(f"{t[i]:6.3f} {ev:9s} {d['y_cmd'][i]:+.3f} {d['y_g'][j]:+.3f} "
              f"{d['y_com_true'][i]:+.3f} | {v['y_cmd'][i - 5]:+.3f} {v['y_g'][i - 5]:+.3f} "
              f"{v['y_com_true'][i - 5]:+.3f} | {d['y_cop_true'][i]:+.3f} {xi:+.3f}")
    if png:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(figsize=(10, 4))
        ax.plot(t, d["y_cop_true"], color="0.7", lw=0.8, label="COP (true)")
        ax.plot(t, d["y_cmd"], label="y_cmd (plan)")
        ax.plot(t, d["y_g"], label="y_g (encoder COG)")
        ax.plot(t, d["y_com_true"], label="y (true COG)")
        for y in (0.13, 0.08, -0.08, -0.13):
            ax.axhline(y, color="k", lw=0.5, ls=":" if abs(y) < 0.1 else "--")
        ax.set_xlabel("t (s)")
        ax.set_ylabel("y (m)")
        ax.set_ylim(-0.25, 0.25)
        ax.legend(loc="lower left", fontsize=8)
        ax.set_title(path.split("/")[-2] + ": ankles (dotted), outer bush lines (dashed)")
        fig.tight_layout()
        fig.savefig(png, dpi=110)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2] if len(sys.argv) > 2 else None)
