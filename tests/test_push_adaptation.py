"""Step adaptation with the swing leg's momentum (issue 15).

The truth the closed form is checked against: the DCM of the LIPM with the ZMP pinned at the
sole's edge, integrated numerically with the swing foot's ZMP shift d = A_x ẍ_f / (M g) of
the commanded quintic (``pattern.swing_momentum``).
"""

import math

import numpy as np
import pytest

from flexbiped.control.balance.step_adaptation import StepAdapter, exp_weighted, swing_terms
from flexbiped.params import BalanceParams
from flexbiped.pattern.polynomials import poly_eval, quintic

W = math.sqrt(9.81 / 0.56)
#: A_x / (M g) of the default robot [s²] (A_x = −1.78 kg m, M = 35 kg; pattern.swing_momentum)
A = -1.78 / (35.0 * 9.81)


def _touchdown_dcm_shift(tau: float, dev: tuple, target: float) -> float:
    """δξ(τ) of ξ̇ = ω (ξ − p − d) from the swing's d alone (p fixed), by Euler steps of 10 µs,
    the foot moved from its departure ``dev`` (x, ẋ, ẍ) to ``target`` at rest."""
    c = quintic(tau, dev, (target, 0.0, 0.0))
    dt, xi = 1e-5, 0.0
    for i in range(int(round(tau / dt))):
        d = A * poly_eval(c, (i + 0.5) * dt)[2]
        xi += dt * W * (xi - d)
    return xi


@pytest.mark.parametrize("tau,dev", [(0.47, (0.0, 0.0, 0.0)), (0.37, (0.02, -0.3, -2.0)),
                                     (0.2, (-0.01, 0.5, 3.0))])
def test_swing_terms_match_the_integrated_lipm(tau, dev):
    c0, kappa = swing_terms(A, W, tau, dev)
    for target in (0.0, -0.1):
        assert c0 + kappa * target == pytest.approx(_touchdown_dcm_shift(tau, dev, target),
                                                    abs=2e-5)


def test_kappa_runs_from_the_instant_limit_to_a_quarter():
    """κ → ω² |A_x|/(M g) (1 + O(ωτ)) as τ → 0 (the foot's whole momentum at once); 0.26 at
    τ = 0.47 s (the first adaptation of the traced push); below 1 over a swing of 0.8 s."""
    assert swing_terms(A, W, 0.01, (0.0, 0.0, 0.0))[1] == pytest.approx(W * W * -A, rel=0.03)
    assert swing_terms(A, W, 0.47, (0.0, 0.0, 0.0))[1] == pytest.approx(0.26, abs=0.005)
    ks = [swing_terms(A, W, t, (0.0, 0.0, 0.0))[1] for t in np.linspace(0.01, 0.8, 40)]
    assert all(0.0 < k < 1.0 for k in ks)


def test_exp_weighted_integrates_a_polynomial():
    c = (0.3, -1.0, 2.0, 0.5)  # g = 0.3 − s + 2 s² + 0.5 s³
    tau = 0.6
    P = np.polynomial.polynomial
    ders = [c]
    for _ in range(3):
        ders.append(tuple(P.polyder(ders[-1])))
    at0 = tuple(float(P.polyval(0.0, d)) for d in ders)
    at1 = tuple(float(P.polyval(tau, d)) for d in ders)
    s = np.linspace(0.0, tau, 200001)
    ref = np.trapezoid(np.exp(W * (tau - s)) * P.polyval(s, c), s)
    assert exp_weighted(at0, at1, W, tau) == pytest.approx(ref, rel=1e-8)


def test_propose_solves_for_the_landing_that_pays_for_the_braking():
    """With (c₀, κ) the x target moves by (e(T) + c₀)/(1 − κ); without, by e(T)."""
    p = BalanceParams(dcm_feedback=True, step_adaptation=True, max_adaptation=0.5)
    a = StepAdapter(p, W)
    room = (-0.02, 0.02, -0.05, 0.05)
    args = (0.4, (-0.05, 0.0), room, (0.375, -0.08), (0.375, -0.08), (0.375, -0.08),
            (0.125, 0.08), -1.0)
    e = a.predicted_error((-0.05, 0.0), room, 0.4)[0]
    plain = a.propose(*args)
    c0, kappa = -0.01, 0.25
    with_swing = a.propose(*args, None, (c0, kappa))
    assert plain[0] == pytest.approx(0.375 + e)
    assert with_swing[0] == pytest.approx(0.375 + (e + c0) / (1.0 - kappa))
    assert with_swing[1] == plain[1]


#: The agile preset without the gyro heading (odometry "auto", no pelvis hold).
HEADING_OFF = {"controller.odometry": "auto", "balance.heading_pelvis_on_support": False}


def _preset_push(impulse: float, **over):
    """(columns, summary) of the agile preset's 4-step walk pushed backward for 0.2 s early
    in single support (``examples/push_table.py``'s cell: 3.5 s, step 2's single support
    3.4–4.2 s, its double support 4.2–4.6 s)."""
    from pathlib import Path

    from flexbiped.params.config import load_config, with_overrides
    from flexbiped.sim.walk import run_walk

    preset = Path(__file__).parents[1] / "examples" / "configs" / "agile_walking.toml"
    cfg = with_overrides(load_config(preset), {
        "gait.steps": 4, "push_at": 3.5, "walk_push_duration": 0.2,
        "walk_push_force": -impulse / 0.2, "walk_push_direction": "x", **over})
    cols, s, _ = run_walk(cfg, "gravity-aware")
    return cols, s


def _true_dcm_and_front_heel(cols, t: float) -> tuple[float, float]:
    """The sim's true DCM x (COM + its velocity / ω) and the front (right) sole's heel edge
    x [m] at time t (the lift-off of step 2's double support)."""
    from flexbiped.params import Config

    r = Config().robot.as_designed()
    tt, x = np.asarray(cols["t"]), np.asarray(cols["x_com_true"])
    k = int(np.argmin(abs(tt - t)))
    v = (x[k + 5] - x[k - 5]) / (tt[k + 5] - tt[k - 5])
    return x[k] + v / W, float(np.asarray(cols["right_x"])[k]) - r.heel_length


@pytest.mark.slow
def test_load_share_from_the_stabilizers_zmp_saves_the_early_backward_push():
    """The preset's missing push cell (README, issue 15): 10 N s backward early in single
    support. Step adaptation shortens step 2 to ≈ 0.21 m, and at its touchdown the true DCM
    is behind the rear ankle. With the load law on the plan's schedule the front foot takes
    the weight anyway, the COP moves ahead of the DCM, and the rear foot lifts off with the
    DCM behind the front sole's heel: the robot falls backward. With the share from the
    stabilizer's ZMP (``balance.load_share_from_zmp_cmd``) the DCM is over the front sole at
    the lift-off and the walk goes on."""
    cols_off, off = _preset_push(10.0, **{"balance.load_share_from_zmp_cmd": False,
                                          **HEADING_OFF})
    cols_on, on = _preset_push(10.0, **HEADING_OFF)
    assert on["options"]["load_share_from_zmp_cmd"]
    assert off["fell"] and not on["fell"], (off["fall_reason"], on["fall_reason"])
    assert on["travelled_distance"] > 0.9 * on["planned_distance"]  # measured 0.93
    xi, heel = _true_dcm_and_front_heel(cols_off, 4.6)
    assert xi < heel - 0.01  # measured: 0.105 against 0.133 m
    xi, heel = _true_dcm_and_front_heel(cols_on, 4.6)
    assert xi > heel  # measured: 0.147 against 0.136 m


@pytest.mark.slow
def test_pelvis_held_on_the_support_foot_keeps_it_from_turning_after_a_push():
    """10 N s backward early in single support with the gyro's heading
    (``controller.odometry = "imu"``). With the pelvis yaw servoed to the
    world through the support hip yaw, the next support foot (right, 4.6–5.4 s) turns on its
    bushes from +2.4 to +20.9° (+41° at most: the servo's reaction turns the foot further
    while the load is on its edge) and the robot falls (6.11 s). Held to the support foot
    (``balance.heading_pelvis_on_support``, in the preset) the walk goes on with the heading
    0.04° off. The truth: the sim's fall and final pose."""
    _, off = _preset_push(10.0, **{"balance.heading_pelvis_on_support": False})
    _, on = _preset_push(10.0)
    assert on["options"]["heading_pelvis_on_support"]
    assert off["fell"] and not on["fell"], (off["fall_reason"], on["fall_reason"])
    assert abs(on["heading_error_deg"]) < 2.0 < abs(off["heading_error_deg"])
