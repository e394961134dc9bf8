"""The robustness map of the report: fell / residual vibration over push force × ankle
stiffness, robust vs gravity-aware gains side by side.

Each point is the push experiment (single stance, a pelvis push along x, release) with the
simulated ankle's k_θ scaled by ``ankle_stiffness_scale`` — a model mismatch the controller
does not know about (it keeps eq. 5's K_g). The runs are shortened (``RUN_LENGTH``) so that
the default 3 × 3 grid per controller takes well under a minute on two cores; the residual
vibration is the true COG's RMS about its final value from 1 s after the release to the end
(``analysis.oscillation.residual_rms``).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from flexbiped.params import Config, with_overrides
from flexbiped.sweep.grid import ParamSpec
from flexbiped.sweep.runner import run_sweep

#: Shortened push runs: stance before the push [s], time logged after the release [s].
RUN_LENGTH: dict[str, float] = {"push.settle_time": 1.0, "push.duration": 5.0}
#: Default pushes [N] (negative = backward, as in the paper's Fig. 12).
PUSH_FORCES: tuple[float, ...] = (-10.0, -20.0, -30.0)
#: Default scales of the simulated ankle stiffness k_θ.
STIFFNESS_SCALES: tuple[float, ...] = (0.7, 1.0, 1.3)
#: Metric coloured in the map.
METRIC = "residual_rms_m"


def _spec(cfg: Config, name: str, path: str, values: Sequence[float]) -> ParamSpec:
    vals = tuple(float(v) for v in values)
    if not vals:
        raise ValueError(f"robustness_map: no values for {name}")
    for v in vals:
        with_overrides(cfg, {path: v})
    return ParamSpec(name=name, path=path, values=vals,
                     text=f"{name}={','.join(repr(v) for v in vals)}")


def _value(row: Mapping[str, Any], col: str) -> Any:
    """A row's value, ``None`` when missing or NaN (a fall has no residual vibration)."""
    v = row.get(col)
    return None if v is None or (isinstance(v, float) and math.isnan(v)) else v


def robustness_map(cfg: Config | None = None,
                   controllers: Sequence[str] = ("robust", "gravity-aware"),
                   push_forces: Sequence[float] = PUSH_FORCES,
                   stiffness_scales: Sequence[float] = STIFFNESS_SCALES,
                   executor: str = "local", workers: int | None = None,
                   address: str | None = None, out: str | Path | None = None,
                   run_length: Mapping[str, float] | None = None,
                   progress: Any = None) -> dict[str, Any]:
    """Sweep push force × ankle-stiffness scale for each controller and draw the map.

    Args:
        cfg: base configuration (default: the defaults); ``run_length`` is applied over it.
        controllers: gain sets, one panel each.
        push_forces: pushes on the pelvis [N].
        stiffness_scales: scales of the simulated ankle k_θ (dimensionless).
        executor: ``local`` or ``ray`` (see ``sweep.executors``).
        workers: processes / Ray CPUs (default: all cores).
        address: an existing Ray cluster.
        out: folder for ``robustness.png`` and ``robustness.csv`` (``None``: no files).
        run_length: overrides shortening the push runs (default :data:`RUN_LENGTH`).
        progress: ``tick(fraction)`` callback.

    Returns:
        ``{"rows", "csv", "figure", "metric", "controllers", "push_forces",
        "stiffness_scales", "executor", "runs", "failed", "fell", "wall_s", "runs_per_s",
        "fell_by_controller", "residual_rms_m_by_controller"}`` — ``rows`` as in ``sweep.csv``
        (a ``controller`` column tells the panels apart); the per-controller dicts map
        ``(push_force, ankle_stiffness_scale)`` pairs, as ``"f,s"`` strings, to fell / metric
        (``None`` where a run fell or failed).
    """
    base = with_overrides(cfg or Config(), dict(run_length or RUN_LENGTH))
    specs = [_spec(base, "push_force", "push.push_force", push_forces),
             _spec(base, "ankle_stiffness_scale", "robot.ankle_stiffness_scale",
                   stiffness_scales)]
    res = run_sweep(base, "push", list(controllers), specs, executor, workers, address,
                    progress)
    result: dict[str, Any] = res.summary()
    result.update({"rows": res.rows, "metric": METRIC, "controllers": list(controllers),
                   "push_forces": list(specs[0].values),
                   "stiffness_scales": list(specs[1].values), "csv": None, "figure": None})
    for key, col in (("fell_by_controller", "fell"), (f"{METRIC}_by_controller", METRIC)):
        result[key] = {c: {f"{r['push_force']!r},{r['ankle_stiffness_scale']!r}": _value(r, col)
                           for r in res.rows if r["controller"] == c} for c in controllers}
    if out is not None:
        from flexbiped.log import write_csv
        from flexbiped.sweep.runner import to_columns

        folder = Path(out)
        folder.mkdir(parents=True, exist_ok=True)
        result["csv"] = str(write_csv(folder / "robustness.csv",
                                      to_columns(res.rows, res.param_names)))
        from flexbiped.analysis.plot_sweep import plot_heatmaps

        panels = {c: [r for r in res.rows if r["controller"] == c] for c in controllers}
        title = ("Robustness: residual vibration of the true COG after a push "
                 "(× = fell)\nvs push force and scale of the simulated ankle stiffness k_θ")
        result["figure"] = str(plot_heatmaps(panels, "push_force", "ankle_stiffness_scale",
                                             METRIC, folder / "robustness.png", base, title))
    return result
