"""The swing foot's forward profile shaped by the sole's margins (``gait.swing_profile``).

**Why (issue 15, measured at 0.4 s + 0.2 s).** The swing leg's angular momentum moves the
true COP away from the COG's LIPM ZMP by −L̇_y/(M g) (``pattern.swing_momentum``), with
L_y ≈ A_x ẋ_f: the COP shift is −A_x ẍ_f /(M g), A_x ≈ −1.78 kg m, i.e. ≈ +5.2 mm per m/s²
of the swing foot's forward acceleration (forward while it accelerates, back while it
decelerates). The paper's rest-to-rest quintic moves the foot 2L in T_s with peak
|ẍ_f| = 5.77·2L/T_s² in both directions; at 0.4 s × 0.25 m that is 18 m/s², and the COP sits
56–78 mm behind the LIPM ZMP late in single support (measured, ``tests/test_cadence.py``):
on the heel bushes, 80 mm behind the ankle. Measured there (the preset): from the second
step on, the true COP is within 3 mm of the support polygon's edge 40–96 % of each single
support, at −79…−81 mm — the sole stands on its heel, the COG law cannot move the ZMP further
back to catch up the load, and the load's DCM lag grows each step until the robot falls.
The sole is not symmetric about the ankle: its heel bushes are 80 mm behind it, its toe
bushes 120 mm ahead.

**The profile.** A rest-to-rest move p(s), s = τ/T_s, with zero velocity and acceleration at
both ends (C², as the quintic) and its peak acceleration and peak deceleration in the ratio
of the rooms the COP has toe-ward and heel-ward of the ankle (each bush minus
``balance.zmp_margin``): the degree-7 polynomial

    p(s) = 10 s³ − 15 s⁴ + 6 s⁵ + s³ (1 − s)³ (a + b s)

with (a, b) minimising max(max p'' / r_toe, −min p'' / r_heel) (a 2-parameter minimax, solved
once per sole). The default sole (rooms 100 mm and 60 mm): peak p'' 7.22 and −4.33 against
the quintic's ±5.77 — the late-swing deceleration, and the COP shift it makes, 25 % smaller,
the early-swing acceleration 25 % larger where the toe has the room. The profile depends on
the ratio only: D/T² scales both peaks alike, so one shape serves every cadence and length.

What it does not change: the swing's angular impulse (the foot's peak velocity is about the
same), so the hinge's lean at touchdown changes little (the earlier linear-model study: a
front-loaded profile changes the hinge's response by ≤ 20 %); what it changes is the COP's
peak against the heel bushes.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

_P = np.polynomial.polynomial
#: s³ (1 − s)³, ascending: zero value, slope and curvature at s = 0 and s = 1
_BUMP = _P.polymul(_P.polypow([0.0, 1.0], 3), _P.polypow([1.0, -1.0], 3))
_QUINTIC = np.array([0.0, 0.0, 0.0, 10.0, -15.0, 6.0])
_S = np.linspace(0.0, 1.0, 1201)


def _shape(a: float, b: float) -> np.ndarray:
    """Ascending coefficients of p(s) (module docstring)."""
    c = np.zeros(8)
    c[:6] += _QUINTIC
    c[:7] += a * _BUMP
    c[1:8] += b * _BUMP
    return c


def _cost(ab: np.ndarray, toe_room: float, heel_room: float) -> float:
    acc = _P.polyval(_S, _P.polyder(_shape(*ab), 2))
    return max(acc.max() / toe_room, -acc.min() / heel_room)


@lru_cache(maxsize=16)
def sole_margin_profile(toe_room: float, heel_room: float) -> tuple[float, ...]:
    """Ascending coefficients of the normalised forward swing p(s), p(0) = 0, p(1) = 1.

    Args:
        toe_room: the COP's room ahead of the ankle [m] (toe bushes minus the margin).
        heel_room: its room behind the ankle [m] (heel bushes minus the margin).
    Returns:
        8 coefficients; equal rooms give a profile within 3 % of the quintic's peaks.
    """
    from scipy.optimize import minimize

    if toe_room <= 0.0 or heel_room <= 0.0:
        raise ValueError(f"the sole's rooms must be positive, got toe {toe_room!r}, "
                         f"heel {heel_room!r}")
    best = None
    for x0 in ((0.0, 0.0), (5.0, -5.0), (-5.0, 5.0)):
        r = minimize(_cost, np.array(x0), args=(toe_room, heel_room), method="Nelder-Mead",
                     options={"xatol": 1e-7, "fatol": 1e-9, "maxiter": 4000})
        if best is None or r.fun < best.fun:
            best = r
    c = _shape(*best.x)
    v = _P.polyval(_S, _P.polyder(c, 1))
    if np.any(v < -1e-9):  # a profile that steps back is no swing
        raise ValueError(f"no monotonic swing profile for rooms {toe_room!r}, {heel_room!r}")
    return tuple(float(x) for x in c)


def scaled_profile(shape: tuple[float, ...], T: float, p0: float, p1: float
                   ) -> tuple[float, ...]:
    """Ascending coefficients in τ [s] of p0 + (p1 − p0) p(τ/T) over a phase of T [s]."""
    out = [float((p1 - p0) * c / T**k) for k, c in enumerate(shape)]
    out[0] += p0
    return tuple(out)


def sole_rooms(robot, zmp_margin: float) -> tuple[float, float]:
    """(toe, heel) room of the COP about the ankle [m]: the bush centres' x on the sole
    (``model.biped.bush_offsets``, design data) minus ``zmp_margin``."""
    from flexbiped.model.biped import bush_offsets

    xs = bush_offsets(robot)[:, 0]
    return float(xs.max()) - zmp_margin, -float(xs.min()) - zmp_margin
