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


@pytest.mark.xfail(strict=True, reason="issue 15 item 3: with the default options the 0.6 s + "
                   "0.2 s gait falls (the load does not cross in double support; "
                   "pattern.lateral); gait.double_support_load makes it walk")
def test_fast_cadence_cell_walks():
    """The must-show at 0.6 s + 0.2 s × 0.25 m: today it falls at step 3 (stabilizer off) —
    strict xfail, so the day it walks this test reports it."""
    s = _walk(0.6, 0.2, 0.25)
    assert not s["fell"]
    assert s["travelled_distance"] >= 0.9 * s["planned_distance"]


#: The best options of issue 15 item 3 (``examples/cadence_grid.py``), at the 1 ms delay.
LOAD_LAW = {"gait.double_support_load": True, "gait.stiff_walking_double_support": True,
            "sim.sensor_delay": 0.001}


def _double_supports(cols):
    """(touchdown index, lift-off index, rear side, front side) of each walking double
    support of a walk log (the root is the rear foot until lift-off)."""
    ph, sup = cols["phase"], cols["support"]
    out, k0 = [], None
    for k in range(1, len(ph)):
        if ph[k] == "double" and ph[k - 1] == "single":
            k0 = k
        elif ph[k] == "single" and ph[k - 1] == "double" and k0 is not None:
            rear = sup[k - 1]
            out.append((k0, k, rear, "left" if rear == "right" else "right"))
    return out


def test_load_law_moves_the_weight_onto_the_front_foot():
    """At 0.6 s + 0.2 s × 0.25 m the front foot hovers through the double support by default
    (the rigid model puts it on the floor; the body leans back on the rear hinge and rolls on
    the rear sole), and the rear foot lifts off carrying the weight. With the load law
    (``FrontFoot.load_dz``) the front foot carries most of it by the lift-off. The truth is the
    simulator's bush forces (``right_fz``, ``left_fz``): the front foot's share of the two
    feet's load over the last 20 ms of each double support after the first step. Measured
    (1 ms delay): default 0.00, 0.08, then the fall at step 3; with the load law and the stiff
    walking double supports 0.55, 1.00, 1.00, 0.99."""
    from flexbiped.params import Config, with_overrides
    from flexbiped.sim.walk import run_walk

    def shares(over):
        o = {"gait.steps": 6, "gait.single_support": 0.6, "gait.double_support": 0.2,
             "gait.step_length": 0.25, "sim.sensor_delay": 0.001, **over}
        cols, s, _ = run_walk(with_overrides(Config(), o), "gravity-aware")
        out = []
        for _, k1, rear, front in _double_supports(cols)[1:]:
            f = float(np.mean(cols[front + "_fz"][k1 - 20:k1]))
            r = float(np.mean(cols[rear + "_fz"][k1 - 20:k1]))
            out.append(f / (f + r))
        return s, out

    s, off = shares({})
    assert s["fell"] and len(off) >= 2 and max(off) < 0.1
    s, on = shares(LOAD_LAW)
    assert not s["fell"] and len(on) == 4
    assert min(on) > 0.45 and float(np.mean(on)) > 0.75


def test_fast_cadence_cell_walks_with_the_load_law():
    """The must-show cell 0.6 s + 0.2 s × 0.25 m walks with the load law and stiff walking
    double supports (measured: travel 0.94, band RMS 6.0 mm; default options fall at
    step 3, ``test_fast_cadence_cell_walks``)."""
    s = _walk(0.6, 0.2, 0.25, **LOAD_LAW)
    assert not s["fell"]
    assert s["travelled_distance"] >= 0.9 * s["planned_distance"]


def test_cadence_options_are_off_by_default_and_reported():
    from flexbiped.params import Config
    g = Config().gait
    assert g.landing_lean == "off" and not g.double_support_load
    assert not g.stiff_walking_double_support and not g.swing_follows_lean
    assert not g.swing_momentum and g.swing_profile == "quintic"
    b = Config().balance
    assert not b.load_share_from_zmp_cmd and not b.adaptation_swing_momentum


# -- the swing leg's angular momentum (pattern.swing_momentum) ----------------------------

def _design_model():
    from flexbiped.model.biped import build_model
    from flexbiped.params import Config
    c = Config()
    return build_model(c.robot.as_designed(), c.sensors.laser, c.belief.z_g, c.sim.timestep)[1]


def test_swing_momentum_coefficients_match_a_body_by_body_sum():
    """A_x, A_z from ``mj_subtreeVel`` against an independent sum over the bodies of
    m (p − c) × v + R I Rᵀ ω (``mj_objectVelocity`` at each body's COM)."""
    import mujoco

    from flexbiped.pattern.swing_momentum import swing_momentum_coefficients
    m = _design_model()
    sm = swing_momentum_coefficients(m)
    assert sm.mass == pytest.approx(35.0, rel=1e-6)
    d = mujoco.MjData(m)
    mujoco.mj_resetDataKeyframe(m, d, 0)
    mujoco.mj_forward(m, d)
    site = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, "left_sole")
    jp, jr = np.zeros((3, m.nv)), np.zeros((3, m.nv))
    mujoco.mj_jacSite(m, d, jp, jr, site)
    from flexbiped.model.names import LEG_JOINTS
    dofs = [m.jnt_dofadr[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, f"left_{j}")]
            for j in LEG_JOINTS]
    J = np.vstack([jp[:, dofs], jr[:, dofs]])
    for axis, want in ((0, sm.a_x), (2, sm.a_z)):
        v = np.zeros(6)
        v[axis] = 1.0
        d.qvel[:] = 0.0
        d.qvel[dofs] = np.linalg.solve(J, v)
        mujoco.mj_forward(m, d)
        c = d.subtree_com[1]
        L = np.zeros(3)
        vel = np.zeros(6)
        for b in range(1, m.nbody):
            mujoco.mj_objectVelocity(m, d, mujoco.mjtObj.mjOBJ_BODY, b, vel, 0)
            w, v_com = vel[:3], vel[3:]  # world orientation, at the body's COM (xipos)
            R = d.ximat[b].reshape(3, 3)
            L += m.body_mass[b] * np.cross(d.xipos[b] - c, v_com) + R @ (
                m.body_inertia[b] * (R.T @ w))
        assert L[1] == pytest.approx(want, abs=1e-6)
    assert -2.5 < sm.a_x < -1.0  # a 7 kg leg swinging below a 0.56 m COM


def test_particular_solution_solves_the_forced_lipm():
    """c_p − c̈_p/ω² = d for a degree-6 d (the lift's z̈ has that degree)."""
    from flexbiped.pattern.swing_momentum import particular_solution
    P = np.polynomial.polynomial
    d = np.array([0.01, -0.2, 0.5, 1.0, -3.0, 2.0, 0.7])
    cp = particular_solution(tuple(d), W)
    np.testing.assert_allclose(P.polysub(cp, P.polyder(cp, 2) / W**2)[:len(d)], d,
                               atol=1e-12)


@pytest.mark.parametrize("ss,ds,length", [(0.8, 0.4, 0.25), (0.6, 0.2, 0.35)])
def test_swing_momentum_pattern_keeps_the_total_zmp_on_the_ankle(ss, ds, length):
    """With the model, the COG's LIPM ZMP (eq. 30) sits d = L̇_y/(M g) off the ankle (the
    swing leg's share) and the pattern's total ZMP (its ``zmp``) on it; C² throughout."""
    from flexbiped.pattern.swing_momentum import SwingMomentum
    sm = SwingMomentum(-1.776, -0.542, 35.0)
    gait = GaitParams(steps=6, single_support=ss, double_support=ds, step_length=length)
    p = WalkingPattern(gait, swing_momentum=sm)
    t = np.arange(0.0, p.duration, 0.0005)
    rows, idx = p.sample_many(t)
    single = np.array([p.phases[i].kind == "single" for i in idx])
    np.testing.assert_allclose(rows[single, 21], rows[single, 18], atol=1e-9)
    cog_zmp = rows[:, 3] - 0.56 / 9.81 * rows[:, 15]
    shift = np.abs(cog_zmp[single] - rows[single, 18]).max()
    # the peak of |A_x ẍ_f| / (M g), ẍ_f of the 2L rest-to-rest swing (5.77·2L/T_s²)
    assert shift == pytest.approx(1.776 * 5.7735 * 2 * length / ss**2 / (35 * 9.81), rel=0.3)
    assert np.abs(np.diff(rows[:, 15])).max() < 0.02  # no acceleration jump (C²)
    plain = WalkingPattern(gait)
    assert plain.duration == p.duration and plain.planned_distance == p.planned_distance


def test_closing_step_ends_with_the_feet_side_by_side():
    """``gait.closing_step``: the last landing beside the previous footprint; the walk ends at
    rest midway between them (same x), the other landings as the regular gait."""
    from flexbiped.pattern.walking_pattern import regular_landings
    plain = GaitParams(steps=5, step_length=0.3)
    close = GaitParams(steps=5, step_length=0.3, closing_step=True)
    a, b = regular_landings(plain), regular_landings(close)
    assert a[:-1] == b[:-1]
    assert b[-1] == (b[-2][0], -b[-2][1])
    p = WalkingPattern(close)
    assert p.planned_distance == pytest.approx(b[-2][0])
    end = p.sample(p.duration)
    assert end.com_pos[0] == pytest.approx(b[-2][0], abs=1e-9)
    assert abs(end.com_vel[0]) < 1e-9 and abs(end.com_pos[1]) < 1e-9
    assert _zmp_margins(close) > 0.03


def test_agile_preset_walks_a_fast_long_cell():
    """``examples/configs/agile_walking.toml`` (the stabilizer without the lift-off hold, the
    load law, stiff walking double supports, the closing step, the front foot's lean bounded
    by the rear foot's load, the swing ankle's rate) walks 1.0 s steps (0.667 + 0.333) ×
    0.30 m, a cell the default options fall in at step 3 (grid of the README, measured:
    travel 0.959 of the plan; the preset's grid walks 22 of 25 cells)."""
    from pathlib import Path

    from flexbiped.params.config import load_config, with_overrides
    from flexbiped.sim.walk import run_walk

    preset = Path(__file__).parents[1] / "examples" / "configs" / "agile_walking.toml"
    cfg = with_overrides(load_config(preset), {
        "gait.steps": 10, "gait.single_support": 0.6667, "gait.double_support": 0.3333,
        "gait.step_length": 0.30})
    assert cfg.balance.dcm_feedback and not cfg.balance.lift_off_hold
    _, s, _ = run_walk(cfg, "gravity-aware")
    assert not s["fell"] and s["steps_completed"] == 10
    assert s["travelled_distance"] >= 0.9 * s["planned_distance"]


# -- the swing ankle's level target with its rate (gait.swing_level_rate) ------------------

def _level_vectors(theta: float) -> np.ndarray:
    """Kinematics rows whose level angle (``level_angles_from_row`` of rows 6–8, column 2)
    is pitch θ, roll 0."""
    v = np.zeros((9, 3))
    v[6, 2], v[7, 2], v[8, 2] = math.sin(theta), 0.0, math.cos(theta)
    return v


def test_swing_ankle_rate_removes_the_lag_of_eq_19():
    """Eq. (19), q̈ = K_p (q_cmd − q) − K_v q̇, follows a target moving at r with the lag
    (K_v / K_p) r (Table I's swing ankle: 62.5 ms). With the lead of
    ``control.balance.swing_ankle_rate`` on the target the same law follows it: integrated
    here on a double integrator (the ankle as the joint DOB makes it), the target a smooth
    swing-like sweep of 0.6 rad in 0.4 s (peak 2.25 rad/s, as at 0.4 s single supports)."""
    from flexbiped.control.balance.swing_ankle_rate import SwingAnkleRate

    kp, kv, dt = 1600.0, 100.0, 0.001
    T = 0.4

    def target(t):  # a quintic rest-to-rest sweep of 0.6 rad, then held
        u = min(max(t / T, 0.0), 1.0)
        return 0.6 * u ** 3 * (10 - 15 * u + 6 * u * u)

    def run(lead: bool) -> float:
        rate = SwingAnkleRate(kp, kv, dt)
        q = qd = 0.0
        worst = 0.0
        for k in range(int(0.6 / dt)):
            t = k * dt
            qc = target(t)
            off = rate.offset(_level_vectors(qc), "right", True) if lead else 0.0
            qdd = kp * (qc + off - q) - kv * qd
            qd += qdd * dt
            q += qd * dt
            worst = max(worst, abs(target(t + dt) - q))
        return worst

    lag, led = run(False), run(True)
    peak_rate = 0.6 * 1.875 / T  # the quintic's peak rate
    assert lag == pytest.approx(kv / kp * peak_rate, rel=0.25)  # the lag of eq. (19)
    assert led < 0.1 * lag  # with the lead: < 10 % of it


def test_swing_ankle_rate_restarts_at_a_root_switch_and_fades_on_the_floor():
    """A new root (the level target jumps with the new swing leg) is no rate; on the floor
    (``swinging`` false) the lead fades to zero within ~0.1 s."""
    from flexbiped.control.balance.swing_ankle_rate import SwingAnkleRate

    rate = SwingAnkleRate(1600.0, 100.0, 0.001)
    for k in range(200):  # 1 rad/s in single support
        off = rate.offset(_level_vectors(0.001 * k), "right", True)
    assert off == pytest.approx(100.0 / 1600.0, rel=0.05)
    assert rate.offset(_level_vectors(0.5), "left", True) == 0.0  # the jump: no spike
    for k in range(100):  # the same rate, but the foot on the floor
        off = rate.offset(_level_vectors(0.5 + 0.001 * k), "left", False)
    assert abs(off) < 0.01 * 100.0 / 1600.0


#: The agile preset without the gyro heading (odometry "auto", no pelvis hold): the tests that pin a
#: mechanism or a fall measured on it keep it.
HEADING_OFF = {"controller.odometry": "auto", "balance.heading_pelvis_on_support": False}


#: The agile preset (``examples/configs/agile_walking.toml``) on a cadence cell.
def _preset_walk(ss, ds, length, observer=None, **over):
    from pathlib import Path

    from flexbiped.params.config import load_config, with_overrides
    from flexbiped.sim.walk import run_walk

    preset = Path(__file__).parents[1] / "examples" / "configs" / "agile_walking.toml"
    cfg = with_overrides(load_config(preset), {
        "gait.steps": 10, "gait.single_support": ss, "gait.double_support": ds,
        "gait.step_length": length, **over})
    return run_walk(cfg, "gravity-aware", observer=observer)[1]


def test_rear_sole_rolls_less_when_the_front_foot_follows_the_hinge_only():
    """The failing cell's mechanism (``FrontFoot.lean_bound``), 0.30 m at 0.533 s + 0.267 s with
    the preset: following the whole measured lean down (the rear hinge's and the rear sole's
    roll), the front foot rolls the rear sole onto its heel in the late double supports.
    The truth: the rear (root) sole's pitch from the simulator in double support, heel down
    negative, over steps 2–4 (before either walk can fall). Measured: −60 mrad following the
    whole lean (the walk falls at step 7), −37 mrad with the lean bounded by the rear foot's
    load (the walk ends); over the whole walk −160 → −41 mrad. The roll that is left comes
    with the COG law acting through a root foot that is losing its load. (The preset as it
    was then: without ``balance.step_adaptation``, and without
    ``balance.load_share_from_zmp_cmd``: with it the whole-lean walk does not fall.)"""
    def rolls(on: bool):
        seen = []

        def obs(rig, k):
            c = rig.controller
            if c.ref is None or c.ref.phase != "double" or c.support is None:
                return
            R = rig.data.site_xmat[rig.truth.sole[c.support]]
            seen.append((k, -math.asin(max(-1.0, min(1.0, R[6])))))
        s = _preset_walk(0.5333, 0.2667, 0.30, obs, **{"balance.front_lean_by_root_load": on,
                                                       "balance.step_adaptation": False,
                                                       "gait.swing_momentum": False,
                                                       "balance.load_share_from_zmp_cmd":
                                                       False, **HEADING_OFF})
        ks = np.array([k for k, _ in seen])
        pitch = np.array([p for _, p in seen])
        return s, pitch[(ks > 2000) & (ks < 3800)]
    s_off, off = rolls(False)
    s_on, on = rolls(True)
    print(f"\nrear sole pitch in double support, steps 2-4 [mrad]: whole lean "
          f"{1e3 * off.min():.0f}, hinge only {1e3 * on.min():.0f}")
    assert s_off["fell"] and not s_on["fell"]
    assert off.min() < -0.05
    assert on.min() > 0.75 * off.min()


def test_agile_preset_walks_the_fast_long_cell():
    """0.30 m at 0.533 s + 0.267 s (0.375 m/s), 10 steps: fell at step 9 with the preset
    before them; with ``front_lean_by_root_load`` and ``swing_level_rate`` it walks
    (measured: travel 0.96, band RMS 5.6 mm; the preset's grid 22 of 25)."""
    s = _preset_walk(0.5333, 0.2667, 0.30)
    assert not s["fell"] and s["steps_completed"] == 10
    assert s["travelled_distance"] >= 0.9 * s["planned_distance"]


def test_agile_preset_adapts_its_steps_and_walks_0_30_m_at_the_fastest_cadence():
    """0.30 m at 0.4 s + 0.2 s (0.5 m/s), 10 steps: the preset without step adaptation falls
    at step 9; with it (``balance.step_adaptation``, in the preset) the
    load's DCM lag moves the landings: steps 3, 4, 6 and 8 are shortened by 3.3–6.1 cm (the
    load lags the plan, ``examples/cadence_grid.py``), steps 9 and 10 land 3.6 and 4.9 cm
    wider, never narrower than the plan's width (the crossover constraint; within 1 mm, the
    width is kept from the support foot's measured position). Measured: travel 0.95, band
    RMS 3.6 mm. (The preset as it was then, without ``gait.swing_momentum``: with it the
    cell walks, travel 0.97; and without ``balance.load_share_from_zmp_cmd``: with that but
    not the swing-momentum pattern the cell falls.)"""
    old = {"gait.swing_momentum": False, "balance.load_share_from_zmp_cmd": False,
           **HEADING_OFF}
    s = _preset_walk(0.4, 0.2, 0.30, **old)
    assert s["options"]["step_adaptation"]
    assert not s["fell"] and s["steps_completed"] == 10
    assert s["travelled_distance"] >= 0.9 * s["planned_distance"]
    planned = np.array(s["landings_planned"])
    landed = np.array(s["landings"])
    assert len(s["adaptations"]) > 0
    assert np.all(np.sign(landed[:, 1]) == np.sign(planned[:, 1]))
    assert np.all(np.abs(landed[:, 1]) >= np.abs(planned[:, 1]) - 0.001)
    assert np.abs(landed[:, 1]).max() > 0.1  # widened
    assert np.diff(landed[:9, 0]).min() < 0.27  # shortened (planned 0.30; 9, 10 close)
    s_off = _preset_walk(0.4, 0.2, 0.30, **{"balance.step_adaptation": False, **old})
    assert s_off["fell"]


def test_agile_preset_walks_the_fastest_cadence():
    """0.25 m at 0.4 s + 0.2 s (0.42 m/s), 10 steps: with the swing-momentum pattern and its
    consistent feed-forward (``gait.swing_momentum``, in the preset) it
    walks (measured: travel 0.966, band RMS 3.2 mm); without them the preset fell at step 7
    (step 6 without step adaptation either)."""
    s = _preset_walk(0.4, 0.2, 0.25)
    assert s["options"]["swing_momentum"]
    assert not s["fell"] and s["steps_completed"] == 10
    assert s["travelled_distance"] >= 0.9 * s["planned_distance"]
    s_off = _preset_walk(0.4, 0.2, 0.25, **{"gait.swing_momentum": False, **HEADING_OFF})
    assert s_off["fell"]


def test_agile_preset_walks_the_fastest_longest_cell():
    """0.35 m at 0.4 s + 0.2 s (0.58 m/s), 10 steps: with the gyro's heading
    (``controller.odometry = "imu"``, ``balance.heading_pelvis_on_support``, in the preset)
    it walks (measured: travel 0.994, heading 0.4° off, band RMS
    4.3 mm). Without them it fell at 8.86 s, in the final double support, travel 0.86
    (``HEADING_OFF``; the next test)."""
    s = _preset_walk(0.4, 0.2, 0.35)
    assert s["options"]["heading_pelvis_on_support"]
    assert not s["fell"] and s["steps_completed"] == 10
    assert s["travelled_distance"] >= 0.9 * s["planned_distance"]
    assert abs(s["heading_error_deg"]) < 3.0


def test_the_fastest_longest_cell_fell_because_the_feet_turn():
    """The cause of the fall at 0.4 s + 0.2 s × 0.35 m (``HEADING_OFF``): the support feet
    turn on their bushes, and on the straight gait the controller's frame keeps yaw 0
    (``controller.odometry = "auto"`` → ``plan``). The hip yaws held at zero land each swing
    foot at the pelvis's yaw, so the turn accumulates: the support foot turned by −2.5, +5.1,
    −2.4, +6.6, −4.1, −13.2° in single supports 5–10, the landed feet stood at +9.8, +14.2°,
    the heading ended 23.8° off and the lateral DCM error at touchdown grew from ≤ 1.1 cm
    (steps 1–5) to 8.4, 9.5, 16.5 cm: the step adaptation chased that drift out to the widest
    closing step. With the gyro's heading (``controller.odometry = "imu"``,
    ``control.heading``) the plan is turned into the measured frame and the hip-yaw rows
    land the swing foot on the plan's yaw: turns within single support ≤ 1.7°, the heading
    ends 1.0° off, no lateral step is adapted, and the cell walks (travel 0.998; the
    preset's grid 25 of 25). The truth: the summary's heading error (the sim's final pose
    against the plan). The gyro's heading alone, the pelvis still servoed to the world."""
    s = _preset_walk(0.4, 0.2, 0.35, **{"balance.heading_pelvis_on_support": False})
    assert not s["fell"] and s["steps_completed"] == 10
    assert s["travelled_distance"] >= 0.9 * s["planned_distance"]
    assert abs(s["heading_error_deg"]) < 3.0
    planned = np.array(s["landings_planned"])
    landed = np.array(s["landings"])
    assert np.abs(landed[:, 1] - planned[:, 1]).max() < 0.01  # no lateral adaptation
    s_plan = _preset_walk(0.4, 0.2, 0.35, **HEADING_OFF)  # the straight gait's frame: yaw 0
    assert s_plan["fell"] and abs(s_plan["heading_error_deg"]) > 10.0


def test_swing_momentum_feedforward_keeps_the_spring_unloaded():
    """The cause of the swing-momentum pattern's failure, and its fix
    (``pattern.swing_momentum.feedforward_terms``). The controller's pendulum inverse
    (``control.feedforward``) reads the COG's LIPM ZMP as spring load. The swing-momentum
    pattern puts that ZMP d off the ankle so that the spring carries nothing, and the
    inverse fed it as it is moves the motor side back by (M g/ℓ) d/(K_g + M g/ℓ). With the
    terms added, it puts the motor side on the pattern. The truth: the inverse of the
    linear plant, where the spring force K_g (x_m − x) is what the LIPM with the swing's ZMP
    shift leaves: with ℓ = z_g (so that the plain LIPM needs no spring force either) that is
    zero, x_m = x, ẋ_m = ẋ, ẍ_m = ẍ, to rounding."""
    from flexbiped.control.feedforward import PendulumInverse
    from flexbiped.pattern.swing_momentum import SwingMomentum, feedforward_terms
    M, K, g = 30.0, 1200.0, 9.81
    sm = SwingMomentum(-1.776, -0.542, 35.0)
    gait = GaitParams(steps=6, single_support=0.4, double_support=0.2, step_length=0.25)
    p = WalkingPattern(gait, g, swing_momentum=sm)
    rows, idx = p.sample_many(np.arange(0.0, p.duration, 0.001))
    inv = PendulumInverse(M, K, gait.z_g, g)  # ℓ = z_g: the plain LIPM loads no spring
    worst_fixed, worst_plain, worst_d = 0.0, 0.0, 0.0
    for r, i in zip(rows, idx, strict=True):
        if p.phases[i].kind != "single":
            continue
        da, dj, ds = feedforward_terms(r, g / gait.z_g, gait.z_g / g, K / M)
        x = r[3] - r[18]  # relative to the support ankle, as the controller's support frame
        xm, vm, am = inv.motor_side(x, r[9], r[15] + da, r[23] + dj, r[25] + ds)
        worst_fixed = max(worst_fixed, abs(xm - x), abs(vm - r[9]), abs(am - r[15]))
        xm0, _, _ = inv.motor_side(x, r[9], r[15], r[23], r[25])
        d = r[3] - gait.z_g / g * r[15] - r[21]
        worst_d = max(worst_d, abs(d))
        den = K + M * g / gait.z_g
        assert xm0 - x == pytest.approx(-(M * g / gait.z_g) * d / den, abs=1e-9)
        worst_plain = max(worst_plain, abs(xm0 - x))
    assert worst_fixed < 1e-9
    assert worst_d > 0.05  # the swing's shift at 0.4 s × 0.25 m (model: ≈ 93 mm peak)
    assert worst_plain > 0.015  # what the inverse asked of the spring without the terms
    plain = WalkingPattern(gait, g)  # the paper's pattern: no terms at all
    rows, idx = plain.sample_many(np.arange(0.0, plain.duration, 0.01))
    single = [plain.phases[i].kind == "single" for i in idx]
    terms = np.array([feedforward_terms(r, g / 0.5, gait.z_g / g, K / M)
                      for r in rows[single]])
    np.testing.assert_allclose(terms, 0.0, atol=1e-9)


def _touchdowns(cols) -> np.ndarray:
    """Indices of the first double-support period after each single support."""
    single = np.asarray(cols["phase"]) == "single"
    return np.where(single[:-1] & ~single[1:])[0] + 1


def test_swing_follows_lean_lands_without_a_jump_and_loads_sooner():
    """``gait.swing_follows_lean`` at 0.25 m, 0.4 s + 0.2 s with the preset: the swing's height
    target follows the rear hinge's backward lean down over the swing's second half, so it
    meets the double support's front-foot lowering (``front_foot_follows_lean``) without a
    jump, and the front sole takes its first 20 N sooner. The truth: the sim's contact forces.
    Measured at touchdowns 2–4: the target's jump −6.0 / −12.7 / −14.8 mm → −0.1 / −0.5 /
    0.0 mm; the first 20 N 63 / 61 / 108 ms → 25 / 21 / 85 ms after touchdown (the walk still
    falls: the cause is the swing leg's momentum, ``examples/cadence_grid.py``). The preset
    without ``gait.swing_momentum``, as it was then."""
    from pathlib import Path

    from flexbiped.params.config import load_config, with_overrides
    from flexbiped.sim.walk import run_walk

    preset = Path(__file__).parents[1] / "examples" / "configs" / "agile_walking.toml"

    def measure(on: bool):
        cfg = with_overrides(load_config(preset), {
            "gait.steps": 10, "gait.single_support": 0.4, "gait.double_support": 0.2,
            "gait.step_length": 0.25, "gait.swing_follows_lean": on,
            "gait.swing_momentum": False, **HEADING_OFF})
        cols, s, _ = run_walk(cfg, "gravity-aware")
        assert s["options"]["swing_follows_lean"] is on
        jumps, delays = [], []
        ph, t, z = np.asarray(cols["phase"]), cols["t"], cols["z_swing_cmd"]
        for i in _touchdowns(cols)[1:4]:
            front = "left" if cols["support"][i] == "right" else "right"
            j = i
            while cols[f"{front}_fz"][j] < 20.0 and ph[j] == "double":
                j += 1
            jumps.append(z[i] - z[i - 1])
            delays.append(t[j] - t[i])
        return np.array(jumps), np.array(delays)
    j_off, d_off = measure(False)
    j_on, d_on = measure(True)
    print(f"\ntarget jump at touchdown [mm]: {np.round(1e3 * j_off, 1)} -> "
          f"{np.round(1e3 * j_on, 1)}; first 20 N [ms]: {np.round(1e3 * d_off)} -> "
          f"{np.round(1e3 * d_on)}")
    assert np.all(j_off < -0.004)
    assert np.all(np.abs(j_on) < 0.002)
    assert d_on.mean() < d_off.mean() - 0.02


def test_swing_leg_momentum_puts_the_cop_behind_the_lipm_zmp_at_fast_cadence():
    """The cause of the lean at touchdown at 0.4 s + 0.2 s (preset, 0.25 m): in the second
    half of single support the true COP sits 50–76 mm behind the LIPM ZMP of the true COM,
    c − (z/(g + z̈)) c̈ (the swing leg's −L̇_y/(M g), ``pattern.swing_momentum``: ∝ L/T_s²),
    up to the heel edge (−80 mm), and the hinge leans back with it. The truth: the sim's COM
    and contact forces (c̈ by a Savitzky–Golay fit over 41 ms). Measured (steps 2–4, the most
    negative over τ = 0.75 … 1 of each single support): −56 / −78 / −75 mm, Δx_g at touchdown
    −12 / −21 / −22 mm; on the paper's gait (0.8 s + 0.4 s) −30 / −35 / −36 mm and
    −7 / −9 / −9 mm (4× the swing's acceleration, 2.2× the shift: the COP meets the heel).
    The preset without ``gait.swing_momentum`` (the LIPM pattern, whose COP this is)."""
    from pathlib import Path

    from scipy.signal import savgol_filter

    from flexbiped.params.config import load_config, with_overrides
    from flexbiped.sim.walk import run_walk

    preset = Path(__file__).parents[1] / "examples" / "configs" / "agile_walking.toml"

    def shift(ss, ds, steps):
        cfg = with_overrides(load_config(preset), {
            "gait.steps": steps, "gait.single_support": ss, "gait.double_support": ds,
            "gait.step_length": 0.25, "gait.swing_momentum": False, **HEADING_OFF})
        cols, _, _ = run_walk(cfg, "gravity-aware")
        t, x, z = cols["t"], cols["x_com_true"], cols["z_com_true"]
        dt = t[1] - t[0]
        xa = savgol_filter(x, 41, 3, deriv=2, delta=dt)
        za = savgol_filter(z, 41, 3, deriv=2, delta=dt)
        d = cols["x_cop_true"] - (x - z * xa / (9.81 + za))
        single = np.asarray(cols["phase"]) == "single"
        lo = np.where(~single[:-1] & single[1:])[0] + 1
        worst, lean = [], []
        for i0, i1 in zip(lo[1:4], _touchdowns(cols)[1:4], strict=True):
            n = i1 - i0
            worst.append(np.nanmin(d[i0 + int(0.75 * n):i1]))
            lean.append(cols["dx_g_true"][i1])
        return np.array(worst), np.array(lean)
    fast, lean_fast = shift(0.4, 0.2, 10)
    slow, lean_slow = shift(0.8, 0.4, 8)
    print(f"\nCOP - LIPM ZMP, late single support [mm]: 0.4 s {np.round(1e3 * fast)}, "
          f"0.8 s {np.round(1e3 * slow)}; dx_g at touchdown {np.round(1e3 * lean_fast)}, "
          f"{np.round(1e3 * lean_slow)}")
    assert np.all(fast < -0.05) and fast.mean() < 1.8 * slow.mean() < 0.0
    assert lean_fast.max() < -0.01 and lean_fast.mean() < 1.5 * lean_slow.mean()


# -- the swing's forward profile shaped by the sole (gait.swing_profile) -------------------

def test_sole_margin_profile_splits_the_swing_acceleration_by_the_rooms():
    """``pattern.swing_profile``: rest to rest (position 0 → 1, zero velocity and
    acceleration at both ends), monotonic, and its peak acceleration and deceleration in
    the ratio of the COP's rooms toe-ward and heel-ward (the default sole: 100 and 60 mm
    with the 20 mm margin). The deceleration 25 % below the quintic's 5.77 (4.33), the
    acceleration above it (7.22); equal rooms give the symmetric minimax (within 3 % of the
    quintic). Scaled to a phase it moves p0 → p1 in T."""
    from flexbiped.params import Config
    from flexbiped.pattern.polynomials import poly_eval
    from flexbiped.pattern.swing_profile import scaled_profile, sole_margin_profile, sole_rooms
    P = np.polynomial.polynomial
    toe, heel = sole_rooms(Config().robot.as_designed(), 0.02)
    assert (toe, heel) == pytest.approx((0.10, 0.06))
    c = sole_margin_profile(toe, heel)
    s = np.linspace(0.0, 1.0, 4001)
    p, v, a = (P.polyval(s, P.polyder(c, n)) for n in (0, 1, 2))
    assert p[0] == pytest.approx(0.0, abs=1e-12) and p[-1] == pytest.approx(1.0, abs=1e-9)
    for end in (0, -1):
        assert abs(v[end]) < 1e-9 and abs(a[end]) < 1e-9
    assert v.min() > -1e-9
    assert a.max() / toe == pytest.approx(-a.min() / heel, rel=0.01)  # both rooms alike
    assert -a.min() == pytest.approx(4.33, abs=0.05)
    assert -a.min() < 0.8 * 10 * math.sqrt(3) / 3  # the quintic's peak: 5.774
    sym = sole_margin_profile(1.0, 1.0)
    a_sym = P.polyval(s, P.polyder(sym, 2))
    assert a_sym.max() == pytest.approx(-a_sym.min(), rel=0.01)
    assert a_sym.max() == pytest.approx(5.774, rel=0.03)
    k = scaled_profile(c, 0.4, 0.1, 0.6)
    assert poly_eval(k, 0.0)[0] == pytest.approx(0.1)
    assert poly_eval(k, 0.4) == pytest.approx((0.6, 0.0, 0.0), abs=1e-9)
    with pytest.raises(ValueError):
        sole_margin_profile(0.1, 0.0)
