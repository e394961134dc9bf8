"""Short real closed-loop runs (each run once per module): a 2-step walk under the gravity-aware
gains (issue 5), the same with 20 % laser dropout (issue 8), the Fig. 3 identification of
eq. (5) (issue 4/3), and bit-exact reruns (issue 8).

Judged against the pattern (planned distance), the simulator's ground truth (true
deflection, beams), eq. (5) and the bytes of the CSV files.
"""

import numpy as np
import pytest

from flexbiped.log import write_csv
from flexbiped.log.layouts import WALK_COLUMNS
from flexbiped.params import Config
from flexbiped.sim.identify import run_identification
from flexbiped.sim.push import run_push
from flexbiped.sim.walk import run_walk


def _cfg(**sections):
    cfg = Config()
    upd = {name: getattr(cfg, name).model_copy(update=vals) for name, vals in sections.items()}
    return cfg.model_copy(update=upd)


def _walk_cfg(dropout=0.0):
    cfg = _cfg(gait={"steps": 2})
    laser = cfg.sensors.laser.model_copy(update={"dropout": dropout})
    return cfg.model_copy(update={"sensors": cfg.sensors.model_copy(update={"laser": laser})})


@pytest.fixture(scope="module")
def walk():
    return run_walk(_walk_cfg(), "gravity-aware")


@pytest.fixture(scope="module")
def walk_dropout():
    return run_walk(_walk_cfg(0.2), "gravity-aware")


def test_two_step_walk_gravity_aware(walk):
    cols, s, pattern = walk
    m = s["metrics"]
    err = cols["dx_g_est"] - cols["dx_g_true"]
    walking = (cols["t"] >= s["settle_time"]) & (cols["t"] <= s["settle_time"]
                                                  + s["pattern_duration"])
    rms = float(np.sqrt(np.mean(err[walking] ** 2)))
    print(f"\nwalk 2 steps gravity-aware: travelled {s['travelled_distance']:.4f} of "
          f"{s['planned_distance']:.4f} m; estimator RMS error {rms * 1e3:.3f} mm; "
          f"band RMS {m['dx_g_true_band_rms_m'] * 1e3:.2f} mm; min COP margin "
          f"{m['min_cop_margin_m'] * 1e3:.1f} mm, on an edge {m['cop_on_edge_fraction']:.0%}")
    assert not s["fell"] and s["fall_time"] is None
    assert s["steps_completed"] == 2
    # the plan: the last two footprints' midpoint, 0.125 + 0.25 / 2 (first step, one step)
    assert pattern.planned_distance == pytest.approx(0.25)
    assert s["travelled_distance"] == pytest.approx(s["planned_distance"], rel=0.10)
    assert not np.any(cols["beam_hit_other"])
    assert m["beam_hit_other_periods"] == 0
    assert rms < 2e-3
    assert set(WALK_COLUMNS) <= set(cols)
    # the log covers settle + pattern + 1 s at 1 ms, with t from 0
    n = round((s["settle_time"] + s["pattern_duration"] + 1.0) / 0.001)
    assert len(cols["t"]) == n and cols["t"][0] == 0.0
    assert np.all(cols["laser_valid"])
    # The COP of unilateral contact forces lies in the hull of its contact points (the bushes):
    # never outside (margin ≥ 0 up to rounding), on an edge only while a foot rocks on two bushes.
    margin = cols["cop_margin"][np.isfinite(cols["cop_margin"])]
    assert margin.min() > -1e-9 and m["min_cop_margin_m"] > -1e-9
    assert 0 <= m["cop_on_edge_fraction"] < 0.3
    assert np.all(cols["pelvis_z"] > 0.5)


def test_walk_with_laser_dropout(walk_dropout):
    cols, s, _ = walk_dropout
    valid = float(np.mean(cols["laser_valid"]))
    print(f"\nwalk 20 % dropout: fell={s['fell']}, laser_valid {valid:.3f}, travelled "
          f"{s['travelled_distance']:.4f} m")
    assert not s["fell"]
    assert valid < 1.0
    # each of the two beams loses ~20 % of its readings: (1 − 0.2)² ≈ 0.64 of the periods
    # have both; anything far from that means the dropout is not applied at its rate
    assert 0.5 < valid < 0.9
    assert s["metrics"]["laser_valid_fraction"] == pytest.approx(valid)
    assert s["travelled_distance"] == pytest.approx(s["planned_distance"], rel=0.10)
    for k in ("x_g", "dx_g_est", "tau_max"):
        assert np.all(np.isfinite(cols[k])), k


def test_identification_recovers_eq5():
    _, s, fits = run_identification(Config())
    print(f"\nidentify: K_g = {s['K_g']:.1f} N/m, D_g = {s['D_g']:.2f} N s/m, ζ = "
          f"{s['zeta']:.4f} (true deviation: K_g = {s['true']['K_g']:.1f}, D_g = "
          f"{s['true']['D_g']:.2f})")
    assert not s["fell"]
    assert s["M_g"] == 30.0
    assert s["K_g"] == pytest.approx(1200.0, rel=0.10)
    assert s["D_g"] == pytest.approx(30.0, rel=0.30)
    # eq. (5) relations: ω_n = √(K/M), ζ = D / (2 √(K M))
    assert s["omega_n"] == pytest.approx(np.sqrt(s["K_g"] / 30.0), rel=1e-6)
    assert s["zeta"] == pytest.approx(s["D_g"] / (2 * np.sqrt(s["K_g"] * 30.0)), rel=1e-6)
    # the estimate and the truth agree
    assert s["true"]["K_g"] == pytest.approx(s["K_g"], rel=0.05)


# --------------------------------------------------------------------------- determinism

def _push_cfg(seed=0, noise=0.0, dropout=0.0):
    cfg = _cfg(push={"settle_time": 1.0, "duration": 1.0}, sim={"seed": seed})
    laser = cfg.sensors.laser.model_copy(update={"noise": noise, "dropout": dropout})
    return cfg.model_copy(update={"sensors": cfg.sensors.model_copy(update={"laser": laser})})


def _push_bytes(tmp_path, name, cfg):
    cols, _ = run_push(cfg, "gravity-aware")
    path = write_csv(tmp_path / f"{name}.csv", cols)
    return path.read_bytes()


def test_same_push_twice_is_byte_identical(tmp_path):
    a = _push_bytes(tmp_path, "a", _push_cfg())
    b = _push_bytes(tmp_path, "b", _push_cfg())
    assert len(a) > 100_000
    assert a == b


def test_noisy_push_is_reproducible_per_seed(tmp_path):
    a = _push_bytes(tmp_path, "a", _push_cfg(seed=3, noise=2e-4, dropout=0.05))
    b = _push_bytes(tmp_path, "b", _push_cfg(seed=3, noise=2e-4, dropout=0.05))
    c = _push_bytes(tmp_path, "c", _push_cfg(seed=4, noise=2e-4, dropout=0.05))
    clean = _push_bytes(tmp_path, "d", _push_cfg(seed=3))
    assert a == b
    assert a != c
    assert a != clean  # the noise really entered the log





@pytest.mark.parametrize("steps", [1, 2, 3, 8])
def test_pattern_ends_between_the_feet(steps):
    """The walk comes to rest midway between the two feet (each foot's last print)."""
    from flexbiped.pattern.walking_pattern import WalkingPattern

    pattern = WalkingPattern(_cfg(gait={"steps": steps}).gait)
    last = {side: (x, y) for side, x, y in pattern.footprints}  # each foot's last print
    mid = np.mean(list(last.values()), axis=0)
    tab = pattern.table()
    assert tab["x_g"][-1] == pytest.approx(mid[0], abs=1e-9)
    assert tab["y_g"][-1] == pytest.approx(mid[1], abs=1e-9)
    assert pattern.planned_distance == pytest.approx(mid[0], abs=1e-9)


def test_double_support_keeps_both_feet_planted(walk):
    """During each double support of the walk (the closed chain through the floor) the soles
    do not slide (floor position drift < 2 mm over a regular phase, < 8 mm over the final one
    that brings the COG to rest) and both feet carry load through most of the phase's first
    40 % (≥ 95 % of the periods; ≥ 60 % in the final phase). Measured on this 2-step walk:
    drift ≤ 0.8 mm (regular), 5.4 mm (final); the rear foot had contact in 71 % of the final
    phase's first 40 %, and on the 8-step walk the rear foot unloads before its planned
    lift-off (60–100 % contact over whole phases): the closed chain is not held all through."""
    cols = walk[0]
    t = cols["t"]
    ds = (cols["phase"] == "double") & (t > 1.0)  # the pattern starts after 1 s standing
    edges = np.flatnonzero(np.diff(np.r_[0, ds.astype(int), 0]))
    phases = list(zip(edges[::2], edges[1::2], strict=True))
    assert len(phases) >= 3  # start-up, one between the steps, the final one
    for n, (a, b) in enumerate(phases):
        m = slice(a + 20, b - 20)  # away from the touchdown and lift-off instants
        early = slice(a + 20, a + int(0.4 * (b - a)))
        final = n == len(phases) - 1
        for side in ("right", "left"):
            assert np.mean(cols[f"{side}_fz"][early] > 0) >= (0.6 if final else 0.95)
        limit = 8e-3 if final else 2e-3
        for side in ("right", "left"):
            for ax in ("x", "y"):
                drift = np.ptp(cols[f"{side}_{ax}"][m])
                assert drift < limit, (side, ax, t[a], drift)
