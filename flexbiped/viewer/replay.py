"""Replaying a recorded run: each logged ``qpos`` shown at its time, nothing simulated.

``walk --out D`` and ``push --out D`` write ``<run>_state.csv`` (``flexbiped.log.state_log``)
beside ``<run>.csv``; :class:`ReplaySession` reads it, builds the robot from the same
parameters (``--config``; the log's columns must match the model's qpos names), and at each
viewer frame sets the row at the requested time and runs ``mj_forward`` (poses, contacts and
laser beams as they were). It offers the viewer driver interface of
:class:`~flexbiped.viewer.session.LiveSession`; the operator switches are refused (a log
cannot be pushed). The panel plots the run CSV's Δx_g and COG up to the current time when
that CSV sits beside the state log.
"""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np

from flexbiped.errors import ConfigError
from flexbiped.params import Config

STATE_SUFFIX = "_state.csv"
_TRACE = ("dx_g_est", "dx_g_true", "x_g", "x_com_true")


def state_log_path(log: Path) -> Path:
    """The state log for ``log``: itself if it is one, else ``<stem>_state.csv`` beside it."""
    if log.name.endswith(STATE_SUFFIX):
        return log
    return log.with_name(log.stem + STATE_SUFFIX)


class ReplaySession:
    """A recorded run as a viewer driver (see the module docstring).

    Args:
        cfg: the run's parameters (to build the same robot).
        log: ``<run>_state.csv`` or ``<run>.csv`` with the state log beside it.

    Raises:
        ConfigError: no state log, or its columns do not fit the robot.
    """

    def __init__(self, cfg: Config, log: Path):
        from flexbiped.log import read_csv
        from flexbiped.log.state_log import qpos_names
        from flexbiped.model.biped import build_model

        log = Path(log)
        path = state_log_path(log)
        if not path.is_file():
            raise ConfigError(f"no state log {str(path)!r} for {str(log)!r} (walk --out and "
                              "push --out write one)")
        try:
            cols = read_csv(path)
        except (ValueError, UnicodeDecodeError, OSError) as err:
            raise ConfigError(f"cannot read {str(path)!r}: {err}") from None
        _, self.model = build_model(cfg.robot, cfg.sensors.laser, cfg.belief.z_g,
                                    cfg.sim.timestep)
        names = qpos_names(self.model)
        missing = [n for n in ["t", *names] if n not in cols]
        if missing:
            raise ConfigError(f"{str(path)!r} lacks the columns {missing[:3]} of this robot's "
                              "state (another robot, or not a state log)")
        try:
            self.t = np.asarray(cols["t"], dtype=float)
            self.q = np.stack([np.asarray(cols[n], dtype=float) for n in names], axis=1)
        except ValueError:
            raise ConfigError(f"{str(path)!r} has non-numeric state values") from None
        if len(self.t) == 0 or not np.all(np.isfinite(self.q)) or \
                np.any(np.diff(self.t) <= 0):
            raise ConfigError(f"{str(path)!r}: empty, non-finite or unordered rows")
        self.source = str(log)
        self.data = mujoco.MjData(self.model)
        self.t_end = float(self.t[-1])
        self._time = float(self.t[0])
        self._row = -1
        self._show(0)
        run = path.with_name(path.name[: -len(STATE_SUFFIX)] + ".csv")
        self._trace: dict[str, np.ndarray] = {}
        if run.is_file():
            rc = read_csv(run)
            if all(k in rc for k in ("t", *_TRACE)):
                self._trace = {k: np.asarray(rc[k], dtype=float) for k in ("t", *_TRACE)}

    def _show(self, row: int) -> None:
        if row != self._row:
            self.data.qpos[:] = self.q[row]
            self.data.qvel[:] = 0.0
            self.data.time = self.t[row]
            mujoco.mj_forward(self.model, self.data)
            self._row = row

    @property
    def time(self) -> float:
        return self._time

    @property
    def finished(self) -> bool:
        return self._time >= self.t_end

    def advance(self, t_target: float, max_periods: int = 0) -> int:
        """Show the last logged row at or before ``t_target`` [s]."""
        self._time = float(min(max(t_target, self.t[0]), self.t_end))
        row = int(np.searchsorted(self.t, self._time + 1e-9, side="right")) - 1
        self._show(max(row, 0))
        return 1

    def set_user_force(self, xfrc: np.ndarray) -> None:
        """A log cannot be pushed: ignored."""

    def control(self, action: str, value: object = None) -> bool:
        return False

    def status_line(self) -> str:
        return f"replay t = {self._time:.2f} of {self.t_end:.2f} s ({self.source})"

    def panel(self) -> dict:
        tr = {}
        if self._trace:
            shown = self._trace["t"] <= self._time
            tr = {k: v[shown][::10].tolist() for k, v in self._trace.items()}
        return {"live": False, "source": self.source, "t_end": self.t_end,
                "status": {"t": self._time}, "trace": tr}
