"""Static postures of the robot by inverse kinematics on MuJoCo's own forward kinematics.

Used to make the ``nominal`` keyframe (Fig. 2(a): both feet flat, COG z_g high) and the
initial states of scenarios (single-leg stance with the swing foot lifted). The flexible
hinges are held at zero; the pelvis is level and the feet flat.
"""

from __future__ import annotations

import mujoco
import numpy as np

from flexbiped.errors import FlexbipedError
from flexbiped.model.names import LEG_JOINTS, PELVIS, other
from flexbiped.params import RobotParams


def _solve(resid, x0: np.ndarray, lo: float = -np.inf, hi: float = np.inf,
           tol: float = 1e-12, iters: int = 100) -> tuple[np.ndarray, np.ndarray]:
    """Levenberg–Marquardt on ``resid(x)`` with a central-difference Jacobian, x kept in
    [lo, hi]. Small, smooth problems only (≤ a dozen unknowns); numpy instead of
    scipy.optimize keeps the import of the model light. Returns (x, resid(x))."""
    x = np.clip(np.asarray(x0, dtype=float), lo, hi)
    r = np.asarray(resid(x))
    lam = 1e-3
    h = 1e-7
    for _ in range(iters):
        J = np.empty((len(r), len(x)))
        for j in range(len(x)):
            e = np.zeros_like(x)
            e[j] = h
            J[:, j] = (np.asarray(resid(x + e)) - np.asarray(resid(x - e))) / (2 * h)
        A = J.T @ J
        g = J.T @ r
        while True:
            step = np.linalg.solve(A + lam * np.diag(np.diag(A) + 1e-12), -g)
            xn = np.clip(x + step, lo, hi)
            rn = np.asarray(resid(xn))
            if rn @ rn < r @ r:
                x, r, lam = xn, rn, max(lam / 10, 1e-12)
                break
            lam *= 10
            if lam > 1e12:
                return x, r
        if np.max(np.abs(r)) < tol:
            break
    return x, r


def _addr(model: mujoco.MjModel, name: str) -> int:
    return int(model.jnt_qposadr[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, name)])


def _site(model, data, name):
    return data.site_xpos[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, name)]


def _com(model, data):
    return data.subtree_com[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, PELVIS)]


def _base_at_identity(model: mujoco.MjModel) -> np.ndarray:
    q = np.zeros(model.nq)
    q[3] = 1.0
    return q


def _fk(model, data, q):
    data.qpos[:] = q
    mujoco.mj_kinematics(model, data)
    mujoco.mj_comPos(model, data)


def double_stance_qpos(model: mujoco.MjModel, robot: RobotParams, z_g: float) -> np.ndarray:
    """qpos of the nominal posture: feet flat at y = ±hip_width/2 and x = 0 on the floor,
    pelvis upright, COG at (0, 0, z_g). Raises FlexbipedError if z_g is unreachable."""
    data = mujoco.MjData(model)
    q0 = _base_at_identity(model)
    idx = {(s, j): _addr(model, f"{s}_{j}") for s in ("right", "left") for j in LEG_JOINTS}

    def pose(x):
        a, b = x
        q = q0.copy()
        for s in ("right", "left"):
            q[idx[s, "hip_pitch"]] = -a
            q[idx[s, "knee"]] = a + b
            q[idx[s, "ankle_pitch"]] = -b
        return q

    def resid(x):
        _fk(model, data, pose(x))
        mid = 0.5 * (_site(model, data, "right_sole") + _site(model, data, "left_sole"))
        c = _com(model, data) - mid
        return [c[0], c[2] - z_g]

    x, r = _solve(resid, np.array([0.6, 0.6]), 0.0, 1.5)
    if np.max(np.abs(r)) > 1e-7:
        raise FlexbipedError(f"no nominal posture with COG height z_g = {z_g} m for this robot")
    q = pose(x)
    _fk(model, data, q)
    mid = 0.5 * (_site(model, data, "right_sole") + _site(model, data, "left_sole"))
    q[0:3] -= mid
    return q


def single_stance_qpos(model: mujoco.MjModel, support: str, z_g: float, swing_lift: float,
                       support_sole_world: np.ndarray, hip_width: float,
                       com_offset: tuple[float, float] = (0.0, 0.0)) -> np.ndarray:
    """qpos for standing on ``support`` with the other sole ``swing_lift`` above the floor,
    beside the support foot (``hip_width`` apart in y), both feet flat, pelvis level, and the
    COG ``com_offset`` (x, y) from the support sole point and ``z_g`` above the floor."""
    data = mujoco.MjData(model)
    q0 = _base_at_identity(model)
    sw = other(support)
    dy = hip_width if sw == "left" else -hip_width
    names = [f"{s}_{j}" for s in (support, sw) for j in LEG_JOINTS if j != "hip_yaw"]
    adr = np.array([_addr(model, n) for n in names])
    a = {n: _addr(model, n) for n in names}

    def pose(x):
        q = q0.copy()
        q[adr] = x
        return q

    def resid(x):
        q = pose(x)
        _fk(model, data, q)
        ps = _site(model, data, f"{support}_sole")
        c = _com(model, data) - ps
        f = _site(model, data, f"{sw}_sole") - ps
        r = [c[0] - com_offset[0], c[1] - com_offset[1], c[2] - z_g,
             f[0], f[1] - dy, f[2] - swing_lift]
        for s in (support, sw):
            r.append(q[a[f"{s}_hip_roll"]] + q[a[f"{s}_ankle_roll"]])
            r.append(q[a[f"{s}_hip_pitch"]] + q[a[f"{s}_knee"]] + q[a[f"{s}_ankle_pitch"]])
        return np.array(r)

    x0 = []
    for _s in (support, sw):
        x0 += [0.0, -0.7, 1.4, -0.7, 0.0]
    x, r = _solve(resid, np.array(x0), tol=1e-13)
    if np.max(np.abs(r)) > 1e-7:
        raise FlexbipedError(
            f"no single-stance posture with z_g = {z_g} m and swing lift {swing_lift} m"
        )
    q = pose(x)
    _fk(model, data, q)
    q[0:3] += np.asarray(support_sole_world) - _site(model, data, f"{support}_sole")
    return q
