"""Walking pattern parameters (Sec. IV-C, Fig. 8)."""

from typing import Literal

from pydantic import Field, model_validator

from flexbiped.params.base import Finite, NonNegative, Positive, StrictModel


class GaitParams(StrictModel):
    """The paper's gait: 1.2 s steps (0.8 s single + 0.4 s double support), 0.25 m steps.

    Attributes:
        steps: number of steps (swing phases).
        step_length: x distance between consecutive footprints [m].
        first_step_length: the first step's length [m] (the paper's 0.125 m).
        single_support: duration of a single-support phase [s].
        double_support: duration of a double-support phase [s].
        first_double_support: the initial double support that moves the COG onto the first
            support foot [s] (2.0 s first step = 1.2 s double + 0.8 s single).
        final_double_support: the last double support that brings the COG to rest [s].
        foot_height: peak height of the swing sole above the floor [m].
        step_width: y distance between the two feet's centre lines [m].
        lateral_amplitude: peak lateral COG excursion toward the support foot [m]; 0 keeps
            the COG in the sagittal plane. ``None`` (default): derived from the step width
            and the timing as the periodic LIPM gait's amplitude
            (``pattern.lateral.periodic_lateral_amplitude``: 0.0656 m for the paper's gait,
            0.050 m for 0.6 s + 0.2 s). A fixed 0.065 m — the hand-tuned value of the paper's
            gait — made the 0.6 s + 0.2 s pattern's lateral ZMP reach 0.71 m (issue 15).
        lateral_zmp_inset: the single-support ZMP's distance inside the support ankle toward
            the midline [m] (``pattern.lateral``); None or 0: on the ankle, as the paper.
            Measured there: helps some fast cadences, breaks the paper's timing; off.
        swing_momentum: the COG pattern corrected for the swing leg's angular momentum so
            that the total ZMP stays on the ankle (``pattern.swing_momentum``; coefficients
            from the controller's rigid model; the straight gait only, not footstep plans).
            Off: the paper's LIPM pattern.
        swing_momentum_feedforward: with ``swing_momentum``, the controller's feed-forward
            through the flexible ankle is told that the pattern's COG ZMP shift d is the
            swing's, not the spring's (``Walker._swing_feedforward``): the motor side then
            follows the pattern. Off: the pendulum inverse as for the paper's pattern (it
            asks the spring for −(M g/ℓ) d / (K_g + M g/ℓ)).
        closing_step: the last step lands beside the previous footprint (the feet end side
            by side) instead of ``step_length`` ahead of it (the paper's: the walk ends
            midway between two footprints ``step_length`` apart).
        landing_lean: the non-root sole's height follows the lean the lasers measure
            (``balance.front_foot.FrontFoot.lean_dz``): the rigid model ignores the support
            hinge's deflection and the sole's roll on its edge, so the front foot hovers
            5–25 mm above the floor at the planned touchdown (measured) and the load crosses
            late. ``"double_support"``: in double support the front foot follows the floor
            down; ``"swing"``: also over the swing's second half. ``"off"`` (default): the
            paper's path, bit for bit.
        stiff_walking_double_support: the front foot keeps the stiff swing gains K_fp, K_fv
            in the walking double supports and becomes compliant
            (``controller.compliant_double_support``) only in the final one; off: compliant
            in every double support.
        double_support_load: the front foot's height in double support follows the plan's
            share of the weight (its DOB load estimate against the plan's ZMP;
            ``FrontFoot.load_dz``); off: the swing law holds the landing height.
        swing_level_rate: the swing ankle's posture law (19) damps the error to its level
            target's rate, not the joint's velocity (``control.balance.swing_ankle_rate``:
            at 0.533 s steps the sole lagged 0.17 rad toe-up and its heel landed 100 ms
            early); off: eq. (19) as the paper.
        swing_follows_lean: with the stabilizer's ``balance.swing_tilt_compensation``, the
            swing sole's height target also moves *down* by the support hinge's backward lean,
            r · Δx_g / ℓ (r the sole's distance ahead of the support ankle; bounded by the lean
            the heel can carry, as the front foot's in double support), blended in over the
            swing's second half, so that it is continuous at touchdown with the double
            support's ``balance.front_foot_follows_lean``. Measured (agile preset, 0.4 s +
            0.2 s × 0.25 m): the hinge leans back by 12–24 mrad over the last 150 ms of single
            support, the sole reached the rigid model's floor on time and hung there 5–7 mm
            above the real one, and took its first 20 N 61–108 ms into the 200 ms double
            support; with it 21–85 ms, but the cells still fall and the grid loses two
            (20 of 25: ``examples/cadence_grid.py``), so it is not in the agile preset
            (``balance.front_foot.FrontFoot.swing_down_dz``). Off: raised only, as before.
        swing_profile: the swing foot's forward profile in single support. ``"quintic"``
            (default): the rest-to-rest quintic, the paper's. ``"sole_margins"``: its peak
            acceleration and deceleration in the ratio of the COP's room toe-ward and heel-ward
            of the ankle (``pattern.swing_profile``; the walker's pattern, from the sole's
            design data): the late-swing deceleration that puts the COP on the heel bushes at
            0.4 s single supports 25 % smaller. Measured (agile preset): the same 23 of 25
            cadence cells walk; with ``swing_momentum`` 0.4 s × 0.35 m walks its 10 steps
            but falls in the final stance. Not in the preset.
        z_g: COG height of the LIPM [m].
        first_support: the support foot of the first single support ("right" as the paper).
    """

    steps: int = Field(default=8, ge=1, le=200)
    step_length: Finite = Field(default=0.25, ge=-0.5, le=0.5)
    first_step_length: Finite = Field(default=0.125, ge=-0.5, le=0.5)
    single_support: Positive = 0.8
    double_support: Positive = 0.4
    first_double_support: Positive = 1.2
    final_double_support: Positive = 1.2
    foot_height: NonNegative = Field(default=0.045, le=0.3)
    step_width: Positive = Field(default=0.16, le=0.6)
    lateral_amplitude: NonNegative | None = Field(default=None, le=0.3)
    lateral_zmp_inset: NonNegative | None = Field(default=None, le=0.1)
    swing_momentum: bool = False
    swing_momentum_feedforward: bool = True
    closing_step: bool = False
    landing_lean: Literal["off", "double_support", "swing"] = "off"
    stiff_walking_double_support: bool = False
    double_support_load: bool = False
    swing_level_rate: bool = False
    swing_follows_lean: bool = False
    swing_profile: Literal["quintic", "sole_margins"] = "quintic"
    z_g: Positive = Field(default=0.56, le=2.0)
    first_support: str = "right"

    @model_validator(mode="after")
    def _check(self) -> "GaitParams":
        if self.first_support not in ("right", "left"):
            raise ValueError(f"first_support must be 'right' or 'left', got {self.first_support!r}")
        return self
