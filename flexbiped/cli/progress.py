"""A progress bar on stderr (never on stdout, which ``--json`` reserves)."""

from __future__ import annotations

import contextlib
import sys
from collections.abc import Callable, Iterator


@contextlib.contextmanager
def progress_bar(label: str, enabled: bool = True) -> Iterator[Callable[[float], None]]:
    """Yield ``tick(fraction)``; draws a rich bar on stderr when it is a terminal."""
    if not enabled or not sys.stderr.isatty():
        yield lambda f: None
        return
    from rich.console import Console
    from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

    with Progress(TextColumn("{task.description}"), BarColumn(), TimeElapsedColumn(),
                  console=Console(stderr=True), transient=True) as prog:
        task = prog.add_task(label, total=1.0)
        yield lambda f: prog.update(task, completed=f)
