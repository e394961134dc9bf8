"""Parameters of the walking stabilizer (issue 15): DCM feedback and step adaptation.

Everything here is beyond the paper; each part is a named switch that travels into results
(``Walker.options()``). ``dcm_feedback`` is the master switch (CLI ``walk --stabilizer``):
off, the walker is the paper's controller on the fixed pattern, bit for bit. It is **off by
default**: the baselines and the reproduction stay the paper's path, and issue 15's targets
are not all met (backward pushes late in single / early in double support, the fast
cadences).

**Pushes while walking** (``examples/push_table.py``: the largest 0.2 s push a 4-step walk
survives, doubling from 2 N s and bisecting to 0.5 N s; N s forward / backward / sideways;
issue 15's target ≥ 10 / ≥ 10 / ≥ 6 at every phase; measured 2026-12-15 with
``balance.terrain_swing`` available):

=====================  ==============  ==============  ==============  ==============
set, stabilizer        early single    late single     early double    late double
=====================  ==============  ==============  ==============  ==============
gravity-aware, off     6 / 9 / 3.5     3 / 5 / 8       22 / 3.5 / 11   18.5 / 5.5 / 10.5
gravity-aware, main    10.5 / 8.5 / 6  3 / 3.5 / 7     22 / 3 / 14     16.5 / 4.5 / 9
gravity-aware, pushes  12 / 10 / 10    13.5 / 7.5 / 9  25 / 6 / 14     18 / 10 / 11
same, 1 ms delay       12 / 10 / 8     14.5 / 6.5 / 9  24.5 / 5.5 / 14 17 / 10 / 10.5
gravity-aware, on      13 / 10 / 10    15 / 8.5 / 9    24.5 / 6 / 14   18 / 10 / 10.5
same, 1 ms delay       12.5 / 10 / 8   14 / 8 / 9      24 / 5.5 / 14   17 / 10 / 10
same, default delay    12.5 / 10 / 8.5 15 / 8.5 / 9    24.5 / 7 / 14   17.5 / 10 / 10.5
same, no hold          12 / 10 / 8.5   15 / 7 / 9      24.5 / 7 / 14   17.5 / 10 / 11
same, sole roll 0.12   13 / 9.5 / 10   15 / 10 / 9     24.5 / 6 / 14   18 / 10 / —
paper, main            13 / 7 / 6      11 / 5.5 / 8.5  23.5 / 0 / 12.5 17.5 / 0 / 12.5
paper, pushes          13 / 8.5 / 8.5  13 / 7.5 / 8    25.5 / 5 / 13.5 16.5 / 8.5 / 9.5
paper, on              13 / 9.5 / 8.5  13 / 9 / 8      26 / 5 / 13.5   16.5 / 8 / 9.5
=====================  ==============  ==============  ==============  ==============

("main": the stabilizer before the fixes below; "pushes": with them, before
the lift-off hold; "on": the lift-off hold on; "1 ms delay":
``sim.sensor_delay`` 0.001 (the rows above it: 0); "default delay": one control period
(``sim.sensor_delay`` None, with its delay design; "no hold": ``lift_off_hold``
false there); "sole roll 0.12": ``front_foot_sole_roll`` 0.12, "—" not measured.)
Robust falls in the nominal 4-step walk (6.7 s, the final double support) with the
stabilizer on or off: 0 in every cell. Survival on the grid 2, 4, … N s below each entry:
``push_table.py grid`` (gravity-aware, on: every cell survives 2, 4, … up to its target
except late single support backward at 10 and early double support backward at 8 and 10:
the table is monotonic where it is read). The misses left: backward 8.5 N s late in single
and 6 N s early in double support (7 at the default delay, with or without the hold); 10 N s
late in single support is caught with ``front_foot_sole_roll`` 0.12, which loses early
single support backward (9.5).

Why backward pushes were lost (the logs' true centre of pressure and bush forces; the
figures of this analysis are drawn by ``examples/push_table.py figure``):

1. At touchdown the robot leans back on the rear hinge (Δx_g −8 … −15 mm in the nominal walk,
   −20 mm after a backward push), and the front foot, held at its landing in the rear foot's
   *rigid* frame, hovers r · Δx_g/ℓ above the floor: in the nominal 8-step walk its first
   20 N came 0.03–0.23 s into the 0.4 s double support, and three of seven double supports
   carried no load on it over their first 0.2 s; after 6–10 N s backward late in single
   support it carried none during the whole double support.
2. Meanwhile the pattern moves the COG across to the front foot through the rear foot
   alone: the true COP sits at the rear heel (x, 4.2–4.5 s: 0.04–0.06 m, the heel edge at
   0.035) — the rear sole rolls onto its heel, which the lasers read as "deflection" (−43 …
   −100 mm where the spring had −20 mm) — and when the front foot finally takes the load, in
   one jump (780–1500 N spikes), the COG arrives with excess speed: the DCM 8 cm ahead of
   the plan in x and 3–5 cm outward in y.
3. In the next single support the lateral DCM passes the new support sole's outer edge and
   the robot rolls over it: the "backward" falls are lateral falls, which no step can catch
   (the swing foot may not cross over), and which step adaptation, acting on the landing
   before the touchdown, did not prevent.
   (The ``main`` row's 3 N s late in single support forward was an artefact of the
   bisection: survival was not monotonic there — 4 N s fell, 6–10 N s walked on.)

The fixes (on with ``dcm_feedback``): ``front_foot_follows_lean`` — in double support the
front foot's target follows the floor down by r · Δx_g/ℓ when the measured lean is backward,
at most the spring's lean with the weight on the heel edge, M g · heel / k_θ = 0.059 rad
(first 20 N after 0.02–0.12 s, 40–50 N over the first 0.2 s; band RMS 5.85 → 5.41 mm);
``double_support_reaction`` — the reaction force (22) acts in double support too, as in the
paper, where the COG law is stable on the pendulum plant (``loop_model.cog_law_growth``:
gravity-aware −3.7 rad/s; eq. 29 +1.11 rad/s, and with it the paper set fell in the nominal
walk), and only with the front foot down (not with ``terrain_swing``, whose swing owns the
foot's height: with both the level walk fell; without the front foot down the nominal walk
fell too). ``controller.reaction_in_double_support`` fades it out there by default because
the deflection jumped at each touchdown as the front foot took the load. Nominal 8-step
gravity-aware walk: Δx_g band RMS 5.45 mm off, 5.85 before these fixes, **4.68** now
(travel 0.974).

Tried and not kept (measured on 8–9 of the failing cells): step adaptation on (with the
front foot down: ±0.5–2 N s per cell, no cell gained beyond 0.5); the DCM feedback in both
phases (no change) or laterally (the nominal walk falls); lowering the front foot by the
whole lean the lasers see (3 or 5 cm: no change); clamping Δx_g to the spring's range in the
reaction force (no change); the front foot lowered until the DOB touchdown estimate sees
load (everything fell); the swing foot lowered by the backward lean over its descent in
single support too (early single support and late double support backward then fell;
nominal band RMS 5.70 mm).

``lift_off_hold`` (step-timing adaptation, ``control.balance.lift_off_hold``; on with the
stabilizer): the double support is extended, and the rest of the pattern re-planned from the
shifted timing (``WalkingPattern``'s per-step ``double_supports``, continuing from the plan's
own state: no COG jump), when the load's DCM is behind the plan by more than
``hold_fraction`` of the heel (f h = 45 mm; by the lag, error / the plan's DCM speed) or
behind the front ankle by as much at the planned lift-off (+``hold_increment``); at most
``max_hold`` per step. It fires in no double support of the nominal walk at the default
delay (8 steps: band RMS 4.68 mm, travel 0.974, unchanged); at 1 ms delay once (5.39 → 5.37
mm, travel 0.969 → 0.997). Push table (rows "pushes" → "on" above): late single support
backward 7.5 → 8.5 N s, forward 13.5 → 15, early single support forward 12 → 13; early
double support forward 25 → 24.5 and late double support sideways 11 → 10.5 (the hold fires
in a later step there; both stay far above the targets); paper set backward 8.5 → 9.5 early
and 7.5 → 9 late in single support, late double support backward 8.5 → 8.

Why the two backward cells stay short of 10 N s: x is caught (the DCM reaches the front sole
at the held lift-off), but the robot rolls *laterally*: the rear sole, standing on its heel's
inner corner while the front foot carries nothing (the lean, cause 1), rolls the robot toward
the front foot (true COG 5–13 cm beyond the encoder COG, ``dy_g_comp`` saturated at 20 mm),
and the new support sole stands on its outer edge; early in double support the robot then
stays on that outer edge through the next single support and the next front foot carries
nothing either. ``front_foot_sole_roll`` (off): the front foot follows the lean the lasers
see down beyond the hinge's, by up to 0.12 rad more (they read −43 … −100 mm, 0.09–0.2 rad,
where the spring had −20 mm): with the hold, 10 N s backward late in single support walks
on (without the hold it falls, with 0.06 rad too, 0.09 walks), but 10 N s backward early in
single support falls (0.06 and 0.09 too: the lateral transfer of the held double support
lags, the COG drifts inward in the next single support). Measured and not kept: the lateral
DCM feedback in the held double support (no change); the lift-off also held while the
lateral DCM is more than f of the half width from the front ankle (none of three backward
cells gained); the lag doubled or tripled (with a re-plan through the offset: late single
support 10 N s then fell at 6.5–6.9 s instead of 5.4, 8 N s fell); ``hold_fraction`` 0.2
(early double support backward 7 and 8 N s caught, but it fires in every double support
of the nominal walk: band RMS 6.18 mm, +32 %); a re-plan that put the COG jump into the
stabilizer's offset (the offset kept the old lateral schedule for 0.5 s).

Cadence (issue 15 item 3): the stabilizer is neither needed for the cells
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
  gravity-aware, with the degradation ladder in place), the stabilizer survived 14 without
  adaptation, 13 with it (re-planning at once), 12 re-planning at touchdown
  (``replan_at_touchdown``): the adapted steps move (see ``docs/fig_push_walk.png``) but do
  not yet catch more pushes than the ankle and the COG law. In the agile preset it is on
  (measured 2026-12-15): at 0.4 s + 0.2 s the load lags the plan by the hinge's lean at every
  lift-off, and the adapted steps (shorter, the last ones wider) walk 0.30 m there (the grid
  22 → 23 of 25; the paper's gait unchanged; the preset's push table within ±2.5 N s per
  cell, backward late in single support still 8 N s: README).
* Step adaptation (``control.balance.step_adaptation``): the load's DCM error predicted at
  touchdown under the ankle's DCM law within ``adaptation_zmp_fraction`` of the sole (0.5:
  the flexible ankle does not reach the edge quickly) moves the landing when it exceeds
  ``adaptation_threshold`` (0.03 m: the nominal lateral error stays below), target = the
  landing planned at the step's start + that error; not in the first ``adaptation_start`` of
  a swing (the lift-off transient), not in the last ``adaptation_min_remaining``; within
  ``max_step_length`` ahead of and ``max_step_back`` behind the support foot, step widths in
  [``min_step_width``, ``max_step_width``] (the lateral crossover constraint), at most
  ``max_adaptation`` from the plan; and no narrower than the plan's ``gait.step_width``
  unless ``allow_narrowing`` (measured with the degradation ladder in place: a 6 N s sideways
  push early in single support, caught with the plan's width as the floor; with steps
  narrowed to 0.12 m the COG rolled over the narrow foot's outer edge, and so did a 6 N s
  backward push in early double support).

Attributes:
    dcm_feedback: the stabilizer (DCM feedback, continuity, adaptation) on, or the paper's path.
    dcm_lateral: the DCM feedback in y too.
    dcm_uses_lasers: the feedback measures the load (lasers) instead of the encoder COG.
    dcm_phases: where the feedback acts: "double", "single" or "both".
    switch_continuity, swing_tilt_compensation, front_foot_follows_lean: see above.
    front_foot_sole_roll: [rad] the rear sole's roll onto its heel that the front foot
        follows down beyond the hinge's lean (0: the hinge's alone; see ``lift_off_hold``
        above).
    double_support_reaction: the reaction force in double support with the stabilizer,
        where the COG law is stable on the pendulum plant (see above).
    dcm_gain: k [rad/s]. dcm_filter_cutoff: ω_f [rad/s]. zmp_margin: [m].
    max_offset: bound of the COG reference offset [m] (anti-windup).
    step_adaptation: move footsteps (true) or keep the plan's.
    adaptation_threshold: [m]. adaptation_min_remaining, adaptation_start: [s].
    adaptation_zmp_fraction: share of the sole the prediction lets the ankle use.
    adaptation_swing_momentum: the prediction counts the DCM the swing foot's own move to
        the new landing costs (its braking moves the DCM back by κ = 0.09–0.26 of the
        shortening; ``control.balance.step_adaptation``). Measured (2026-12-15, agile
        preset, 10 N s backward early in single support): step 2 lands at 0.195 m instead
        of 0.213 m and the robot still falls (5.91 s); not in the preset.
    heading_pelvis_on_support: with the yaw rows active (``controller.odometry`` ``imu``,
        ``control.heading``), in single support the pelvis yaw is held to the support foot's
        planned yaw instead of the world's; the swing foot still lands on the plan's world
        yaw (issue 15). The support hip yaw then puts no yaw moment on the
        floor: a pelvis servoed to the world turns it through the support hip yaw, and its
        reaction turns the support foot on its bushes further when the foot's friction
        moment drops (the load on one edge). Measured (agile preset with ``odometry =
        "imu"``, 10 N s backward early in single support): the support foot turned +2.4 →
        +20.9° in the next single support (+41° at most) and the robot fell (6.11 s); with
        this option the walk ends with the heading 0.04° off. Off by default.
    load_share_from_zmp_cmd: with ``gait.double_support_load``, the front foot's share of
        the weight in double support follows the ZMP the stabilizer asks for (the plan's
        ZMP plus its offset δp) instead of the plan's ZMP: the lever rule of the ZMP the
        feedback wants, so that the load law does not move the COP forward on the plan's
        schedule while the DCM is behind (``Walker._fill``). Measured (2026-12-15,
        agile preset, 10 N s backward early in single support, the sim's truth): with the
        plan's share the front foot took 58 → 272 N over the double support after the
        adapted step while the true DCM stood at 0.08–0.10 m, 2–5 cm *behind* the rear ankle
        (0.123 m); the COP went from the rear heel (0.046 m) to 0.114 m, ahead of the DCM,
        and held it back (0.073 → 0.105 m). The rear foot lifted off with the DCM 3 cm
        behind the front sole's heel, and the robot fell backward in the next single
        support (5.91 s). With the share from δp the COP stays on the rear heel for the
        first half (0.042–0.065 m), the DCM reaches 0.147 m at the lift-off (over the front
        sole) and the walk goes on.
    max_step_length, max_step_back: [m]. min_step_width, max_step_width: [m].
    allow_narrowing: adapted steps may be narrower than the plan's width (to min_step_width).
    replan_at_touchdown: an adapted step keeps the current single support's plan and the
        re-planned pattern takes over at touchdown (false: at once).
    max_adaptation: [m].
    lift_off_hold: step-timing adaptation (``control.balance.lift_off_hold``, see above).
    hold_fraction: f, the share of the heel behind the plan / the front ankle that
        triggers it (0.5: ``adaptation_zmp_fraction``'s, the sole share the flexible ankle
        uses in time). hold_lag_factor: the extension per lag (1: the lag itself).
    hold_start: no lag check in the first [s] of a double support (the touchdown).
    hold_increment, max_hold: [s].
    front_lean_by_root_load: the backward lean the front foot follows down in double support
        is bounded by the root foot's measured load (``FrontFoot.lean_bound``; off by default).
    terrain_swing: beyond the paper (issue 16): touchdown-ended swings on ground the pattern
        does not know (``control.swing``: DOB touchdown, landing height and pitch from the
        ground estimate, the COG height following the landed foot).
    terrain_lean: beyond the paper (issue 16): the COG along gravity over a tilted support
        sole — the sole's pitch to the world from the pelvis gyro, the encoders and the
        ankle torque (``control.estimation.sole_tilt``), the COG reference and the
        stabilizer's measured COG moved by z_g tan ψ along the sole (``control.walker``).
    landing_compliance: beyond the paper (issue 16): in double support the landed ankle's roll
        turns its sole onto the ground while the DOB's COP estimate sits on one edge
        (``control.balance.landing_compliance``).
    terrain_cog_follows_search: with ``terrain_swing``, in double support the COG height
        follows the late search's depth until the foot lands (``TerrainSwing.
        cog_follows_search``; off: it steps by the landed height at a landing inside the
        double support).
    terrain_landing_pitch: with ``terrain_swing``, the landing sole pitched to the line the
        map's single-support samples give under it (``TerrainWalk._landing_pitch``).
    terrain_pitch_feedforward: with ``terrain_landing_pitch``, the pendulum-inverse
        feed-forward (``control.feedforward``) runs with gravity tilted by the root sole's
        pitch (``TerrainSwing.support_pitch``: the landed map pitch, re-measured by the IMU
        early in single support), and the COG lean over a pitched root is a step at the
        root switch (``control.terrain_walk``); on by default (it acts only with
        ``terrain_landing_pitch`` and a running IMU, and only on a pitched root: level
        ground unchanged to the digit); false: ``terrain_landing_pitch`` as it was.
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
    front_foot_follows_lean: bool = True
    front_foot_sole_roll: NonNegative = Field(default=0.0, le=0.5)
    double_support_reaction: bool = True
    dcm_gain: NonNegative = Field(default=1.0, le=50.0)
    dcm_filter_cutoff: Positive = Field(default=25.0, le=500.0)
    zmp_margin: NonNegative = Field(default=0.02, le=0.1)
    max_offset: Positive = Field(default=0.15, le=1.0)
    step_adaptation: bool = False
    adaptation_threshold: NonNegative = Field(default=0.03, le=0.5)
    adaptation_swing_momentum: bool = False
    load_share_from_zmp_cmd: bool = False
    heading_pelvis_on_support: bool = False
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
    terrain_lean: bool = False
    terrain_cog_follows_search: bool = False
    landing_compliance: bool = False
    terrain_landing_pitch: bool = False
    terrain_pitch_feedforward: bool = True
    lift_off_hold: bool = True
    hold_fraction: Positive = Field(default=0.5, le=1.0)
    hold_lag_factor: Positive = Field(default=1.0, le=10.0)
    hold_start: NonNegative = Field(default=0.02, le=1.0)
    hold_increment: Positive = Field(default=0.1, le=1.0)
    max_hold: NonNegative = Field(default=0.4, le=1.0)
    front_lean_by_root_load: bool = False
