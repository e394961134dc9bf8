"""Sensor parameters: the two laser distance sensors (Keyence LK-500 like) and the encoders."""

from pydantic import Field, model_validator

from flexbiped.params.base import NonNegative, Positive, Probability, StrictModel


class LaserParams(StrictModel):
    """Laser distance sensors on the hip plate (Sec. V-B, Fig. 10(b)).

    Attributes:
        spacing: L, the left-right interval of the two beams [m] (eq. 1).
        height: beam-source height above the floor in the nominal posture [m].
        forward_offset: x offset of the sensor bracket ahead of the hip joints [m].
        range_min, range_max: valid measuring range [m].
        resolution: quantization step [m] (50 µm).
        noise: standard deviation of Gaussian noise added to each reading [m].
        dropout: probability that a reading is lost in a period.
    """

    spacing: Positive = 0.41
    height: Positive = 0.69
    forward_offset: Positive = Field(default=0.50, le=1.0)
    range_min: Positive = 0.25
    range_max: Positive = 0.75
    resolution: NonNegative = 50e-6
    noise: NonNegative = 0.0
    dropout: Probability = 0.0

    @model_validator(mode="after")
    def _check(self) -> "LaserParams":
        if self.range_min >= self.range_max:
            raise ValueError(
                f"range_min ({self.range_min}) must be below range_max ({self.range_max})"
            )
        return self


class EncoderParams(StrictModel):
    """Joint encoders of the 12 actuated joints.

    Attributes:
        counts_per_rev: encoder resolution at the joint (after the harmonic gear) [counts/rev].
    """

    counts_per_rev: int = Field(default=800_000, ge=16)


class SensorParams(StrictModel):
    """All sensors."""

    laser: LaserParams = Field(default_factory=LaserParams)
    encoder: EncoderParams = Field(default_factory=EncoderParams)
