"""Parameters of the walking stabilizer (issue 15): DCM feedback and step adaptation.

Everything here is beyond the paper; each part is a named switch that travels into results
(``Walker.options()``). Defaults and where they come from:

* ``dcm_gain`` k = 2 rad/s: the DCM error decays as e^{−kt} while the ZMP stays inside the
  feet. It sets the DCM loop's slow pole at about −k, below the LIPM's ω = 4.19 rad/s and the
  ankle resonance ω_a = 6.3 rad/s, where the reaction-force loop works. The combined loop
  (``control.balance.loop_model``, tested with python-control) is stable for the
  gravity-aware set (slowest pair −1.26 ± 1.76j, damping ≥ 0.32 at k = 2) and for robust.
  **Measured in the simulation it is not**: the nominal gravity-aware walk with the feedback
  on oscillated and grew at ≈ 0.75 Hz and fell for k ≥ 1 (k = 0.5 walked, Δx_g band RMS
  12.6 mm against 5.4 mm without) — hence ``dcm_feedback`` defaults to false (see the issue
  15 note: the linear model omits double support, the ZMP bound and the sole's roll).
* ``dcm_filter_cutoff`` ω_f = 25 rad/s: the measured DCM is low-passed (second order, two
  real poles at −ω_f) — above the DCM and reaction-force loops, so it barely shifts them,
  and low enough that the 50 µm laser steps and encoder noise in ξ = x + ẋ/ω stay ≈ 1 mm.
  The filter gives ξ̇ too, which the feed-forward through the flexible ankle needs (the
  combined loop without it is unstable for the gravity-aware set: a pair at +0.6 rad/s).
* ``zmp_margin`` 0.02 m inside the sole edges for the stabilizer's ZMP.
* Step adaptation: when the DCM error predicted at touchdown exceeds ``adaptation_threshold``
  the swing foot's landing moves by it (capture-point stepping), within
  ``max_step_length`` (fore/aft from the support foot), step widths in
  [``min_step_width``, ``max_step_width``] (the lateral crossover constraint: the swing foot
  never lands closer than ``min_step_width`` to the support foot's centre line, nor on its
  other side) and at most ``max_adaptation`` from the plan; no adaptation in the last
  ``adaptation_min_remaining`` of a swing.

Attributes:
    dcm_feedback: DCM (capture-point) feedback on (true) or the pattern tracked as the paper.
    dcm_lateral: the DCM feedback in y too (default false: see below).
    dcm_gain: k [rad/s].
    dcm_filter_cutoff: ω_f [rad/s].
    zmp_margin: [m].
    max_offset: bound of the COG reference offset [m] (anti-windup of the offset pendulum).
    step_adaptation: move footsteps (true) or keep the plan's.
    adaptation_threshold: [m]. adaptation_min_remaining: [s].
    max_step_length: [m]. min_step_width, max_step_width: [m]. max_adaptation: [m].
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
    dcm_gain: NonNegative = Field(default=2.0, le=50.0)
    dcm_filter_cutoff: Positive = Field(default=25.0, le=500.0)
    zmp_margin: NonNegative = Field(default=0.02, le=0.1)
    max_offset: Positive = Field(default=0.15, le=1.0)
    step_adaptation: bool = True
    adaptation_threshold: NonNegative = Field(default=0.03, le=0.5)
    adaptation_min_remaining: NonNegative = Field(default=0.12, le=2.0)
    adaptation_start: NonNegative = Field(default=0.15, le=2.0)
    adaptation_zmp_fraction: Positive = Field(default=0.5, le=1.0)
    max_step_length: Positive = Field(default=0.42, le=1.0)
    max_step_back: NonNegative = Field(default=0.10, le=1.0)
    min_step_width: Positive = Field(default=0.12, le=1.0)
    max_step_width: Positive = Field(default=0.34, le=1.0)
    max_adaptation: Positive = Field(default=0.25, le=1.0)
