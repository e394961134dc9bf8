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


def test_level_walk_with_the_lean():
    """The lean must not break the level walk: 8 steps, no fall, ≥ 90 % of the plan
    (must-show configuration plus ``balance.terrain_lean``)."""
    from flexbiped.analysis.terrain_metrics import walk_case
    from flexbiped.params import Config, with_overrides

    cfg = with_overrides(Config(), {
        "terrain": "flat", "gait.steps": 8, "controller.ground_estimator": "torque",
        "dcm_feedback": True, "balance.terrain_swing": True, "balance.terrain_lean": True})
    row = walk_case(cfg)
    assert not row["fell"]
    assert row["steps"] == 8
    assert row["travel_fraction"] >= 0.9
