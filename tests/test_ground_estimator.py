"""GroundEstimator on synthetic beams: a known lean Δq(t) plus known ground h(x_b) under the
beams (ramps, steps, a re-rooting onto a step, bumps); the truth is the lean, l Δq. The ankle
load torque is k Δq with the hinge's k = 650 N m/rad while the estimator starts from the
belief's 447 (as on the simulated robot)."""

import math

import numpy as np
import pytest

from flexbiped.control.estimation.ground import GroundEstimator

DT = 0.001
T = np.arange(0.0, 6.0, DT)
STEP, PERIOD = 0.25, 1.2  # the paper's gait: 0.25 m every 1.2 s
SOLE = STEP * np.floor(T / PERIOD)  # the support sole's x, world [m]
LEVER = 0.40 + STEP * (T / PERIOD - np.floor(T / PERIOD))  # beams ahead of the sole [m]
X_B = SOLE + LEVER  # the beams' spots, world [m]
LEAN = 0.002 + 0.004 * np.sin(2 * math.pi * 1.0 * T)  # static + 1 Hz ringing [rad]
K_HINGE = 650.0
TAU = K_HINGE * LEAN  # the support ankle's load torque [N m]


def _run(ground, tau=None, noise=25e-6, seed=0, z_error=0.0, with_x=False):
    """Walk over ``ground(x)`` (world heights [m], one callable or one per beam): the beams
    read r_i = l Δq + ground(x_b) − ground(sole) (+ noise); at each re-rooting the estimator
    is told the landed sole's height (off by ``z_error``, as a lean would make the rigid
    kinematics; with ``with_x`` also where it landed, so the map can be used). Returns
    r − ĥ − l Δq per beam (the error left in eqs. 3–4's numerator), the raw error and the
    estimator."""
    rng = np.random.default_rng(seed)
    est = GroundEstimator(DT, k_theta=447.0)
    beams = ground if isinstance(ground, tuple) else (ground, ground)
    base = beams[0](SOLE)
    raw = np.vstack([g(X_B) - base for g in beams])
    out = np.empty((2, len(T)))
    for k, t in enumerate(T):
        if k and SOLE[k] != SOLE[k - 1]:
            est.reroot(t, float(base[k] - base[k - 1]) + z_error, STEP if with_x else None)
        r = LEVER[k] * LEAN[k] + raw[:, k] + noise * rng.standard_normal(2)
        hl, hr = est.update(t, (r[0], r[1]), LEVER[k], None if tau is None else tau[k])
        out[:, k] = r - (hl, hr) - LEVER[k] * LEAN[k]
    return out, raw, est


def _step(height, at):
    return lambda x: np.where(np.asarray(x) >= at, height, 0.0)


def test_flat_floor_without_reference_changes_nothing():
    err, _, est = _run(lambda x: np.zeros_like(x))
    assert est.edges == 0 and np.max(np.abs(err)) < 1.5e-4  # the noise only


@pytest.mark.parametrize("height", [0.02, -0.02, 0.01])
def test_step_edge_is_re_referenced_not_read_as_lean(height):
    """A step at x = 1.6 (the beams cross it at t ≈ 3.2 s, the feet never reach it):
    uncorrected it reads as a lean of h/l for the rest of the run; the estimator's error stays
    at the noise (one edge per beam)."""
    err, raw, est = _run(_step(height, 1.6))
    assert est.edges == 2
    assert np.max(np.abs(raw)) == pytest.approx(abs(height))
    assert np.max(np.abs(err)) < 3e-4


def test_re_rooting_onto_the_step_is_absorbed():
    """The beams cross the edge at x = 0.95 at t ≈ 1.9 s (an edge each); at t = 4.8 s the
    support sole re-roots at x = 1.0, on the step: the prediction drops by H and ``reroot``
    hands the landed sole's height; the ground under the beams relative to the sole is 0
    again, the error stays at the noise (and the re-rooting is no edge)."""
    H = 0.02
    err, raw, est = _run(_step(H, 0.95))
    assert est.edges == 2
    assert np.max(np.abs(raw[:, T > 4.81])) < 1e-12 and np.max(np.abs(raw)) == H
    assert np.max(np.abs(err)) < 3e-4


def test_re_rooting_takes_the_landed_height_from_the_map():
    """As above, but the rigid kinematics misplace every landed sole by 8 mm (a lean of
    32 mrad over the 0.25 m step): told only that, the estimator reads 8 mm of false ground
    after each re-rooting; told where the foot landed, it takes the height from what the beams
    saw there (the step's 2 cm at the re-rooting onto it) and the error stays small — after the
    first landing, which the beams (0.4 m ahead at the start) never saw: its 8 mm last one
    step, the next re-rooting, from the map, takes them back."""
    H = 0.02
    err0, _, _ = _run(_step(H, 0.95), z_error=0.008)
    assert np.max(np.abs(err0[:, T > 4.9])) > 0.03  # five re-rootings' worth of false ground
    err, _, est = _run(_step(H, 0.95), z_error=0.008, with_x=True)
    assert est.z_landed == pytest.approx(H, abs=1e-3)  # the last landing (4.8 s): onto the step
    first = (T > 1.25) & (T < 2.4)
    assert np.min(np.abs(err[:, first])) > 0.007
    assert np.max(np.abs(err[:, T > 2.45])) < 1e-3
    assert est.height_at(0.5) == pytest.approx(0.0, abs=1e-3)


def test_ramp_needs_the_torque_reference():
    """A 5° ramp from x = 1.3 under the beams (from t ≈ 3.8 s), the soles level: without the
    torque the error grows as the ramp (no edge); with it (0.3 N m of noise) the filter
    follows the ramp as a slope along the beams' travel and the error stays within a few mm."""
    sigma = math.tan(math.radians(5.0))

    def ramp(x):
        return sigma * np.clip(np.asarray(x) - 1.3, 0.0, None)
    err0, raw, _ = _run(ramp)
    assert np.max(np.abs(err0)) == pytest.approx(np.max(raw), rel=1e-2)  # untouched
    rng = np.random.default_rng(3)
    err, _, est = _run(ramp, tau=TAU + 0.3 * rng.standard_normal(len(T)))
    assert est.edges == 0
    late = T > 1.0
    rms = float(np.sqrt(np.mean(err[:, late] ** 2)))
    assert rms < 1.5e-3 and np.max(np.abs(err[:, late])) < 5e-3
    assert rms < 0.1 * float(np.sqrt(np.mean(raw ** 2)))


def test_the_hinge_stiffness_is_learnt():
    """Level ground: the filter starts from the belief's 447 N m/rad and learns the hinge's
    650 from the lean the torque and the beams share; the lean reaches eqs. (3)–(4) whole."""
    err, _, est = _run(lambda x: np.zeros_like(x), tau=TAU)
    assert est.stiffness == pytest.approx(K_HINGE, rel=0.03)
    assert float(np.sqrt(np.mean(err[:, T > 1.0] ** 2))) < 3e-4


def test_bumps_reach_the_estimate_bounded():
    """15 cm bumps of ±1 cm, opposite under the two beams (their mean is flat): no edge, and
    each beam's error stays within the bump height (the filter estimates the mean only)."""
    def bumps(x):
        return 0.01 * np.sin(2 * math.pi * np.asarray(x) / 0.15)
    err, _, est = _run((bumps, lambda x: -bumps(x)), tau=TAU)
    assert est.edges == 0 and np.max(np.abs(err)) <= 0.0105


def test_corrected_readings_move_the_floor_back():
    est = GroundEstimator(DT)
    est.h = [0.02, -0.01]
    assert est.corrected((0.67, 0.70), (-1.0, -0.5)) == pytest.approx((0.69, 0.68))


def test_closed_loop_edges_mode_across_a_step():
    """The walk (gravity-aware, 4 steps) toward a 2 cm step at x = 0.765 m that the beams
    cross at ≈ 4.7 s while the feet stay on the level floor: eqs. (1)–(4) alone read the step
    as ≈ 22 mm of Δx_g; with ``controller.ground_estimator = "edges"`` the estimate stays
    within a few mm of the truth (measured: RMS 27 → 0.9 mm over 4.9–6.3 s)."""
    from flexbiped.params import Config, with_overrides
    from flexbiped.sim.walk import run_walk

    errors = {}
    for mode in ("off", "edges"):
        cfg = with_overrides(Config(), {"terrain": "step:0.02@0.765", "gait.steps": 4,
                                        "controller.ground_estimator": mode})
        cols, summary, _ = run_walk(cfg, "gravity-aware")
        t = cols["t"]
        w = (t > 4.9) & (t < 6.3)  # after the edge, before a foot reaches it
        assert summary["options"]["ground_estimator"] == mode
        assert summary["terrain"] == "step:0.02@0.765"
        errors[mode] = float(np.sqrt(np.mean((cols["dx_g_est"][w] - cols["dx_g_true"][w]) ** 2)))
    assert errors["off"] > 0.012
    assert errors["edges"] < 0.003


def test_touchdown_re_references_ground_the_zero_absorbed():
    """The beams stood on a 2 cm step while the zero was taken (the map reads it as 0); a
    foot landing there at its true +2 cm moves every height the beams hold by +2 cm; a
    landing within ``reref_min`` of the map, or where the beams never were, moves nothing."""
    est = GroundEstimator(DT, k_theta=447.0)
    for k in range(200):  # the beams advance from 0.40 to 0.60 m over ground they read as 0
        est.update(k * DT, (0.0, 0.0), 0.40 + 0.001 * k, None)
    assert est.height_at(0.5) == pytest.approx(0.0, abs=1e-12)
    assert est.touchdown(0.5, 0.003) == 0.0 and est.touchdown(0.9, 0.02) == 0.0
    assert est.touchdown(0.5, 0.02) == pytest.approx(0.02)
    assert est.height_at(0.45) == pytest.approx(0.02) and est.h == pytest.approx([0.02, 0.02])
    assert est.rereferences == 1
    # what the beams read next is now 2 cm of ground, not a lean
    hl, hr = est.update(0.2, (0.0, 0.0), 0.6, None)
    assert (hl, hr) == pytest.approx((0.02, 0.02))


def test_edge_between_tells_a_step_from_a_ramp():
    """The map's largest change across 4 cm: a 2 cm step reads its height (signed along the
    direction asked), a 5° ramp tan 5° × 4 cm ≈ 3.5 mm, where the beams never passed 0."""
    x = np.arange(0.0, 1.0, 0.005)
    g = GroundEstimator(0.001)
    g._map_x, g._map_h = list(x), list(np.where(x >= 0.5, 0.02, 0.0))
    assert g.edge_between(0.3, 0.8) == pytest.approx(0.02)
    assert g.edge_between(0.8, 0.3) == pytest.approx(-0.02)
    assert g.edge_between(0.0, 0.4) == 0.0
    g._map_h = list(np.tan(np.radians(5.0)) * x)
    assert g.edge_between(0.2, 0.8) == pytest.approx(np.tan(np.radians(5.0)) * 0.04, abs=5e-4)
    assert GroundEstimator(0.001).edge_between(0.0, 1.0) == 0.0


@pytest.mark.parametrize("edge", [0.5, 0.5125, 0.77])
def test_edge_at_finds_a_step_edge_to_the_map_spacing(edge):
    """A 2 cm step at ``edge`` on the map's 5 mm grid: edge_at puts it within 5 mm (the
    middle of the windows that read the full height, not the first of them, 2 cm short) and
    reads its height signed along the scan; a map without an edge: (NaN, 0)."""
    x = np.arange(0.0, 1.2, 0.005)
    g = GroundEstimator(0.001)
    g._map_x, g._map_h = list(x), list(np.where(x >= edge, 0.02, 0.0))
    at, h = g.edge_at(0.3, 1.0)
    assert abs(at - edge) <= 0.005 and h == pytest.approx(0.02)
    at, h = g.edge_at(1.0, 0.3)
    assert abs(at - edge) <= 0.005 and h == pytest.approx(-0.02)
    g._map_h = list(np.zeros_like(x))
    at, h = g.edge_at(0.3, 1.0)
    assert math.isnan(at) and h == 0.0


def test_plane_at_reads_a_ramp_and_refuses_a_step_edge():
    """Over a sole's 22 cm: a 5° ramp with ±1 mm map noise fits (slope within 0.01, height
    at the middle within 1 mm); a 2 cm step inside the span is no plane (residual ≈ 1 cm)
    and neither is a map with gaps (under 80 % covered)."""
    rng = np.random.default_rng(3)
    x = np.arange(0.0, 1.2, 0.005)
    g = GroundEstimator(0.001)
    slope = np.tan(np.radians(5.0))
    g._map_x = list(x)
    g._map_h = list(slope * (x - 0.4) + rng.uniform(-0.001, 0.001, x.size))
    h, s = g.plane_at(0.6, 0.82)
    assert s == pytest.approx(slope, abs=0.01) and h == pytest.approx(slope * 0.31, abs=0.001)
    g._map_h = list(np.where(x >= 0.7, 0.02, 0.0))
    assert g.plane_at(0.6, 0.82) is None
    assert g.plane_at(0.2, 0.42) == pytest.approx((0.0, 0.0), abs=1e-12)
    g._map_x, g._map_h = list(x[::2]), list(np.zeros(x[::2].size))
    assert g.plane_at(0.2, 0.42) is None
