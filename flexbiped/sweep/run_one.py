"""One point of a sweep: its configuration, its seed, its run, its flat result row.

A run never raises: an exception inside it (a refused parameter combination, a simulation
error) becomes a row with ``status = "failed"`` and the exception's one-line message in
``error``. A robot that falls is a result (``status = "ok"``, ``fell = True``).
"""

from __future__ import annotations

import hashlib
import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from flexbiped.params import Config, resolve_name, with_overrides

#: Scenarios a sweep can run.
SCENARIOS: tuple[str, ...] = ("push", "walk")
#: Dotted path of the seed parameter; sweeping it sets the seed directly.
SEED_PATH = "sim.seed"
#: Columns every row has, after the parameter values (metrics follow, ``error`` is last).
BASE_COLUMNS: tuple[str, ...] = ("status", "fell", "fall_time", "seed")

Value = float | int


@dataclass(frozen=True)
class Task:
    """One run to do.

    Attributes:
        cfg: the base configuration (the sweep's ``--config``).
        scenario: ``"push"`` or ``"walk"``.
        controller: gain set name (``robust``, ``paper``, ``gravity-aware``).
        point: ``{parameter name: value}`` of this grid point, in grid-spec order.
        index: position in the grid (rows are written in this order).
    """

    cfg: Config
    scenario: str
    controller: str
    point: Mapping[str, Value]
    index: int = 0
    extra: Mapping[str, Any] = field(default_factory=dict)


def derive_seed(point: Mapping[str, Value], base_seed: int = 0) -> int:
    """A noise seed from the parameter values alone: stable across runs, machines, processes
    and the order of ``point``.

    SHA-256 of the canonical ``repr`` of ``(base_seed, sorted((name, float(value))))``; the
    first 8 bytes shifted to 53 bits (a valid ``numpy.random.default_rng`` seed that a CSV
    reader parsing numbers as float64 still reads exactly). Names should
    be canonical (dotted paths) so that ``K_r`` and ``controller.K_r`` give the same seed.
    The controller is not hashed: every gain set meets the same noise at the same point.

    Args:
        point: ``{name: value}``.
        base_seed: the configuration's own ``sim.seed``, so a user can draw another
            realisation of the whole sweep.
    """
    canon = repr((int(base_seed), sorted((str(k), float(v)) for k, v in point.items())))
    digest = hashlib.sha256(canon.encode("utf-8")).digest()
    return int.from_bytes(digest[:8], "big") >> 11


def canonical_point(cfg: Config, point: Mapping[str, Value]) -> dict[str, Value]:
    """``point`` keyed by dotted paths."""
    return {resolve_name(cfg, k): v for k, v in point.items()}


def task_seed(task: Task) -> int:
    """The seed a task runs with: the swept ``sim.seed`` if any, else :func:`derive_seed`."""
    canon = canonical_point(task.cfg, task.point)
    if SEED_PATH in canon:
        return int(canon[SEED_PATH])
    return derive_seed(canon, task.cfg.sim.seed)


def _one_line(err: BaseException) -> str:
    msg = " ".join(str(err).split())
    return f"{type(err).__name__}: {msg}" if msg else type(err).__name__


def _num(v: Any) -> Any:
    """A CSV-ready cell: None → NaN; numbers and strings as they are."""
    if v is None:
        return math.nan
    return v


def push_row(summary: Mapping[str, Any]) -> dict[str, Any]:
    """Flat metrics of a push run: the true COG's oscillation metrics under their own names
    (``settling_time_s``, ``residual_rms_m`` [m], ``peak_excursion_m`` [m] …), the true
    deflection's with a ``dx_g_true_`` prefix, and the scalar extras."""
    row: dict[str, Any] = {}
    for k, v in summary.get("metrics_x_com_true", {}).items():
        row[k] = _num(v)
    for k, v in summary.get("metrics_dx_g_true", {}).items():
        row[f"dx_g_true_{k}"] = _num(v)
    for k in ("peak_x_com_true_m", "estimator_error_rms_m", "saturated_periods"):
        if k in summary:
            row[k] = _num(summary[k])
    return row


def walk_row(summary: Mapping[str, Any]) -> dict[str, Any]:
    """Flat metrics of a walk: distances [m], steps, and every scalar of ``metrics``."""
    row: dict[str, Any] = {}
    for k in ("fall_reason", "travelled_distance", "planned_distance", "steps_completed",
              "saturated_periods"):
        if k in summary:
            v = summary[k]
            row[k] = "" if (k == "fall_reason" and v is None) else _num(v)
    for k, v in summary.get("metrics", {}).items():
        if not isinstance(v, list | tuple | dict):
            row[k] = _num(v)
    return row


def push_metric_names() -> list[str]:
    """The metric columns of a standing push run (from the metric functions themselves)."""
    import numpy as np

    from flexbiped.analysis.oscillation import push_metrics

    t = np.linspace(0.0, 3.0, 301)
    m = push_metrics(t, np.exp(-t) * np.sin(6 * t), 0.5)
    return list(push_row({"metrics_x_com_true": m, "metrics_dx_g_true": m,
                          "peak_x_com_true_m": 0.0, "estimator_error_rms_m": 0.0,
                          "saturated_periods": 0}))


#: Metric columns of a walk (``analysis.walk_metrics`` scalars and the summary's extras).
WALK_METRICS: tuple[str, ...] = (
    "travelled_distance", "planned_distance", "steps_completed", "saturated_periods",
    "dx_g_true_band_rms_m", "dx_g_true_max_abs_m", "dx_g_true_growth",
    "dx_g_true_slope_m_per_cycle", "dx_g_est_band_rms_m", "dx_g_est_max_abs_m",
    "tracking_rms_true_m", "tracking_rms_encoder_m", "zmp_est_vs_cop_rms_m",
    "zmp_est_vs_cop_rms_y_m", "min_cop_margin_m", "laser_valid_fraction",
    "beam_hit_other_periods",
)


def metric_names(scenario: str) -> list[str]:
    """Numeric columns a heat map can colour: ``fell``, ``fall_time`` and the metrics."""
    names = ["fell", "fall_time"]
    return names + (push_metric_names() if scenario == "push" else list(WALK_METRICS))


def _base_row(task: Task, seed: int | None) -> dict[str, Any]:
    row: dict[str, Any] = dict(task.point)
    row.update(task.extra)
    row.update({"status": "ok", "fell": False, "fall_time": math.nan,
                "seed": seed if seed is not None else -1})
    return row


def failed_row(task: Task, message: str) -> dict[str, Any]:
    """The row of a run that did not complete (``status = "failed"``, ``error`` = message)."""
    try:
        seed: int | None = task_seed(task)
    except Exception:  # noqa: BLE001 — a bad name: no seed to report
        seed = None
    row = _base_row(task, seed)
    row.update({"status": "failed", "fell": math.nan, "error": " ".join(message.split())})
    return row


def run_one(task: Task) -> dict[str, Any]:
    """Run one grid point and return its flat row; never raises.

    Row: the parameter values (keyed as given), ``status`` (``ok``/``failed``), ``fell``,
    ``fall_time`` [s] (NaN if it stood), ``seed``, the scenario's metrics (see
    :func:`push_row`, :func:`walk_row`) and ``error`` (``""`` when ok).
    """
    try:
        seed = task_seed(task)
        cfg = with_overrides(task.cfg, {**task.point, SEED_PATH: seed})
        if task.scenario == "push":
            from flexbiped.sim.push import run_push

            _, summary = run_push(cfg, task.controller)
            metrics = push_row(summary)
        elif task.scenario == "walk":
            from flexbiped.sim.walk import run_walk

            _, summary, _ = run_walk(cfg, task.controller)
            metrics = walk_row(summary)
        else:
            raise ValueError(f"scenario {task.scenario!r} is not one of {', '.join(SCENARIOS)}")
    except Exception as err:  # noqa: BLE001 — recorded, never raised (see module doc)
        return failed_row(task, _one_line(err))
    row = _base_row(task, seed)
    row["fell"] = bool(summary["fell"])
    row["fall_time"] = _num(summary.get("fall_time"))
    row.update(metrics)
    # the options in force and the belief, as every result states them (one text cell each)
    row["options"] = ";".join(f"{k}={v}" for k, v in summary.get("options", {}).items())
    row["belief_source"] = summary.get("belief", {}).get("source", "")
    row["error"] = ""
    return row
