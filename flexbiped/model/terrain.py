"""The world's ground beyond the level floor: ramps, steps and rough ground (issue 16).

The simulated robot walks on it; the controller is not told (its rigid model is built without
it: ``sim.setup.build_rig`` passes the terrain to the world's model only).

Geometry (world frame, x forward; X = ``TerrainSpec.start``; every geom reaches the floor's
half size ``FLOOR_HALF_SIZE`` in x and y, so the beams — which see a geom only within its size
— keep meeting ground on any walk the gait allows):

* ``slope:DEG@X`` up: the floor plane stays at z = 0; a ramp box (10 cm thick) whose top face
  starts at (X, 0) and rises at DEG to x = FLOOR_HALF_SIZE. Down: the floor plane is lowered
  below the ramp's far end, a landing box (top z = 0) covers x < X and the ramp descends from
  (X, 0).
* ``step:H@X`` up: a box with its top at z = H covers x ≥ X. Down: the floor plane moves to
  z = H and a landing box (top z = 0) covers x < X.
* ``rough:A@X``: a MuJoCo heightfield over x ∈ [X, X + ROUGH_LENGTH], |y| ≤ ROUGH_HALF_WIDTH,
  ``ROUGH_CELL`` cells, heights in [−A, A] (:func:`rough_heights`: white noise seeded by
  ``sim.seed``, smoothed by a Gaussian of ``ROUGH_CORRELATION`` so that a 8 mm bush meets
  ground, not needles, tapered to 0 over ``ROUGH_TAPER`` at the patch's border and scaled so
  max |h| = A). The floor plane sits below −A; four boxes with their top at z = 0 surround the
  patch. Beyond the patch the ground is level again (8 steps of 0.25 m end at ≈ 2 m).

The heightfield's data are normalised by MuJoCo to [0, 1] (min → 0, max → 1), row 0 at
y = −radius_y, columns along x, heights z = pos_z + size_z · data, interpolated linearly in a
cell (checked against ``mj_ray`` in ``tests/test_terrain.py``); :func:`rough_heights` therefore
hands exact min and max, and :class:`TerrainProfile` interpolates the same data.

Every terrain geom has the floor's contact bits and friction (the bushes and robot bodies touch
it; a robot body touching it is a fall, ``sim.truth``) and the name prefix ``terrain``.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from flexbiped.params.terrain import TerrainSpec

#: Rough patch: length along x and half width [m], cell size [m], correlation length of the
#: smoothing [m] and the border over which the heights taper to 0 [m].
ROUGH_LENGTH = 6.0
ROUGH_HALF_WIDTH = 1.0
ROUGH_CELL = 0.01
ROUGH_CORRELATION = 0.03
ROUGH_TAPER = 0.10
TERRAIN_PREFIX = "terrain"
_THICK = 0.10  # thickness of ramp, step and landing boxes [m]
_COLOR = [0.75, 0.7, 0.6, 1.0]


def rough_heights(amplitude: float, seed: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The rough patch's grid: (xs (ncol,) from 0 along the patch, ys (nrow,), H (nrow, ncol))
    [m], heights in [−amplitude, amplitude] with max |H| = amplitude, 0 on the border."""
    nx = int(round(ROUGH_LENGTH / ROUGH_CELL)) + 1
    ny = int(round(2 * ROUGH_HALF_WIDTH / ROUGH_CELL)) + 1
    xs = np.linspace(0.0, ROUGH_LENGTH, nx)
    ys = np.linspace(-ROUGH_HALF_WIDTH, ROUGH_HALF_WIDTH, ny)
    rng = np.random.default_rng([seed, 16])  # its own stream: sensor noise keeps its own
    white = rng.standard_normal((ny, nx))
    # Gaussian smoothing in the frequency domain (periodic; the taper hides the wrap-around)
    fy = np.fft.fftfreq(ny, ROUGH_CELL)[:, None]
    fx = np.fft.fftfreq(nx, ROUGH_CELL)[None, :]
    kernel = np.exp(-2.0 * (math.pi * ROUGH_CORRELATION) ** 2 * (fx ** 2 + fy ** 2))
    H = np.real(np.fft.ifft2(np.fft.fft2(white) * kernel))
    H -= H.mean()

    def taper(u: np.ndarray, length: float) -> np.ndarray:
        d = np.minimum(u - u[0], u[-1] - u)
        return np.where(d >= length, 1.0, 0.5 - 0.5 * np.cos(math.pi * np.clip(d, 0, None)
                                                              / length))
    H *= taper(ys, ROUGH_TAPER)[:, None] * taper(xs, ROUGH_TAPER)[None, :]
    H *= amplitude / np.max(np.abs(H))
    return xs, ys, H


def _box(wb, name: str, center, half, friction, quat=(1.0, 0.0, 0.0, 0.0)):
    g = wb.add_geom(name=name, type=mujoco.mjtGeom.mjGEOM_BOX, size=list(half),
                    pos=list(center), quat=list(quat), rgba=_COLOR)
    return g


def add_terrain(spec: mujoco.MjSpec, floor, terrain: TerrainSpec, seed: int,
                contact: tuple[int, int], friction: list[float], half: float) -> None:
    """Add the terrain's geoms to ``spec`` (world body) and move the ``floor`` plane where the
    terrain needs it. ``contact``: the floor's (contype, conaffinity); ``half``: the floor's
    half size [m]."""
    if terrain.kind == "flat":
        return
    wb = spec.worldbody
    X, v = terrain.start, terrain.value
    geoms = []
    if terrain.kind == "step":
        if v > 0:
            geoms.append(_box(wb, f"{TERRAIN_PREFIX}_step", ((X + half) / 2, 0, (v - _THICK) / 2),
                              ((half - X) / 2, half, (v + _THICK) / 2), friction))
        else:
            floor.pos = [0.0, 0.0, v]
            geoms.append(_box(wb, f"{TERRAIN_PREFIX}_landing", ((X - half) / 2, 0,
                                                                 (v - _THICK) / 2),
                              ((X + half) / 2, half, (-v + _THICK) / 2), friction))
    elif terrain.kind == "slope":
        th = math.radians(v)
        run = half - X
        length = run / math.cos(th)
        n = np.array([-math.sin(th), 0.0, math.cos(th)])  # the ramp's top normal
        top_mid = np.array([X + run / 2, 0.0, run / 2 * math.tan(th)])
        center = top_mid - n * _THICK / 2
        quat = [math.cos(-th / 2), 0.0, math.sin(-th / 2), 0.0]  # −θ about y: x tilts up
        geoms.append(_box(wb, f"{TERRAIN_PREFIX}_ramp", center, (length / 2, half, _THICK / 2),
                          friction, quat))
        if v < 0:
            z_end = run * math.tan(th)
            floor.pos = [0.0, 0.0, z_end - 1.0]
            geoms.append(_box(wb, f"{TERRAIN_PREFIX}_landing", ((X - half) / 2, 0, -_THICK / 2),
                              ((X + half) / 2, half, _THICK / 2), friction))
    elif terrain.kind == "rough":
        xs, ys, H = rough_heights(v, seed)
        lo, hi = float(H.min()), float(H.max())
        hf = spec.add_hfield(name=f"{TERRAIN_PREFIX}_rough")
        hf.nrow, hf.ncol = H.shape
        base = 0.05
        hf.size = [ROUGH_LENGTH / 2, ROUGH_HALF_WIDTH, hi - lo, base]
        hf.userdata = ((H - lo) / (hi - lo)).ravel().tolist()
        x0, x1, w = X, X + ROUGH_LENGTH, ROUGH_HALF_WIDTH
        geoms.append(wb.add_geom(name=f"{TERRAIN_PREFIX}_rough", type=mujoco.mjtGeom.mjGEOM_HFIELD,
                                 hfieldname=f"{TERRAIN_PREFIX}_rough",
                                 pos=[(x0 + x1) / 2, 0.0, lo], rgba=_COLOR))
        floor.pos = [0.0, 0.0, lo - base - 0.05]
        zc, zh = -(base + 0.05) / 2, (base + 0.05) / 2  # slabs: top at z = 0
        for name, c, hs in (
            ("behind", ((x0 - half) / 2, 0, zc), ((x0 + half) / 2, half, zh)),
            ("ahead", ((x1 + half) / 2, 0, zc), ((half - x1) / 2, half, zh)),
            ("left", ((x0 + x1) / 2, (w + half) / 2, zc), ((x1 - x0) / 2, (half - w) / 2, zh)),
            ("right", ((x0 + x1) / 2, -(w + half) / 2, zc), ((x1 - x0) / 2, (half - w) / 2, zh)),
        ):
            geoms.append(_box(wb, f"{TERRAIN_PREFIX}_{name}", c, hs, friction))
    for g in geoms:
        g.contype, g.conaffinity = contact
        g.friction = list(friction)


class TerrainProfile:
    """The terrain's height z(x, y) [m] for ground truth and analysis (never the controller).

    Args:
        terrain: the spec. seed: ``sim.seed`` (the rough patch's heights).
    """

    def __init__(self, terrain: TerrainSpec, seed: int = 0):
        self.terrain = terrain
        self._grid = rough_heights(terrain.value, seed) if terrain.kind == "rough" else None

    def height(self, x, y=0.0) -> np.ndarray:
        """Ground height at (x, y), world frame [m] (arrays broadcast)."""
        x = np.asarray(x, dtype=float)
        y = np.broadcast_to(np.asarray(y, dtype=float), x.shape)
        t = self.terrain
        if t.kind == "flat":
            return np.zeros_like(x)
        if t.kind == "step":
            return np.where(x >= t.start, t.value, 0.0)
        if t.kind == "slope":
            return math.tan(math.radians(t.value)) * np.clip(x - t.start, 0.0, None)
        xs, ys, H = self._grid
        u = np.clip((x - t.start) / ROUGH_CELL, 0, len(xs) - 1)
        w = np.clip((y - ys[0]) / ROUGH_CELL, 0, len(ys) - 1)
        i0 = np.minimum(np.floor(u).astype(int), len(xs) - 2)
        j0 = np.minimum(np.floor(w).astype(int), len(ys) - 2)
        fu, fw = u - i0, w - j0
        # MuJoCo splits each cell into two triangles along the diagonal (0,0)-(1,1)
        h00, h10 = H[j0, i0], H[j0, i0 + 1]
        h01, h11 = H[j0 + 1, i0], H[j0 + 1, i0 + 1]
        lower = fu >= fw
        z = np.where(lower, h00 + fu * (h10 - h00) + fw * (h11 - h10),
                     h00 + fw * (h01 - h00) + fu * (h11 - h01))
        inside = (x >= t.start) & (x <= t.start + ROUGH_LENGTH) & (np.abs(y) <= ROUGH_HALF_WIDTH)
        return np.where(inside, z, 0.0)

    def ray_length(self, origin: np.ndarray, direction: np.ndarray, iters: int = 6
                   ) -> np.ndarray:
        """Length of a downward ray from ``origin`` (..., 3) along unit ``direction`` (..., 3)
        to the ground [m] (fixed-point iteration on the height; beams within ~10° of the
        vertical converge in a few steps); NaN for a ray that does not point down."""
        o, d = np.asarray(origin, float), np.asarray(direction, float)
        dz = d[..., 2]
        down = dz < 0
        safe = np.where(down, -dz, 1.0)
        s = o[..., 2] / safe
        for _ in range(iters):
            h = self.height(o[..., 0] + s * d[..., 0], o[..., 1] + s * d[..., 1])
            s = (o[..., 2] - h) / safe
        return np.where(down, s, np.nan)
