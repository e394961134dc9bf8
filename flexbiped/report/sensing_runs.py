"""The sensing study of the reproduce report (issue 14): the fusion, the delay study and the
fault ladder, each one gravity-aware walk of the paper's gait.

The paper's figures keep the paper's sensing (``report.reproduce.PAPER_SENSING``: lasers alone,
eqs. 1–4, zero sensing-to-actuation delay). These rows run the fused estimator
(``controller.estimator = "fusion"``, ``control.estimation.fusion``) with the degradation
ladder (``control.modes``) on the belief the report's design used. Each row is one task of
the reproduce pool (``stage`` :func:`sensing_walk`), so the rows run in parallel with the
rest; a row costs about one walk (≈ 5–10 s on one core).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from flexbiped.params import Config, with_overrides


@dataclass(frozen=True)
class SensingCase:
    """One row: ``key`` (summary key), ``label`` (as the table shows it), ``overrides``."""

    key: str
    label: str
    overrides: dict[str, Any]


def _case(key: str, label: str, delay: float | None = None, faults: tuple[str, ...] = (),
          dropout: float | None = None) -> SensingCase:
    """``delay`` [s]; None: one control period (the default loop)."""
    ov: dict[str, Any] = {"sim.sensor_delay": delay, "sensors.faults": list(faults)}
    if dropout is not None:
        ov["sensors.laser.dropout"] = dropout
    return SensingCase(key, label, ov)


#: The rows of the full report: the delay study (0–4 ms), then the faults (at the default
#: delay, one control period).
CASES: tuple[SensingCase, ...] = (
    _case("delay_0", "delay 0 ms", 0.0),
    _case("delay_1", "delay 1 ms", 0.001),
    _case("delay_2", "delay 2 ms", 0.002),
    _case("delay_4", "delay 4 ms", 0.004),
    _case("laser_left", "--fault laser-left@5", faults=("laser-left@5",)),
    _case("lasers", "--fault lasers@5", faults=("lasers@5",)),
    _case("dropout", "--laser-dropout 0.3", dropout=0.3),
    _case("stuck_left", "--fault laser-stuck-left@5", faults=("laser-stuck-left@5",)),
    _case("imu_bias", "--fault imu-bias@5", faults=("imu-bias@5",)),
    _case("lasers_imu", "--fault lasers@5 --fault imu@7", faults=("lasers@5", "imu@7")),
)
#: ``--quick`` (the 2-step gait, over before t = 5 s): the delay rows 0 and 2 ms only.
QUICK_CASES: tuple[SensingCase, ...] = (CASES[0], CASES[2])
#: Rough cost of a row [s] on one core (the reproduce pool submits the longest first).
COST = 8.0


def cases(quick: bool) -> tuple[SensingCase, ...]:
    """The rows a run makes."""
    return QUICK_CASES if quick else CASES


def case(key: str) -> SensingCase:
    """The row named ``key`` (``ValueError`` naming the valid keys otherwise)."""
    for c in CASES:
        if c.key == key:
            return c
    raise ValueError(f"sensing case {key!r} is not one of {', '.join(c.key for c in CASES)}")


def row(case_: SensingCase, summary: dict[str, Any]) -> dict[str, Any]:
    """The table row of one walk summary: fell / steps / travel / band RMS / mode / error."""
    m = summary.get("metrics") or {}
    return {
        "key": case_.key, "label": case_.label, "overrides": case_.overrides,
        "fell": summary["fell"], "fall_time": summary["fall_time"],
        "steps_completed": summary["steps_completed"], "steps": summary["steps"],
        "travelled_distance": summary["travelled_distance"],
        "planned_distance": summary["planned_distance"],
        "band_rms_m": m.get("dx_g_true_band_rms_m"),
        "estimate_error_rms_m": m.get("dx_g_error_rms_m"),
        "final_mode": summary.get("final_mode"),
        "mode_timeline": summary.get("mode_timeline"),
        "safe_stop_time": summary.get("safe_stop_time"),
        "saturated_periods": summary.get("saturated_periods"),
    }


def sensing_walk(cfg: Config, key: str, folder: Path, tick, clip=None
                 ) -> tuple[dict[str, Any], None]:
    """One row (a reproduce task; ``key`` names the case): the gravity-aware walk with the
    fusion and the case's delay and faults. Writes no file and records no clip (``folder``,
    ``clip``: the task interface); returns the row."""
    from flexbiped.sim.walk import run_walk

    c = case(key)
    over = dict(c.overrides)
    if over["sim.sensor_delay"] is None:  # one period (the reproduce config holds 0)
        over["sim.sensor_delay"] = cfg.sim.control_period
    run_cfg = with_overrides(cfg, {"controller.estimator": "fusion", **over})
    _, summary, _ = run_walk(run_cfg, "gravity-aware", progress=tick)
    return row(c, summary), None
