"""Controller parameters: Table I of the paper plus the decisions of DESIGN.md."""

from typing import Literal

from pydantic import Field, field_validator

from flexbiped.params.base import Finite, NonNegative, Positive, StrictModel

GainSetName = Literal["robust", "paper", "gravity-aware"]
GAIN_SETS: tuple[str, ...] = ("robust", "paper", "gravity-aware")


def _three(v: list[float]) -> list[float]:
    if len(v) != 3:
        raise ValueError(f"needs 3 values (x, y, z), got {len(v)}")
    return v


def _twelve(v: list[float]) -> list[float]:
    if len(v) != 12:
        raise ValueError(f"needs 12 values (support leg first, then swing leg), got {len(v)}")
    return v


class ControllerParams(StrictModel):
    """Gains and observer settings of the whole-body controller (Table I, Sec. III-IV).

    Joint-indexed vectors are ordered support leg first (hip yaw, hip roll, hip pitch, knee,
    ankle pitch, ankle roll), then the swing leg in the same order, as Table I.

    Attributes:
        K_gp_robust, K_gv_robust: COG PD gains of the robust set [1/s², 1/s] (Table I).
            The y and z entries are shared by every gain set.
        K_fp, K_fv: swing-foot PD gains [1/s², 1/s] (eq. 23, Table I).
        K_r: override of the reaction-force gain [1/kg] of the chosen set (``None``: the set's
            own value). The sweep's ``K_r``.
        workspace_observer_cutoff: g_g [rad/s] of the COG and swing-foot workspace observers;
            None (default): designed per task direction for the design delay
            (``control.delay_design``: Table I's 100 rad/s where the delay allows, down to
            30 rad/s; 72 rad/s for the vertical COG at zero delay).
        joint_dob_cutoff: cut-off of each joint disturbance observer at zero delay [rad/s];
            with ``delay_aware_dob`` the design raises it to keep the observer's lag plus the
            delay at this value's (``control.delay_design`` formula 6: 1500 at 1 ms).
        delay_aware_dob: apply formula 6 (default true); false: ``joint_dob_cutoff`` as is.
        null_Kp, null_Kv: K_p^null, K_v^null of eq. (19) [1/s², 1/s].
        weights: diagonal of W of the weighted pseudo-inverse (Table I lists 11; the 12th is 1).
        singularity_damping: λ² of the damped pseudo-inverse near singular J W⁻¹ Jᵀ [m²/s⁴].
        ankle_spring_feedforward: feed the laser-estimated ankle-spring torque forward into
            the support ankle-pitch command (DESIGN.md: DOB lag otherwise acts as negative
            damping on the spring).
        velocity_filter_cutoff: cut-off of the encoder velocity filter [rad/s].
        deflection_filter_cutoff: cut-off of the low-pass on the laser Δx_g [rad/s].
        laser_hold_time: how long the last good laser estimate is held when data is invalid [s].
        laser_blend_time: time over which the COG gains blend to the fallback (robust x gains,
            no reaction force) after a laser fault, and back when the data return [s]; also
            the blend-in after the calibration.
        pattern_feedforward: for gain sets with K_r > 0, command the motor side with the
            inverse of the pendulum plant during single support, so that the true COG (the
            load side), not the motor side, follows the pattern (``control.feedforward``).
        lateral_tilt_compensation: beyond the paper — eq. (1) on the measured beams minus the
            same on the rigid prediction is the whole robot's roll on the floor (a foot
            tipping on its edge), which the encoders cannot see; its lateral COG shift
            Δy_g = −z_g tan(roll), limited to ±``lateral_tilt_limit``, is added to the y
            command. Without it the stiff y law keeps pulling the encoder COG back, which
            demands a lateral ZMP beyond the foot edge and feeds the tipping: with it the
            gravity-aware walk survived ankle stiffness scales 0.8–2.0 (0.6–0.7 fell), without it
            0.8–1.2 and 2.0 (1.4 and 1.7 fell tipping sideways) — measured with the reaction
            force still applied in double support; empirical, not derived. Set false for the
            paper's COG law.
        lateral_tilt_limit: bound of that y-command shift [m].
        reaction_in_double_support: apply the reaction-force feedback (22) in double support
            too, as the paper does (true). The default, false, fades it out there (30 ms
            low-pass): with both feet down, the laser deflection relative to the rear (root)
            foot is no pendulum deflection — it jumps by ~+20 mm at every touchdown as the
            front foot takes the load — and feeding it back drove the COG ahead. Measured on
            the gravity-aware walk over ankle-stiffness scales: with the fade 0.6–2.0 walk (0.5
            falls); without it 0.5 and 0.8–2.0 walk, 0.6 and 0.7 fall; nominal Δx_g band RMS
            3.9 mm with the fade, 2.8 mm without.
        compliant_double_support: beyond the paper — in double support the non-root foot
            stands on the floor, and eq. (23) with K_fp, K_fv would servo its rigid-model sole
            position, which moves with the unmodelled deflection of that foot's own flexible
            hinge under load: measured on the gravity-aware walk's final stance, the sole
            error stayed within ±1 mm while the load swung between the feet (0–300 N) at
            ≈ 5.8 Hz and the true COP by 290 mm peak to peak. A foot on the floor is a
            contact, not a trajectory: with this option (default true) its gains blend
            (20 ms) to ``K_fp_double_support``, ``K_fv_double_support`` there and back at
            lift-off. False keeps eq. (23) with K_fp, K_fv throughout, as the paper.
        K_fp_double_support, K_fv_double_support: those gains [1/s², 1/s]: ω = √50 ≈ 7 rad/s,
            critically damped (2ω ≈ 14.1), five times below the 36 rad/s of the chatter and
            near the ankle resonance, so the foot's servo cannot close a loop through the
            hinge spring. Measured, COP range over the final 1 s: K_fp = 2500: 290 mm;
            250 (ω 16): 34 mm; 50: 10 mm.
        laser_terms_for_robust: the terms above that read the lasers
            (``ankle_spring_feedforward``, ``lateral_tilt_compensation``) act only for gain
            sets with K_r > 0 (paper, gravity-aware) unless this is true. Default false: the
            paper's robust controller has no laser feedback at all, and neither has ours.
        encoder_hold_time: a non-finite encoder reading holds that joint's last good angle
            for at most this long [s] (counted); after it the joint's motor is left limp
            (zero torque) while the others go on. 20 ms: a few lost frames of a joint bus.
        nominal_inertia: the joint DOBs' nominal inertia: ``coupled`` (default), the 12×12
            inertia of the free-floating rigid model, ((M⁻¹)_aa)⁻¹ — never above what the
            motors really see, in any contact state, so the DOBs are stable for any delay
            (``control.delay_design`` formula 1); ``diagonal``: one inertia per joint with the
            other joints locked (before issue 14; up to 3× too large on the hip pairs).
        design_delay: the sensing-to-actuation delay [s] the controller is designed for
            (``control.delay_design``); None (default): the loop's ``sim.sensor_delay``.
        delay_aware_gains: bound each task direction's PD gains by the delay design
            (formula 5; only the vertical COG is bounded at 1–4 ms). False: the gains as
            configured, whatever the delay.
        laser_gate: largest plausible jump of a beam from its prediction [m]; a larger one
            (e.g. a beam that meets a foot) marks the reading invalid.
        estimator: how the controller estimates the deflection (``control.estimation``):
            ``"lasers"`` the paper's eqs. (1)–(4) alone (the sensing of the paper's figures,
            which ``reproduce`` uses for them); ``"fusion"`` (default) encoders + IMU +
            lasers with the zero reference corrected for the static load, and the
            degradation ladder down to a safe stop (``control.modes``). Fusion is the
            default because it is what a robot should run: a lost laser degrades it one
            rung instead of dropping the reaction-force law, and its estimate is the more
            accurate one (identification: 10.3 % → 0.9 % of the RMS).
        ground_estimator: beyond the paper (issue 16) — the ground under the beams relative to
            the support sole (``control.estimation.ground``): ``off`` (eqs. 1–4 as the paper),
            ``edges`` (step edges and re-rootings onto a step re-referenced), ``torque``
            (also slopes, with the support ankle's DOB load torque / k_θ as the slow lean).
        odometry: beyond the paper (issue 16) — the support foot's world yaw the controller
            turns the plan into its frame with (``control.estimation.odometry``, ``heading``):
            ``plan`` (the plan's footprint yaw: 0 on the straight gait, the paper's
            controller), ``encoders`` (chained through the feet at each touchdown), ``imu``
            (the pelvis gyro's heading: it catches the feet turning on the floor), ``auto``
            (default): ``imu`` for a footstep plan (``walk --plan/--turn/...``), ``plan`` for
            the paper's gait (bit for bit the paper's path; ``--odometry imu`` keeps its
            heading on long walks).
    """

    K_gp_robust: list[Finite] = Field(default_factory=lambda: [2500.0, 2500.0, 2500.0])
    K_gv_robust: list[Finite] = Field(default_factory=lambda: [100.0, 100.0, 100.0])
    K_fp: list[Finite] = Field(default_factory=lambda: [2500.0, 2500.0, 2500.0])
    K_fv: list[Finite] = Field(default_factory=lambda: [100.0, 100.0, 100.0])
    K_r: Finite | None = None
    workspace_observer_cutoff: Positive | None = None
    joint_dob_cutoff: Positive = 600.0
    delay_aware_dob: bool = True
    null_Kp: list[NonNegative] = Field(
        default_factory=lambda: [400.0, 1600.0, 2500.0, 0, 0, 0, 400.0, 400.0, 0, 0, 1600.0, 4900.0]
    )
    null_Kv: list[NonNegative] = Field(
        default_factory=lambda: [40.0, 80.0, 100.0, 0, 0, 0, 60.0, 60.0, 0, 0, 100.0, 140.0]
    )
    weights: list[Positive] = Field(
        default_factory=lambda: [10.0, 10.0, 1, 1, 1, 10.0, 1, 1, 1, 1, 20.0, 1]
    )
    singularity_damping: NonNegative = 1e-6
    ankle_spring_feedforward: bool = True
    velocity_filter_cutoff: Positive = 500.0
    deflection_filter_cutoff: Positive = 1000.0
    laser_hold_time: NonNegative = 0.05
    laser_blend_time: Positive = 0.3
    pattern_feedforward: bool = True
    lateral_tilt_compensation: bool = True
    lateral_tilt_limit: NonNegative = 0.02
    reaction_in_double_support: bool = False
    laser_gate: Positive = 0.005
    estimator: Literal["lasers", "fusion"] = "fusion"
    laser_terms_for_robust: bool = False
    compliant_double_support: bool = True
    K_fp_double_support: list[Finite] = Field(default_factory=lambda: [50.0, 50.0, 50.0])
    K_fv_double_support: list[Finite] = Field(default_factory=lambda: [14.1, 14.1, 14.1])
    encoder_hold_time: NonNegative = 0.02
    nominal_inertia: Literal["coupled", "diagonal"] = "coupled"
    design_delay: NonNegative | None = None
    delay_aware_gains: bool = True
    ground_estimator: Literal["off", "edges", "torque"] = "off"
    odometry: Literal["auto", "plan", "encoders", "imu"] = "auto"

    _v3 = field_validator("K_gp_robust", "K_gv_robust", "K_fp", "K_fv", "K_fp_double_support",
                          "K_fv_double_support")(_three)
    _v12 = field_validator("null_Kp", "null_Kv", "weights")(_twelve)
