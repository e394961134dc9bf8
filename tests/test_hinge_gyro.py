"""The foot-gyro hinge filter (control.estimation.hinge_gyro) against an independent truth: a
synthetic walk of rotations — a rigid chain with pitch, roll and yaw, a known hinge angle per
foot, a root foot that pivots toe-down after each switch — seen by gyros with known biases and
noise (BMI088 figures), anchored to a laser model that takes the foot's pitch for the hinge;
plus the simulated foot gyros (sensors.foot_gyros) and the Measurement's defaults."""

import math

import mujoco
import numpy as np

from flexbiped.control.estimation.hinge_gyro import HingeGyro
from flexbiped.control.measurement import Measurement
from flexbiped.model.biped import build_model
from flexbiped.model.imu import FOOT_GYROS, FOOT_IMU_SITES
from flexbiped.params import Config
from flexbiped.sim.sensors import SensorSuite

DT = 0.001
CFG = Config()
_, MODEL = build_model(CFG.robot.as_designed(), CFG.sensors.laser, CFG.belief.z_g,
                       CFG.sim.timestep)


def _rx(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def _ry(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def _rz(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def _vee_log(R):
    """Rotation vector of R (small angles enough here: one period's rotation)."""
    return 0.5 * np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])


def _synthetic(T=7.0, step=0.5, ds=0.1):
    """Per period: support, single, rigid Q_r of both feet, true hinges, the root's sole
    pitch ψ, and the true body rates (pelvis, feet) in their own frames. The world is given
    (pelvis turning in pitch, roll and yaw; each sole's pitch; each hinge), the encoders'
    rigid chain closes it: Q_r,i = R_y(Δθ_i)ᵀ R_sole,iᵀ R_pelvis."""
    n = int(round(T / DT))
    t = np.arange(n) * DT
    walk = t >= 1.0
    k_step = np.where(walk, np.floor((t - 1.0) / step), -1).astype(int)
    support = np.where(walk, k_step % 2, 0)
    since = np.where(walk, (t - 1.0) - k_step * step, t)
    single = walk & (since < step - ds)
    ss = step - ds
    w = 2 * math.pi / (2 * step)
    tw = np.where(walk, t - 1.0, 0.0)
    hinge = np.stack([0.015 * np.sin(w * tw + i * math.pi) - 6e-4 for i in range(2)], -1)
    # sole pitches: the root pivots toe-down after each switch (5 mrad, decaying in 0.05 s),
    # the swing foot swings (50 mrad), the landed front foot rolls onto its toe line in
    # double support (0 → 5 mrad): the laser model's error where it is largest
    psi = np.zeros((n, 2))
    for k in range(n):
        if not walk[k]:
            continue
        r, o = support[k], 1 - support[k]
        if single[k]:
            psi[k, r] = 5e-3 * math.exp(-since[k] / 0.05) if k_step[k] >= 1 else 0.0
            psi[k, o] = 0.05 * math.sin(math.pi * since[k] / ss)
        else:
            psi[k, o] = 5e-3 * (since[k] - ss) / ds
    Rp = np.array([_rz(0.08 * math.sin(w * x)) @ _rx(0.05 * math.sin(w * x + 1))
                   @ _ry(0.04 * math.sin(w * x + 2)) if x > 0 else np.eye(3) for x in tw])
    Rs = np.array([[_ry(psi[k, i]) for i in range(2)] for k in range(n)])
    Qr = np.zeros((n, 2, 3, 3))
    for k in range(n):
        for i in range(2):
            Qr[k, i] = _ry(hinge[k, i]).T @ Rs[k, i].T @ Rp[k]
    wp = np.zeros((n, 3))
    wf = np.zeros((n, 2, 3))
    for k in range(1, n):
        wp[k] = _vee_log(Rp[k - 1].T @ Rp[k]) / DT
        for i in range(2):
            wf[k, i] = _vee_log(Rs[k - 1, i].T @ Rs[k, i]) / DT
    return t, support, single, Qr, hinge, psi[np.arange(n), support], wp, wf


SYN = _synthetic()


def _run(bias_p, bias_f, noise=1.0, seed=0, drop=None):
    t, support, single, Qr, hinge, psi, wp, wf = SYN
    n = len(t)
    rng = np.random.default_rng(seed)
    sg = CFG.sensors.imu.gyro_noise_density / math.sqrt(DT) * noise
    hg = HingeGyro(DT, CFG.sensors.imu, MODEL)
    hg.sole_ids = np.array([0, 1], dtype=np.int64)
    est, anchor, active = np.full(n, np.nan), np.full(n, np.nan), np.zeros(n, dtype=bool)
    for k in range(n):
        r = support[k]
        # the laser model takes the root foot's pitch for the hinge (plus 14 µm / 0.44 m)
        z = hinge[k, r] + psi[k] + 3e-5 * rng.standard_normal()
        g = wp[k] + bias_p + sg * rng.standard_normal(3)
        f = wf[k] + bias_f + sg * rng.standard_normal((2, 3))
        ok = np.ones(2, dtype=bool)
        if drop is not None and drop[0] <= t[k] < drop[1]:
            ok[1] = False
            f[1] = np.nan
        xmat = np.stack([Qr[k, 0].T.reshape(9), Qr[k, 1].T.reshape(9)])
        hg.update(t[k], g, True, f, ok, xmat, int(r), bool(single[k]), 0.3 <= t[k] < 1.0, z, 2)
        est[k], anchor[k], active[k] = hg.dq, z, hg.active
    return hg, est, anchor, active


BIAS_P = np.array([0.004, -0.017, 0.012])  # rad/s, the data sheet's ±1 °/s class
BIAS_F = np.array([[0.01, 0.015, -0.008], [-0.012, -0.02, 0.005]])


def test_pivot_hinge_tracked_where_the_laser_model_fails():
    t, support, single, Qr, hinge, psi, wp, wf = SYN
    hg, est, anchor, active = _run(BIAS_P, BIAS_F)
    root = hinge[np.arange(len(t)), support]
    walk = t >= 1.0
    assert active[walk].all()
    pivot = walk & (psi > 1e-3)
    e_new = np.sqrt(np.mean((est - root)[pivot] ** 2))
    e_old = np.sqrt(np.mean((anchor - root)[pivot] ** 2))
    assert e_old > 2.5e-3  # the anchor is off by the foot's pitch there
    assert e_new < 0.25 * e_old, (e_new, e_old)
    assert np.sqrt(np.mean((est - root)[walk] ** 2)) < 6e-4


def test_standing_biases_recovered():
    hg, *_ = _run(BIAS_P, BIAS_F, seed=3)
    S = hg.S
    from flexbiped.control.estimation import hinge_gyro as hgm

    sig = CFG.sensors.imu.gyro_noise_density / math.sqrt(DT) / math.sqrt(700)  # 0.29 mrad/s
    assert np.allclose(S[hgm.B_P:hgm.B_P + 3], BIAS_P, atol=4 * sig)
    assert np.allclose(S[hgm.B_F:hgm.B_F + 6].reshape(2, 3), BIAS_F, atol=4 * sig)


def test_lost_foot_gyro_passes_the_anchor_then_restarts():
    t, support, *_ = SYN
    hg, est, anchor, active = _run(BIAS_P, BIAS_F, drop=(3.0, 3.5))
    lost = (t >= 3.0) & (t < 3.5)
    assert not active[lost].any()
    assert np.array_equal(est[lost], anchor[lost])
    assert active[(t >= 3.5) & (t < 7.0)].all()


def test_without_gyros_it_never_runs():
    hg = HingeGyro(DT, CFG.sensors.imu, MODEL)
    xm = np.tile(np.eye(3).reshape(9), (MODEL.nsite, 1))
    for k in range(1200):
        hg.update(k * DT, np.full(3, np.nan), False, np.full((2, 3), np.nan),
                  np.zeros(2, dtype=bool), xm, 0, False, 0.3 <= k * DT < 1.0, 1e-3, 2)
        assert not hg.active and hg.dq == 1e-3


def test_model_always_carries_the_foot_gyros():
    for name, site in zip(FOOT_GYROS, FOOT_IMU_SITES, strict=True):
        s = MODEL.sensor(name)
        assert s.type[0] == mujoco.mjtSensor.mjSENS_GYRO
        assert MODEL.site(site).bodyid[0] == MODEL.body(site.replace("_imu", "")).id


def test_measurement_defaults_and_suite_off():
    m = Measurement(0.0, np.zeros(12))
    assert m.foot_gyro.shape == (2, 3) and np.isnan(m.foot_gyro).all()
    assert not m.foot_gyro_valid.any()
    data = mujoco.MjData(MODEL)
    mujoco.mj_forward(MODEL, data)
    assert np.isnan(SensorSuite(MODEL, CFG.sensors).measure(data).foot_gyro).all()


def test_simulated_foot_gyros_bias_and_noise():
    sensors = CFG.sensors.model_copy(update={"foot_gyros": True})
    suite = SensorSuite(MODEL, sensors, seed=5)
    data = mujoco.MjData(MODEL)
    mujoco.mj_forward(MODEL, data)  # at rest: the ideal gyros read zero
    r = np.array([suite.measure(data).foot_gyro for _ in range(2000)])
    assert suite.measure(data).foot_gyro_valid.all()
    sg = CFG.sensors.imu.gyro_noise_density / math.sqrt(DT)
    assert np.allclose(r.std(axis=0), sg, rtol=0.1)
    assert np.allclose(r.mean(axis=0), suite.foot_gyros.bias, atol=5 * sg / math.sqrt(2000))
    assert np.all(np.abs(suite.foot_gyros.bias) < 5 * CFG.sensors.imu.gyro_bias_sigma)
    assert suite.foot_gyros.bias.std() > 0.2 * CFG.sensors.imu.gyro_bias_sigma


def test_walk_with_foot_gyros_halves_the_error():
    """The same walk (sensor seed 0) with and without the foot gyros: the Δx_g estimate error
    at least halves, and meets issue 14's 0.2 mm there (measured 0.169 against 0.424 mm;
    over seeds 0–7 0.160–0.217 mm, pooled 0.183: README, "With foot gyros")."""
    from flexbiped.sim.walk import run_walk

    err = {}
    for on in (False, True):
        cfg = CFG.model_copy(update={
            "sensors": CFG.sensors.model_copy(update={"foot_gyros": on}),
            "sim": CFG.sim.model_copy(update={"seed": 0})})
        _, summary, _ = run_walk(cfg, "gravity-aware")
        assert not summary["fell"]
        assert summary["travelled_distance"] > 0.9 * summary["planned_distance"]
        assert summary["options"]["foot_gyros"] is on
        err[on] = summary["metrics"]["dx_g_error_rms_m"]
    assert err[True] < 0.5 * err[False]
    assert err[True] < 0.2e-3


# -- the beam study's geometry (examples/foot_gyro_feasibility.py, ``beam_study``) ------------

def _study():
    import importlib.util
    from pathlib import Path
    path = Path(__file__).parents[1] / "examples" / "foot_gyro_feasibility.py"
    spec = importlib.util.spec_from_file_location("foot_gyro_feasibility", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def _hom(R=None, p=(0.0, 0.0, 0.0)):
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = np.eye(3) if R is None else R, p
    return T


def _ry(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def _rx(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def test_beam_study_geometry_recovers_a_known_hinge_on_a_pivoting_sole():
    """A sole pivoting toe-down by ψ on its toe line (x_p = 0.12 m) and rolled by χ about that
    corner, a known hinge a: the beam distances built with 4×4 transforms (the beam's floor
    point found by stepping along the ray, not by −p_z/u_z); ``beam_distance`` matches them and
    ``solve_beams`` (ψ and the pivot given, χ unknown) gives back a and χ."""
    fg = _study()
    h, x_p = 0.06, 0.12
    src = np.array([[0.44, 0.285, 0.85], [0.44, -0.125, 0.85]])  # left, right (sole frame)
    u_r = np.array([[0.02, 0.0, -1.0], [0.02, 0.0, -1.0]])
    u_r /= np.linalg.norm(u_r, axis=1, keepdims=True)
    cases = [(2e-3, 5e-3, -3e-3), (-1.5e-3, 0.0, 4e-3), (3e-4, 2e-3, 0.0)]  # (a, ψ, χ)
    n = len(cases)
    V = np.zeros((n, 9, 3))
    V[:, 2:4], V[:, 4:6] = src, u_r
    laser = np.zeros((n, 2))
    for k, (a, psi, chi) in enumerate(cases):
        piv = np.array([x_p, 0.0, 0.0])
        T_floor = _hom(p=piv) @ _hom(_ry(psi) @ _rx(chi)) @ _hom(p=-piv)
        T_hinge = _hom(p=(0, 0, h)) @ _hom(_ry(a)) @ _hom(p=(0, 0, -h))
        T = T_floor @ T_hinge
        for i in (0, 1):
            p = (T @ np.append(src[i], 1.0))[:3]
            u = T[:3, :3] @ u_r[i]
            lo, hi = 0.0, 2.0  # bisection for the ray's floor crossing
            for _ in range(80):
                mid = 0.5 * (lo + hi)
                lo, hi = (mid, hi) if (p + mid * u)[2] > 0 else (lo, mid)
            laser[k, i] = lo
    psi = np.array([c[1] for c in cases])

    def pose(chi):
        R = np.einsum("nij,njk->nik", fg._rot(1, psi), fg._rot(0, chi))
        c = np.zeros((n, 3))
        c[:, 0] = x_p
        return R, c - np.einsum("nij,nj->ni", R, c)

    a_true = np.array([c[0] for c in cases])
    chi_true = np.array([c[2] for c in cases])
    for i in (0, 1):
        d = fg.beam_distance(a_true, V, i, h, *pose(chi_true))
        assert np.allclose(d, laser[:, i], atol=1e-9)
    a, chi = fg.solve_beams(V, laser, h, pose)
    assert np.allclose(a, a_true, atol=1e-8)
    assert np.allclose(chi, chi_true, atol=1e-8)
    # the fusion's model (the sole's pitch read as hinge) is off by about ψ (1 − x_p/l)
    a0, _ = fg.solve_beams(V, laser, h, lambda c: (fg._rot(0, c), np.zeros((n, 3))))
    assert abs(a0[0] - a_true[0]) > 0.5 * psi[0] * (1 - x_p / 0.44)
