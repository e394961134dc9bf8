"""Simulation and scenario parameters: timing, the push of Figs. 3/12, the walk of Fig. 13."""

from typing import Literal

from pydantic import Field, field_validator, model_validator

from flexbiped.params.base import Finite, NonNegative, Positive, StrictModel


class SimParams(StrictModel):
    """Physics and control timing.

    Attributes:
        timestep: MuJoCo physics step [s].
        control_period: controller period [s]; an integer multiple of ``timestep``.
        seed: seed of every random stream (noise, dropout) of a run.
        sensor_delay: sensing-to-actuation delay [s], an integer multiple of
            ``control_period``: the torques computed from the measurement of period k reach
            the motors at period k + sensor_delay / control_period (``sim.loop``). A real
            driver has at least one period (read, compute, write on the next tick); None
            means one control period, whatever the period. The controller is designed for
            the delay in force (``control.delay_design``; ``controller.design_delay``
            overrides): the walk and the push work at 0–4 ms. Default None: one period
            (issue 14). At 1 ms the joint DOBs run at 1500 rad/s (``control.delay_design``
            formula 6: the observer's lag plus the delay kept at the 600 rad/s design's):
            the final double stance of the walk then settles within ≈ 1 s (COP range over
            the last 1 s 31 mm, 16 mm at 0 delay, 84 mm at 1 ms before formula 6) and the
            ladder's safe stop stands still (COG 0.32 mm peak to peak over the last 1 s; 8.4
            before). The paper's figures in ``reproduce`` use 0
            (``report.reproduce.PAPER_SENSING``).
        terrain: the world's ground, ``flat`` or ``slope:DEG@X``, ``step:HEIGHT@X``,
            ``rough:AMPLITUDE@X`` (``params.terrain``; the controller is not told).
    """

    timestep: Positive = Field(default=0.001, le=0.01)
    control_period: Positive = Field(default=0.001, le=0.02)
    seed: int = Field(default=0, ge=0)
    sensor_delay: NonNegative | None = Field(default=None, le=0.05)
    terrain: str = "flat"

    @field_validator("terrain")
    @classmethod
    def _terrain(cls, v: str) -> str:
        from flexbiped.params.terrain import parse_terrain

        parse_terrain(v)  # raises ValueError naming the bad spec and the valid forms
        return v

    @model_validator(mode="after")
    def _check(self) -> "SimParams":
        ratio = self.control_period / self.timestep
        if abs(ratio - round(ratio)) > 1e-9 or round(ratio) < 1:
            raise ValueError(
                f"control_period ({self.control_period}) must be an integer multiple of "
                f"timestep ({self.timestep})"
            )
        delay = self.delay_seconds / self.control_period
        if abs(delay - round(delay)) > 1e-9:
            raise ValueError(
                f"sensor_delay ({self.sensor_delay}) must be an integer multiple of "
                f"control_period ({self.control_period})"
            )
        return self

    @property
    def delay_seconds(self) -> float:
        """Sensing-to-actuation delay [s] (``sensor_delay``; None: one control period)."""
        return self.control_period if self.sensor_delay is None else self.sensor_delay

    @property
    def delay_periods(self) -> int:
        """Sensing-to-actuation delay in control periods."""
        return int(round(self.delay_seconds / self.control_period))

    @property
    def substeps(self) -> int:
        """Physics steps per control period."""
        return int(round(self.control_period / self.timestep))


class PushParams(StrictModel):
    """The push experiment: single-leg stance on the right foot, a pelvis push along x.

    Attributes:
        push_force: signed x force on the pelvis, world frame [N] (negative = backward).
        push_duration: how long the force is held [s].
        settle_time: stance time before the push starts [s].
        duration: time logged after the release [s].
        swing_lift: height of the lifted (left) foot's sole [m].
    """

    push_force: Finite = Field(default=-15.0, ge=-500, le=500)
    push_duration: Positive = Field(default=0.5, le=10)
    settle_time: Positive = Field(default=2.0, le=30)
    duration: Positive = Field(default=7.0, le=120)
    swing_lift: NonNegative = Field(default=0.05, le=0.2)


class WalkParams(StrictModel):
    """Options of the walking scenario.

    Attributes:
        push_at: time of an optional push during the walk [s] (``-1``: none).
        walk_push_force: x force of that push [N].
        walk_push_duration: its duration [s].
        walk_push_direction: ``x`` (forward for a positive force) or ``y`` (to the left),
            world frame, on the pelvis.
        fall_height: the pelvis below this height [m] counts as a fall.
    """

    push_at: Finite = -1.0
    walk_push_force: Finite = Field(default=0.0, ge=-500, le=500)
    walk_push_duration: Positive = 0.2
    walk_push_direction: Literal["x", "y"] = "x"
    fall_height: Positive = 0.35
