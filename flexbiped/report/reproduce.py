"""``reproduce``: every stage of the paper in one run, in parallel, then the report.

The stages are independent, so they run as tasks in a pool of processes (one per core,
``spawn``: a clean interpreter per worker, no forked threads or GL state). Each worker gets
the Config (a picklable pydantic model) and returns its stage's JSON-ready summary, plus, for
push and walk, the columns the overlay figures need; those figures, the summary and the report
are written by the parent. Progress comes back through a managed queue.
"""

from __future__ import annotations

import multiprocessing as mp
import os
import sys
import time
from collections.abc import Callable
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from dataclasses import dataclass
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

from flexbiped.params import GAIN_SETS, Config, with_overrides
from flexbiped.report import sensing_runs
from flexbiped.report.stages import ClipSpec

SCHEMA_VERSION = 1

#: What ``--quick`` shortens (for tests): a 3 s log after the push, 1.2 s settling, 2 steps.
QUICK_OVERRIDES = {"push.duration": 3.0, "push.settle_time": 1.2, "gait.steps": 2}
#: The paper's sensing for its figures: lasers and encoders read and torques applied in the
#: same 1 ms period (zero sensing-to-actuation delay; the default loop has one period).
PAPER_SENSING = {"sim.sensor_delay": 0.0}
#: Clips: the whole run at 640×360 (quick: the first 2 s of each push at 384×216, no walk).
FULL_CLIP = ClipSpec(None, 640, 360)
QUICK_CLIP = ClipSpec(2.0, 384, 216)


@dataclass(frozen=True)
class Task:
    """One stage to run in a worker.

    Attributes:
        key: where its result goes in the summary (``"push.robust"``).
        stage: name of the function in ``report.stages``.
        controller: gain-set name for push/walk, else ``None``.
        clip: the video to record during the run, or ``None``.
        cost: rough run time [s] on one core; the longest are submitted first.
    """

    key: str
    stage: str
    controller: str | None = None
    clip: ClipSpec | None = None
    cost: float = 1.0


def plan(quick: bool, can_render: bool) -> list[Task]:
    """The tasks of a run, longest first."""
    push_clip = (QUICK_CLIP if quick else FULL_CLIP) if can_render else None
    walk_clip = None if quick or not can_render else FULL_CLIP
    tasks = [Task(f"walk.{c}", "walk", c, walk_clip, 8.0 + (30.0 if walk_clip else 0.0))
             for c in GAIN_SETS]
    tasks += [Task(f"push.{c}", "push", c, push_clip, 4.0 + (20.0 if push_clip else 0.0))
              for c in GAIN_SETS]
    tasks += [Task(f"sensing.{c.key}", "sensing_walk", c.key, None, sensing_runs.COST)
              for c in sensing_runs.cases(quick)]
    tasks += [Task("identify", "identify", cost=4.0), Task("linear", "linear", cost=3.0),
              Task("design", "design", cost=2.5), Task("pattern", "pattern", cost=1.5),
              Task("model", "model", cost=1.0)]
    return sorted(tasks, key=lambda t: -t.cost)


#: Stages that do not depend on the belief: they run beside the identification.
BELIEF_FREE = ("identify", "pattern", "model")


def belief_for_design(cfg: Config, identify_summary: dict | None) -> tuple[Config, dict]:
    """The Config the design-dependent stages run with, and what the summary says of it.

    As the paper did, the gains are designed from the identified plant: a default belief
    (``source`` = the paper's eq. 5) is replaced by what the identification measured. A
    belief the user gave (``--belief``, any other source) is kept. If the identification
    fell or failed, the default stays and the summary says so."""
    from flexbiped.params.belief import PAPER_SOURCE
    from flexbiped.sim.identify import identified_belief

    if cfg.belief.source != PAPER_SOURCE:
        return cfg, {"origin": "given", **cfg.belief.model_dump()}
    ident = identified_belief(cfg, identify_summary) if identify_summary else None
    if ident is None:
        return cfg, {"origin": "paper eq. (5) (the identification gave nothing)",
                     **cfg.belief.model_dump()}
    return cfg.model_copy(update={"belief": ident}), {"origin": "identified",
                                                      **ident.model_dump()}


def _worker(task: Task, cfg: Config, folder: str, queue: Any) -> tuple[dict, dict | None, float]:
    """Run one task in a worker process: (summary, overlay columns or None, seconds)."""
    from flexbiped.report import stages
    from flexbiped.sim.gl_backend import RenderUnavailableError

    t0 = time.perf_counter()
    last = [-1.0]

    def tick(f: float) -> None:
        if f - last[0] >= 0.02:  # a few dozen messages per task, not one per period
            last[0] = f
            queue.put((task.key, f))

    fn = getattr(stages, task.stage, None) or getattr(sensing_runs, task.stage)
    out = Path(folder)
    if task.controller is None:
        summary, cols = fn(cfg, out, tick), None
    else:
        try:
            summary, cols = fn(cfg, task.controller, out, tick, task.clip)
        except RenderUnavailableError as err:  # the probe passed but this worker cannot
            summary, cols = fn(cfg, task.controller, out, tick, None)
            summary["clip_missing"] = str(err)
    queue.put((task.key, 1.0))
    return summary, cols, time.perf_counter() - t0


def _versions() -> dict[str, str]:
    from importlib.metadata import PackageNotFoundError, version

    out = {"python": sys.version.split()[0]}
    for pkg in ("flexbiped", "mujoco", "numpy", "scipy", "control", "matplotlib", "pydantic"):
        try:
            out[pkg] = version(pkg)
        except PackageNotFoundError:
            out[pkg] = "not installed"
    return out


def _render_check() -> dict[str, Any]:
    """Whether clips can be recorded here: the GL probe (before mujoco is imported)."""
    from flexbiped.sim.gl_backend import RenderUnavailableError, select_gl_backend

    try:
        return {"available": True, "backend": select_gl_backend()}
    except RenderUnavailableError as err:
        return {"available": False, "reason": str(err)}


def run_tasks(tasks: list[Task], cfg: Config, folder: Path, workers: int,
              on_progress: Callable[[str, float], None],
              on_done: Callable[[str, float, str | None], None]
              ) -> dict[str, tuple[dict | None, dict | None, float, str | None]]:
    """Run the tasks in a process pool; ``{key: (summary, columns, seconds, error)}``.

    A task that raises is reported (``error``: one line) and the others go on.
    """
    ctx = mp.get_context("spawn")
    results: dict[str, tuple[dict | None, dict | None, float, str | None]] = {}
    with ctx.Manager() as manager, ProcessPoolExecutor(max_workers=workers,
                                                       mp_context=ctx) as pool:
        queue = manager.Queue()
        started = time.perf_counter()
        pending: dict[Future, Task] = {
            pool.submit(_worker, t, cfg, str(folder), queue): t for t in tasks}
        while pending:
            done, _ = wait(list(pending), timeout=0.2, return_when=FIRST_COMPLETED)
            while not queue.empty():
                on_progress(*queue.get())
            for fut in done:
                task = pending.pop(fut)
                try:
                    summary, cols, secs = fut.result()
                    results[task.key] = (summary, cols, secs, None)
                except Exception as err:  # noqa: BLE001 - one failed stage must not stop the rest
                    results[task.key] = (None, None, time.perf_counter() - started,
                                         f"{type(err).__name__}: {err}".splitlines()[0])
                on_done(task.key, results[task.key][2], results[task.key][3])
    return results


def _robustness(cfg: Config, folder: Path, quick: bool, workers: int,
                on_progress: Callable[[str, float], None],
                on_done: Callable[[str, float, str | None], None]) -> dict[str, Any]:
    """The robustness map (issue 9): push force × ankle-stiffness scale, robust vs gravity-aware,
    run after the stages on its own process pool (a tiny grid with ``--quick``)."""
    from flexbiped.sweep.robustness import robustness_map

    t = time.perf_counter()
    grid = ({"push_forces": (-15.0,), "stiffness_scales": (1.0,),
             "run_length": {"push.settle_time": 0.8, "push.duration": 1.5}} if quick else {})
    try:
        res = robustness_map(cfg, workers=workers, out=folder,
                             progress=lambda f: on_progress("robustness", f), **grid)
    except Exception as err:  # the report says what failed; the rest stands
        on_done("robustness", time.perf_counter() - t, str(err))
        return {"error": f"{type(err).__name__}: {err}"}
    on_done("robustness", time.perf_counter() - t, None)
    keep = ("metric", "controllers", "push_forces", "stiffness_scales", "runs", "failed",
            "fell", "wall_s", "fell_by_controller", "residual_rms_m_by_controller")
    return {k: res[k] for k in keep if k in res} | {"figure": "robustness.png",
                                                     "csv": "robustness.csv"}


def reproduce(cfg: Config, folder: Path, quick: bool = False, workers: int | None = None,
              command: str = "flexbiped reproduce",
              on_progress: Callable[[str, float], None] = lambda k, f: None,
              on_done: Callable[[str, float, str | None], None] = lambda k, s, e: None,
              on_plan: Callable[[list[Task]], None] = lambda tasks: None) -> dict[str, Any]:
    """Run everything, write the figures, ``params.toml``, ``columns.md`` (the CSV column
    dictionary), ``summary.json`` and the reports.

    The identification runs first (with the belief-free stages); the design, the linear
    model, the pushes, the walks and the robustness map then run on the identified belief
    (:func:`belief_for_design`); ``params.toml`` holds that belief.

    Args:
        cfg: the parameters (the paper's sensing, :data:`PAPER_SENSING`, and the
            ``--quick`` shortenings are applied here).
        folder: output folder (exists).
        quick: the short run for tests.
        workers: processes (default: the machine's cores).
        command: the command line, quoted in the report.
        on_progress, on_done, on_plan: progress callbacks ``(key, fraction)``,
            ``(key, seconds, error)`` and the task list before the start.

    Returns:
        The summary (as written to ``summary.json``).
    """
    from flexbiped.log import columns, write_json
    from flexbiped.params import to_toml
    from flexbiped.report import html, markdown
    from flexbiped.report.content import build_report
    from flexbiped.report.stages import overlay_figures

    t0 = time.perf_counter()
    cfg = with_overrides(cfg, PAPER_SENSING)
    if quick:
        cfg = with_overrides(cfg, QUICK_OVERRIDES)
    # The paper's figures keep the paper's sensing: the lasers alone, eqs. (1)-(4) (issue 14)
    cfg = with_overrides(cfg, {"controller.estimator": "lasers"})
    render = _render_check()
    tasks = plan(quick, render["available"])
    workers = workers or os.cpu_count() or 1
    on_plan(tasks)
    # Identify first (beside the belief-free stages), then design from what was identified.
    first = [t for t in tasks if t.stage in BELIEF_FREE]
    results = run_tasks(first, cfg, folder, workers, on_progress, on_done)
    cfg, belief = belief_for_design(cfg, results["identify"][0])
    params_toml = to_toml(cfg)
    (folder / "params.toml").write_text(params_toml, encoding="utf-8")
    (folder / "columns.md").write_text(columns.markdown(), encoding="utf-8")
    results |= run_tasks([t for t in tasks if t.stage not in BELIEF_FREE], cfg, folder,
                         workers, on_progress, on_done)

    summary: dict[str, Any] = {
        "schema_version": SCHEMA_VERSION, "quick": quick, "command": command,
        "finished": datetime.now(UTC).isoformat(timespec="seconds"),
        "workers": workers, "render": render, "versions": _versions(),
        "stage_seconds": {k: round(r[2], 2) for k, r in results.items()},
        "errors": {k: r[3] for k, r in results.items() if r[3]},
        "belief": belief,
    }
    runs: dict[str, dict[str, tuple[dict, dict]]] = {"push": {}, "walk": {}}
    for key in ("design", "linear", "pattern", "model", "identify"):
        summary[key] = results[key][0] or {"error": results[key][3]}
    for scenario in ("push", "walk"):
        summary[scenario] = {}
        for c in GAIN_SETS:
            s, cols, _, err = results[f"{scenario}.{c}"]
            summary[scenario][c] = s if s is not None else {"error": err}
            if s is not None:
                runs[scenario][c] = (cols, s)
    summary["sensing"] = {k.split(".", 1)[1]: (r[0] if r[0] is not None else {"error": r[3]})
                          for k, r in results.items() if k.startswith("sensing.")}
    summary["figures"] = overlay_figures(runs["push"], runs["walk"], folder)
    summary["robustness"] = _robustness(cfg, folder, quick, workers, on_progress, on_done)
    summary["elapsed_s"] = round(time.perf_counter() - t0, 1)
    report = build_report(summary, params_toml)
    html.write(report, folder / "report.html")
    markdown.write(report, folder / "report.md")
    summary["elapsed_s"] = round(time.perf_counter() - t0, 1)
    write_json(folder / "summary.json", summary)
    return summary
