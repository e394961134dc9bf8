"""Per-foot sums of the contact normal forces, compiled (numba): the ground truth reads them
every period, and a Python loop over the contact list cost ~9 µs of the ~70 µs period.

With MuJoCo's pyramidal friction cones a contact's normal force is the sum of its
2 (condim − 1) pyramid-edge forces in ``efc_force`` (what ``mj_contactForce`` computes;
``tests/test_truth.py`` compares the two).
"""

from __future__ import annotations

import numpy as np
from numba import njit

#: ``foot_of`` code of a ground geom (the floor plane and any terrain geom: the world body's).
GROUND = -2


@njit(cache=True)
def pyramidal_foot_sums(geom: np.ndarray, pos: np.ndarray, efc_address: np.ndarray,
                        dim: np.ndarray, efc_force: np.ndarray, foot_of: np.ndarray,
                        out: np.ndarray) -> bool:  # pragma: no cover - compiled
    """Fill ``out`` (2, 3) with, per foot, Σ f_n, Σ f_n x, Σ f_n y over its contacts.

    Args:
        geom (ncon, 2), pos (ncon, 3), efc_address (ncon,), dim (ncon,): the contact list's
            fields (MuJoCo's strided views). efc_force (nefc,): constraint forces.
        foot_of (ngeom,): 0/1 for the right/left bush geoms, ``GROUND`` for the ground's
            geoms (floor and terrain), −1 for any other geom. out (2, 3): written.
    Returns:
        True if a geom other than a bush touches the ground (a fall).
    """
    out[:, :] = 0.0
    other = False
    for i in range(geom.shape[0]):
        f1, f2 = foot_of[geom[i, 0]], foot_of[geom[i, 1]]
        foot = f2 if f1 == GROUND else f1
        if foot < 0:
            if f1 == GROUND or f2 == GROUND:
                other = True
            continue
        adr = efc_address[i]
        fn = 0.0
        for k in range(2 * (dim[i] - 1)) if dim[i] > 1 else range(1):
            fn += efc_force[adr + k]
        out[foot, 0] += fn
        out[foot, 1] += fn * pos[i, 0]
        out[foot, 2] += fn * pos[i, 1]
    return other
