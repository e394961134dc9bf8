"""Sensor parameters: the two laser distance sensors (Keyence LK-500 like), the encoders, the
IMU (Bosch BMI088 class, beyond the paper) and scheduled sensor faults."""

import math

from pydantic import Field, field_validator, model_validator

from flexbiped.params.base import Finite, NonNegative, Positive, Probability, StrictModel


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
        delay: sample delay [s] (a multiple of the control period): the reading in the
            measurement of period k was taken delay seconds earlier. The paper's lasers are
            sampled every 1 ms (Sec. II) and read in the same period: 0.
    """

    spacing: Positive = 0.41
    height: Positive = 0.69
    forward_offset: Positive = Field(default=0.50, le=1.0)
    range_min: Positive = 0.25
    range_max: Positive = 0.75
    resolution: NonNegative = 50e-6
    noise: NonNegative = 0.0
    dropout: Probability = 0.0
    delay: NonNegative = Field(default=0.0, le=0.05)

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


_DEG = math.pi / 180.0
_G = 9.80665


class ImuParams(StrictModel):
    """IMU on the pelvis (``model.imu``): a 3-axis gyro and accelerometer sampled at 1 kHz.

    Figures of a Bosch Sensortec BMI088 (data sheet BST-BMI088-DS001, rev. 1.3–1.4, Table 1
    gyroscope, Table 2 accelerometer, typical values), a MEMS IMU sold for drones and robots:

    * gyro output noise density 0.014 °/s/√Hz → ``gyro_noise_density`` 2.44e-4 rad/s/√Hz;
    * gyro zero-rate offset ±1 °/s → ``gyro_bias_sigma`` 0.0175 rad/s (σ of the bias drawn
      at start-up, per axis);
    * gyro bias stability 2 °/h → 9.7e-6 rad/s; modelled as a random walk that drifts by that
      much over τ = 100 s: ``gyro_bias_walk`` = 9.7e-6/√100 ≈ 1e-6 rad/s/√s;
    * accelerometer output noise density 160 µg/√Hz (±3 g range) → ``accel_noise_density``
      1.57e-3 m/s²/√Hz;
    * accelerometer zero-g offset ±20 mg → ``accel_bias_sigma`` 0.196 m/s²;
    * accelerometer bias drift: not given by the data sheet; ``accel_bias_walk`` 4e-5
      m/s²/√s (≈ 40 µg over 100 s) is our assumption for this class, stated as such.

    Discrete white noise per sample: σ = noise density / √dt (the continuous-to-discrete
    convention of Kalibr's IMU noise model), i.e. 7.7e-3 rad/s and 0.050 m/s² at 1 kHz.

    Attributes:
        enabled: the robot carries the IMU (its readings reach the Measurement).
        gyro_noise_density [rad/s/√Hz], gyro_bias_sigma [rad/s], gyro_bias_walk [rad/s/√s].
        accel_noise_density [m/s²/√Hz], accel_bias_sigma [m/s²], accel_bias_walk [m/s²/√s].
        noise_scale: multiplies every noise, bias and walk figure (``--imu-noise-scale``).
        delay: sample delay [s] (multiple of the control period); the BMI088's digital
            low-pass at 1 kHz ODR adds ≈ 1 ms of group delay on the chip — not modelled by
            default (0).
        fault_bias_step: gyro bias step of the ``imu-bias`` fault [rad/s] (≈ the data sheet's
            zero-rate offset, 1 °/s, on every axis).
    """

    enabled: bool = True
    gyro_noise_density: NonNegative = 0.014 * _DEG
    gyro_bias_sigma: NonNegative = 1.0 * _DEG
    gyro_bias_walk: NonNegative = 2.0 * _DEG / 3600.0 / 10.0
    accel_noise_density: NonNegative = 160e-6 * _G
    accel_bias_sigma: NonNegative = 20e-3 * _G
    accel_bias_walk: NonNegative = 4e-5
    noise_scale: NonNegative = Field(default=1.0, le=1000.0)
    delay: NonNegative = Field(default=0.0, le=0.05)
    fault_bias_step: Finite = 1.0 * _DEG


class SensorParams(StrictModel):
    """All sensors.

    Attributes:
        faults: scheduled faults, ``"NAME@T"`` strings (``params.faults``; e.g.
            ``"laser-left@5"``), applied by the simulated sensors from time T on.
        foot_gyros: beyond the paper — the robot carries a gyro on each foot (``model.imu``),
            of the pelvis IMU's class: ``imu``'s gyro figures, noise scale and delay; the
            simulated sensors fill ``Measurement.foot_gyro`` and the controller's fusion
            reads the sole's pitch from them (``control.estimation.hinge_gyro``). Off by
            default: the paper's and issue 14's sensing.
    """

    laser: LaserParams = Field(default_factory=LaserParams)
    encoder: EncoderParams = Field(default_factory=EncoderParams)
    imu: ImuParams = Field(default_factory=ImuParams)
    faults: list[str] = Field(default_factory=list)
    foot_gyros: bool = False

    @field_validator("faults")
    @classmethod
    def _faults(cls, v: list[str]) -> list[str]:
        from flexbiped.params.faults import parse_fault

        for spec in v:
            parse_fault(spec)  # raises ValueError naming the bad spec
        return v
