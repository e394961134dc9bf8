"""Resonance-ratio design of the x-axis COG gains (eqs. 24-29) and its gravity-aware extension.

The loop is Fig. 6: ideal acceleration control of the motor side x_m (the encoder COG x_g),
a load x_l (the true COG) on the spring K_g and damper D_g, and the COG law (22) with the
reaction force (21), F_reac = -K_g (x_l - x_m) (DESIGN.md signs)::

    ẍ_m = ẍ_cmd + k_gp (x_cmd - x_m) + k_gv (ẋ_cmd - ẋ_m) + K_r K_g (x_l - x_m)
    M_g ẍ_l = K_g (x_m - x_l) + D_g (ẋ_m - ẋ_l) [+ (M_g g / ℓ) x_m]

The bracketed term is the *pendulum plant*: the COG is an inverted pendulum of height ℓ on the
flexible ankle axis (the identified K_g already contains the gravity softening; the extra term
couples the motor side). Without it, the *two-mass plant* of Fig. 4/6.

For D_g = 0 the characteristic polynomial is (derived in the tests with sympy)::

    s⁴ + k_gv s³ + (k_gp + K_r K_g + ω_a²) s² + k_gv ω_a² s + k_gp ω_a² - c K_r K_g g/ℓ

with c = 1 for the pendulum plant and 0 for the two-mass plant (then it is eq. 24's denominator,
K_r K_g + ω_a² = ω_m²). Both designs match it to (s + ω_a)⁴.

python-control is slow to import (about 1.4 s), so it is imported inside the functions.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:  # pragma: no cover
    import control

#: Standard gravity [m/s²], the default of the pendulum plant.
GRAVITY = 9.81


@dataclass(frozen=True)
class CogGains:
    """x-axis COG gains of eq. (22).

    Attributes:
        k_gp: position gain [1/s²].
        k_gv: velocity gain [1/s].
        K_r: reaction-force gain [1/kg] (multiplies F_reac [N] into an acceleration).
    """

    k_gp: float
    k_gv: float
    K_r: float


@dataclass(frozen=True)
class ResonanceRatioDesign:
    """The paper's design (eqs. 25-29) for one (M_g, K_g).

    Attributes:
        omega_a: ω_a = sqrt(K_g/M_g), load-side natural frequency [rad/s] (eq. 25).
        omega_m: ω_m = K ω_a, motor-side natural frequency [rad/s] (eq. 26).
        resonance_ratio: K = sqrt(1 + K_r M_g) (eq. 27), = sqrt(5) for this design.
        gains: k_gp = ω_a², k_gv = 4 ω_a, K_r = 4/M_g (eq. 29).
    """

    omega_a: float
    omega_m: float
    resonance_ratio: float
    gains: CogGains


def _check_positive(**values: float) -> None:
    for name, v in values.items():
        if not (math.isfinite(v) and v > 0):
            raise ValueError(f"{name} must be finite and > 0, got {v!r}")


def omega_a(mass: float, stiffness: float) -> float:
    """ω_a = sqrt(K_g / M_g) [rad/s], eq. (25)."""
    _check_positive(mass=mass, stiffness=stiffness)
    return math.sqrt(stiffness / mass)


def paper_design(mass: float, stiffness: float) -> ResonanceRatioDesign:
    """Eq. (29): match eq. (24)'s denominator to (s + ω_a)⁴ on the two-mass plant.

    Args:
        mass: M_g [kg] > 0.
        stiffness: K_g [N/m] > 0.
    """
    wa = omega_a(mass, stiffness)
    K_r = 4.0 / mass
    ratio = math.sqrt(1.0 + K_r * mass)  # eq. (27)
    return ResonanceRatioDesign(
        omega_a=wa, omega_m=ratio * wa, resonance_ratio=ratio,
        gains=CogGains(k_gp=wa**2, k_gv=4.0 * wa, K_r=K_r),
    )


def gravity_aware_design(
    mass: float, stiffness: float, pendulum_length: float, gravity: float = GRAVITY
) -> CogGains:
    """Gains placing all four poles of the pendulum plant (D_g = 0) at -ω_a.

    Matching s⁴ + k_gv s³ + (k_gp + K_r K_g + ω_a²) s² + k_gv ω_a² s + k_gp ω_a² - K_r K_g g/ℓ
    to (s + ω_a)⁴ = s⁴ + 4ω_a s³ + 6ω_a² s² + 4ω_a³ s + ω_a⁴ gives

        k_gv = 4 ω_a,   K_r K_g = 4 ω_a⁴ / (ω_a² + g/ℓ),   k_gp = 5 ω_a² - K_r K_g.

    Args:
        mass: M_g [kg] > 0.
        stiffness: K_g [N/m] > 0.
        pendulum_length: ℓ, COG height above the flexible ankle axis [m] > 0.
        gravity: g [m/s²] > 0.
    """
    _check_positive(pendulum_length=pendulum_length, gravity=gravity)
    wa = omega_a(mass, stiffness)
    KrKg = 4.0 * wa**4 / (wa**2 + gravity / pendulum_length)
    return CogGains(k_gp=5.0 * wa**2 - KrKg, k_gv=4.0 * wa, K_r=KrKg / stiffness)


def characteristic_polynomial(
    gains: CogGains, mass: float, stiffness: float, damping: float = 0.0,
    pendulum_length: float | None = None, gravity: float = GRAVITY,
) -> np.ndarray:
    """Monic closed-loop characteristic polynomial, coefficients highest power first, shape (5,).

    The closed form with D_g (the loop's two equations, the load's divided by M_g)::

        [s² + k_gv s + k_gp + K_r K_g] (s² + d s + ω_a²) - K_r K_g (d s + ω_a² + c g/ℓ)

    with d = D_g/M_g and c = 1 for the pendulum plant, 0 for the two-mass plant. For D_g = 0
    it is the polynomial of the module docstring.

    Args:
        gains: the COG gains.
        mass, stiffness, damping: M_g [kg], K_g [N/m], D_g [N s/m].
        pendulum_length: ℓ [m] for the pendulum plant; ``None`` for the two-mass plant.
        gravity: g [m/s²].
    """
    wa2 = stiffness / mass
    d = damping / mass
    KrKg = gains.K_r * stiffness
    grav = 0.0 if pendulum_length is None else gravity / pendulum_length
    motor = np.array([1.0, gains.k_gv, gains.k_gp + KrKg])
    load = np.array([1.0, d, wa2])
    return np.polysub(np.polymul(motor, load), KrKg * np.array([d, wa2 + grav]))


def closed_loop_system(
    gains: CogGains, mass: float, stiffness: float, damping: float = 0.0,
    pendulum_length: float | None = None, gravity: float = GRAVITY,
) -> control.StateSpace:
    """The Fig. 6 loop interconnected by python-control from its transfer-function blocks.

    Blocks: two integrators (commanded acceleration -> ẋ_m -> x_m), the load
    x_l/x_m = (D_g s + K_g [+ M_g g/ℓ]) / (M_g s² + D_g s + K_g), and the static COG law
    u = r - (k_gp + K_r K_g) x_m - k_gv ẋ_m + K_r K_g x_l. The input r = ẍ_cmd + k_gv ẋ_cmd +
    k_gp x_cmd is the law's feed-forward; outputs x_m, x_l [m]. Four states: its poles are all
    the closed-loop poles (also the load's when K_r = 0 leaves them unobservable from x_m).
    """
    import control

    grav = 0.0 if pendulum_length is None else mass * gravity / pendulum_length
    KrKg = gains.K_r * stiffness
    blocks = [
        control.tf([1.0], [1.0, 0.0], inputs="u", outputs="v_m", name="motor_velocity"),
        control.tf([1.0], [1.0, 0.0], inputs="v_m", outputs="x_m", name="motor_position"),
        control.tf([damping, stiffness + grav], [mass, damping, stiffness],
                   inputs="x_m", outputs="x_l", name="load"),
        control.ss([], [], [], [[1.0, -(gains.k_gp + KrKg), -gains.k_gv, KrKg]],
                   inputs=["r", "x_m", "v_m", "x_l"], outputs="u", name="cog_law"),
    ]
    return control.interconnect(blocks, inputs="r", outputs=["x_m", "x_l"])


def closed_loop_tf(
    gains: CogGains, mass: float, stiffness: float, damping: float = 0.0,
    pendulum_length: float | None = None, gravity: float = GRAVITY,
) -> control.TransferFunction:
    """x_l / x_cmd, the COG's response to its command (eq. 24 when D_g = 0, two-mass plant).

    (x_l / r) of :func:`closed_loop_system` times the feed-forward (s² + k_gv s + k_gp).
    """
    import control

    sys = closed_loop_system(gains, mass, stiffness, damping, pendulum_length, gravity)
    x_l_over_r = control.ss2tf(sys[1, 0])
    num, den = x_l_over_r.num[0][0], x_l_over_r.den[0][0]
    # ss2tf leaves round-off (~1e-14) in numerator powers the system does not have; x_l/r has
    # relative degree >= 2 (the two motor integrators), drop them so the TF stays proper.
    num = np.trim_zeros(np.where(np.abs(num) > 1e-9 * np.max(np.abs(num)), num, 0.0), "f")
    return control.tf(np.polymul(num, [1.0, gains.k_gv, gains.k_gp]), den)


def closed_loop_poles(
    gains: CogGains, mass: float, stiffness: float, damping: float = 0.0,
    pendulum_length: float | None = None, gravity: float = GRAVITY,
) -> np.ndarray:
    """The four closed-loop poles [rad/s] (complex, shape (4,)), by python-control.

    Poles of :func:`closed_loop_system`, sorted by real part, then imaginary part.
    """
    import control

    poles = control.poles(closed_loop_system(gains, mass, stiffness, damping, pendulum_length,
                                             gravity))
    return np.array(sorted(poles, key=lambda p: (p.real, p.imag)), dtype=complex)
