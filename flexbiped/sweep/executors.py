"""Run a list of sweep tasks on this machine's cores or on a Ray cluster.

Both executors return the rows in task order whatever the completion order, and turn an error
outside :func:`~flexbiped.sweep.run_one.run_one` (a crashed worker, a lost node) into a failed
row of that task, so a sweep always completes.

- ``local``: a :class:`concurrent.futures.ProcessPoolExecutor` with ``workers`` processes
  (default ``os.cpu_count()``), started with ``spawn`` (safe beside the progress-bar thread and
  MuJoCo's state; a worker imports flexbiped once, then takes task after task).
- ``ray``: one ``ray.remote`` task per point (1 CPU each). ``address`` connects to an existing
  cluster (whose nodes must have flexbiped installed); without it a local cluster of
  ``workers`` CPUs is started and shut down afterwards. ``workers`` also caps the tasks in
  flight on an existing cluster. Ray is imported only here, only when asked for.
"""

from __future__ import annotations

import multiprocessing
import os
from collections.abc import Callable, Sequence
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from typing import Any

from flexbiped.errors import ConfigError
from flexbiped.sweep.run_one import Task, failed_row, run_one

#: Executor names.
EXECUTORS: tuple[str, ...] = ("local", "ray")

Row = dict[str, Any]
Progress = Callable[[float], None]


def _check_workers(workers: int | None) -> int | None:
    if workers is not None and workers < 1:
        raise ConfigError(f"--workers {workers} must be at least 1")
    return workers


def run_local(tasks: Sequence[Task], workers: int | None = None,
              progress: Progress | None = None) -> list[Row]:
    """Run every task on a local process pool; rows in task order."""
    workers = _check_workers(workers) or os.cpu_count() or 1
    rows: list[Row | None] = [None] * len(tasks)
    if not tasks:
        return []
    ctx = multiprocessing.get_context("spawn")
    with ProcessPoolExecutor(max_workers=min(workers, len(tasks)), mp_context=ctx) as pool:
        futures = {pool.submit(run_one, t): i for i, t in enumerate(tasks)}
        pending = set(futures)
        while pending:
            done, pending = wait(pending, return_when=FIRST_COMPLETED)
            for f in done:
                i = futures[f]
                try:
                    rows[i] = f.result()
                except Exception as err:  # noqa: BLE001 — a broken worker: record, go on
                    rows[i] = failed_row(tasks[i], f"worker failed: {type(err).__name__}: "
                                                   f"{err}")
            if progress is not None:
                progress(1.0 - len(pending) / len(tasks))
    return [r for r in rows if r is not None]


def import_ray() -> Any:
    """``import ray``, or a one-line ConfigError telling how to install it."""
    try:
        import ray
    except ImportError:
        raise ConfigError("--executor ray needs Ray: pip install 'flexbiped[ray]'") from None
    return ray


#: Seconds to wait for a TCP connection to a cluster's address before giving up.
CONNECT_TIMEOUT_S = 5.0


def check_reachable(address: str, timeout_s: float = CONNECT_TIMEOUT_S) -> None:
    """Refuse an unreachable ``host:port`` / ``ray://host:port`` address in seconds (Ray
    itself retries for minutes). ``auto`` and addresses without a port are left to Ray."""
    import socket

    hostport = address.removeprefix("ray://")
    host, sep, port = hostport.rpartition(":")
    if not sep or not port.isdigit() or not host:
        return
    try:
        with socket.create_connection((host.strip("[]"), int(port)), timeout=timeout_s):
            pass
    except OSError as err:
        raise ConfigError(f"cannot reach the Ray cluster at {address!r}: {err}") from None


def run_ray(tasks: Sequence[Task], workers: int | None = None, address: str | None = None,
            progress: Progress | None = None) -> list[Row]:
    """Run every task as a Ray task; rows in task order.

    Args:
        tasks: the runs.
        workers: CPUs of the local cluster (default ``os.cpu_count()``); on an existing
            cluster, the most tasks in flight at once (default: all).
        address: an existing cluster (``"auto"``, ``"ray://host:10001"``, ``"host:6379"``);
            ``None`` starts a local one.
        progress: called with the fraction done.
    """
    workers = _check_workers(workers)
    if not tasks:
        return []
    ray = import_ray()
    started = False
    if not ray.is_initialized():
        try:
            if address:
                check_reachable(address)
                ray.init(address=address, log_to_driver=False)
            else:
                # "local": always a fresh cluster, never one recorded by an earlier
                # ``ray start`` in /tmp/ray (Ray's default for address=None).
                ray.init(address="local", num_cpus=workers or os.cpu_count() or 1,
                         include_dashboard=False, log_to_driver=False)
        except (ConnectionError, RuntimeError, ValueError) as err:
            where = f"at {address!r}" if address else "locally"
            msg = " ".join(str(err).split())
            raise ConfigError(f"cannot start or reach a Ray cluster {where}: {msg}") from None
        started = True
    try:
        remote = ray.remote(num_cpus=1, max_retries=0)(run_one)
        limit = workers if (address and workers) else len(tasks)
        rows: list[Row | None] = [None] * len(tasks)
        refs: dict[Any, int] = {}
        queue = list(range(len(tasks)))[::-1]
        done_count = 0
        while queue or refs:
            while queue and len(refs) < limit:
                i = queue.pop()
                refs[remote.remote(tasks[i])] = i
            ready, _ = ray.wait(list(refs), num_returns=1)
            for ref in ready:
                i = refs.pop(ref)
                try:
                    rows[i] = ray.get(ref)
                except Exception as err:  # noqa: BLE001 — a crashed worker or lost node
                    msg = str(err).strip().splitlines()[0] if str(err).strip() else ""
                    rows[i] = failed_row(tasks[i], f"ray task failed: {type(err).__name__}: "
                                                   f"{msg}")
                done_count += 1
            if progress is not None:
                progress(done_count / len(tasks))
        return [r for r in rows if r is not None]
    finally:
        if started:
            ray.shutdown()


def run_tasks(tasks: Sequence[Task], executor: str = "local", workers: int | None = None,
              address: str | None = None, progress: Progress | None = None) -> list[Row]:
    """Run the tasks on the named executor (``local`` or ``ray``); rows in task order."""
    if executor == "local":
        if address:
            raise ConfigError("--address is for --executor ray")
        return run_local(tasks, workers, progress)
    if executor == "ray":
        return run_ray(tasks, workers, address, progress)
    raise ConfigError(f"--executor {executor!r} is not one of {', '.join(EXECUTORS)}")
