"""Options and helpers every command shares: config loading, JSON output, output folders."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import typer

from flexbiped.errors import ConfigError
from flexbiped.params import Config, load_config, with_overrides

CONFIG_HELP = "TOML file overriding the built-in parameters (CLI flags override the file)."
OUT_HELP = "Folder for the files this command writes (created if missing)."
JSON_HELP = "Print one JSON object on stdout (nothing else there)."

ConfigOption = typer.Option(None, "--config", help=CONFIG_HELP, dir_okay=False)
OutOption = typer.Option(None, "--out", help=OUT_HELP, file_okay=False)
JsonOption = typer.Option(False, "--json", help=JSON_HELP)
PrintConfigOption = typer.Option(
    False, "--print-config", help="Print the effective parameters as TOML and exit."
)


#: Sensor-fault and model-mismatch options shared by push, walk, identify and reproduce.
SeedOption = typer.Option(None, "--seed", help="Seed of the sensor noise streams.")
LaserNoiseOption = typer.Option(None, "--laser-noise", help="Laser noise σ [m].")
LaserDropoutOption = typer.Option(None, "--laser-dropout",
                                  help="Probability a laser reading is lost.")
StiffnessScaleOption = typer.Option(None, "--ankle-stiffness-scale",
                                    help="Scale of the simulated ankle k_θ only.")


#: Real-sensing options (issue 14) shared by push, walk and identify.
SensorDelayOption = typer.Option(None, "--sensor-delay",
                                 help="Sensing-to-actuation delay (s), a multiple of the period.")
FaultOption = typer.Option(None, "--fault",
                           help="Scheduled sensor fault NAME@T (repeatable), e.g. lasers@5.")
ImuNoiseScaleOption = typer.Option(None, "--imu-noise-scale",
                                   help="Scale of every IMU noise, bias and walk figure.")

#: The world's ground (issue 16), shared by walk and push; the controller is not told.
TerrainOption = typer.Option(None, "--terrain",
                             help="Ground: flat, slope:DEG@X, step:HEIGHT@X or rough:AMPLITUDE@X "
                             "(X ahead of the feet, m; default 0.4).")


def sensing_overrides(sensor_delay: float | None, faults: list[str] | None,
                      imu_noise_scale: float | None) -> dict[str, Any]:
    """The overrides of the real-sensing options (``None`` / empty: not given)."""
    return {"sim.sensor_delay": sensor_delay, "sensors.faults": faults or None,
            "sensors.imu.noise_scale": imu_noise_scale}


def fault_overrides(seed: int | None, laser_noise: float | None,
                    laser_dropout: float | None,
                    ankle_stiffness_scale: float | None = None) -> dict[str, Any]:
    """The overrides of those options (``None``: not given)."""
    return {"seed": seed, "sensors.laser.noise": laser_noise,
            "sensors.laser.dropout": laser_dropout,
            "ankle_stiffness_scale": ankle_stiffness_scale}


def load(config: Path | None, overrides: dict[str, Any] | None = None) -> Config:
    """The defaults, the TOML file, then the CLI overrides (``None`` values are skipped)."""
    cfg = load_config(config)
    if overrides:
        cfg = with_overrides(cfg, overrides)
    return cfg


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


def _clean(obj: Any) -> Any:
    """JSON-safe: numpy scalars/arrays to Python, non-finite floats to null."""
    try:
        import numpy as np

        if isinstance(obj, np.ndarray):
            return [_clean(x) for x in obj.tolist()]
        if isinstance(obj, np.generic):
            obj = obj.item()
    except ImportError:  # pragma: no cover
        pass
    if isinstance(obj, float):
        return obj if math.isfinite(obj) else None
    if isinstance(obj, dict):
        return {str(k): _clean(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [_clean(x) for x in obj]
    return obj


def to_json(obj: Any) -> str:
    """Serialize a result dict as JSON (numpy-safe, NaN -> null)."""
    return json.dumps(_clean(obj), indent=2, sort_keys=False)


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


def check_choice(name: str, value: str, choices: tuple[str, ...]) -> str:
    """Refuse a value outside ``choices`` with one line naming it."""
    if value not in choices:
        raise ConfigError(f"{name} {value!r} is not one of {', '.join(choices)}")
    return value
