"""The lateral COG amplitude of a periodic LIPM gait, from the step width and the step timing.

Why (issue 15): with the amplitude fixed at 0.065 m (tuned for 0.8 s + 0.4 s), the 0.6 s + 0.2 s
gait's double-support quintic had to carry the COG 0.13 m across in 0.2 s from end states that
do not fit: its lateral ZMP reached 0.71 m from the midline (|ÿ| 11.8 m/s², the feet are at
±0.08 m) — the pattern itself was infeasible, and the robot fell at step 2. Derived from the
timing the amplitude is 0.050 m there and the pattern's ZMP stays on the feet.

Derivation (one regular cycle, y from the midline, the support foot at y = +b, b = w/2):

* single support, ZMP on the ankle, τ ∈ [−T_s/2, T_s/2] from its middle:
  y = b + c cosh ωτ  (symmetric about mid single support, c < 0: the COG stays inside);
* double support, the ZMP moving linearly from +b to −b over T_d (t from its start):
  ÿ = ω² (y − p(t)), p = b − 2b t/T_d, whose solution odd about the middle of the double
  support is y = p(t) + β sinh ω(t − T_d/2).

Matching position and velocity at the single → double boundary:

    c cosh(ωT_s/2) = −β sinh(ωT_d/2),
    c ω sinh(ωT_s/2) = −2b/T_d + β ω cosh(ωT_d/2),

so  c = −2b / (T_d ω [sinh(ωT_s/2) + cosh(ωT_s/2) coth(ωT_d/2)]),  and the peak distance of
the COG from the midline is A = b + c. For the paper's gait (w = 0.16 m, z_g = 0.56 m, 0.8 s +
0.4 s) A = 0.0656 m — the 0.065 m that was found by hand (DESIGN/params history); for 0.6 s +
0.2 s A = 0.0502 m; for 1.0 s + 0.2 s A = 0.0667 m.
"""

from __future__ import annotations

import math


def periodic_lateral_amplitude(step_width: float, single_support: float,
                               double_support: float, omega: float) -> float:
    """Peak lateral COG distance from the midline [m] of the periodic LIPM gait (above).

    Args:
        step_width: y distance between the feet's centre lines [m] (2b).
        single_support, double_support: T_s, T_d [s] (> 0).
        omega: LIPM ω = sqrt(g/z_g) [rad/s].
    """
    b = 0.5 * step_width
    hs, hd = 0.5 * omega * single_support, 0.5 * omega * double_support
    c = -2.0 * b / (double_support * omega * (math.sinh(hs) + math.cosh(hs) / math.tanh(hd)))
    return b + c


def lateral_zmp_inset(gait) -> float:
    """The single-support ZMP's distance inside the support ankle toward the midline [m]."""
    return 0.0 if gait.lateral_zmp_inset is None else gait.lateral_zmp_inset
