"""Sensor models between MuJoCo and the controller: lasers, encoders, IMU, the Measurement.

The controller sees only what a real robot's driver would give it (``Measurement``): the 12
quantized encoder angles, the two laser beam lengths with validity flags and (beyond the
paper) the pelvis IMU's gyro and accelerometer with theirs. Everything here reads the
simulation's ``MjData``; nothing here is imported by ``flexbiped.control``.

Faults (``sensors.faults``, ``params.faults``) switch on at their time and stay. Per-sensor
sample delays (``laser.delay``, ``imu.delay``) hand the controller readings taken that many
control periods earlier (encoders: none).

Timing: ``sensordata`` (the rangefinders) is computed by MuJoCo's position stage, while
``qpos`` is advanced by the integrator, so after ``mj_step`` the two belong to different
instants (one physics step apart). Call :meth:`SensorSuite.measure` after ``mj_step1`` (the
usual control split ``mj_step1 -> measure -> controller -> ctrl -> mj_step2``) or after
``mj_forward``; or pass ``refresh=True`` to recompute the position stage first.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from flexbiped.control.measurement import Measurement
from flexbiped.errors import FlexbipedError
from flexbiped.model.imu import ACCEL, FOOT_GYROS, GYRO
from flexbiped.model.names import ACTUATED_JOINTS, LASER_SITES
from flexbiped.params import EncoderParams, LaserParams, SensorParams
from flexbiped.params.faults import Fault, parse_faults
from flexbiped.params.sensors import ImuParams

#: Fault modes of one laser: None (healthy), "stuck" (holds its last output), "out_of_range"
#: (reports nothing, as when the floor is beyond the measuring range).
LASER_FAULTS: tuple[str | None, ...] = (None, "stuck", "out_of_range")


def quantize(x: np.ndarray, step: float, out: np.ndarray | None = None) -> np.ndarray:
    """Round to the nearest multiple of ``step`` (``step`` = 0: unchanged), half to even;
    into ``out`` if given (``out`` may be ``x``)."""
    if step <= 0:
        if out is None:
            return x
        out[...] = x
        return out
    out = np.divide(x, step, out=out)
    np.rint(out, out=out)
    out *= step
    return out


def _id(model: mujoco.MjModel, obj: mujoco.mjtObj, name: str) -> int:
    i = mujoco.mj_name2id(model, obj, name)
    if i < 0:
        raise FlexbipedError(f"the model has no {obj.name[6:].lower()} named {name!r}")
    return i


class LaserModel:
    """The two laser distance sensors (Keyence LK-500 like), ``[d_l, d_r]`` (eq. 1).

    Each period, per beam: MuJoCo's rangefinder length (−1 when the ray hits nothing), plus
    Gaussian noise (σ = ``noise``), quantized to ``resolution``; valid only if the ray hit
    something, the value lies in [``range_min``, ``range_max``] and the reading was not lost
    (probability ``dropout``). Invalid readings are NaN with ``valid = False``.

    Args:
        model: the compiled robot (sensors ``laser_left``, ``laser_right``).
        laser: laser parameters.
        rng: the random stream for noise and dropout (``numpy.random.Generator``).
    """

    def __init__(self, model: mujoco.MjModel, laser: LaserParams, rng: np.random.Generator):
        ids = [_id(model, mujoco.mjtObj.mjOBJ_SENSOR, n) for n in LASER_SITES]
        if any(model.sensor_type[i] != mujoco.mjtSensor.mjSENS_RANGEFINDER for i in ids):
            raise FlexbipedError(f"sensors {LASER_SITES} must be rangefinders")
        self._adr = model.sensor_adr[ids].astype(np.intp)
        self.params = laser
        self.rng = rng
        self.faults: list[str | None] = [None, None]
        self._last = [math.nan, math.nan]
        self._last_valid = [False, False]

    def set_fault(self, index: int, fault: str | None) -> None:
        """Inject a fault in sensor ``index`` (0 = left, 1 = right); ``None`` heals it."""
        if fault not in LASER_FAULTS:
            raise FlexbipedError(f"laser fault {fault!r} is not one of {LASER_FAULTS}")
        self.faults[index] = fault

    def read(self, data: mujoco.MjData) -> tuple[np.ndarray, np.ndarray]:
        """One period's readings.

        Returns:
            (values (2,) [m] with NaN where invalid, valid (2,) bool).
        """
        # Two beams: Python floats are cheaper than array operations here. The random stream
        # is drawn exactly as an array version would (normal pair, then the dropout pair).
        p = self.params
        r0, r1 = data.sensordata[self._adr].tolist()
        x0, x1 = r0, r1
        if p.noise > 0:
            n0, n1 = self.rng.standard_normal(2).tolist()
            x0, x1 = r0 + p.noise * n0, r1 + p.noise * n1
        res = p.resolution
        if res > 0:  # round half to even, as np.round; a non-finite value stays (invalid)
            x0 = round(x0 / res) * res if math.isfinite(x0) else x0
            x1 = round(x1 / res) * res if math.isfinite(x1) else x1
        lo, hi = p.range_min, p.range_max
        v0 = r0 >= 0.0 and lo <= x0 <= hi  # MuJoCo reports "no intersection" as −1
        v1 = r1 >= 0.0 and lo <= x1 <= hi
        if p.dropout > 0:
            l0, l1 = self.rng.random(2).tolist()
            v0, v1 = v0 and l0 >= p.dropout, v1 and l1 >= p.dropout
        d, valid = [x0, x1], [v0, v1]
        if self.faults[0] is not None or self.faults[1] is not None:
            for i, f in enumerate(self.faults):
                if f == "out_of_range":
                    valid[i] = False
                elif f == "stuck":  # the sensor repeats its last output, flags and all
                    d[i], valid[i] = self._last[i], self._last_valid[i]
        if not (valid[0] and valid[1]):
            d = [x if ok else math.nan for x, ok in zip(d, valid, strict=True)]
        self._last, self._last_valid = d, valid
        return np.array(d), np.array(valid)


def beam_hits(model: mujoco.MjModel, data: mujoco.MjData) -> tuple[int, int]:
    """Ground truth for logs only: the geom id each beam hits (−1: nothing), ``(left, right)``.

    Casts the ray the rangefinder casts — from the site along its +z, every geom group,
    static geoms included, the site's own body (the pelvis) excluded — so a walk can check
    that the beams only ever see the floor. Needs current kinematics (``site_xpos``).
    """
    out = []
    gid = np.zeros(1, dtype=np.int32)
    for name in LASER_SITES:
        s = _id(model, mujoco.mjtObj.mjOBJ_SITE, name)
        mujoco.mj_ray(model, data, data.site_xpos[s], data.site_xmat[s].reshape(3, 3)[:, 2],
                      None, 1, int(model.site_bodyid[s]), gid)
        out.append(int(gid[0]))
    return out[0], out[1]


class EncoderModel:
    """Encoders of the 12 actuated joints, in actuator order, quantized to 2π/counts_per_rev.

    Args:
        model: the compiled robot; its actuators must drive ``ACTUATED_JOINTS`` in order.
        encoder: encoder parameters.
    """

    def __init__(self, model: mujoco.MjModel, encoder: EncoderParams):
        if model.nu != len(ACTUATED_JOINTS) or np.any(
            model.actuator_trntype != mujoco.mjtTrn.mjTRN_JOINT
        ):
            raise FlexbipedError(f"expected {len(ACTUATED_JOINTS)} joint actuators")
        jnt = model.actuator_trnid[:, 0]
        names = tuple(mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_JOINT, j) for j in jnt)
        if names != ACTUATED_JOINTS:
            raise FlexbipedError(f"actuators drive {names}, expected {ACTUATED_JOINTS}")
        self._qadr = model.jnt_qposadr[jnt].astype(np.intp)
        self.step = 2.0 * math.pi / encoder.counts_per_rev

    def read(self, data: mujoco.MjData) -> np.ndarray:
        """(12,) quantized joint angles [rad] (error ≤ half a count); a new array."""
        q = data.qpos[self._qadr]  # a fresh copy: quantized in place
        return quantize(q, self.step, out=q)


class ImuModel:
    """The pelvis gyro and accelerometer (``model.imu``) with BMI088-class errors
    (``params.sensors.ImuParams``, figures and sources there).

    Per sample, per axis: reading = truth + b + σ n, n ~ N(0, 1), σ = density · s / √dt; the
    bias b starts at N(0, σ_b²) and walks, b ← b + walk · s · √dt · n' (s = ``noise_scale``).
    Faults: ``dead`` (both invalid, NaN) and a gyro bias step (:meth:`add_gyro_bias`).

    Args:
        model: the compiled robot (sensors ``imu_gyro``, ``imu_accel``).
        imu: IMU parameters. dt: sample period [s] (the control period).
        rng: its own random stream (the lasers' stream stays as it was without an IMU).
    """

    def __init__(self, model: mujoco.MjModel, imu: ImuParams, dt: float,
                 rng: np.random.Generator):
        g, a = (_id(model, mujoco.mjtObj.mjOBJ_SENSOR, n) for n in (GYRO, ACCEL))
        self._g = slice(int(model.sensor_adr[g]), int(model.sensor_adr[g]) + 3)
        self._a = slice(int(model.sensor_adr[a]), int(model.sensor_adr[a]) + 3)
        self.params = imu
        self.rng = rng
        s = imu.noise_scale
        self._sg = imu.gyro_noise_density * s / math.sqrt(dt)
        self._sa = imu.accel_noise_density * s / math.sqrt(dt)
        self._wg = imu.gyro_bias_walk * s * math.sqrt(dt)
        self._wa = imu.accel_bias_walk * s * math.sqrt(dt)
        #: Current biases (ground truth, for tests and logs) [rad/s], [m/s²].
        self.gyro_bias = rng.standard_normal(3) * imu.gyro_bias_sigma * s
        self.accel_bias = rng.standard_normal(3) * imu.accel_bias_sigma * s
        self.dead = False

    def add_gyro_bias(self, step: float) -> None:
        """A step of ``step`` [rad/s] in the gyro bias of every axis (the ``imu-bias`` fault)."""
        self.gyro_bias = self.gyro_bias + step

    def read(self, data: mujoco.MjData) -> tuple[np.ndarray, np.ndarray, bool]:
        """(gyro (3,) [rad/s], accel (3,) [m/s²], valid)."""
        n = self.rng.standard_normal(12)
        self.gyro_bias = self.gyro_bias + self._wg * n[6:9]
        self.accel_bias = self.accel_bias + self._wa * n[9:12]
        if self.dead:
            return np.full(3, math.nan), np.full(3, math.nan), False
        sd = data.sensordata
        gyro = sd[self._g] + self.gyro_bias + self._sg * n[0:3]
        accel = sd[self._a] + self.accel_bias + self._sa * n[3:6]
        return gyro, accel, True


class FootGyroModel:
    """The gyros on the two feet (``model.imu.FOOT_GYROS``, ``sensors.foot_gyros``): the
    pelvis gyro's error model (:class:`ImuModel`, the same BMI088 figures and noise scale),
    each foot its own bias and noise.

    Args:
        model: the compiled robot. imu: IMU parameters (the gyro figures). dt: sample period
            [s]. rng: its own random stream (the other sensors' streams stay as they were).
    """

    def __init__(self, model: mujoco.MjModel, imu: ImuParams, dt: float,
                 rng: np.random.Generator):
        adr = [int(model.sensor_adr[_id(model, mujoco.mjtObj.mjOBJ_SENSOR, n)])
               for n in FOOT_GYROS]
        self._idx = np.array([[a + i for i in range(3)] for a in adr], dtype=np.intp)
        self.rng = rng
        s = imu.noise_scale
        self._sg = imu.gyro_noise_density * s / math.sqrt(dt)
        self._wg = imu.gyro_bias_walk * s * math.sqrt(dt)
        #: Current biases (2, 3), [right, left] (ground truth, for tests and logs) [rad/s].
        self.bias = rng.standard_normal((2, 3)) * imu.gyro_bias_sigma * s
        self._valid = np.ones(2, dtype=bool)

    def read(self, data: mujoco.MjData) -> tuple[np.ndarray, np.ndarray]:
        """(readings (2, 3) [rad/s], valid (2,))."""
        n = self.rng.standard_normal((2, 2, 3))
        self.bias = self.bias + self._wg * n[1]
        return data.sensordata[self._idx] + self.bias + self._sg * n[0], self._valid.copy()


class SampleDelay:
    """Hands out each value ``n`` calls after it was put in (``n`` = 0: at once)."""

    def __init__(self, n: int):
        self.n = n
        self._q: list = []

    def __call__(self, value):
        if self.n == 0:
            return value
        self._q.append(value)
        return self._q.pop(0) if len(self._q) > self.n else self._q[0]


def _periods(delay: float, dt: float, what: str) -> int:
    n = delay / dt
    if abs(n - round(n)) > 1e-9:
        raise FlexbipedError(f"{what} ({delay} s) must be a multiple of the control period")
    return int(round(n))


class SensorSuite:
    """All the robot's sensors; :meth:`measure` fills the controller's :class:`Measurement`.

    Args:
        model: the compiled robot.
        sensors: sensor parameters (faults included).
        seed: seed of the noise/dropout stream (``numpy.random.default_rng``): same seed, same
            readings.
        dt: the control period [s] (IMU noise discretisation, sample delays).
    """

    def __init__(self, model: mujoco.MjModel, sensors: SensorParams, seed: int = 0,
                 dt: float = 0.001):
        self.model = model
        self.rng = np.random.default_rng(seed)
        self.laser = LaserModel(model, sensors.laser, self.rng)
        self.encoder = EncoderModel(model, sensors.encoder)
        self.imu = (ImuModel(model, sensors.imu, dt, np.random.default_rng([seed, 1]))
                    if sensors.imu.enabled else None)
        self.foot_gyros = (FootGyroModel(model, sensors.imu, dt, np.random.default_rng([seed, 2]))
                           if sensors.foot_gyros else None)
        self.faults: list[Fault] = sorted(parse_faults(sensors.faults), key=lambda f: f.t)
        self._next_fault = 0
        self._bias_step = sensors.imu.fault_bias_step
        self._laser_delay = SampleDelay(_periods(sensors.laser.delay, dt, "laser.delay"))
        self._imu_delay = SampleDelay(_periods(sensors.imu.delay, dt, "imu.delay"))
        self._foot_delay = SampleDelay(_periods(sensors.imu.delay, dt, "imu.delay"))

    def _apply_faults(self, t: float) -> None:
        """Switch on every fault whose time has come (once each)."""
        while self._next_fault < len(self.faults) and self.faults[self._next_fault].t <= t:
            name = self.faults[self._next_fault].name
            self._next_fault += 1
            if name in ("laser-left", "lasers"):
                self.laser.set_fault(0, "out_of_range")
            if name in ("laser-right", "lasers"):
                self.laser.set_fault(1, "out_of_range")
            if name == "laser-stuck-left":
                self.laser.set_fault(0, "stuck")
            if name == "laser-stuck-right":
                self.laser.set_fault(1, "stuck")
            if self.imu is not None and name == "imu":
                self.imu.dead = True
            if self.imu is not None and name == "imu-bias":
                self.imu.add_gyro_bias(self._bias_step)

    def measure(self, data: mujoco.MjData, refresh: bool = False) -> Measurement:
        """Readings at ``data.time`` (see the module note on timing).

        Args:
            data: the simulation state, with ``sensordata`` computed for its ``qpos``.
            refresh: recompute kinematics and the position-stage sensors first (slower).
        """
        if refresh:
            mujoco.mj_fwdPosition(self.model, data)
            mujoco.mj_sensorPos(self.model, data)
        t = float(data.time)
        if self.faults:
            self._apply_faults(t)
        laser, valid = self._laser_delay(self.laser.read(data))
        q = self.encoder.read(data)
        if self.imu is None:
            m = Measurement(t=t, q=q, laser=laser, laser_valid=valid)
        else:
            gyro, accel, ok = self._imu_delay(self.imu.read(data))
            if self.foot_gyros is None:
                # every field given: the defaults' two NaN arrays are not made (≈ 1.5 µs)
                return Measurement(t, q, laser, valid, gyro, accel, ok, ok)
            m = Measurement(t, q, laser, valid, gyro, accel, ok, ok)
        if self.foot_gyros is not None:
            m.foot_gyro, m.foot_gyro_valid = self._foot_delay(self.foot_gyros.read(data))
        return m
