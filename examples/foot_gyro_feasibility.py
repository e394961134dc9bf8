"""Post-hoc feasibility of a gyro on each foot for the walking Δx_g estimate (issue 14).

Not part of the library: a study. It records one healthy walk (the CLI's defaults:
gravity-aware gains, the paper's 8-step gait, the controller's fusion in the loop) with the
simulator's truth, synthesises a BMI088-class gyro on each foot from the simulator's foot
angular velocity (``params.sensors.ImuParams`` figures: 0.014 °/s/√Hz, bias N(0, (1 °/s)²)
per axis, 1 kHz), and replays a hinge filter on the recording:

* kinematics: the pelvis in the sole frame of foot i is Q_i = R_y(Δθ_i) Q_r,i (the passive
  hinge about the foot's y, then the rigid chain Q_r,i of the encoders), so the sole-frame
  relative angular velocity Q_i ω_p − ω_f,i = Δθ̇_i e_y + R_y(Δθ_i) ω_r,i and, R_y keeping
  the y component, **Δθ̇_i = [Q_r,i ω_p − ω_f,i]_y − [ω_r,i]_y** (ω_p, ω_f,i the pelvis and
  foot gyros in their own frames, ω_r,i the rigid chain's angular velocity from successive
  Q_r,i — not the derivative of a pitch angle: with the legs' roll and yaw that differs by
  0.02 rad/s RMS). With the simulator's true rates, integrating this from the true start for
  the whole 13 s walk gives Δx_g within 0.04 mm RMS (0.17 mrad of hinge);
* the gyro biases from the standing window 0.3–1.0 s (both feet flat: each gyro reads its
  bias; σ = 7.7e-3 rad/s / √700 = 0.29 mrad/s per gyro);
* a Kalman filter x = [Δθ_R, Δθ_L, β_p, δ_R, δ_L] (β_p the pelvis pitch gyro's residual
  bias, common to both feet; δ_i foot i's residual bias): Δθ̇_i = u_i − β_p + δ_i,
  Q from the two gyros' noise density (the pelvis part correlated between the feet), prior
  σ(β_p) = 1 mrad/s, σ(δ_i) = 0.3 mrad/s; the low-frequency anchor is today's laser model
  (the fusion's Δθ of the root, 0.12 mm RMS in mid single support): R = (1 mrad)² per
  sample 0.25–0.6 s into single support (crossover √(2 σ_g² / (R dt)) ≈ 11 rad/s), (10
  mrad)² elsewhere (≈ 1.1 rad/s); in double support a weak constraint that both soles are
  flat, Δθ_front − Δθ_root = θ_r,root − θ_r,front, R = (32 mrad)².

The noise figures and windows are chosen on this same recording: the numbers are an
optimistic bound, not a validated design.

Run: ``PYTHONPATH=. python examples/foot_gyro_feasibility.py [--sensor-delay S] [--seeds N]``
(one walk, ≈ 15 s, then the replay).
"""

from __future__ import annotations

import argparse
import math

import mujoco
import numpy as np

from flexbiped.cli.options import build, fault_overrides, sensing_overrides
from flexbiped.model.names import FOOT_BODIES, SOLE_SITES
from flexbiped.params.sensors import ImuParams
from flexbiped.sim.walk import run_walk


def record(delay: float | None, seed: int | None = None) -> dict[str, np.ndarray]:
    """One walk (``seed``: the simulated sensors' noise stream, ``sim.seed``): per period the
    controller's signals and the simulator's truth."""
    cfg = build(None, {**sensing_overrides(delay), **fault_overrides(seed)})
    rows: dict[str, list] = {k: [] for k in ("t", "support", "dq", "gyro", "Qr", "wf")}
    ids: dict = {}

    def observe(rig, k):
        m, d, c = rig.model, rig.data, rig.controller
        if not ids:
            ids["foot"] = [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, b) for b in FOOT_BODIES]
            ids["sole"] = [mujoco.mj_name2id(c.model, mujoco.mjtObj.mjOBJ_SITE, s)
                           for s in SOLE_SITES]
        meas = rig.loop.measurement
        rows["t"].append(meas.t)
        rows["support"].append(1 if c.support == "left" else 0)
        rows["dq"].append(c.fusion.dq)
        rows["gyro"].append(np.array(meas.gyro))
        # rigid model (pelvis at the identity): each sole's orientation in the pelvis frame
        rows["Qr"].append([c.kin.data.site_xmat[s].reshape(3, 3).T.copy() for s in ids["sole"]])
        v6 = np.zeros(6)
        wf = []
        for b in ids["foot"]:
            mujoco.mj_objectVelocity(m, d, mujoco.mjtObj.mjOBJ_BODY, b, v6, 1)
            wf.append(v6[:3].copy())
        rows["wf"].append(wf)

    cols, summary, _ = run_walk(cfg, "gravity-aware", observer=observe)
    n = len(cols["t"])
    rec = {k: np.array(v[:n]) for k, v in rows.items()}
    rec["dx_true"], rec["dx_est"] = np.asarray(cols["dx_g_true"]), np.asarray(cols["dx_g_est"])
    rec["single"] = np.asarray(cols["phase"]) == "single"
    rec["root_fz"] = np.asarray(np.where(np.asarray(cols["support"]) == "left",
                                         cols["left_fz"], cols["right_fz"]), dtype=float)
    rec["window"] = np.array([summary["settle_time"],
                              summary["settle_time"] + summary["pattern_duration"]])
    rec["ell"] = np.array(cfg.belief.pendulum_length)
    return rec


def _vee(M: np.ndarray) -> np.ndarray:
    return 0.5 * np.stack([M[..., 2, 1] - M[..., 1, 2], M[..., 0, 2] - M[..., 2, 0],
                           M[..., 1, 0] - M[..., 0, 1]], -1)


def replay(rec: dict[str, np.ndarray], seed: int, ideal_feet: bool = False) -> np.ndarray:
    """The root's Δθ [rad] per period from the foot-gyro filter of the module note."""
    imu = ImuParams()
    t, s, Qr = rec["t"], rec["support"], rec["Qr"]
    n, dt = len(t), float(t[1] - t[0])
    rng = np.random.default_rng(seed)
    wf = rec["wf"].copy()
    if not ideal_feet:
        wf += (rng.standard_normal((2, 3))[None] * imu.gyro_bias_sigma
               + imu.gyro_noise_density / math.sqrt(dt) * rng.standard_normal((n, 2, 3)))
    wr = np.vstack([np.zeros((1, 2, 3)),
                    _vee(np.einsum("nijk,nilk->nijl", Qr[1:], Qr[:-1])) / dt])
    thr = np.arctan2(Qr[..., 0, 2], Qr[..., 2, 2])
    still = (t >= 0.3) & (t < 1.0)
    gp = rec["gyro"] - rec["gyro"][still].mean(0)
    u = (np.einsum("nijk,nk->nij", Qr, gp)[:, :, 1] - (wf - wf[still].mean(0))[:, :, 1]
         - wr[:, :, 1])
    since = np.zeros(n)
    for k in range(1, n):
        since[k] = 0.0 if s[k] != s[k - 1] else since[k - 1] + dt
    q = imu.gyro_noise_density ** 2 * dt
    k0 = int(np.argmax(t >= 1.0))
    x = np.array([rec["dq"][k0], rec["dq"][k0], 0.0, 0.0, 0.0])
    P = np.diag([1e-6, 1e-6, 1e-3 ** 2, 3e-4 ** 2, 3e-4 ** 2])
    F = np.eye(5)
    F[0, 2] = F[1, 2] = -dt
    F[0, 3] = F[1, 4] = dt
    Q = np.array([[2 * q, q], [q, 2 * q]])
    out = np.full(n, np.nan)
    for k in range(k0, n):
        x[0] += dt * (u[k, 0] - x[2] + x[3])
        x[1] += dt * (u[k, 1] - x[2] + x[4])
        P = F @ P @ F.T
        P[:2, :2] += Q
        i = int(s[k])
        mid = rec["single"][k] and 0.25 <= since[k] <= 0.6
        updates = [(np.eye(5)[i], rec["dq"][k], 1e-6 if mid else 1e-4)]
        if not rec["single"][k] and since[k] > 0.1:
            h = np.zeros(5)
            h[1 - i], h[i] = 1.0, -1.0
            updates.append((h, thr[k, i] - thr[k, 1 - i], 1e-3))
        for h, z, r in updates:
            gain = P @ h / (h @ P @ h + r)
            x += gain * (z - h @ x)
            P -= np.outer(gain, h @ P)
        out[k] = x[i]
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sensor-delay", type=float, default=None)
    ap.add_argument("--seeds", type=int, default=4, help="foot-gyro noise realisations")
    ap.add_argument("--seed", type=int, default=None, help="the walk's sensor seed (sim.seed)")
    a = ap.parse_args()
    rec = record(a.sensor_delay, a.seed)
    t = rec["t"]
    w = (t >= rec["window"][0]) & (t <= rec["window"][1])
    ell = float(rec["ell"])

    def rms(dx):
        return 1e3 * float(np.sqrt(np.mean((dx - rec["dx_true"])[w] ** 2)))

    print(f"today's fusion: {rms(rec['dx_est']):.3f} mm RMS")
    res = [rms(ell * np.tan(replay(rec, sd))) for sd in range(a.seeds)]
    print(f"foot gyros, seeds 0..{a.seeds - 1}: {' '.join(f'{r:.3f}' for r in res)} mm RMS "
          f"(mean {float(np.mean(res)):.3f})")
    print(f"ideal foot gyros: {rms(ell * np.tan(replay(rec, 0, ideal_feet=True))):.3f} mm RMS")
    # by phase of the step (time since the root switched; the root's true load for the end
    # of double support), as the fusion module's error budget
    s, single = rec["support"], rec["single"]
    since = np.zeros(len(t))
    for k in range(1, len(t)):
        since[k] = 0.0 if s[k] != s[k - 1] else since[k - 1] + (t[k] - t[k - 1])
    e_new = ell * np.tan(replay(rec, 0)) - rec["dx_true"]
    e_old = rec["dx_est"] - rec["dx_true"]
    phases = {"0-0.1 s after the switch": since < 0.1,
              "0.1-0.25 s single": single & (since >= 0.1) & (since < 0.25),
              "0.25-0.6 s single": single & (since >= 0.25) & (since < 0.6),
              "0.6 s- single": single & (since >= 0.6),
              "double, root loaded": ~single & (since >= 0.1) & (rec["root_fz"] >= 100),
              "double, root < 100 N": ~single & (since >= 0.1) & (rec["root_fz"] < 100)}
    total = float(np.sum(e_new[w] ** 2))
    print(f"{'window (seed 0)':28s} time  foot gyros [mm] (share)  today [mm]")
    for name, sel in phases.items():
        m = w & sel
        print(f"{name:28s} {m.sum() / w.sum():4.0%}  "
              f"{1e3 * np.sqrt(np.mean(e_new[m] ** 2)):.3f} ({np.sum(e_new[m] ** 2) / total:4.0%})"
              f"          {1e3 * np.sqrt(np.mean(e_old[m] ** 2)):.3f}")


if __name__ == "__main__":
    main()
