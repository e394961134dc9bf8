"""Typed parameters with units (pydantic); one TOML file can override any of them."""

from flexbiped.params.cog_model import CogModelParams
from flexbiped.params.config import (
    Config,
    build_config,
    load_config,
    resolve_name,
    to_toml,
    with_overrides,
)
from flexbiped.params.controller import GAIN_SETS, ControllerParams
from flexbiped.params.gait import GaitParams
from flexbiped.params.robot import RobotParams
from flexbiped.params.scenario import PushParams, SimParams, WalkParams
from flexbiped.params.sensors import EncoderParams, LaserParams, SensorParams

__all__ = [
    "GAIN_SETS",
    "CogModelParams",
    "Config",
    "ControllerParams",
    "EncoderParams",
    "GaitParams",
    "LaserParams",
    "PushParams",
    "RobotParams",
    "SensorParams",
    "SimParams",
    "WalkParams",
    "build_config",
    "load_config",
    "resolve_name",
    "to_toml",
    "with_overrides",
]
