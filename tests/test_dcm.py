"""DCM stabilizer, step adaptation and the combined loop's poles (issue 15)."""

import math

import numpy as np
import pytest

from flexbiped.control.balance.dcm_stabilizer import DcmStabilizer
from flexbiped.control.balance.loop_model import combined_loop_poles
from flexbiped.control.balance.step_adaptation import StepAdapter
from flexbiped.control.balance.support_polygon import support_box
from flexbiped.control.resonance_ratio import CogGains, gravity_aware_design, paper_design
from flexbiped.params import BalanceParams

W = math.sqrt(9.81 / 0.56)
DT = 0.001
BIG = (-1.0, 1.0, -1.0, 1.0)


def _lipm_run(k, v0, box=BIG, T=2.0):
    """An ideal ZMP-controlled LIPM (its ZMP = the stabilizer's) after a velocity kick v0:
    returns times, the true DCM deviation, the ZMP offsets."""
    st = DcmStabilizer(W, k, 25.0, DT, 0.15)
    x, v = 0.0, v0
    out = []
    for i in range(int(T / DT)):
        st.update((x, 0.0), (0.0, 0.0), box)
        p = st.zmp_offset[0]
        v += W * W * (x - p) * DT
        x += v * DT
        out.append((i * DT, x + v / W, p))
    return np.array(out)


def test_dcm_loop_matches_its_closed_form():
    """The LIPM ξ̇ = ω (ξ − δp) with δp = (1 + k/ω) F(s) ξ, F the filter (ω_f/(s + ω_f))²:
    characteristic polynomial (s − ω)(s + ω_f)² + (ω + k) ω_f²; for k = 2, ω_f = 25 its roots
    are −34.9 and −5.44 ± 2.49j (so the filter, not k alone, sets the rate). The discrete
    stabilizer on an ideal ZMP-controlled LIPM follows the continuous loop (expm)."""
    from scipy.linalg import expm

    k, wf, v0 = 2.0, 25.0, 0.2
    roots = np.roots(np.polyadd(np.polymul([1, -W], [1, 2 * wf, wf * wf]),
                                [(W + k) * wf * wf]))
    assert sorted(roots.real)[-1] == pytest.approx(-5.437, abs=0.01)
    cp = 1 + k / W
    # states x, v, f1, f2; δp = cp (f2 + ω_f (f1 − f2)/ω)
    A = np.array([[0, 1, 0, 0],
                  [W * W, 0, -W * W * cp * wf / W, -W * W * cp * (1 - wf / W)],
                  [wf, 0, -wf, 0],
                  [0, 0, wf, -wf]])
    r = _lipm_run(k, v0)
    for t in (0.2, 0.5, 1.0, 1.5):
        x = expm(A * t) @ np.array([0.0, v0, 0.0, 0.0])
        xi = x[0] + x[1] / W
        assert r[int(round(t / DT)) - 1, 1] == pytest.approx(xi, abs=1e-3)  # 2 % of peak
    assert abs(r[-1, 1]) < 0.01 * np.max(r[:, 1])


def test_without_feedback_the_dcm_diverges():
    r = _lipm_run(0.0, 0.02, box=(0.0, 0.0, 0.0, 0.0), T=1.0)  # ZMP held on the plan
    assert r[-1, 1] == pytest.approx(0.02 / W * math.exp(W * 1.0), rel=0.02)


def test_zmp_stays_in_the_box():
    box = (-0.07, 0.11, -0.04, 0.04)
    r = _lipm_run(2.0, 0.5, box=box, T=0.5)
    assert r[:, 2].max() == pytest.approx(0.11, abs=1e-12)  # clamped at the toe side
    assert r[:, 2].min() >= -0.07


def test_support_box():
    assert support_box([(0.0, -0.08)], 0.09, 0.13, 0.06, 0.02) == pytest.approx(
        (-0.07, 0.11, -0.12, -0.04))
    assert support_box([(0.0, -0.08), (0.25, 0.08)], 0.09, 0.13, 0.06, 0.0) == pytest.approx(
        (-0.09, 0.38, -0.14, 0.14))


def test_step_adapter_moves_by_the_predicted_error_within_limits():
    p = BalanceParams()
    a = StepAdapter(p, W)
    # clamped ZMP offset 0.1, error 0.12: ξ(T) = 0.1 + 0.02 e^{ω T}
    T = 0.3
    e = 0.1 + 0.02 * math.exp(W * T)
    assert a.predicted_error((0.12, 0.0), (0.1, 0.0), T)[0] == pytest.approx(e)
    new = a.propose(T, (0.12, 0.0), (0.1, 0.0), (0.2, 0.08), (0.2, 0.08), (0.0, -0.08), 1.0)
    assert new == pytest.approx((0.2 + e, 0.08))
    # free ZMP: ξ(T) = ξ e^{−kT}, below the threshold: nothing moves
    cp = 1 + p.dcm_gain / W
    assert a.propose(T, (0.01, 0.0), (cp * 0.01, 0.0), (0.25, 0.08), (0.25, 0.08),
                     (0.0, -0.08), 1.0) is None
    # too late in the swing
    assert a.propose(0.05, (0.12, 0.0), (0.1, 0.0), (0.25, 0.08), (0.25, 0.08), (0.0, -0.08),
                     1.0) is None
    # kinematic limit fore/aft and the plan bound
    x, _ = a.propose(T, (0.6, 0.0), (0.1, 0.0), (0.25, 0.08), (0.25, 0.08), (0.0, -0.08), 1.0)
    assert x == pytest.approx(min(0.25 + p.max_adaptation, p.max_step_length))


def test_step_adapter_never_crosses_over():
    """A DCM error toward the support side cannot put the left swing foot across the right
    support foot's line: it lands min_step_width from it."""
    p = BalanceParams()
    a = StepAdapter(p, W)
    new = a.propose(0.3, (0.0, -0.2), (0.0, -0.04), (0.25, 0.08), (0.25, 0.08),
                    (0.0, -0.08), 1.0)
    assert new[1] == pytest.approx(-0.08 + p.min_step_width)
    new = a.propose(0.3, (0.0, -0.3), (0.0, -0.04), (0.25, -0.08), (0.25, -0.08),
                    (0.0, 0.08), -1.0)  # right swing foot, outward: max width
    assert new[1] == pytest.approx(0.08 - p.max_step_width)


def test_combined_loop_poles():
    """python-control poles of the DCM loop around the COG law on the pendulum plant (D_g =
    30): gravity-aware and robust stable, the DCM pair slowest and below ω_a; the paper's set
    keeps its own unstable real pole (eq. 29 on the pendulum plant, DESIGN.md)."""
    ga = gravity_aware_design(30.0, 1200.0, 0.5)
    wa = math.sqrt(1200 / 30)
    p = combined_loop_poles(ga, 30.0, 1200.0, 30.0, 0.5, 0.56, 2.0, 25.0)
    assert p.real.max() < -1.0
    slow = p[np.argmax(p.real)]
    assert abs(slow) < wa  # the DCM loop below the ankle resonance
    assert min(-z.real / abs(z) for z in p) > 0.3
    robust = combined_loop_poles(CogGains(2500.0, 100.0, 0.0), 30.0, 1200.0, 30.0, 0.5, 0.56,
                                 2.0, 25.0)
    assert robust.real.max() < 0
    # robust keeps its own lightly damped spring mode at ω_a (no reaction-force feedback)
    assert np.min(np.abs(robust - complex(-0.5, 6.3))) < 0.1
    paper = combined_loop_poles(paper_design(30.0, 1200.0).gains, 30.0, 1200.0, 30.0, 0.5,
                                0.56, 2.0, 25.0)
    assert paper.real.max() > 0.5
