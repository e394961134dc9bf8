"""A whole sweep: grid → tasks → executor → rows in grid order → columns for ``sweep.csv``."""

from __future__ import annotations

import math
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from flexbiped.params import Config
from flexbiped.sweep.executors import Progress, run_tasks
from flexbiped.sweep.grid import ParamSpec, grid_points
from flexbiped.sweep.run_one import BASE_COLUMNS, Task

Row = dict[str, Any]


@dataclass
class SweepResult:
    """Rows of a sweep in grid order, and how long it took.

    Attributes:
        rows: one flat row per run (see :func:`flexbiped.sweep.run_one.run_one`).
        param_names: the swept parameters, in spec order (the first CSV columns).
        executor: ``local`` or ``ray``.
        wall_s: wall-clock time of the runs [s] (executor start-up included).
    """

    rows: list[Row]
    param_names: list[str]
    executor: str
    wall_s: float

    @property
    def runs(self) -> int:
        """Number of runs."""
        return len(self.rows)

    @property
    def failed(self) -> int:
        """Runs that did not complete."""
        return sum(r["status"] != "ok" for r in self.rows)

    @property
    def fell(self) -> int:
        """Runs that completed with a fall."""
        return sum(r["status"] == "ok" and bool(r["fell"]) for r in self.rows)

    def summary(self) -> dict[str, Any]:
        """``executor, runs, failed, fell, wall_s, runs_per_s``."""
        return {"executor": self.executor, "runs": self.runs, "failed": self.failed,
                "fell": self.fell, "wall_s": self.wall_s,
                "runs_per_s": self.runs / self.wall_s if self.wall_s > 0 else math.nan}


def make_tasks(cfg: Config, scenario: str, controllers: Sequence[str],
               points: Sequence[Mapping[str, Any]]) -> list[Task]:
    """One task per controller × grid point (controller outermost), indexed in that order."""
    tasks = []
    for c in controllers:
        for p in points:
            tasks.append(Task(cfg, scenario, c, dict(p), len(tasks), {"controller": c}))
    return tasks


def run_sweep(cfg: Config, scenario: str, controllers: str | Sequence[str],
              specs: Sequence[ParamSpec], executor: str = "local", workers: int | None = None,
              address: str | None = None, progress: Progress | None = None) -> SweepResult:
    """Run the Cartesian grid of ``specs`` for each controller; rows in grid order."""
    ctrls = [controllers] if isinstance(controllers, str) else list(controllers)
    tasks = make_tasks(cfg, scenario, ctrls, grid_points(specs))
    t0 = time.perf_counter()
    rows = run_tasks(tasks, executor, workers, address, progress)
    wall = time.perf_counter() - t0
    return SweepResult(rows, [s.name for s in specs], executor, wall)


def column_order(rows: Sequence[Row], param_names: Sequence[str]) -> list[str]:
    """Parameters, ``controller``, the base columns, metrics (first appearance in grid order),
    ``error`` last — the same for the same rows whatever order they completed in."""
    names = list(param_names) + ["controller", *BASE_COLUMNS]
    for r in rows:
        for k in r:
            if k not in names and k != "error":
                names.append(k)
    return [*names, "error"]


def to_columns(rows: Sequence[Row], param_names: Sequence[str]) -> dict[str, list[Any]]:
    """Rows as equal-length columns for :func:`flexbiped.log.write_csv`; a value a row lacks
    is NaN (``""`` for ``error``)."""
    names = column_order(rows, param_names)
    return {n: [r.get(n, "" if n in ("error", "fall_reason") else math.nan) for r in rows]
            for n in names}
