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

**The lateral ZMP inset** (``gait.lateral_zmp_inset`` d, default 0): the single-support ZMP
sits d inside the support ankle, toward the step's midline; the amplitude is then that of a
gait of ZMP width w − 2d (the same derivation with b − d), the double support carries the ZMP
2(b − d) across, and the ZMP keeps d more room toward the sole's outer edge for a lateral DCM
error. Measured (gravity-aware, 10 steps, ``examples/cadence_grid.py``): it helps some fast
cells (0.6 s + 0.2 s × 0.25 m: falls at step 3 → 10 steps, fell in the final stance, travel
0.69; 0.533 + 0.267 s × 0.10 m walks) but breaks the paper's timing (1.2 s × 0.20/0.25 m fall
at step 5 with d = 0.03 m): not a default, not the fix.

Why the fast cadences fall (issue 15, measured 2026-12-15; gravity-aware,
stabilizer off unless said; ``examples/cadence_diagnose.py`` prints the lateral state at each
lift-off from a walk log; sole heights, foot loads and angular momentum from the simulator):

1. *The lateral DCM error is made in double support.* Lift-off lateral DCM error of the true
   COG ξ_e = (y − y_cmd) + (ẏ − ẏ_cmd)/ω: paper's gait +0.01…0.035 m; 1.0 s × 0.25 m
   +0.027, then −0.065 m; 0.6 s + 0.2 s × 0.25 m +0.027 (the true lateral velocity 0.30 m/s
   against the plan's 0.20 at lift-off; the encoder COG 0.24: the rest is the feet rolling
   on their bushes, κ ≈ 0.03–0.07 m of COG per m of COP shift). In single support the COP then
   sits on the sole's outer bush line (±0.05 m from the ankle) for the whole phase
   (``cop_on_edge_fraction`` 0.23 on the paper's gait, 0.47–0.68 at 0.6 s), the foot tips
   (roll 4–6° at 0.6 s + 0.2 s × 0.10 m), the encoder COG is held 0.02 m off the plan
   (``controller.lateral_tilt_limit``) while the true COG rolls out over the edge two or
   three steps later. The pattern itself is feasible: its ZMP stays ≥ 50 mm inside the
   support hull (bush points) in every cell of the grid.
2. *The load does not cross in double support.* The rear foot leaves the floor still
   carrying 31–190 N on the paper's gait, 75–150 N at 1.0 s, 170–560 N at 0.6 s + 0.2 s (the
   whole weight): the front foot takes load late — at the planned touchdown its sole is
   +5…9 mm above the floor for 0.25 m steps and +16…23 mm for 0.35 m (0.8 s + 0.4 s), loads
   > 30 N 120–250 ms after it (of a 200–400 ms double support), after a light heel bounce
   170 ms early. Cause of the height: the body leans back on the support hinge at touchdown
   (Δx_g −12 mm for 0.25 m, −13…−17 mm for 0.35 m, −3 mm for 0.10 m: the front foot is lifted
   by ≈ L Δx_g / ℓ) and the foot rolls; the step-length dependence of the grid (1.0 s: 0.10 m
   walks, 0.20 m falls) follows it.
3. *The double-support foot law.* With ``controller.compliant_double_support`` (the front
   foot's gains 50/14.1 in double support: ω = 7 rad/s) the front foot cannot pick the load
   up within 0.2–0.33 s. Off (the paper's K_fp = 2500 there), the 1.0 s row walks up to
   0.25 m (travel 0.95–0.97) and the paper's gait improves (10 steps: band RMS 5.59 → 4.73 mm,
   travel 0.976 → 0.988) — but the final stance chatters (COP range over the last second 16 →
   285 mm, the reason the option exists); stiff in the walking double supports and compliant
   only in the final one gives the same walking results without the chatter. That is a
   controller change (``control.controller``), not made here.
4. *The swing leg's angular momentum* (``pattern.swing_momentum``): the true COP minus the
   LIPM ZMP of the true COM equals −L̇_y/(M g) within ~2 mm; the 7 kg swing leg's
   deceleration puts the real ZMP ≈ 20 mm behind the ankle late in single support (paper's
   gait; ∝ L/T_s²). Correcting the COG pattern for it (``gait.swing_momentum``) keeps the
   pattern's total ZMP on the ankle, but measured it does not reduce the lean at touchdown
   (Δx_g −12.8 mm against −12.3) and changes little in the grid: kept as an option, off.
5. *The root switch.* At each lift-off the encoder COG jumps by ≈ −10 mm in y (the new root
   foot's roll on its bushes, unseen); with the stabilizer off the stiff y law (2500/100)
   answers with an outward kick that puts the COP on the edge within 40 ms.
   ``balance.switch_continuity`` (stabilizer on) removes the kick, but the stabilizer does not
   make the fast cells walk (grid below, ``examples/cadence_grid.py``).
6. *Slip.* At 0.6 s + 0.2 s the feet slide back 2–3 cm and yaw 3–7° in each double support
   (travel 0.69–0.78 of the plan even when no fall).

The swing's timing and height, the ankle resonance (ω_a = 6.3 rad/s, 1.0 Hz: the lean at
touchdown is its ringing after the lift-off surge) and the hip-roll torque (≤ 97 N m of 200)
were checked as well; the torque limits are not reached. Stiffer bushes (solref 0.002 s
instead of 0.005 s) change nothing at 0.6 s + 0.2 s; neither do the touchdown-ended swings of
``balance.terrain_swing``. With ``gait.closing_step`` (the last step beside the
previous footprint) the long steps no longer fall in the final stance (1.2 s × 0.30 m walks);
with it and the stiff walking double support of 3. the grid has 8 of 25 cells walking (every
cell of 1.0 s and 1.2 s up to 0.30 m); the 0.6–0.8 s periods still fall after 3–6 steps
(``examples/cadence_grid.py`` has the table). Lateral DCM feedback
(``balance.dcm_lateral``, any phase, encoder or laser measure, with or without the tilt
compensation) made every cell tried fall earlier, the paper's gait included.

Measured at ``sim.sensor_delay`` 0.001 s (grid in ``examples/cadence_grid.py``):

* 2 and 3 are now options (``gait``, off by default): ``stiff_walking_double_support`` (3 in the
  code: 6/25 cells walk, 9 with the closing step); ``landing_lean`` (the front foot follows the
  lean the lasers see down, ``control.walker``: 8/25). The hover is more than the hinge lean:
  at 0.35 m × 0.8 s + 0.4 s the front sole was 23 mm high at touchdown, 9 mm from the lean
  (−26 mrad) and 10 mm from the rear sole rolled 63 mrad on its outer edge.
  ``double_support_load`` closes the loop on the load instead: the front foot's height
  follows the plan's share of the weight, measured by the DOB (``FrontFoot.load_dz``). With it
  the rear foot's true load at lift-off falls from 170–580 N to 0–135 N at 0.6 s + 0.2 s ×
  0.25 m (``tests/test_cadence.py``), and with the stiff walking double support and the
  closing step 12/25 cells walk (13 at zero delay), the 0.6 s + 0.2 s gait up to 0.25 m.
* 6, the slip, is the load not crossing: in double support the loaded feet slide ≤ 2 mm
  (tangential/normal ≤ 0.4 per foot; μ = 1); the 2–3 cm came from the rear foot lifting off
  still carrying the weight and being dragged by the swing law. With the load law: no drag; the
  support foot still yaws +3–4° and creeps back 2–12 mm per single support at 0.6 s + 0.2 s,
  and the stiff walking double support leaves ≈ 70–110 N of internal horizontal force between
  the feet (stiff only in z: the same grid count, 13).
* 1 re-measured with the load crossing on time (0.6 s + 0.2 s × 0.25 m, load + stiff + close,
  walks): the true lateral velocity at lift-off is still 0.24–0.30 m/s against the plan's 0.21,
  the encoder COG's 0.21–0.33; the lift-off DCM error stays within −0.054…+0.015 m, growing
  by ≈ 5 mm per step at the right-support lift-offs (−0.035 → −0.054 over four). Left as it
  is: no lateral change was made.
* The 0.35 m column still falls everywhere: near touchdown the lasers' beams (0.35 m ahead of
  the hip) meet the front foot (``beam_hit_other`` 113–131 periods around each touchdown at
  0.8 s + 0.4 s × 0.35 m) and the deflection estimate is off by up to +70 mm when the gate
  misses it — a sensing limit, not the pattern.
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
    """The single-support ZMP's distance inside the support ankle toward the midline [m]
    (``gait.lateral_zmp_inset``; None: 0, the ZMP on the ankle as the paper)."""
    return 0.0 if gait.lateral_zmp_inset is None else gait.lateral_zmp_inset
