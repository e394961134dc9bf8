"""Every command's ``--help`` shows its units (issue 13 item 9): typer renders help with rich
markup, which swallows a bare ``[s]`` ("Time of a push ."), so units are written ``\\[s]``.

Each command's help is rendered as a user sees it (typer's CliRunner, rich on); every unit
in brackets that an option's help text declares must be visible, and no sentence may end in
the " ." a swallowed unit leaves behind.
"""

import re

import pytest
import typer
from typer.testing import CliRunner

from flexbiped.cli import app

GROUP = typer.main.get_command(app)
COMMANDS = sorted(GROUP.commands)
#: A unit written for rich: ``\[unit]`` (the backslash escapes the markup).
ESCAPED_UNIT = re.compile(r"\\\[([^\]]+)\]")


def _help(name: str) -> str:
    res = CliRunner().invoke(app, [name, "--help"], env={"COLUMNS": "240"},
                             terminal_width=240)
    assert res.exit_code == 0, res.output
    return res.output


def test_every_command_is_checked():
    assert {"push", "walk", "identify", "sweep", "reproduce", "render", "view",
            "replay"} <= set(COMMANDS)


@pytest.mark.parametrize("name", COMMANDS)
def test_units_survive_in_help(name):
    text = _help(name)
    declared = [u for p in GROUP.commands[name].params for u in
                ESCAPED_UNIT.findall(getattr(p, "help", None) or "")]
    for unit in declared:
        assert f"[{unit}]" in text, (name, unit)
    assert not re.search(r"\w \.(\s|$)", text), (name, "a unit was swallowed")
    bare = [p.name for p in GROUP.commands[name].params
            if re.search(r"(?<!\\)\[[^\]]+\]", getattr(p, "help", None) or "")]
    assert bare == [], f"{name}: help with an unescaped [unit]: {bare}"


def test_known_units_are_visible():
    """The two strings the issue quotes, by hand."""
    assert "Time of a push [s]." in _help("walk")
    assert "Laser noise σ [m]." in _help("push")
    assert "[deg]" in _help("identify")
