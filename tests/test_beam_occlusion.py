"""Beam occlusion (issue 15, the 0.35 m column): the controller's prediction from its rigid
kinematics against MuJoCo's own ray casts — on random poses of the rigid model, and over a
recorded walk at 0.35 m steps against the simulator's rangefinders."""

import mujoco
import numpy as np
import pytest

from flexbiped.control.estimation.beam_occlusion import BeamOcclusion, foot_box
from flexbiped.model.biped import build_model
from flexbiped.model.names import LASER_SITES, SIDES
from flexbiped.params import Config, LaserParams, RobotParams, with_overrides
from flexbiped.sim.walk import run_walk

R = RobotParams()


@pytest.fixture(scope="module")
def model():
    return build_model(R, LaserParams())[1]


def test_foot_box_is_the_sole_outline(model):
    """The box bounds the sole: heel 0.09 m behind the hinge, toe 0.13 m ahead, ±0.06 m wide,
    its bottom on the sole (the bush spheres touch it) ``hinge_height`` below the hinge."""
    for side in SIDES:
        _, lo, hi = foot_box(model, side)
        np.testing.assert_allclose(lo[:2], [-R.heel_length, -R.foot_width / 2], atol=1e-9)
        np.testing.assert_allclose(hi[:2], [R.foot_length - R.heel_length, R.foot_width / 2],
                                   atol=1e-9)
        assert lo[2] == pytest.approx(-R.hinge_height, abs=1e-9)
        assert 0.0 < hi[2] + R.hinge_height < 0.05  # the plate's top, a few cm up


def _true_hits(m, d) -> list[bool]:
    """Per beam: does its ray meet a geom of either foot (``mju_rayGeom`` on each)?"""
    feet = {m.body(f"{s}_foot").id for s in SIDES}
    out = []
    for s in LASER_SITES:
        p = d.site(s).xpos.copy()
        u = d.site(s).xmat.reshape(3, 3)[:, 2].copy()
        hit = False
        for g in range(m.ngeom):
            if m.geom_bodyid[g] in feet:
                dist = mujoco.mju_rayGeom(d.geom_xpos[g], d.geom_xmat[g], m.geom_size[g], p, u,
                                          int(m.geom_type[g]))
                hit |= dist >= 0.0
        out.append(hit)
    return out


def test_prediction_covers_every_ray_hit_on_random_poses(model):
    """With no margin the box test finds every ray that meets a foot geom (the box bounds
    them), and is not much wider than the geoms: on poses that swing a foot forward and out
    under the beams, predicted ≥ true and predicted ≤ 2 × true."""
    m = model
    d = mujoco.MjData(m)
    occ = BeamOcclusion(m, margin=0.0, lever=0.0)
    rng = np.random.default_rng(3)
    q0 = d.qpos.copy()
    q0[:] = 0.0
    q0[3] = 1.0
    leg = {s: [m.joint(f"{s}_{j}").qposadr[0] for j in
               ("hip_yaw", "hip_roll", "hip_pitch", "knee", "ankle_pitch", "ankle_roll")]
           for s in SIDES}
    lo = np.array([-0.4, -0.5, -1.4, 0.0, -0.8, -0.3])
    hi = np.array([0.4, 0.5, 0.2, 1.6, 0.8, 0.3])
    n_true = n_pred = 0
    for _ in range(3000):
        d.qpos[:] = q0
        for s in SIDES:
            d.qpos[leg[s]] = rng.uniform(lo, hi)
        mujoco.mj_kinematics(m, d)
        truth = _true_hits(m, d)
        occ.update(d, 0.0)
        for i in range(2):
            assert occ.occluded[i] or not truth[i]  # a true hit is always predicted
        n_true += sum(truth)
        n_pred += int(occ.occluded.sum())
    assert n_true > 50  # the poses do put feet under the beams
    assert n_pred <= 2 * n_true


def test_margin_grows_with_the_deflection(model):
    """``margin`` + ``lever`` |Δθ|: a foot 2 cm beside a beam is missed at Δθ = 0 (margin
    1 cm) and caught at Δθ = 0.05 rad (1 + 1.5 cm)."""
    m = model
    d = mujoco.MjData(m)
    mujoco.mj_kinematics(m, d)
    occ = BeamOcclusion(m)
    # move the left foot box under the left beam, its toe edge 2 cm behind the beam
    body = m.body("left_foot").id
    _, _, hi = foot_box(m, "left")
    beam = d.site(LASER_SITES[0]).xpos
    d.xmat[body] = np.eye(3).ravel()
    d.xpos[body] = [beam[0] - hi[0] - 0.02, beam[1], beam[2] - 0.5]
    assert not occ.update(d, 0.0)
    assert occ.update(d, 0.05) and occ.occluded.tolist() == [True, False]


BEST = {"gait.double_support_load": True, "gait.stiff_walking_double_support": True,
        "gait.closing_step": True}


def _walk(length: float, steps: int, over: dict):
    """A walk (gravity-aware, 0.8 s + 0.4 s) recording per period the simulator's
    rangefinder truth per beam (``mj_ray`` over the whole scene, as the rangefinder casts it:
    the nearest geom belongs to a foot) and the controller's prediction."""
    cfg = with_overrides(Config(), {"gait.steps": steps, "gait.step_length": length, **over})
    truth, pred = [], []
    ctx = {}

    def observer(rig, k):
        m, d = rig.model, rig.data
        if not ctx:
            ctx["feet"] = {m.body(f"{s}_foot").id for s in SIDES}
        row = []
        for s in LASER_SITES:
            gid = np.zeros(1, dtype=np.int32)
            dist = mujoco.mj_ray(m, d, d.site(s).xpos.copy(),
                                 d.site(s).xmat.reshape(3, 3)[:, 2].copy(), None, 1, -1, gid)
            row.append(dist >= 0.0 and m.geom_bodyid[gid[0]] in ctx["feet"])
        truth.append(row)
        pred.append(rig.controller.occlusion.occluded.tolist())

    cols, summary, _ = run_walk(cfg, "gravity-aware", observer=observer)
    n = len(cols["t"])
    return cols, summary, np.array(truth)[:n], np.array(pred)[:n]


@pytest.mark.slow
def test_walk_at_035_m_prediction_covers_the_rangefinder():
    """0.35 m steps, 4 steps: the beams meet the front foot around each touchdown (≥ 100
    periods in all); the prediction covers every such period, is at most 2.5× as long, the
    ladder never reaches the encoders rung (no safe stop: an occlusion is not a fault), and
    the estimate error in the hit periods stays below 1 mm (measured: 0.22 mm RMS, 0.5 mm
    largest; without the prediction 0.82 mm RMS and 8.4 mm, and the walk falls at step 3)."""
    cols, s, truth, pred = _walk(0.35, 4, BEST)
    assert not s["fell"]
    hits = truth.sum(axis=0)
    assert hits.sum() >= 100
    assert not np.any(truth & ~pred)  # covered
    assert pred.sum() <= 2.5 * hits.sum()
    assert all(mode != "encoders" for _, mode in s["mode_timeline"])
    e = (cols["dx_g_est"] - cols["dx_g_true"])[truth.any(axis=1)]
    assert np.sqrt(np.mean(e ** 2)) < 1e-3


@pytest.mark.slow
def test_paper_gait_predicts_no_occlusion():
    """The paper's 0.25 m steps: no beam ever meets a foot, none is predicted to, so the
    walk is the one without the prediction (measured: the 8-step walk's Δx_g estimate is
    bit-identical with ``controller.beam_occlusion`` on and off)."""
    _, s, truth, pred = _walk(0.25, 3, {})
    assert not s["fell"]
    assert not truth.any() and not pred.any()
