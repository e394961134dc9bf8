"""Parameters of the walking stabilizer (issue 15): DCM feedback and step adaptation.

Everything here is beyond the paper; each part is a named switch that travels into results
(``Walker.options()``). ``dcm_feedback`` is the master switch (CLI ``walk --stabilizer``):
off, the walker is the paper's controller on the fixed pattern, bit for bit. It is **off by
default**: the baselines and the reproduction stay the paper's path, and issue 15's targets
are not all met yet (backward pushes, the fast cadences); it costs +7.4 % of Δx_g band RMS on
the paper's gait and helps against pushes (below). Measured on main 4bde574 (largest 0.2 s
push survived by a 4-step gravity-aware walk, ``examples/push_table.py``, off → on, N s,
forward/backward/sideways):
early single support 6/9/3.5 → 10.5/8.5/6; late single support 3/5/8 → 3/3.5/7 (there
survival is not monotonic: 4 N s falls either way, on survives 6–10, off only 6); early
double support 22/3.5/11 → 22/3/14; late double support 18.5/5.5/10.5 → 16.5/4.5/9. Paper
set: 5.5/0/2.5 → 13/7/6, 2.5/0/4 → 11/5.5/8.5, 17.5/2/7.5 → 23.5/0/12.5,
19.5/0/8.5 → 17.5/0/12.5. Nominal 8-step gravity-aware walk: Δx_g band RMS 5.45 → 5.85 mm
(+7.4 %), travel 0.977 → 0.980. Robust falls in the nominal walk either way. Most falls left
are lateral: the lateral DCM error grows from step to step and the robot rolls over a sole's
outer edge.

Cadence (issue 15 item 3, branch cadence): the stabilizer is neither needed for the cells
that walk nor enough for the others — on the 25-cell grid (0.6–1.2 s × 0.10–0.35 m, 10 steps)
4 cells walk with it off and 4 with it on (3 and 3 at a 1 ms sensor delay); the causes of the
fast-cadence falls (the load not crossing in double support, the front foot's soft
double-support law, the lean at touchdown) and the table are in ``pattern.lateral`` and
``examples/cadence_grid.py``. It stays off by default.

The DCM law (``control.balance.dcm_stabilizer``): the ZMP offset δp = (1 + k/ω) ξ_e, clamped
to the support box, enters the COG reference as the LIPM acceleration at the *measured* state,
δc̈ = ω² (ē − δp), integrated into a consistent (position, velocity, acceleration) offset the
COG PD does not fight; the slow pole is −k (−1.8 with the filter at k = 2), below the LIPM's
ω = 4.19 rad/s and the ankle resonance ω_a = 6.3 rad/s, where the reaction-force loop of the
gravity-aware set works (``loop_model``: single support −0.95 at k = 1 against ≈ −3 ± 3j and
faster for the reaction-force loop). Defaults and where they come from (the nominal 8-step
gravity-aware walk, Δx_g band RMS 5.37 mm with the stabilizer off; ``tests/test_dcm.py``):

* ``dcm_phases`` "double": the feedback acts in double support only (in single support the
  offset relaxes to the plan, the COG law alone balances, and the adaptation moves the step).
  Measured, k = 1: double only 5.82 mm (+8 %); both phases 7.7 mm with the encoder COG, a fall
  with the load (lasers); single only 7.2 mm. The nominal DCM error of the paper's gait is
  ±30 mm at the step frequency (0.83 Hz, inside the 0.6–1.6 Hz band): correcting it in single
  support moves the ZMP by ≈ 1.5× that, and the ZMP is the spring torque (p − x_ankle ≈
  k_θ Δx_g / (M g ℓ) ≈ 3 Δx_g), so the correction is vibration by construction.
* ``dcm_uses_lasers`` false: the feedback measures the encoder COG. With the load (x_g + Δx_g,
  live in single support, held in double support) the walk fell at every k tried (0–3, also
  with the deflection low-passed at 1–5 rad/s): the lift-off surge of the load (Δx_g +14 →
  +33 mm in 40 ms, an ankle-resonance transient the reaction force handles) and the sole's
  roll, which the lasers see as deflection, drive the ZMP to the sole edges and the DCM error
  grows from step to step (+40, −60, +100 mm at 0.83 Hz). In double support the live
  deflection is also unstable in the linear model (+2.8 ± 6.2j rad/s at k = 2: no reaction
  force there). The load's DCM (lasers) serves the step adaptation.
* ``dcm_gain`` k = 1 rad/s (k = 2: the same band RMS, one push case fewer of 24).
* ``dcm_filter_cutoff`` ω_f = 25 rad/s, three real poles: ξ_e and its derivatives without
  differentiation; lower cut-offs destabilise the loop (model: ω_f = 8 gives +0.2 ± 3.9j at
  k = 2) because ξ needs the phase of ẋ.
* ``dcm_lateral`` false: in y the feedback made the nominal walk fall (k = 1, double support).
* ``switch_continuity``: at each lift-off the new root's rigid frame is tilted by the hinge
  deflections, so the encoder COG jumps (−27 mm in x, ±9 mm in y on the paper's gait); the COG
  reference moves with it and returns to the plan through the stabilizer (no kick).
* ``swing_tilt_compensation``: the swing height follows the floor as the lasers see the
  robot tilt (r · tilt, raised only): a 10 N s forward push had landed the swing foot 0.1 m
  short of its adapted target (the foot 12–14 mm lower than the rigid model believed).
* ``zmp_margin`` 0.02 m inside the sole edges for the stabilizer's ZMP.
* ``step_adaptation`` false: measured on 24 pushes (6 and 10 N s, 4 phases, 3 directions,
  gravity-aware, after the merge of the fault ladder), the stabilizer survived 14 without
  adaptation, 13 with it (re-planning at once), 12 re-planning at touchdown
  (``replan_at_touchdown``): the adapted steps move (see ``docs/fig_push_walk.png``) but do
  not yet catch more pushes than the ankle and the COG law.
* Step adaptation (``control.balance.step_adaptation``): the load's DCM error predicted at
  touchdown under the ankle's DCM law within ``adaptation_zmp_fraction`` of the sole (0.5:
  the flexible ankle does not reach the edge quickly) moves the landing when it exceeds
  ``adaptation_threshold`` (0.03 m: the nominal lateral error stays below), target = the
  landing planned at the step's start + that error; not in the first ``adaptation_start`` of
  a swing (the lift-off transient), not in the last ``adaptation_min_remaining``; within
  ``max_step_length`` ahead of and ``max_step_back`` behind the support foot, step widths in
  [``min_step_width``, ``max_step_width``] (the lateral crossover constraint), at most
  ``max_adaptation`` from the plan; and no narrower than the plan's ``gait.step_width``
  unless ``allow_narrowing`` (measured after the merge of the fault ladder: a 6 N s sideways
  push early in single support, caught with the plan's width as the floor; with steps
  narrowed to 0.12 m the COG rolled over the narrow foot's outer edge, and so did a 6 N s
  backward push in early double support).

Attributes:
    dcm_feedback: the stabilizer (DCM feedback, continuity, adaptation) on, or the paper's path.
    dcm_lateral: the DCM feedback in y too.
    dcm_uses_lasers: the feedback measures the load (lasers) instead of the encoder COG.
    dcm_phases: where the feedback acts: "double", "single" or "both".
    switch_continuity, swing_tilt_compensation: see above.
    dcm_gain: k [rad/s]. dcm_filter_cutoff: ω_f [rad/s]. zmp_margin: [m].
    max_offset: bound of the COG reference offset [m] (anti-windup).
    step_adaptation: move footsteps (true) or keep the plan's.
    adaptation_threshold: [m]. adaptation_min_remaining, adaptation_start: [s].
    adaptation_zmp_fraction: share of the sole the prediction lets the ankle use.
    max_step_length, max_step_back: [m]. min_step_width, max_step_width: [m].
    allow_narrowing: adapted steps may be narrower than the plan's width (to min_step_width).
    replan_at_touchdown: an adapted step keeps the current single support's plan and the
        re-planned pattern takes over at touchdown (false: at once).
    max_adaptation: [m].
    terrain_swing: beyond the paper (issue 16): touchdown-ended swings on ground the pattern
        does not know (``control.swing``: DOB touchdown, landing height and pitch from the
        ground estimate, the COG height following the landed foot).
"""

from typing import Literal

from pydantic import Field

from flexbiped.params.base import NonNegative, Positive, StrictModel


class BalanceParams(StrictModel):
    """See the module docstring."""

    dcm_feedback: bool = False
    dcm_lateral: bool = False
    dcm_uses_lasers: bool = False
    dcm_phases: Literal["double", "single", "both"] = "double"
    switch_continuity: bool = True
    swing_tilt_compensation: bool = True
    dcm_gain: NonNegative = Field(default=1.0, le=50.0)
    dcm_filter_cutoff: Positive = Field(default=25.0, le=500.0)
    zmp_margin: NonNegative = Field(default=0.02, le=0.1)
    max_offset: Positive = Field(default=0.15, le=1.0)
    step_adaptation: bool = False
    adaptation_threshold: NonNegative = Field(default=0.03, le=0.5)
    adaptation_min_remaining: NonNegative = Field(default=0.12, le=2.0)
    adaptation_start: NonNegative = Field(default=0.15, le=2.0)
    adaptation_zmp_fraction: Positive = Field(default=0.5, le=1.0)
    max_step_length: Positive = Field(default=0.42, le=1.0)
    max_step_back: NonNegative = Field(default=0.10, le=1.0)
    min_step_width: Positive = Field(default=0.12, le=1.0)
    allow_narrowing: bool = False
    replan_at_touchdown: bool = False
    max_step_width: Positive = Field(default=0.34, le=1.0)
    max_adaptation: Positive = Field(default=0.25, le=1.0)
    terrain_swing: bool = False
