"""Scheduled sensor faults: ``NAME@T`` specs (``--fault``, ``sensors.faults``) → typed faults.

Names (what fails from time T [s] on, until the end of the run):

======================  ======================================================================
``laser-left``          the left laser reports nothing (invalid)
``laser-right``         the right laser reports nothing
``lasers``              both lasers report nothing
``laser-stuck-left``    the left laser repeats its last reading (a constant, flagged valid)
``laser-stuck-right``   the right laser repeats its last reading
``imu``                 gyro and accelerometer report nothing (invalid)
``imu-bias``            a step of ``sensors.imu.fault_bias_step`` in the gyro bias (all axes)
======================  ======================================================================
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from flexbiped.errors import ConfigError

FAULT_NAMES: tuple[str, ...] = (
    "laser-left", "laser-right", "lasers", "laser-stuck-left", "laser-stuck-right", "imu",
    "imu-bias",
)


@dataclass(frozen=True)
class Fault:
    """One scheduled fault: ``name`` (one of :data:`FAULT_NAMES`) from time ``t`` [s] on."""

    name: str
    t: float


def parse_fault(spec: str) -> Fault:
    """``"NAME@T"`` → :class:`Fault`.

    Raises:
        ValueError: not ``NAME@T``, an unknown name (the message lists the valid ones), or a
            time that is not a finite number ≥ 0 (pydantic turns it into a config error).
    """
    name, sep, t_text = spec.partition("@")
    if not sep or not name:
        raise ValueError(f"fault {spec!r} is not NAME@T (e.g. laser-left@5)")
    if name not in FAULT_NAMES:
        raise ValueError(f"fault {name!r} is not one of {', '.join(FAULT_NAMES)}")
    try:
        t = float(t_text)
    except ValueError:
        raise ValueError(f"fault {spec!r}: time {t_text!r} is not a number [s]") from None
    if not math.isfinite(t) or t < 0:
        raise ValueError(f"fault {spec!r}: time must be finite and >= 0 s")
    return Fault(name, t)


def parse_faults(specs: list[str]) -> list[Fault]:
    """Every spec parsed; :class:`ConfigError` (one line) on the first bad one."""
    out = []
    for spec in specs:
        try:
            out.append(parse_fault(spec))
        except ValueError as err:
            raise ConfigError(f"bad --fault: {err}") from None
    return out
