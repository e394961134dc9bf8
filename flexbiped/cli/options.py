"""The options the commands share, each defined once as an ``Annotated`` alias.

A command declares ``laser_noise: LaserNoise = None`` and gets the same flag, help text and
validation as every other command that takes it; :func:`build` turns the values into the run's
Config (defaults → ``--config`` file → ``--belief`` file → flags). Help texts write units as
``\\[s]``: rich markup (typer's help renderer) would swallow a bare ``[s]``.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Annotated, Any

import typer

from flexbiped.errors import ConfigError
from flexbiped.params import GAIN_SETS, Config, load_belief, load_config, with_overrides

# --------------------------------------------------------------------------- every command
ConfigFile = Annotated[Path | None, typer.Option(
    "--config", dir_okay=False,
    help="TOML file overriding the built-in parameters (CLI flags override the file).")]
OutDir = Annotated[Path | None, typer.Option(
    "--out", file_okay=False,
    help="Folder for the files this command writes (created if missing).")]
AsJson = Annotated[bool, typer.Option(
    "--json", help="Print one JSON object on stdout (nothing else there).")]
PrintConfig = Annotated[bool, typer.Option(
    "--print-config", help="Print the effective parameters as TOML and exit.")]
Controller = Annotated[str, typer.Option(
    "--controller", help=f"Gain set: {', '.join(GAIN_SETS)}.")]

# --------------------------------------------------------------------------- the belief
BeliefFile = Annotated[Path | None, typer.Option(
    "--belief", dir_okay=False,
    help="The controller's belief (a \\[belief] TOML table, as `identify --out` writes it); "
         "default: the paper's eq. (5).")]

# --------------------------------------------------------------------------- sensor faults
Seed = Annotated[int | None, typer.Option("--seed", help="Seed of the sensor noise streams.")]
LaserNoise = Annotated[float | None, typer.Option("--laser-noise", help="Laser noise σ \\[m].")]
LaserDropout = Annotated[float | None, typer.Option(
    "--laser-dropout", help="Probability a laser reading is lost, each period \\[0-1].")]

# --------------------------------------------------------------------------- real sensing
SensorDelay = Annotated[float | None, typer.Option(
    "--sensor-delay", help="Sensing-to-actuation delay \\[s], a multiple of the period "
    "(default one period).")]
Faults = Annotated[list[str] | None, typer.Option(
    "--fault", help="Scheduled sensor fault NAME@T (repeatable), e.g. lasers@5.")]
ImuNoiseScale = Annotated[float | None, typer.Option(
    "--imu-noise-scale", help="Scale of every IMU noise, bias and walk figure.")]

# --------------------------------------------------------------------------- logs
Mcap = Annotated[bool, typer.Option(
    "--mcap", help="Also write an MCAP log (Foxglove) next to the CSV in --out (the mcap "
                   "extra).")]

# --------------------------------------------------------------------------- world mismatch
StiffnessScale = Annotated[float | None, typer.Option(
    "--ankle-stiffness-scale", help="Scale of the simulated ankle k_θ only (the belief stays).")]
HingeDampingScale = Annotated[float | None, typer.Option(
    "--hinge-damping-scale", help="Scale of the simulated ankle c_θ only (the belief stays).")]
Payload = Annotated[float | None, typer.Option(
    "--payload", help="Mass added to the simulated pelvis only \\[kg].")]
LaserMountError = Annotated[float | None, typer.Option(
    "--laser-mount-error",
    help="Pitch error of the simulated laser bracket \\[deg], + tilts the beams forward.")]
Terrain = Annotated[str | None, typer.Option(
    "--terrain",
    help="The world's ground, unknown to the controller: flat, slope:DEG@X, step:HEIGHT@X or "
         "rough:AMPLITUDE@X (X ahead of the start \\[m], default 0.4; HEIGHT, AMPLITUDE "
         "\\[m]).")]
GroundEstimator = Annotated[str | None, typer.Option(
    "--ground-estimator",
    help="The ground under the beams (controller.ground_estimator): off (eqs. 1-4 as the "
         "paper), edges (step edges re-referenced) or torque (also slopes, from the ankle's "
         "DOB torque).")]

#: Largest laser mount error the robot parameters accept (``laser_mount_pitch_error``) [deg].
MOUNT_ERROR_MAX_DEG = math.degrees(0.2)


def check_choice(name: str, value: str, choices: tuple[str, ...]) -> str:
    """Refuse a value outside ``choices`` with one line naming it and the valid ones."""
    if value not in choices:
        raise ConfigError(f"{name} {value!r} is not one of {', '.join(choices)}")
    return value


def check_controller(name: str) -> str:
    """``--controller``: one of robust, paper, gravity-aware."""
    return check_choice("--controller", name, GAIN_SETS)


def fault_overrides(seed: int | None = None, laser_noise: float | None = None,
                    laser_dropout: float | None = None) -> dict[str, Any]:
    """Overrides of the sensor-fault options (``None``: not given)."""
    return {"sim.seed": seed, "sensors.laser.noise": laser_noise,
            "sensors.laser.dropout": laser_dropout}


def sensing_overrides(sensor_delay: float | None = None, faults: list[str] | None = None,
                      imu_noise_scale: float | None = None) -> dict[str, Any]:
    """Overrides of the real-sensing options (``None`` / empty: not given)."""
    return {"sim.sensor_delay": sensor_delay, "sensors.faults": faults or None,
            "sensors.imu.noise_scale": imu_noise_scale}


def world_overrides(ankle_stiffness_scale: float | None = None,
                    hinge_damping_scale: float | None = None,
                    payload: float | None = None,
                    laser_mount_error_deg: float | None = None) -> dict[str, Any]:
    """Overrides of the world-only mismatch options (the simulated robot; never the belief).

    ``laser_mount_error_deg`` [deg] becomes ``robot.laser_mount_pitch_error`` [rad].
    """
    mount = None
    if laser_mount_error_deg is not None:
        e = laser_mount_error_deg
        if not math.isfinite(e) or abs(e) > MOUNT_ERROR_MAX_DEG:
            raise ConfigError(f"--laser-mount-error {e!r} deg must be finite and within "
                              f"±{MOUNT_ERROR_MAX_DEG:.2f} deg")
        mount = math.radians(e)
    return {"robot.ankle_stiffness_scale": ankle_stiffness_scale,
            "robot.ankle_damping_scale": hinge_damping_scale,
            "robot.payload_mass": payload,
            "robot.laser_mount_pitch_error": mount}


def build(config: Path | None, overrides: dict[str, Any] | None = None,
          belief: Path | None = None) -> Config:
    """The run's Config: defaults, the ``--config`` file, the ``--belief`` file, then the
    flags (``None`` values skipped). Raises ConfigError (exit 2, one line) on bad input."""
    cfg = load_config(config)
    if belief is not None:
        cfg = cfg.model_copy(update={"belief": load_belief(belief)})
    if overrides:
        cfg = with_overrides(cfg, overrides)
    return cfg
