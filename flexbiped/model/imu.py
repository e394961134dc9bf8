"""The IMU of the simulated robot: a gyro and an accelerometer at one site on the pelvis.

Beyond the paper (its robot had lasers and encoders only; better sensing is its further work).
The site ``imu`` sits on the pelvis at the hip point, its axes the pelvis axes (x forward,
y left, z up), as a board bolted to the hip plate. MuJoCo's ``gyro`` gives the angular
velocity of the site frame in that frame [rad/s]; ``accelerometer`` the specific force
a − g in the site frame [m/s²] (+9.81 along z standing upright at rest). Noise, bias and its
random walk are added by ``sim.sensors.ImuModel``; the controller never sees these sensors
directly, only the ``Measurement``.

Timing: the gyro is a velocity-stage sensor (computed by ``mj_step1``, like the encoders); the
accelerometer is an acceleration-stage sensor, computed by ``mj_step2``, so the reading
available after ``mj_step1`` belongs to the previous period (1 ms old).
"""

from __future__ import annotations

import mujoco

IMU_SITE = "imu"
GYRO = "imu_gyro"
ACCEL = "imu_accel"
#: Site position in the pelvis frame [m]: the hip point (between the hip joints).
IMU_POS = (0.0, 0.0, 0.0)


def add_imu(spec: mujoco.MjSpec, pelvis: mujoco.MjsBody) -> None:
    """Add the ``imu`` site to ``pelvis`` and its gyro and accelerometer to ``spec``."""
    pelvis.add_site(name=IMU_SITE, pos=list(IMU_POS), size=[0.01, 0, 0], rgba=[0.1, 0.8, 0.1, 1])
    for name, kind in ((GYRO, mujoco.mjtSensor.mjSENS_GYRO),
                       (ACCEL, mujoco.mjtSensor.mjSENS_ACCELEROMETER)):
        spec.add_sensor(name=name, type=kind, objtype=mujoco.mjtObj.mjOBJ_SITE,
                        objname=IMU_SITE)
