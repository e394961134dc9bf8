"""The ``flexbiped`` command: thin — parse, call the library, print.

Each sub-command lives in its own module of this package with a ``register(app)`` function;
modules import heavy libraries inside the command bodies so that ``flexbiped --help`` stays fast.
"""

from __future__ import annotations

import importlib
import sys

import typer

from flexbiped import __version__
from flexbiped.errors import FlexbipedError

COMMAND_MODULES = (
    "design", "linear", "pattern", "model", "identify", "push", "walk",
    "reproduce", "render", "bench", "sweep", "view",
)

app = typer.Typer(
    name="flexbiped",
    help="Laser-sensed vibration suppression for a biped with flexible ankles (Oda & Ito).",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)


def _version(value: bool) -> None:
    if value:
        print(f"flexbiped {__version__}")
        raise typer.Exit()


@app.callback()
def _root(
    version: bool = typer.Option(
        False, "--version", callback=_version, is_eager=True, help="Print the version and exit."
    ),
) -> None:
    """flexbiped: robot, sensors, controller, walking patterns and experiments."""


for _name in COMMAND_MODULES:
    try:
        _mod = importlib.import_module(f"flexbiped.cli.{_name}")
    except ModuleNotFoundError as _err:
        if _err.name != f"flexbiped.cli.{_name}":
            raise
        continue
    _mod.register(app)


# Typer vendors click in recent versions; find its exception classes through the public ones.
_UsageError = next(c for c in typer.BadParameter.__mro__ if c.__name__ == "UsageError")
_ClickException = next(c for c in typer.BadParameter.__mro__ if c.__name__ == "ClickException")
_NoArgsIsHelp = getattr(
    sys.modules[_UsageError.__module__], "NoArgsIsHelpError",
    getattr(sys.modules[_UsageError.__module__], "NoArgsIsHelp", ()),
)


def fail(message: str) -> None:
    """Print one error line on stderr and exit with status 2."""
    one_line = " ".join(str(message).splitlines())
    print(f"flexbiped: error: {one_line}", file=sys.stderr)
    sys.exit(2)


def main(argv: list[str] | None = None) -> None:
    """Entry point: runs the app; bad input exits 2 with one line, never a traceback."""
    try:
        rv = app(args=argv, standalone_mode=False)
    except FlexbipedError as err:
        fail(str(err))
    except _NoArgsIsHelp:
        sys.exit(0)
    except _UsageError as err:
        where = f" ({err.ctx.command_path})" if getattr(err, "ctx", None) is not None else ""
        fail(f"{err.format_message()}{where}".replace("\n", " "))
    except typer.Abort:
        fail("aborted")
    except _ClickException as err:
        fail(err.format_message().replace("\n", " "))
    except typer.Exit as err:
        sys.exit(err.exit_code)
    sys.exit(rv if isinstance(rv, int) else 0)
