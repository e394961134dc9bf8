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
    """The LIPM ξ̇ = ω (ξ − δp) with δp = (1 + k/ω) F(s) ξ, F the filter (ω_f/(s + ω_f))³:
    characteristic polynomial (s − ω)(s + ω_f)³ + (ω + k) ω_f³; for k = 2, ω_f = 25 its
    slowest roots are −2.52 ± 4.43j (the filter, not k alone, sets the rate). The discrete
    stabilizer on an ideal ZMP-controlled LIPM follows the continuous loop (expm)."""
    from scipy.linalg import expm

    k, wf, v0 = 2.0, 25.0, 0.2
    roots = np.roots(np.polyadd(np.polymul([1, -W], np.poly([-wf] * 3)), [(W + k) * wf ** 3]))
    slow = roots[np.argmax(roots.real)]
    assert slow.real == pytest.approx(-2.52, abs=0.01)
    assert abs(slow.imag) == pytest.approx(4.43, abs=0.01)
    cp = 1 + k / W
    # states x, v, f1, f2, f3; δp = cp (f3 + ω_f (f2 − f3)/ω)
    A = np.array([[0, 1, 0, 0, 0],
                  [W * W, 0, 0, -W * W * cp * wf / W, -W * W * cp * (1 - wf / W)],
                  [wf, 0, -wf, 0, 0],
                  [0, 0, wf, -wf, 0],
                  [0, 0, 0, wf, -wf]])
    r = _lipm_run(k, v0)
    for t in (0.2, 0.5, 1.0, 1.5):
        x = expm(A * t) @ np.array([0.0, v0, 0.0, 0.0, 0.0])
        xi = x[0] + x[1] / W
        assert r[int(round(t / DT)) - 1, 1] == pytest.approx(xi, abs=1e-3)  # 2 % of peak
    assert abs(r[-1, 1]) < 0.01 * np.max(r[:, 1])


def test_reference_offset_follows_the_measured_state():
    """The reference offset is the LIPM *at the measured state* with the ZMP p_ref + δp:
    δc̈ = ω² (ē − δp). A robot that follows the reference (its deviation = δc + d, d a
    constant it cannot shake off, e.g. a push's displacement) then has the loop
    (s + k)(s + ω) plus the filter: the deviation returns to the plan with no overshoot
    beyond 5 %, decaying at k; the offset ends at −d."""
    k, d = 2.0, 0.03
    st = DcmStabilizer(W, k, 25.0, DT, 0.15)
    st.reset((d, 0.0))
    dev = []
    for _ in range(int(4.0 / DT)):
        e = st.offset[0] + d
        st.update((e, 0.0), (0.0, 0.0), BIG)
        dev.append(e)
        # consistency of the reference offset: δc̈ = ω² (ē − δp)
        assert st.offset_acc[0] == pytest.approx(W * W * (st._f[0][2] - st.zmp_offset[0]))
    dev = np.array(dev)
    assert dev.min() > -0.05 * d
    # the slow pole: of s² (s + ω_f)³ + (k ω + (ω + k) s) ω_f³ (−k moved a little by the
    # filter), against the log-decay rate between 1 s and 2 s
    wf = 25.0
    roots = np.roots(np.polyadd(np.polymul([1, 0, 0], np.poly([-wf] * 3)),
                                [(W + k) * wf ** 3, k * W * wf ** 3]))
    slow = roots[np.argmax(roots.real)]
    assert abs(slow.imag) < 1e-9 and -2.0 < slow.real < -1.6
    rate = math.log(dev[int(1.0 / DT)] / dev[int(2.0 / DT)]) / 1.0
    assert rate == pytest.approx(-slow.real, rel=0.03)
    assert st.offset[0] == pytest.approx(-d, abs=1e-4)


def test_a_jump_moves_position_not_rate():
    """A belief jump of the measured deviation (the root switch) moves ξ_e by the jump and
    leaves its rate alone; a rate jump (a re-plan) moves ē' by exactly that."""
    st = DcmStabilizer(W, 1.0, 25.0, DT, 0.15)
    for _ in range(300):
        st.update((0.01, 0.0), (0.0, 0.0), BIG, active=False)
    xi0 = st.dcm_error[0]
    st.jump(0, -0.027)
    st.update((0.01 - 0.027, 0.0), (0.0, 0.0), BIG, active=False)
    assert st.dcm_error[0] == pytest.approx(xi0 - 0.027, abs=2e-4)
    st2 = DcmStabilizer(W, 1.0, 25.0, DT, 0.15)
    v = 0.3
    st2.jump(0, 0.0, v)  # the deviation now ramps at v from 0
    for i in range(1, 4):
        st2.update((v * i * DT, 0.0), (0.0, 0.0), BIG, active=False)
    # ē lags the ramp by the filter (3/ω_f), ē' is the rate at once
    assert st2.dcm_error[0] == pytest.approx(v * (3 * DT - 3 / 25.0) + v / W, rel=0.01)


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


ROOM = (-0.07, 0.11, -0.04, 0.04)


def test_step_adapter_prediction_under_the_ankle_law():
    """Beyond the ZMP room r the error grows as r + (e − r) e^{ωT}; within r/c it decays at
    k; in between the ZMP sits at the edge, the error falls (never reverses: the law frees
    the ZMP at r/c) — continuous at both borders."""
    p = BalanceParams()
    a = StepAdapter(p, W)
    T, r, c = 0.3, 0.11, 1 + p.dcm_gain / W
    e = 0.13
    assert a.predicted_error((e, 0.0), ROOM, T)[0] == pytest.approx(r + (e - r) * math.exp(W * T))
    assert a.predicted_error((0.5 * r / c, 0.0), ROOM, T)[0] == pytest.approx(
        0.5 * r / c * math.exp(-p.dcm_gain * T))
    inner = [a.predicted_error((x, 0.0), ROOM, T)[0] for x in np.linspace(r / c, r, 50)]
    assert min(inner) > 0 and all(np.diff(inner) >= -1e-12)
    for edge in (r / c, r):
        lo, hi = (a.predicted_error((edge + s, 0.0), ROOM, T)[0] for s in (-1e-7, 1e-7))
        assert hi == pytest.approx(lo, abs=1e-5)
    # backward (heel side, room 0.07) and sideways are symmetric in form
    assert a.predicted_error((-0.09, 0.0), ROOM, T)[0] == pytest.approx(
        -(0.07 + 0.02 * math.exp(W * T)))


def test_step_adapter_moves_by_the_predicted_error_within_limits():
    p = BalanceParams()
    a = StepAdapter(p, W)
    T = 0.3
    e = 0.11 + 0.02 * math.exp(W * T)
    new = a.propose(T, (0.13, 0.0), ROOM, (0.2, 0.08), (0.2, 0.08), (0.2, 0.08), (0.0, -0.08),
                    1.0)
    assert new == pytest.approx((0.2 + e, 0.08))  # y below the threshold: unchanged
    # the target is base + error: proposing again within the step does not add up
    again = a.propose(T, (0.13, 0.0), ROOM, (0.2, 0.08), new, (0.2, 0.08), (0.0, -0.08), 1.0)
    assert again is None
    # within the room the error decays at k: 0.02 m → 0.015 m at touchdown, below the
    # threshold: nothing moves; 0.05 m → 0.037 m is still moved by
    assert a.propose(T, (0.02, 0.0), ROOM, (0.25, 0.08), (0.25, 0.08), (0.25, 0.08),
                     (0.0, -0.08), 1.0) is None
    x, _ = a.propose(T, (0.05, 0.0), ROOM, (0.25, 0.08), (0.25, 0.08), (0.25, 0.08),
                     (0.0, -0.08), 1.0)
    assert x == pytest.approx(0.25 + 0.05 * math.exp(-p.dcm_gain * T))
    # too late in the swing
    assert a.propose(0.05, (0.13, 0.0), ROOM, (0.25, 0.08), (0.25, 0.08), (0.25, 0.08),
                     (0.0, -0.08), 1.0) is None
    # kinematic limits fore/aft and the plan bound
    x, _ = a.propose(T, (0.6, 0.0), ROOM, (0.25, 0.08), (0.25, 0.08), (0.25, 0.08),
                     (0.0, -0.08), 1.0)
    assert x == pytest.approx(min(0.25 + p.max_adaptation, p.max_step_length))
    x, _ = a.propose(T, (-0.6, 0.0), ROOM, (0.25, 0.08), (0.25, 0.08), (0.25, 0.08),
                     (0.2, -0.08), 1.0)
    assert x == pytest.approx(0.2 - p.max_step_back)


def test_step_adapter_never_crosses_over():
    """A DCM error toward the support side cannot put the left swing foot across the right
    support foot's line: it lands min_step_width from it."""
    p = BalanceParams()
    a = StepAdapter(p, W)
    new = a.propose(0.3, (0.0, -0.2), ROOM, (0.25, 0.08), (0.25, 0.08), (0.25, 0.08),
                    (0.0, -0.08), 1.0)
    assert new[1] == pytest.approx(-0.08 + p.min_step_width)
    new = a.propose(0.3, (0.0, -0.3), ROOM, (0.25, -0.08), (0.25, -0.08), (0.25, -0.08),
                    (0.0, 0.08), -1.0)  # right swing foot, outward: max width
    assert new[1] == pytest.approx(0.08 - p.max_step_width)


GA = gravity_aware_design(30.0, 1200.0, 0.5)
PLANT = (30.0, 1200.0, 30.0, 0.5, 0.56)
WA = math.sqrt(1200 / 30)


def test_combined_loop_poles_single_support():
    """python-control poles of the DCM loop around the COG law on the pendulum plant (D_g =
    30), single support: gravity-aware and robust stable, the DCM pole slowest and below
    ω_a; the paper's set keeps its own unstable real pole (eq. 29 on the pendulum plant)."""
    for measure in ("load", "motor"):
        p = combined_loop_poles(GA, *PLANT, 1.0, 25.0, measure=measure)
        p = p[np.abs(p) > 1e-9]  # h (the held deflection) is a pole at 0 by construction
        assert p.real.max() < -0.9
        assert abs(p[np.argmax(p.real)]) < WA  # the DCM loop below the ankle resonance
    robust = combined_loop_poles(CogGains(2500.0, 100.0, 0.0), *PLANT, 1.0, 25.0)
    robust = robust[np.abs(robust) > 1e-9]
    assert robust.real.max() < 0
    # robust keeps its own lightly damped spring mode at ω_a (no reaction-force feedback)
    assert np.min(np.abs(robust - complex(-0.5, 6.3))) < 0.1
    paper = combined_loop_poles(paper_design(30.0, 1200.0).gains, *PLANT, 1.0, 25.0)
    assert paper.real.max() > 1.0


def test_double_support_needs_the_encoder_measurement():
    """Double support has no reaction force (nor feed-forward): the laser deflection fed back
    live makes the spring mode unstable (+2.8 ± 6.2j at k = 2, as the walk's vibration
    grew: band RMS 9.4 mm live vs 6.2 held), the encoder COG (or the deflection held at
    touchdown) leaves it stable."""
    live = combined_loop_poles(GA, *PLANT, 2.0, 25.0, phase="double", measure="load")
    assert live.real.max() == pytest.approx(2.79, abs=0.05)
    for measure in ("motor", "held"):
        p = combined_loop_poles(GA, *PLANT, 2.0, 25.0, phase="double", measure=measure)
        assert p[np.abs(p) > 1e-9].real.max() < -0.4


def test_step_cycle_is_a_contraction():
    """Floquet multipliers of single (0.8 s) + double (0.4 s) support for the walker's design
    (encoder COG, feedback in double support only, the offset relaxing in single support)
    and for the law acting in both phases: all inside the unit circle. Without any feedback
    the offset's integrator and h are neutral (|λ| = 1)."""
    from flexbiped.control.balance.loop_model import step_cycle_multipliers

    design = step_cycle_multipliers(GA, *PLANT, 1.0, 25.0, 0.8, 0.4,
                                    single={"law": "relax", "measure": "motor"},
                                    double={"measure": "motor"})
    assert np.abs(design).max() < 0.6
    both = step_cycle_multipliers(GA, *PLANT, 1.0, 25.0, 0.8, 0.4)
    assert np.abs(both).max() < 0.5
    off = step_cycle_multipliers(GA, *PLANT, 1.0, 25.0, 0.8, 0.4, single={"law": "off"},
                                 double={"law": "off"})
    assert np.abs(off).max() == pytest.approx(1.0, abs=1e-6)


def test_compiled_update_equals_the_reference():
    """The compiled twin (``dcm_kernel``) and the Python reference give the same state on
    the same random inputs — free, clamped, inactive, one axis off, jumps and shifts —
    and the walker's reference fill adds the offsets where ``LiveSample`` keeps them."""
    from flexbiped.control.balance.dcm_kernel import fill_reference

    rng = np.random.default_rng(3)
    clamps = 0
    a = DcmStabilizer(W, 1.0, 25.0, DT, 0.15, compiled=True)
    b = DcmStabilizer(W, 1.0, 25.0, DT, 0.15, compiled=False)
    for i in range(3000):
        dev = tuple(rng.normal(0.0, 0.05, 2))
        p_ref = tuple(rng.normal(0.0, 0.05, 2))
        box = (-0.06, 0.08, -0.04, 0.04) if i % 3 else (0.1, -0.1, -0.04, 0.04)
        active, axes = bool(i % 5), (True, bool(i % 2))
        a.update(dev, p_ref, box, active, axes)
        b.update(dev, p_ref, box, active, axes)
        np.testing.assert_allclose(a._s, b._s, rtol=0, atol=1e-12)
        clamps += int(a.clamped.sum())
        if i % 500 == 7:
            for s in (a, b):
                s.jump(0, 0.01, -0.02)
                s.shift(1, -0.005, 0.03)
    np.testing.assert_allclose(a._s, b._s, rtol=0, atol=1e-12)
    np.testing.assert_allclose(a._f, b._f, rtol=0, atol=1e-12)
    assert 0 < clamps < 2 * 3000
    buf, row = np.zeros(25), rng.normal(size=27)
    fill_reference(buf, row, a._s)
    want = np.concatenate([row[0:21], row[23:27]])
    for r, cols in enumerate(((3, 4), (9, 10), (15, 16), (21, 22), (23, 24))):
        want[list(cols)] += a._s[r]
    np.testing.assert_array_equal(buf, want)


def test_cog_law_growth_separates_the_gain_sets():
    """The walker's test for the reaction force in double support: the COG law alone on the
    pendulum plant is stable for the gravity-aware and robust sets and has a real unstable
    pole for eq. (29) — checked here against the characteristic polynomial written out
    (two-mass plant with the pendulum term, eq. 22 with the reaction force)."""
    from flexbiped.control.balance.loop_model import cog_law_growth

    M, K, D, ell, g = 30.0, 1200.0, 30.0, 0.5, 9.81
    ga = gravity_aware_design(M, K, ell)
    pa = paper_design(M, K).gains
    assert cog_law_growth(ga, M, K, D, ell, 0.56, g) < -1.0
    assert cog_law_growth(CogGains(2500.0, 100.0, 0.0), M, K, D, ell, 0.56, g) < 0.0
    grow = cog_law_growth(pa, M, K, D, ell, 0.56, g)
    # independent truth: x_m'' = −k_gp x_m − k_gv x_m' + K_r K_g (x_l − x_m),
    # M x_l'' = K_g (x_m − x_l) + D_g (x_m' − x_l') + (M g/ℓ) x_m
    kp, kv, kr = pa.k_gp, pa.k_gv, pa.K_r
    A = np.array([[0, 1, 0, 0], [-kp - kr * K, -kv, kr * K, 0], [0, 0, 0, 1],
                  [(K + M * g / ell) / M, D / M, -K / M, -D / M]])
    assert grow == pytest.approx(np.linalg.eigvals(A).real.max(), abs=1e-6)
    assert 0.5 < grow < 2.0


def test_double_support_reaction_is_the_single_support_law_without_feed_forward():
    """``double_support_reaction`` (the stabilizer's reaction force in double support): on a
    double-support plant as stiff as one ankle, the loop is the single-support loop without the
    pendulum inverse — and without it the double-support loop has no K_r term at all (its
    matrix does not change with K_r)."""
    from dataclasses import replace

    from flexbiped.control.balance.loop_model import combined_loop_matrix

    kw = {"law": "measured", "measure": "held", "delay": 0.001}
    ds = combined_loop_matrix(GA, *PLANT, 1.0, 25.0, phase="double",
                              double_support_reaction=True, **kw)
    ss = combined_loop_matrix(GA, *PLANT, 1.0, 25.0, phase="single", feedforward=False, **kw)
    np.testing.assert_array_equal(ds, ss)
    off = combined_loop_matrix(GA, *PLANT, 1.0, 25.0, phase="double", **kw)
    off_kr = combined_loop_matrix(replace(GA, K_r=2 * GA.K_r), *PLANT, 1.0, 25.0,
                                  phase="double", **kw)
    np.testing.assert_array_equal(off, off_kr)
    assert not np.array_equal(ds, off)
