"""The IMU of the simulated robot: a gyro and an accelerometer at one site on the pelvis.

Beyond the paper (its robot had lasers and encoders only; better sensing is its further work).
The site ``imu`` sits on the pelvis at the hip point, its axes the pelvis axes (x forward,
y left, z up), as a board bolted to the hip plate. MuJoCo's ``gyro`` gives the angular
velocity of the site frame in that frame [rad/s]; ``accelerometer`` the specific force
a − g in the site frame [m/s²] (+9.81 along z standing upright at rest). Noise, bias and its
random walk are added by ``sim.sensors.ImuModel``; the controller never sees these sensors
directly, only the ``Measurement``.

Foot gyros (beyond the paper and beyond issue 14's first IMU: ``sensors.foot_gyros``): a gyro
of the same class on each foot, sites ``right_foot_imu`` / ``left_foot_imu`` at the sole point
with the foot's axes (x forward along the foot, y left, z up), MuJoCo sensors
``right_foot_gyro`` / ``left_foot_gyro``. Every exported model carries them (a driver reads
them by name, ``FOOT_GYROS``); the simulated sensors hand them to the controller only when
``sensors.foot_gyros`` is on. They see the sole's own pitch — the foot rocking and pivoting
on its bushes, which the lasers and the pelvis IMU cannot tell from the hinge
(``control.estimation.hinge_gyro``).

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
#: The foot gyros' sites and sensors, [right, left] (the Measurement's ``foot_gyro`` rows).
FOOT_IMU_SITES: tuple[str, str] = ("right_foot_imu", "left_foot_imu")
FOOT_GYROS: tuple[str, str] = ("right_foot_gyro", "left_foot_gyro")


def add_imu(spec: mujoco.MjSpec, pelvis: mujoco.MjsBody) -> None:
    """Add the ``imu`` site to ``pelvis`` and its gyro and accelerometer to ``spec``."""
    pelvis.add_site(name=IMU_SITE, pos=list(IMU_POS), size=[0.01, 0, 0], rgba=[0.1, 0.8, 0.1, 1])
    for name, kind in ((GYRO, mujoco.mjtSensor.mjSENS_GYRO),
                       (ACCEL, mujoco.mjtSensor.mjSENS_ACCELEROMETER)):
        spec.add_sensor(name=name, type=kind, objtype=mujoco.mjtObj.mjOBJ_SITE,
                        objname=IMU_SITE)


def add_foot_gyros(spec: mujoco.MjSpec, feet: tuple[mujoco.MjsBody, mujoco.MjsBody],
                   sole_pos: tuple[float, float, float]) -> None:
    """Add a site on each foot body (``feet`` = (right, left)) at ``sole_pos`` (the sole point
    in the foot frame [m]) with the foot's axes, and a gyro on each (``FOOT_GYROS``)."""
    for foot, site, name in zip(feet, FOOT_IMU_SITES, FOOT_GYROS, strict=True):
        foot.add_site(name=site, pos=list(sole_pos), size=[0.008, 0, 0], rgba=[0.1, 0.8, 0.1, 1])
        spec.add_sensor(name=name, type=mujoco.mjtSensor.mjSENS_GYRO,
                        objtype=mujoco.mjtObj.mjOBJ_SITE, objname=site)
