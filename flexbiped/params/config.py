"""The root parameter set, TOML loading, overrides by name and TOML export."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

from pydantic import Field, ValidationError

from flexbiped.errors import ConfigError
from flexbiped.params.balance import BalanceParams
from flexbiped.params.base import StrictModel, read_toml
from flexbiped.params.belief import BeliefParams
from flexbiped.params.controller import ControllerParams
from flexbiped.params.gait import GaitParams
from flexbiped.params.robot import RobotParams
from flexbiped.params.scenario import PushParams, SimParams, WalkParams
from flexbiped.params.sensors import SensorParams


class Config(StrictModel):
    """Every parameter of a flexbiped run; each section is one TOML table."""

    belief: BeliefParams = Field(default_factory=BeliefParams)
    robot: RobotParams = Field(default_factory=RobotParams)
    sensors: SensorParams = Field(default_factory=SensorParams)
    controller: ControllerParams = Field(default_factory=ControllerParams)
    gait: GaitParams = Field(default_factory=GaitParams)
    sim: SimParams = Field(default_factory=SimParams)
    push: PushParams = Field(default_factory=PushParams)
    walk: WalkParams = Field(default_factory=WalkParams)
    balance: BalanceParams = Field(default_factory=BalanceParams)


def _describe(err: ValidationError) -> str:
    """One line naming the first bad key and what is wrong with it."""
    e = err.errors()[0]
    loc = ".".join(str(p) for p in e["loc"]) or "<root>"
    if not loc.isprintable():
        loc = repr(loc)[1:-1]  # keep the message on one line
    msg = e["msg"]
    if e["type"] == "extra_forbidden":
        return f"unknown key '{loc}'"
    inp = e.get("input")
    if isinstance(inp, dict | list):
        return f"'{loc}': {msg}"
    return f"'{loc}' = {inp!r}: {msg}"


def build_config(data: dict[str, Any]) -> Config:
    """Validate a nested dict into a :class:`Config`; raises ConfigError with one line."""
    try:
        return Config.model_validate(data)
    except ValidationError as err:
        raise ConfigError(f"bad parameter {_describe(err)}") from None


def load_config(path: str | Path | None = None) -> Config:
    """Load a TOML file over the defaults (``None``: the defaults)."""
    if path is None:
        return Config()
    return build_config(read_toml(path, "config"))


def _field_paths(model: StrictModel, prefix: str = "", out: dict[str, str] | None = None
                 ) -> dict[str, str]:
    """Map every leaf field's dotted path, and its bare name, to its dotted path.

    A bare name that two sections share maps to ``""`` (ambiguous).
    """
    out = {} if out is None else out
    for name, value in model:
        path = f"{prefix}{name}"
        if isinstance(value, StrictModel):
            _field_paths(value, path + ".", out)
        else:
            out[path] = path
            if out.setdefault(name, path) != path:
                out[name] = ""
    return out


def resolve_name(cfg: Config, name: str) -> str:
    """Dotted path of a parameter given by dotted path or by its unique bare name."""
    paths = _field_paths(cfg)
    path = paths.get(name)
    if path is None:
        raise ConfigError(f"unknown parameter '{name}'")
    if path == "":
        choices = sorted(p for p in paths if p.endswith("." + name))
        raise ConfigError(f"parameter name '{name}' is ambiguous; use one of {choices}")
    return path


def with_overrides(cfg: Config, overrides: dict[str, Any]) -> Config:
    """A new Config with ``{name or dotted.path: value}`` applied and re-validated."""
    data = cfg.model_dump()
    for name, value in overrides.items():
        if value is None:
            continue
        if isinstance(value, float) and not math.isfinite(value):
            raise ConfigError(f"bad parameter '{name}' = {value!r}: must be finite")
        path = resolve_name(cfg, name).split(".")
        node = data
        for key in path[:-1]:
            node = node[key]
        node[path[-1]] = value
    return build_config(data)


def _toml_value(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        return repr(v)
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(v, list):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    raise TypeError(f"cannot write {type(v).__name__} to TOML")


def to_toml(cfg: Config) -> str:
    """The effective parameters as TOML that :func:`load_config` reads back identically."""
    lines: list[str] = []

    def emit(table: str, d: dict[str, Any]) -> None:
        scalars = {k: v for k, v in d.items() if not isinstance(v, dict)}
        subs = {k: v for k, v in d.items() if isinstance(v, dict)}
        if scalars:
            lines.append(f"[{table}]")
            for k, v in scalars.items():
                if v is not None:
                    lines.append(f"{k} = {_toml_value(v)}")
            lines.append("")
        for k, v in subs.items():
            emit(f"{table}.{k}", v)

    for section, d in cfg.model_dump().items():
        emit(section, d)
    return "\n".join(lines)
