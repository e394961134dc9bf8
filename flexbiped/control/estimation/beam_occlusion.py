"""Which laser beam may meet a foot: a prediction from the controller's rigid kinematics.

Beyond the paper (its lasers look at the floor only). With long steps the beams, 0.50 m ahead
of the hips (``model.biped``), reach the front foot near touchdown: at 0.35 m steps and
0.8 s + 0.4 s the simulator's rangefinders met it in 113–131 periods around each touchdown
(``beam_hit_other`` in the walk log). A beam that meets a foot reads short by the foot's
height, and the jump test of ``LaserGate`` only catches the first period of it; when the beam
slides onto the foot gradually (the toe's slope, its edge) the reading passes the gate and
the deflection estimate is off by up to +70 mm.

So the controller predicts the occlusion from what it knows — the design geometry and the
encoders — and treats a beam as invalid while its ray may meet either foot:

* the ray: the beam source and its unit direction u from the rigid model (pelvis at the
  identity, hinges at zero: ``SupportKinematics``'s MjData after its update);
* each foot: the box that bounds its geoms (the sole plate and the four bushes) in the foot
  body's frame, from the rigid model, inflated by a margin on every side;
* the test: the slab test of the ray against the inflated box (Kay & Kajiya), a hit at any
  positive distance along the ray.

The margin is ``margin`` + ``lever`` · |Δθ| [m]: the rigid model leaves out the deflection,
which turns the support foot relative to the pelvis about its hinge (the swing foot moves
with the pelvis, so the hinge of the root is what matters); a point of the box ``lever`` from
the hinge moves by ``lever`` · Δθ. ``margin`` covers the one-period delay of the encoders
(≲ 1 mm at the swing foot's landing speed), the foot's own pitch on its bushes (≈ 2 mrad ×
0.13 m) and the sway the encoders do not see. Defaults (0.01 m, 0.3 m) from the foot's size:
its toe lies 0.13 m ahead of the hinge and its diagonal 0.27 m from it.

Measured (``tests/test_beam_occlusion.py``'s recording over a 10-step gravity-aware walk at
0.35 m steps, 0.8 s + 0.4 s, 1 ms delay; truth: ``mj_ray`` from each rangefinder site meets a
foot geom first): with ``gait.double_support_load``, ``stiff_walking_double_support`` and
``closing_step`` 1121 true periods (left 575, right 546), all predicted, 2174 predicted; with
the default gait options 1615 true, all predicted, 2721 predicted. The estimate error in the
true-hit periods (2.2–5.0 s): 0.22 mm RMS, 0.5 mm largest (without the prediction 0.82 mm,
8.4 mm, and that walk falls at step 3 with the estimate off by centimetres; with it, it walks
all 10 steps). The paper's gait (0.25 m) predicts no occlusion: its 8-step walk is
bit-identical with and without. Cost ≈ 0.8 µs per period.

A predicted occlusion is not a fault: the fusion then uses one beam + IMU, or the IMU, for
those periods (``control.modes``); the beam's source counts as alive for the hold time, so
the ladder does not even change rung for an occlusion shorter than that.
"""

from __future__ import annotations

import mujoco
import numpy as np
from numba import njit

from flexbiped.control.fast_call import single_entry_point
from flexbiped.model.names import LASER_SITES, SIDES


def foot_box(model: mujoco.MjModel, side: str) -> tuple[int, np.ndarray, np.ndarray]:
    """(body id, lower corner (3,), upper corner (3,)) [m] of the box that bounds every geom
    of a foot body (the sole plate, the bushes), in the foot body's frame."""
    body = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, f"{side}_foot")
    if body < 0:
        raise ValueError(f"model has no body {side}_foot")
    lo, hi = np.full(3, np.inf), np.full(3, -np.inf)
    for g in range(model.ngeom):
        if model.geom_bodyid[g] != body:
            continue
        R = np.zeros(9)
        mujoco.mju_quat2Mat(R, model.geom_quat[g])
        R = R.reshape(3, 3)
        size = model.geom_size[g]
        if model.geom_type[g] == mujoco.mjtGeom.mjGEOM_BOX:
            half = np.abs(R) @ size  # the rotated box's half extents
        elif model.geom_type[g] == mujoco.mjtGeom.mjGEOM_SPHERE:
            half = np.full(3, size[0])
        else:  # any other shape: its bounding sphere
            half = np.full(3, model.geom_rbound[g])
        lo = np.minimum(lo, model.geom_pos[g] - half)
        hi = np.maximum(hi, model.geom_pos[g] + half)
    if not np.all(np.isfinite(lo)):
        raise ValueError(f"body {side}_foot has no geoms")
    return body, lo, hi


class BeamOcclusion:
    """Per beam [left, right]: may its ray meet a foot (either) of the rigid model?

    Args:
        model: the controller's rigid model. margin: [m], lever: [m] (module note).

    Call :meth:`update` after ``SupportKinematics.update`` with its MjData; read
    ``occluded`` (2,) bool, and ``any``.
    """

    def __init__(self, model: mujoco.MjModel, margin: float = 0.01, lever: float = 0.3):
        self.margin, self.lever = float(margin), float(lever)
        self._site = np.array([mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, s)
                               for s in LASER_SITES], dtype=np.int64)
        boxes = [foot_box(model, side) for side in SIDES]
        self._body = np.array([b for b, _, _ in boxes], dtype=np.int64)
        self._lo = np.array([lo for _, lo, _ in boxes])
        self._hi = np.array([hi for _, _, hi in boxes])
        self.occluded = np.zeros(2, dtype=bool)
        self.any = False
        self._data = None
        self._views: tuple = ()
        self._kernel = _occluded
        self.update(mujoco.MjData(model), 0.0)  # compile (or load) now, not at 1 kHz
        # every argument is this object's own (MjData views of the controller's model, its
        # arrays, a float): call the one compiled version without the dispatcher's type
        # resolution (``control.fast_call``; ≈ 1.8 µs → measured in the module note)
        self._kernel = single_entry_point(_occluded)

    def update(self, data: mujoco.MjData, dtheta: float) -> bool:
        """Predict from the rigid model's kinematics in ``data`` (after mj_kinematics) and the
        estimated hinge deflection ``dtheta`` [rad]; returns ``any``."""
        if data is not self._data:  # MjData's buffers never move: keep the views
            self._data = data
            self._views = (data.site_xpos, data.site_xmat, data.xpos, data.xmat)
        sx, sm, bx, bm = self._views
        self.any = bool(self._kernel(sx, sm, bx, bm, self._site, self._body, self._lo,
                                     self._hi, float(self.margin + self.lever * abs(dtheta)),
                                     self.occluded))
        return self.any


@njit(cache=True)
def _occluded(site_xpos, site_xmat, xpos, xmat, sites, bodies, lo, hi, pad,
              out):  # pragma: no cover - compiled
    """Slab test of each beam's ray (origin site_xpos, direction the site's z axis) against
    each foot box [lo − pad, hi + pad] in that foot's frame; writes ``out``, returns any."""
    hit_any = False
    for i in range(sites.shape[0]):
        s = sites[i]
        hit = False
        for f in range(bodies.shape[0]):
            b = bodies[f]
            t0, t1 = 0.0, np.inf
            inside = True
            for c in range(3):  # the ray in the foot frame: Rᵀ (o − p), Rᵀ u
                o = 0.0
                u = 0.0
                for r in range(3):
                    o += xmat[b, 3 * r + c] * (site_xpos[s, r] - xpos[b, r])
                    u += xmat[b, 3 * r + c] * site_xmat[s, 3 * r + 2]
                a, z = lo[f, c] - pad, hi[f, c] + pad
                if abs(u) < 1e-12:
                    if o < a or o > z:
                        inside = False
                        break
                else:
                    ta, tz = (a - o) / u, (z - o) / u
                    if ta > tz:
                        ta, tz = tz, ta
                    t0 = max(t0, ta)
                    t1 = min(t1, tz)
                    if t0 > t1:
                        inside = False
                        break
            if inside:
                hit = True
                break
        out[i] = hit
        hit_any = hit_any or hit
    return hit_any
