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

**The beams with the sole's pitch** (``--beams``, :func:`beam_study`): could the lasers be
used every period, with a beam model that knows the root sole's pitch ψ (from the foot gyro),
so that they bound the pelvis gyro's drift? The study gives the beams the simulator's *true*
ψ (any foot-gyro ψ is worse) and solves the exact rigid kinematics of the two beams
(:func:`beam_distance`: the hinge about the sole's y at the hinge height, the sole's pose on
the floor, the beam's floor distance −p_z/u_z) for the hinge and the sole's roll χ (which the
two beams see: 0.05 mrad RMS off the true roll). Seeds 0–3 of the walk (1 ms), hinge error
[mrad] / Δx_g error [mm] RMS over the pattern, the same on every seed to ±0.01:

========================================================  =============  ============
the sole's pose in the beam model                         hinge [mrad]   Δx_g [mm]
========================================================  =============  ============
today's fusion ((1 + ρ) Δθ + φ_load; in the loop)         0.83–0.84      0.418–0.425
ψ = 0 (a rigid flat foot)                                 1.27–1.30      0.622–0.634
true ψ, about the sole point                              0.67           0.342–0.345
true ψ, about the toe / heel bush line by its sign        0.66–0.67      0.342–0.346
true ψ and the true height of the sole point              0.10           0.035
========================================================  =============  ============

So the exact pivot model with the true ψ (0.34 mm) does **not** beat the foot-gyro filter in
the loop (0.16–0.22 mm, 8 seeds), and is worse than today's fusion mid single support
(0.71 against 0.27 mrad; the fusion's φ_load models the bushes' sinking there). What the
beams miss is the **sole point's height** on its bushes: 0.27 mm RMS over the walk, +0.66 ±
0.41 mm in the first 0.1 s after a switch, +0.35 mm 0.1–0.25 s into single support (the
foot rolling on a bush edge, χ 6–8 mrad RMS), −0.07 mm late in single support; a 0.27 mm
height is 0.6 mrad of hinge at the beams' 0.44 m lever. The pivot line explains little of it
(0.23 mm RMS off). Even a height model fitted *on the truth* (z = 0.036 |χ| + 0.127 ψ⁺ −
0.032 ψ⁻ − 0.3 mm; seed 0, checked on seed 1) leaves 0.12 mm of height and gives 0.29 mrad /
0.139 mm with the true ψ — not well below the filter's 0.17 mm, with a fitted model, before
any foot-gyro error in ψ. No sensor on the robot measures the sole's height.

Run: ``PYTHONPATH=. python examples/foot_gyro_feasibility.py [--sensor-delay S] [--seeds N]
[--seed K] [--beams]`` (one walk, ≈ 15 s, then the replay or the beam study).
"""

from __future__ import annotations

import argparse
import math

import mujoco
import numpy as np

from flexbiped.cli.options import build, fault_overrides, sensing_overrides
from flexbiped.model.names import FLEX_JOINTS, FOOT_BODIES, SOLE_SITES
from flexbiped.params.sensors import ImuParams
from flexbiped.sim.walk import run_walk


def record(delay: float | None, seed: int | None = None) -> dict[str, np.ndarray]:
    """One walk (``seed``: the simulated sensors' noise stream, ``sim.seed``): per period the
    controller's signals and the simulator's truth."""
    cfg = build(None, {**sensing_overrides(delay), **fault_overrides(seed)})
    rows: dict[str, list] = {k: [] for k in ("t", "support", "dq", "gyro", "Qr", "wf", "laser",
                                             "V", "R_sole", "p_sole", "hinge")}
    ids: dict = {}

    def observe(rig, k):
        m, d, c = rig.model, rig.data, rig.controller
        if not ids:
            ids["foot"] = [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, b) for b in FOOT_BODIES]
            ids["sole"] = [mujoco.mj_name2id(c.model, mujoco.mjtObj.mjOBJ_SITE, s)
                           for s in SOLE_SITES]
            ids["true_sole"] = [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, s)
                                for s in SOLE_SITES]
            ids["hinge"] = [int(m.jnt_qposadr[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, j)])
                            for j in FLEX_JOINTS]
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
        # for the beam study: the beams, the rigid geometry, the true root sole pose and hinge
        i = rows["support"][-1]
        rows["laser"].append(np.array(meas.laser))
        rows["V"].append(c.kin.vectors.copy())
        rows["R_sole"].append(d.site_xmat[ids["true_sole"][i]].reshape(3, 3).copy())
        rows["p_sole"].append(d.site_xpos[ids["true_sole"][i]].copy())
        rows["hinge"].append(-d.qpos[ids["hinge"][i]])  # model sign: + is a backward lean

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
    rec["hinge_h"] = np.array(cfg.robot.hinge_height)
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


# -- the beams with the sole's pose (issue 14) ---------------------------------------------------

def _rot(axis: int, a: np.ndarray) -> np.ndarray:
    """(n, 3, 3) rotations by a [rad] about x (0) or y (1)."""
    c, s = np.cos(a), np.sin(a)
    R = np.zeros(a.shape + (3, 3))
    if axis == 1:
        R[..., 0, 0], R[..., 0, 2], R[..., 1, 1], R[..., 2, 0], R[..., 2, 2] = c, s, 1, -s, c
    else:
        R[..., 0, 0], R[..., 1, 1], R[..., 1, 2], R[..., 2, 1], R[..., 2, 2] = 1, c, -s, s, c
    return R


def beam_distance(a: np.ndarray, V: np.ndarray, i: int, h: float, R_f: np.ndarray,
                  p_f: np.ndarray) -> np.ndarray:
    """Beam i's floor distance [m] (i = 0 left, 1 right) for a hinge a [rad] (forward lean
    positive, about the sole's y at the hinge height h [m]) on a sole whose pose on the floor
    is (R_f, p_f) (the floor frame z up; p_f the sole point): the rigid beam source and
    direction are rows 2 + i, 4 + i of ``SupportKinematics.vectors`` V (support sole frame).
    Exact rigid kinematics: source p = p_f + R_f (h e_z + R_y(a) (p_r − h e_z)), direction
    u = R_f R_y(a) u_r, distance −p_z / u_z."""
    Ra = _rot(1, a)
    pr = V[:, 2 + i].copy()
    pr[:, 2] -= h
    p1 = np.einsum("nij,nj->ni", Ra, pr)
    p1[:, 2] += h
    u1 = np.einsum("nij,nj->ni", Ra, V[:, 4 + i])
    pz = p_f[:, 2] + np.einsum("nj,nj->n", R_f[:, 2], p1)
    return -pz / np.einsum("nj,nj->n", R_f[:, 2], u1)


def solve_beams(V: np.ndarray, laser: np.ndarray, h: float, pose) -> tuple[np.ndarray, np.ndarray]:
    """(hinge a, sole roll χ) [rad] per period from the two beams: Newton on
    d_i(a, χ) = laser_i, the sole's pose ``pose(χ) -> (R_f, p_f)`` (its pitch and height from
    elsewhere, its roll about its own x axis the unknown the two beams see)."""
    n = len(V)
    a, chi = np.zeros(n), np.zeros(n)

    def F(a, chi):
        R_f, p_f = pose(chi)
        return np.stack([beam_distance(a, V, i, h, R_f, p_f) - laser[:, i] for i in (0, 1)], 1)

    e = 1e-6
    if not np.any(pose(np.full(n, 1e-3))[0] != pose(np.zeros(n))[0]):
        # the pose is given whole (roll too): each beam's own hinge, their mean
        for _ in range(4):
            f = F(a, chi)
            a = a - f.mean(1) / ((F(a + e, chi) - F(a - e, chi)).mean(1) / (2 * e))
        return a, chi
    for _ in range(4):
        f = F(a, chi)
        Ja = (F(a + e, chi) - F(a - e, chi)) / (2 * e)
        Jc = (F(a, chi + e) - F(a, chi - e)) / (2 * e)
        det = Ja[:, 0] * Jc[:, 1] - Ja[:, 1] * Jc[:, 0]
        a = a - (Jc[:, 1] * f[:, 0] - Jc[:, 0] * f[:, 1]) / det
        chi = chi - (Ja[:, 0] * f[:, 1] - Ja[:, 1] * f[:, 0]) / det
    return a, chi


def beam_study(rec: dict[str, np.ndarray], pivots: tuple[float, float]) -> None:
    """The beams' hinge with the sole's **true** pitch ψ (an upper bound for any ψ estimate:
    a foot gyro's ψ can only be worse), for several models of the sole's pose; ``pivots``:
    the toe and heel bush lines' x [m] (``model.biped.bush_offsets``). Prints the hinge and
    Δx_g errors over the pattern, overall and by phase of the step."""
    t, V, las, h = rec["t"], rec["V"], rec["laser"], float(rec["hinge_h"])
    ell, hinge = float(rec["ell"]), rec["hinge"]
    w = (t >= rec["window"][0]) & (t <= rec["window"][1])
    R_true, p_true = rec["R_sole"], rec["p_sole"]
    psi = np.arcsin(-R_true[:, 2, 0])  # the sole's pitch (toe down positive)
    n = len(t)
    z_true = np.zeros((n, 3))
    z_true[:, 2] = p_true[:, 2]
    x_piv = np.where(psi > 0, pivots[0], pivots[1])  # toe down: on the toe line

    def about(ps, x_p, z):  # R_y(ps) R_x(χ) about (x_p, 0, 0), then z added
        def pose(chi):
            R = np.einsum("nij,njk->nik", _rot(1, ps), _rot(0, chi))
            c = np.zeros((n, 3))
            c[:, 0] = x_p
            return R, c - np.einsum("nij,nj->ni", R, c) + z
        return pose

    zero = np.zeros(n)
    models = {"true sole pose (rotation and position)": lambda chi: (R_true, z_true),
              "true psi, true sole height": about(psi, zero, z_true),
              "true psi, pivot line by its sign": about(psi, x_piv, 0 * z_true),
              "true psi about the sole point": about(psi, zero, 0 * z_true),
              "psi = 0 (rigid foot)": about(zero, zero, 0 * z_true)}
    est = {"today's fusion (in the loop)": np.arctan(rec["dx_est"] / ell)}
    for name, pose in models.items():
        est[name] = solve_beams(V, las, h, pose)[0]
    ok = w & np.all([np.isfinite(a) for a in est.values()], 0)
    print(f"{'beams, hinge from':40s} hinge [mrad]  dx_g [mm] RMS")
    for name, a in est.items():
        print(f"{name:40s} {1e3 * np.sqrt(np.mean((a - hinge)[ok] ** 2)):8.3f}  "
              f"{1e3 * np.sqrt(np.mean((ell * np.tan(a) - rec['dx_true'])[ok] ** 2)):8.3f}")
    piv_z = x_piv * np.sin(psi)  # the sole point's height on its pivot line
    cal = (t >= 0.3) & (t < 0.9)
    z_rel = p_true[:, 2] - p_true[cal, 2].mean()
    print(f"sole point height over the pattern: {1e3 * np.std(z_true[w, 2]):.3f} mm RMS; the "
          f"pivot line's {1e3 * np.sqrt(np.mean((piv_z - z_rel)[w] ** 2)):.3f} mm RMS off it")
    s, single = rec["support"], rec["single"]
    since = np.zeros(n)
    for k in range(1, n):
        since[k] = 0.0 if s[k] != s[k - 1] else since[k - 1] + (t[k] - t[k - 1])
    phases = {"0-0.1 s after the switch": since < 0.1,
              "0.1-0.25 s single": single & (since >= 0.1) & (since < 0.25),
              "0.25-0.6 s single": single & (since >= 0.25) & (since < 0.6),
              "0.6 s- single": single & (since >= 0.6),
              "double (0.1 s- after the switch)": ~single & (since >= 0.1)}
    keys = ["today's fusion (in the loop)", "true psi, pivot line by its sign",
            "true psi, true sole height"]
    print(f"{'hinge error by phase [mrad RMS]':34s} time  fusion  pivot  true-height  "
          f"sole height [mm]")
    for name, sel in phases.items():
        m = ok & sel
        r = [1e3 * np.sqrt(np.mean((est[k] - hinge)[m] ** 2)) for k in keys]
        print(f"{name:34s} {m.sum() / ok.sum():4.0%}  {r[0]:6.3f}  {r[1]:5.3f}  {r[2]:11.3f}  "
              f"{1e3 * z_rel[m].mean():+.3f} ± {1e3 * z_rel[m].std():.3f}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sensor-delay", type=float, default=None)
    ap.add_argument("--seeds", type=int, default=4, help="foot-gyro noise realisations")
    ap.add_argument("--seed", type=int, default=None, help="the walk's sensor seed (sim.seed)")
    ap.add_argument("--beams", action="store_true",
                    help="the beam study with the true sole pitch (beam_study) instead")
    a = ap.parse_args()
    rec = record(a.sensor_delay, a.seed)
    if a.beams:
        from flexbiped.model.biped import bush_offsets
        from flexbiped.params.robot import RobotParams
        b = bush_offsets(RobotParams())
        beam_study(rec, (float(b[:, 0].max()), float(b[:, 0].min())))
        return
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
