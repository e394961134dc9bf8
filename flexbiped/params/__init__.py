"""Typed parameters with units (pydantic); one TOML file can override any of them."""

from flexbiped.params.balance import BalanceParams
from flexbiped.params.belief import BeliefParams, belief_to_toml, load_belief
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
    "BalanceParams",
    "BeliefParams",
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
    "belief_to_toml",
    "build_config",
    "load_belief",
    "load_config",
    "resolve_name",
    "to_toml",
    "with_overrides",
]
