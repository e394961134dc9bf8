"""Cadence (issue 15): the lateral amplitude from width and timing, and a feasible pattern over
step periods 0.6–1.2 s × step lengths 0.10–0.35 m."""

import math

import numpy as np
import pytest

from flexbiped.params import GaitParams
from flexbiped.pattern.lateral import periodic_lateral_amplitude
from flexbiped.pattern.walking_pattern import WalkingPattern

W = math.sqrt(9.81 / 0.56)
HEEL, TOE, HALF_W = 0.09, 0.13, 0.06  # the default sole (params.robot)


def _periodic_cycle(width, Ts, Td, A, n=20000):
    """Integrate ÿ = ω² (y − p) over single + double support from the symmetric state at mid
    single support (y = A, ẏ = 0, ZMP on the ankle at +b, then linear to −b): returns y, ẏ at
    the middle of the next single support (should be −A, 0)."""
    b = width / 2
    y, v = A, 0.0
    T = Ts / 2 + Td + Ts / 2
    dt = T / n
    for i in range(n):
        t = (i + 0.5) * dt
        if t < Ts / 2:
            p = b
        elif t < Ts / 2 + Td:
            p = b - 2 * b * (t - Ts / 2) / Td
        else:
            p = -b
        a = W * W * (y - p)  # midpoint-ish (semi-implicit) integration
        v += a * dt
        y += v * dt
    return y, v


@pytest.mark.parametrize("Ts,Td", [(0.8, 0.4), (0.6, 0.2), (1.0, 0.2), (0.4, 0.2)])
def test_amplitude_gives_a_periodic_gait(Ts, Td):
    A = periodic_lateral_amplitude(0.16, Ts, Td, W)
    y, v = _periodic_cycle(0.16, Ts, Td, A)
    assert y == pytest.approx(-A, abs=2e-4)  # mirrored, not diverging
    assert abs(v) < 2e-3
    # a 2 mm wrong amplitude diverges visibly over the same cycle
    y2, _ = _periodic_cycle(0.16, Ts, Td, A - 0.002)
    assert abs(y2 + A) > 0.004


def test_paper_gait_amplitude_is_the_hand_tuned_value():
    assert periodic_lateral_amplitude(0.16, 0.8, 0.4, W) == pytest.approx(0.065, abs=0.001)


def _zmp_margins(gait):
    p = WalkingPattern(gait)
    tab = p.table(0.002)
    worst = np.inf
    for ph in p.phases:
        sel = (tab["t"] >= ph.t0) & (tab["t"] < ph.t1)
        zx, zy = tab["x_zmp"][sel], tab["y_zmp"][sel]
        feet = [ph.support_xy] + ([ph.swing_to] if ph.kind == "double" else [])
        xs, ys = [f[0] for f in feet], [f[1] for f in feet]
        mx = np.minimum(zx - (min(xs) - HEEL), max(xs) + TOE - zx)
        my = np.minimum(zy - (min(ys) - HALF_W), max(ys) + HALF_W - zy)
        worst = min(worst, float(np.min(mx)), float(np.min(my)))
    return worst


def test_the_cause_fixed_amplitude_makes_the_fast_pattern_infeasible():
    """Today's 0.6 s + 0.2 s fall: the fixed 0.065 m put the pattern's own lateral ZMP 0.6 m
    outside the feet; derived, it stays on them."""
    fixed = GaitParams(single_support=0.6, double_support=0.2, lateral_amplitude=0.065)
    tab = WalkingPattern(fixed).table(0.002)
    assert np.max(np.abs(tab["y_zmp"])) > 0.5
    assert _zmp_margins(fixed) < -0.4
    derived = GaitParams(single_support=0.6, double_support=0.2)
    assert _zmp_margins(derived) > 0.05


@pytest.mark.parametrize("period", [0.6, 0.8, 1.0, 1.2])
@pytest.mark.parametrize("length", [0.10, 0.25, 0.35])
def test_pattern_zmp_on_the_feet_over_the_grid(period, length):
    """Double support a quarter of the period (0.6 → 0.45 + 0.15 … 1.2 → 0.9 + 0.3), 10 steps:
    the pattern's ZMP stays ≥ 3 cm inside the support polygon (box per phase)."""
    gait = GaitParams(steps=10, single_support=0.75 * period, double_support=0.25 * period,
                      step_length=length, first_step_length=length / 2)
    assert _zmp_margins(gait) > 0.03


# -- the lateral ZMP inset (gait.lateral_zmp_inset) ----------------------------------------

@pytest.mark.parametrize("inset", [0.02, 0.03])
def test_inset_puts_the_single_support_zmp_inside_the_ankle(inset):
    """Regular single supports: the pattern's ZMP (eq. 30 on its COG) sits ``inset`` inside
    the support ankle, and the COG swing is the periodic one of the narrower ZMP width."""
    gait = GaitParams(steps=6, single_support=0.6, double_support=0.2,
                      lateral_zmp_inset=inset)
    p = WalkingPattern(gait)
    assert p.lateral_zmp_inset == inset
    assert p.lateral_amplitude == pytest.approx(
        periodic_lateral_amplitude(0.16 - 2 * inset, 0.6, 0.2, W))
    tab = p.table(0.002)
    for ph in p.phases[3:-3]:  # regular steps only (the first and last are free)
        if ph.kind != "single":
            continue
        sel = (tab["t"] > ph.t0 + 0.01) & (tab["t"] < ph.t1 - 0.01)
        want = ph.support_xy[1] - math.copysign(inset, ph.support_xy[1])
        np.testing.assert_allclose(tab["y_zmp"][sel], want, atol=1e-6)
        # the COG's peak distance from the midline is the amplitude
        assert np.max(np.abs(tab["y_g"][sel])) == pytest.approx(p.lateral_amplitude, abs=2e-4)
    assert _zmp_margins(gait) >= HALF_W - inset - 1e-6  # never further in than the inset


def test_inset_gait_is_periodic():
    """The narrower ZMP width's amplitude closes the LIPM cycle (the same check as above)."""
    A = periodic_lateral_amplitude(0.16 - 0.06, 0.6, 0.2, W)
    y, v = _periodic_cycle(0.10, 0.6, 0.2, A)
    assert y == pytest.approx(-A, abs=2e-4)
    assert abs(v) < 2e-3


# -- walking cells of the grid (examples/cadence_grid.py runs all of them) -------------------

def _walk(ss, ds, length, steps=10, **over):
    from flexbiped.params import Config, with_overrides
    from flexbiped.sim.walk import run_walk
    o = {"gait.steps": steps, "gait.single_support": ss, "gait.double_support": ds,
         "gait.step_length": length, **over}
    _, s, _ = run_walk(with_overrides(Config(), o), "gravity-aware")
    return s


def test_slow_cadence_cell_walks():
    """1.2 s steps (0.8 + 0.4) × 0.20 m, 10 steps, gravity-aware: no fall, travel ≥ 90 % of
    the plan (measured 0.975, band RMS 4.05 mm)."""
    s = _walk(0.8, 0.4, 0.20)
    assert not s["fell"]
    assert s["steps_completed"] == 10
    assert s["travelled_distance"] >= 0.9 * s["planned_distance"]


@pytest.mark.xfail(strict=True, reason="issue 15 item 3 not met: the 0.6 s + 0.2 s gait falls "
                   "sideways (lateral DCM error built in double support; pattern.lateral)")
def test_fast_cadence_cell_walks():
    """The must-show at 0.6 s + 0.2 s × 0.25 m: today it falls at step 3 (stabilizer off) —
    strict xfail, so the day it walks this test reports it."""
    s = _walk(0.6, 0.2, 0.25)
    assert not s["fell"]
    assert s["travelled_distance"] >= 0.9 * s["planned_distance"]
