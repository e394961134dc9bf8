"""The support sole's tilt from the gyro, the encoders and the ankle torque
(``control.estimation.sole_tilt``), on synthetic signals with a known truth, and the COG lean
it drives (``balance.terrain_lean``) on the level floor."""

import math

import numpy as np
import pytest

from flexbiped.control.estimation.sole_tilt import SoleTilt

DT = 1e-3


def _beam(theta_r: float, phi_r: float) -> np.ndarray:
    """The rigid beam direction (support frame) of a pelvis pitched θ_r forward and rolled
    φ_r (the inverse of ``θ_r = atan2(−u_x, −u_z)``, ``φ_r = atan2(u_y, −u_z)``)."""
    u = np.array([-math.tan(theta_r), math.tan(phi_r), -1.0])
    return u / np.linalg.norm(u)


def _run(psi, phi_s, theta_r, dtheta, bias=(0.01, -0.02), t_end=3.0, gyro_ok=None):
    """Feed SoleTilt the gyro of a pelvis whose pitch is θ_r + Δθ − ψ and roll φ_r + φ_s
    (all functions of t), plus a constant bias; returns the filter and the last truth."""
    st = SoleTilt(DT, (0.3, 1.0), cutoff=1e3)
    n = int(round(t_end / DT))
    pitch = [theta_r(k * DT) + dtheta(k * DT) - psi(k * DT) for k in range(n + 1)]
    phi_r = [0.02 * math.sin(max(k * DT - 1.0, 0.0)) for k in range(n + 1)]
    roll = [phi_r[k] + phi_s(k * DT) for k in range(n + 1)]
    for k in range(n):
        t = k * DT
        w = np.array([(roll[k + 1] - roll[k]) / DT + bias[0],
                      (pitch[k + 1] - pitch[k]) / DT + bias[1], 0.0])
        ok = True if gyro_ok is None else gyro_ok(t)
        st.update(t + DT, w if ok else np.full(3, np.nan), ok,
                  _beam(theta_r(t + DT), phi_r[k + 1]), dtheta(t + DT))
    return st


def test_level_standing_then_a_ramp_under_the_sole():
    """Standing level through the window (bias learnt), then the sole turns toe-up by 5°
    while the rigid pelvis pitch and the hinge swing: ψ to 1 mrad, roll to 1 mrad."""
    ramp = math.radians(5.0)
    st = _run(lambda t: 0.0 if t < 1.5 else min(ramp, (t - 1.5) * 0.2),
              lambda t: 0.0 if t < 2.0 else -0.03,
              lambda t: 0.05 * math.sin(3.0 * t) if t > 1.0 else 0.0,
              lambda t: 0.02 * math.sin(7.0 * t) if t > 1.0 else 0.0)
    assert st.ready
    assert st.bias == pytest.approx([0.01, -0.02], abs=1e-6)
    assert st.raw_pitch == pytest.approx(ramp, abs=1e-3)
    assert st.raw_roll == pytest.approx(-0.03, abs=1e-3)


def test_zero_before_the_window_ends_and_a_gyro_gap_holds():
    """Nothing before the window's end; a 0.2 s gyro gap while the sole stays still leaves
    the estimate where it was (the integral holds)."""
    st = SoleTilt(DT)
    for k in range(500):
        st.update(k * DT, np.array([0.0, 0.0, 0.0]), True, _beam(0.0, 0.0), 0.0)
    assert not st.ready and st.pitch == 0.0
    st = _run(lambda t: 0.04 if t > 1.2 else 0.0, lambda t: 0.0, lambda t: 0.0,
              lambda t: 0.0, gyro_ok=lambda t: not 2.0 < t < 2.2)
    assert st.raw_pitch == pytest.approx(0.04, abs=1e-3)


def test_the_bound():
    st = _run(lambda t: 0.5 if t > 1.5 else 0.0, lambda t: 0.0, lambda t: 0.0,
              lambda t: 0.0, t_end=2.0)
    assert st.raw_pitch == pytest.approx(st.limit)


def _tilt_walk(terrain: str):
    """One must-show walk (``--stabilizer --ground-estimator torque``, terrain swing) with
    ``balance.terrain_lean``: its summary and, per period, (t, phase is single, the root's
    true toe-up pitch and roll from the simulator, the estimate's)."""
    import mujoco

    from flexbiped.model.names import SOLE_SITES
    from flexbiped.params import Config, with_overrides
    from flexbiped.sim.walk import run_walk

    cfg = with_overrides(Config(), {
        "terrain": terrain, "gait.steps": 8, "controller.ground_estimator": "torque",
        "dcm_feedback": True, "balance.terrain_swing": True, "balance.terrain_lean": True})
    rows = []

    def observe(rig, k):
        walker = rig.loop.controller
        c = walker.controller
        if c.support is None:
            return
        site = mujoco.mj_name2id(rig.model, mujoco.mjtObj.mjOBJ_SITE,
                                 SOLE_SITES[1 if c.support == "left" else 0])
        R = rig.data.site_xmat[site].reshape(3, 3)
        rows.append((k * DT, c.ref.phase == "single", c.support == "left",
                     math.atan2(R[2, 0], R[2, 2]), math.atan2(R[2, 1], R[2, 2]),
                     walker.tilt.pitch, walker.tilt.roll))

    _, summary, _ = run_walk(cfg, "gravity-aware", observer=observe)
    return summary, np.array(rows, dtype=float)


def _single_support_errors(a: np.ndarray) -> tuple[float, float, float]:
    """RMS and max |pitch error| and RMS roll error [rad] in single support, 0.1 s after
    each root switch on (the low-pass smooths the switch's jump), after the zero window."""
    t, single, left = a[:, 0], a[:, 1] > 0.5, a[:, 2]
    switch = np.r_[True, left[1:] != left[:-1]]
    last = np.maximum.accumulate(np.where(switch, t, -np.inf))
    m = single & (t - last > 0.1) & (t > 1.0)
    ep, er = a[m, 5] - a[m, 3], a[m, 6] - a[m, 4]
    return float(np.sqrt(np.mean(ep ** 2))), float(np.max(np.abs(ep))), \
        float(np.sqrt(np.mean(er ** 2)))


def test_level_walk_with_the_lean():
    """The lean must not break the level walk (8 steps, no fall, ≥ 90 % of the plan), and
    the sole's tilt estimate stays near the truth (measured 4.5 / 10.9 mrad pitch RMS / max,
    2.5 mrad roll RMS in single support)."""
    summary, a = _tilt_walk("flat")
    assert not summary["fell"]
    assert summary["steps_completed"] == 8
    assert summary["travelled_distance"] / summary["planned_distance"] >= 0.9
    rms, worst, roll = _single_support_errors(a)
    assert rms < 0.007 and worst < 0.02 and roll < 0.005


def test_down_ramp_with_the_lean():
    """−5° from 0.4 m: walks with the lean; the support sole's pitch is read to ≈ 7 mrad RMS
    in single support (measured 6.7 RMS, 16.9 max) where the truth reaches 0.09–0.12."""
    summary, a = _tilt_walk("slope:-5@0.4")
    assert not summary["fell"]
    assert summary["travelled_distance"] / summary["planned_distance"] >= 0.9
    rms, worst, _ = _single_support_errors(a)
    assert rms < 0.01 and worst < 0.03
    assert np.max(np.abs(a[a[:, 0] > 1.0, 3])) > 0.08  # the truth did tilt: a real test
