"""The controller's contract with the robot: what it may see and what it returns.

A real robot's driver fills a :class:`Measurement` every control period from its encoders, its
two laser distance sensors and (beyond the paper) its IMU, calls ``Controller.step`` and writes
the :class:`Command`'s torques to the motor drivers. Nothing else reaches the controller: no
force sensor, no simulator state. A driver without an IMU leaves ``gyro``/``accel`` at their
defaults (NaN, invalid); old call sites ``Measurement(t, q, laser, laser_valid)`` still work.

Joint order (both types): the 12 actuated joints in the model's actuator order,
``flexbiped.model.names.ACTUATED_JOINTS``: right hip yaw, hip roll, hip pitch, knee, ankle
pitch, ankle roll, then the same six of the left leg. Angles follow the joint axes of the
model (pitch about +y, roll about +x, yaw about +z; a positive knee angle bends the knee).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass
class Measurement:
    """One control period's sensor readings.

    Attributes:
        t: timestamp of the readings [s], monotonic, from the start of the run.
        q: (12,) encoder joint angles [rad], quantized by the encoder resolution.
        laser: (2,) beam lengths [m], ``[d_l, d_r]`` (left, right sensor, eq. 1); NaN where the
            reading is invalid.
        laser_valid: (2,) bool, False when the reading was lost, out of the 0.25–0.75 m range,
            or the sensor saw nothing. An invalid reading's value is never a number.
        gyro: (3,) angular velocity of the pelvis IMU in its own frame (x forward, y left,
            z up) [rad/s], with the sensor's noise and bias; NaN when invalid.
        accel: (3,) specific force a − g in the IMU frame [m/s²] (+9.81 on z at rest
            upright); NaN when invalid. On the simulated robot it is one period old
            (``model.imu``).
        gyro_valid, accel_valid: the readings arrived and are plausible.
        foot_gyro: (2, 3) angular velocity of the gyros on the [right, left] foot, each in
            its foot's frame (x forward along the foot, y left, z up; ``model.imu``)
            [rad/s], with noise and bias; NaN when absent (``sensors.foot_gyros`` off, or a
            robot without them) or invalid.
        foot_gyro_valid: (2,) bool per foot.
    """

    t: float
    q: np.ndarray
    laser: np.ndarray = field(default_factory=lambda: np.full(2, np.nan))
    laser_valid: np.ndarray = field(default_factory=lambda: np.zeros(2, dtype=bool))
    gyro: np.ndarray = field(default_factory=lambda: np.full(3, np.nan))
    accel: np.ndarray = field(default_factory=lambda: np.full(3, np.nan))
    gyro_valid: bool = False
    accel_valid: bool = False
    foot_gyro: np.ndarray = field(default_factory=lambda: np.full((2, 3), np.nan))
    foot_gyro_valid: np.ndarray = field(default_factory=lambda: np.zeros(2, dtype=bool))


@dataclass
class Command:
    """One control period's output.

    Attributes:
        tau: (12,) motor torques [N m] in actuator order, already within the torque limits.
        mode: the sensing mode the controller runs on (``control.modes.MODES``:
            ``two-lasers``, ``laser-imu``, ``imu``, ``encoders``).
        stop: a safe stop is under way (``control.modes``): the walk ends after the
            current step and the robot stands in double support.
    """

    tau: np.ndarray
    mode: str = "two-lasers"
    stop: bool = False
