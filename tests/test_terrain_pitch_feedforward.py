"""The pendulum-inverse feed-forward on a pitched support sole (``control.feedforward``,
``PendulumInverse.pitch``; ``balance.terrain_pitch_feedforward``, issue 16's ramps).

The truth here is written from the gravity *vector* in the sole frame, g_s = g (−sin θ,
−cos θ) (toe up +): the toppling force on the load about the hinge is (M/ℓ) times the moment
arm's cross product with g_s, (M/ℓ)(−g_s,z x_m + g_s,x ℓ); the plant is integrated with it and
the load must follow x_d. Also checked by hand: on the gravity line through the hinge
(x = ℓ tan θ) the spring carries nothing (x_m = x_d), and θ = 0 is the level form bit for bit.
"""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from flexbiped.control.feedforward import PendulumInverse

M, K, ELL, G = 30.0, 1200.0, 0.50, 9.81
PITCH = math.radians(5.0)


def _xd(t: float) -> np.ndarray:
    """A smooth COG path about the lean ℓ tan θ (x_d and four derivatives)."""
    a, w, p = 0.03, 2 * math.pi / 1.2, 0.3
    s, c = math.sin(w * t + p), math.cos(w * t + p)
    out = a * np.array([s, w * c, -w**2 * s, -w**3 * c, w**4 * s])
    out[0] += ELL * math.tan(PITCH)
    return out


def _tilted_plant(x_m_of_t, pitch: float, T: float = 6.0):
    gx, gz = -G * math.sin(pitch), -G * math.cos(pitch)  # gravity in the sole frame

    def rhs(t, y):
        xm = x_m_of_t(t)
        topple = M / ELL * (-gz * xm + gx * ELL)
        return [y[1], (K * (xm - y[0]) + topple) / M]

    d0 = _xd(0.0)
    ts = np.linspace(0.0, T, 1201)
    sol = solve_ivp(rhs, (0.0, T), [d0[0], d0[1]], method="DOP853", t_eval=ts, rtol=1e-11,
                    atol=1e-13, max_step=0.01)
    assert sol.success
    return ts, sol.y[0]


def test_the_load_follows_on_a_pitched_sole_and_the_level_form_does_not():
    inv = PendulumInverse(M, K, ELL, G, pitch=PITCH)
    ts, x_l = _tilted_plant(lambda t: inv.motor_side(*_xd(t))[0], PITCH)
    x_d = np.array([_xd(t)[0] for t in ts])
    assert np.max(np.abs(x_l - x_d)) < 1e-7  # metres
    level = PendulumInverse(M, K, ELL, G)
    ts, x_l = _tilted_plant(lambda t: level.motor_side(*_xd(t))[0], PITCH)
    assert np.max(np.abs(x_l - x_d)) > 0.005  # the level form is centimetres off


def test_on_the_gravity_line_through_the_hinge_the_spring_carries_nothing():
    """x_d = ℓ tan θ at rest: x_m = x_d for either sign of the pitch and any stiffness; the
    level form commands ≈ 0.67 x_d (≈ 11 mm behind on a 5° ramp) and expects that much
    forward deflection."""
    for pitch in (PITCH, -PITCH, 0.02):
        for k in (600.0, 1200.0, 5000.0):
            x = ELL * math.tan(pitch)
            inv = PendulumInverse(M, k, ELL, G, pitch=pitch)
            assert inv.motor_side(x, 0.0, 0.0, 0.0, 0.0)[0] == pytest.approx(x, rel=1e-12)
    x = ELL * math.tan(PITCH)
    xm_level = PendulumInverse(M, K, ELL, G).motor_side(x, 0.0, 0.0, 0.0, 0.0)[0]
    assert x - xm_level == pytest.approx(x * (1.0 - 1200.0 / 1788.6), rel=1e-4)
    assert 0.010 < x - xm_level < 0.0150


def test_zero_pitch_is_the_level_form_bit_for_bit():
    inv, level = PendulumInverse(M, K, ELL, G, pitch=0.0), PendulumInverse(M, K, ELL, G)
    for t in (0.0, 0.4, 1.7):
        d = _xd(t)
        assert inv.motor_side(*d) == level.motor_side(*d)
        xm = (M * d[2] + K * d[0]) / (K + M * G / ELL)
        assert level.motor_side(*d)[0] == xm


def _walk(spec: str, delay: float | None = None) -> tuple[dict, dict]:
    """One must-show walk (8 steps; the default 1 ms delay unless ``delay``) with
    ``balance.terrain_landing_pitch`` and ``balance.terrain_pitch_feedforward``: the summary
    and what the walker did, read from its own state in the loop (the feed-forward's pitch
    over the walk, the IMU's corrections); nothing of the simulator reaches it."""
    from flexbiped.params import Config, with_overrides
    from flexbiped.sim.walk import run_walk

    over = {"terrain": spec, "gait.steps": 8, "dcm_feedback": True,
            "controller.ground_estimator": "torque", "balance.terrain_swing": True,
            "balance.terrain_landing_pitch": True, "balance.terrain_pitch_feedforward": True}
    if delay is not None:
        over["sim.sensor_delay"] = delay
    seen: dict = {"pitches": set(), "walker": None}

    def observe(rig, k):
        w = rig.loop.controller
        seen["walker"] = w
        seen["pitches"].add(round(w.controller.inverse.pitch, 6))

    _, summary, _ = run_walk(with_overrides(Config(), over), "gravity-aware", observer=observe)
    return summary, seen


@pytest.mark.parametrize("deg", [5.0, -5.0])
def test_the_ramps_from_one_metre_walk_with_the_tilted_feed_forward(deg):
    """``slope:±5@1.0`` (1 ms): 8/8 steps, travel ≥ 90 % of the plan (measured 98.5 % up,
    100.4 % down; without the option the +5° walk falls at 10.05 s after 82 %, the −5° at
    13.27 s). The IMU re-measures the first pitched root within 10 mrad of the ramp's
    ±0.0873 rad (the map read 0.068 up, −0.113 down)."""
    summary, seen = _walk(f"slope:{deg:g}@1.0")
    assert summary["options"]["terrain_pitch_feedforward"]
    assert not summary["fell"] and summary["steps_completed"] == 8
    assert summary["travelled_distance"] >= 0.9 * summary["planned_distance"]
    fixes = seen["walker"].terrain_walk.tilt_fixes
    assert fixes, "the IMU corrected no pitched root"
    _, _, _, psi = fixes[0]
    assert psi == pytest.approx(math.radians(deg), abs=0.010)
    assert any(abs(p) > 0.05 for p in seen["pitches"])  # the feed-forward was tilted


def test_on_the_level_floor_the_option_changes_nothing():
    """Level floor: no root is pitched, so the feed-forward's pitch stays 0 (the level form
    bit for bit) and the IMU corrects nothing; the walk completes as without the option."""
    summary, seen = _walk("flat")
    assert not summary["fell"] and summary["steps_completed"] == 8
    assert seen["pitches"] == {0.0}
    assert seen["walker"].terrain_walk.tilt_fixes == []
