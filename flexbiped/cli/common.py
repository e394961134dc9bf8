"""Helpers every command shares: printing the result, output folders, ``--print-config``.

The shared options themselves are in :mod:`flexbiped.cli.options`.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import typer

from flexbiped.errors import ConfigError
from flexbiped.log.json_text import to_json
from flexbiped.params import Config


def print_config_and_exit(cfg: Config) -> None:
    """Dump the effective parameters as TOML on stdout and stop."""
    from flexbiped.params import to_toml

    print(to_toml(cfg), end="")
    raise typer.Exit()


def out_dir(path: Path | None) -> Path | None:
    """Create the output folder; a path that exists as a file is an error."""
    if path is None:
        return None
    if path.exists() and not path.is_dir():
        raise ConfigError(f"--out {str(path)!r} exists and is not a folder")
    path.mkdir(parents=True, exist_ok=True)
    return path


def chain_observers(*observers):
    """One ``observer(rig, k)`` calling each given one in turn (``None``s skipped); ``None``
    if none is given (the runs then skip the call)."""
    chain = [o for o in observers if o is not None]
    if not chain:
        return None

    def observe(rig, k: int) -> None:
        for o in chain:
            o(rig, k)

    return observe


def emit(result: dict[str, Any], as_json: bool, human: str | None = None) -> None:
    """Print the result: JSON on stdout with ``--json``, else a short human summary."""
    if as_json:
        print(to_json(result))
    elif human is not None:
        print(human)
    else:
        for k, v in result.items():
            if not isinstance(v, dict | list):
                print(f"{k}: {v}")
