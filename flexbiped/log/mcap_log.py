"""MCAP logs of a closed-loop run, for Foxglove and any other MCAP reader (issue 17).

``flexbiped walk --out D --mcap`` (and ``push``) writes ``D/<name>.mcap`` beside the CSV: one
message per control period on each channel, stamped with the simulation time (log and publish
time = ``t`` [ns] from the start of the run; the CSV's ``t`` column), so every channel has as
many messages as the CSV has rows.

Channels (topic — schema — fields; units SI: m, rad, N, N m, s):

* ``/joint_states`` — ``foxglove.JointStates``: ground truth of the 12 actuated joints and the
  two passive flexible-ankle hinges (``*_ankle_flex``): position [rad], velocity [rad/s], at
  the end of the period (as the CSV's ``flex_true``; the encoders read its start).
* ``/sensors/encoders`` — ``foxglove.JointStates``: what the controller measures of the 12
  actuated joints: position = the quantized encoder angle, velocity = the controller's
  filtered derivative of it (``Controller.velocity``).
* ``/sensors/lasers`` — ``flexbiped.Lasers``: the two beam lengths ``d_left``, ``d_right``
  [m] (``null`` when invalid) and their validity flags, as the controller received them.
* ``/command`` — ``foxglove.JointStates``: effort = the controller's motor torques [N m]
  (already within the torque limits: the torques applied).
* ``/estimate`` — ``flexbiped.Estimate``: the controller's view: support foot, phase, the
  commanded COG (``x_cmd``, ``y_cmd``), the encoder COG (``x_g``, ``y_g``), Δx_g estimate
  (eq. 4, ``dx_g_est``), the ankle deflection estimate, laser acceptance, the gain blend β,
  the swing-sole command and position, and (walks) the ZMP estimate of Sec. V-B.
* ``/truth`` — ``flexbiped.Truth``: the true COG, ``dx_g_true``, the true support hinge angle,
  pelvis height, the push force, the soles' true poses, beam-hit check.
* ``/contact`` — ``flexbiped.Contact``: normal force per foot (sum over its bushes) [N], the
  true centre of pressure and its margin inside the support polygon [m].

The CSV's meaning of each field is the recorder's (``flexbiped.sim.recorder``); every
``flexbiped.*`` schema is a JSON Schema whose property descriptions carry the units.
Attachments: ``robot.xml`` (the simulated robot's MJCF, ``application/xml``) and
``config.toml`` (the run's effective parameters, ``application/toml``). Metadata records:
``run`` (scenario, controller, flexbiped version) and ``summary`` (the JSON summary's
top-level keys, nested values as JSON strings; MCAP metadata values are strings).

Why JSON-Schema'd JSON through the ``mcap`` package, not ``foxglove-sdk``: on the default
8-step walk (13 600 periods, 7 channels, 95 200 messages; the same data; 2-core machine shared
with other jobs, two runs each) mcap + JSON wrote 17.6 MB in 1.4–2.5 s; foxglove-sdk 0.30
(protobuf ``foxglove.JointStates`` for the three joint channels, its JSON channels for the
rest) 13.5 MB in 1.0–1.3 s. The CSV of the same walk is 6.4 MB; the walk itself takes
1.4–3.9 s. foxglove-sdk is faster and a quarter smaller (binary doubles), not so much better
that it pays for what it costs: a 19 MB native wheel with a process-global logging context,
and protobuf messages that Python readers (and the tests) can only decode with generated
classes or ``mcap-protobuf-support``. ``mcap`` is a small pure-Python wheel (plus zstandard
and lz4) that brings its reader; JSON reads anywhere (``mcap cat --json``). Foxglove
recognises ``foxglove.JointStates`` by its schema name in any encoding, JSON included, and
plots every field of the ``flexbiped.*`` schemas. Floats are written at full precision
(``repr``, as the CSV): the values read back equal the CSV's.

Nothing here imports ``mcap`` at module import: :func:`mcap_tap` checks it is installed (the
``mcap`` extra: ``pip install flexbiped[mcap]``) before the run starts.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from flexbiped import __version__
from flexbiped.errors import ConfigError
from flexbiped.model.names import ACTUATED_JOINTS, FLEX_JOINTS

if TYPE_CHECKING:
    from flexbiped.params import Config

#: Topics in the order they are registered.
TOPICS: tuple[str, ...] = (
    "/joint_states", "/sensors/encoders", "/sensors/lasers", "/command", "/estimate",
    "/truth", "/contact",
)

_NUM = {"type": ["number", "null"]}
_TIME = {
    "type": "object", "title": "time", "description": "simulation time since the run's start",
    "properties": {"sec": {"type": "integer", "minimum": 0},
                   "nsec": {"type": "integer", "minimum": 0, "maximum": 999_999_999}},
}
#: foxglove.JointStates as JSON Schema (Foxglove's field names: docs "JointStates").
JOINT_STATES_SCHEMA: dict[str, Any] = {
    "title": "foxglove.JointStates", "type": "object",
    "description": "The state of a set of joints at a given time",
    "properties": {
        "timestamp": _TIME,
        "joints": {"type": "array", "items": {
            "title": "foxglove.JointState", "type": "object",
            "properties": {
                "name": {"type": "string"},
                "position": {**_NUM, "description": "[rad]"},
                "velocity": {**_NUM, "description": "[rad/s]"},
                "effort": {**_NUM, "description": "[N m]"},
            },
        }},
    },
}

#: Fields of the flexbiped.* channels: (CSV column, description with unit).
ESTIMATE_FIELDS: tuple[tuple[str, str], ...] = (
    ("support", "kinematic root foot: right | left"),
    ("phase", "single | double support"),
    ("x_cmd", "commanded COG x, world [m]"), ("y_cmd", "commanded COG y, world [m]"),
    ("x_g", "encoder (rigid-model) COG x, world [m]"),
    ("y_g", "encoder (rigid-model) COG y, world [m]"),
    ("dx_g_est", "laser estimate of Δx_g, eq. (4), support frame [m]"),
    ("dq_ankle_est", "laser estimate of the ankle deflection, eq. (2) [rad]"),
    ("laser_valid", "the controller accepted both laser readings"),
    ("gain_blend", "laser-trust weight β: 0 fallback gains, 1 the chosen set"),
    ("dy_g_comp", "lateral tilt compensation added to the y command [m]"),
    ("x_zmp_est", "ZMP estimate x, Sec. V-B (walks only) [m]"),
    ("y_zmp_est", "ZMP estimate y, Sec. V-B (walks only) [m]"),
    ("x_swing_cmd", "commanded swing sole x, world [m]"),
    ("z_swing_cmd", "commanded swing sole z, world [m]"),
    ("x_swing", "swing sole x from the encoders, world [m]"),
    ("z_swing", "swing sole z from the encoders, world [m]"),
)
TRUTH_FIELDS: tuple[tuple[str, str], ...] = (
    ("x_com_true", "true COG x, world [m]"), ("y_com_true", "true COG y, world [m]"),
    ("z_com_true", "true COG z, world [m]"),
    ("dx_g_true", "true COG minus x_g along the true support sole's x [m]"),
    ("flex_true", "true support hinge angle as a forward lean [rad]"),
    ("pelvis_z", "pelvis origin height [m]"), ("push_force", "x force on the pelvis [N]"),
    ("tau_max", "largest |motor torque| [N m]"),
    ("beam_hit_other", "a laser beam met something other than the floor"),
    ("right_x", "right sole x [m]"), ("right_y", "right sole y [m]"),
    ("right_yaw", "right sole yaw [rad]"),
    ("left_x", "left sole x [m]"), ("left_y", "left sole y [m]"),
    ("left_yaw", "left sole yaw [rad]"),
)
CONTACT_FIELDS: tuple[tuple[str, str], ...] = (
    ("right_fz", "normal force on the right foot's bushes [N]"),
    ("left_fz", "normal force on the left foot's bushes [N]"),
    ("x_cop_true", "true centre of pressure x, world [m]"),
    ("y_cop_true", "true centre of pressure y, world [m]"),
    ("cop_margin", "COP distance inside the support polygon [m]"),
)
LASER_FIELDS: tuple[tuple[str, str], ...] = (
    ("d_left", "left beam length, eq. (1) d_l [m]; null when invalid"),
    ("d_right", "right beam length, eq. (1) d_r [m]; null when invalid"),
    ("valid_left", "left reading valid"), ("valid_right", "right reading valid"),
)


def _flat_schema(title: str, description: str, fields: tuple[tuple[str, str], ...],
                 kinds: Mapping[str, str]) -> dict[str, Any]:
    props: dict[str, Any] = {"timestamp": _TIME}
    for name, desc in fields:
        kind = kinds.get(name, "number")
        props[name] = ({"type": kind, "description": desc} if kind != "number"
                       else {**_NUM, "description": desc})
    return {"title": title, "type": "object", "description": description,
            "properties": props}


class JointTap:
    """The ``observer(rig, k)`` of ``run_walk`` / ``run_push`` that keeps, per period, what the
    CSV does not hold: encoder angles and the velocity estimate, laser readings as received,
    the commanded torques and the true joint positions and velocities (actuated + flexible).

    Call :meth:`write` after the run with the run's columns. Time stamps are the recorder's:
    ``data.time − control_period`` (the start of the period just run).
    """

    def __init__(self) -> None:
        self.t: list[float] = []
        self.encoder: list[np.ndarray] = []
        self.velocity: list[np.ndarray] = []
        self.laser: list[np.ndarray] = []
        self.laser_valid: list[np.ndarray] = []
        self.tau: list[np.ndarray] = []
        self.q: list[np.ndarray] = []
        self.qd: list[np.ndarray] = []
        self._qadr: np.ndarray | None = None
        self._dadr: np.ndarray | None = None
        self._dt = 0.0

    def _addresses(self, rig) -> None:
        import mujoco

        m = rig.model
        ids = [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, n)
               for n in ACTUATED_JOINTS + FLEX_JOINTS]
        self._qadr = m.jnt_qposadr[ids].astype(np.intp)
        self._dadr = m.jnt_dofadr[ids].astype(np.intp)
        self._dt = rig.cfg.sim.control_period

    def __call__(self, rig, k: int) -> None:
        if self._qadr is None:
            self._addresses(rig)
        d, c, meas = rig.data, rig.controller, rig.loop.measurement
        self.t.append(d.time - self._dt)
        self.encoder.append(meas.q)  # a new array every period
        self.laser.append(meas.laser)
        self.laser_valid.append(meas.laser_valid)
        self.velocity.append(c.velocity.v.copy())
        self.tau.append(c.tau.copy())
        self.q.append(d.qpos[self._qadr])  # fancy indexing: copies
        self.qd.append(d.qvel[self._dadr])

    def __len__(self) -> int:
        return len(self.t)

    def write(self, path: str | Path, cols: Mapping[str, np.ndarray], summary: Mapping,
              cfg: Config, scenario: str) -> Path:
        """Write the MCAP file (see the module docstring); returns its path."""
        return write_run_mcap(path, cols, summary, cfg, self, scenario)


def require_mcap() -> None:
    """Refuse (ConfigError, one line) when the ``mcap`` package is not installed."""
    try:
        import mcap.writer  # noqa: F401
    except ImportError:
        raise ConfigError("--mcap needs the mcap package: pip install 'flexbiped[mcap]'"
                          ) from None


def mcap_tap(enabled: bool, folder: Path | None) -> JointTap | None:
    """The CLI's one call: ``None`` unless ``--mcap``; then checks ``--out`` and the ``mcap``
    package before the run (so a missing extra fails fast, exit 2) and returns the observer."""
    if not enabled:
        return None
    if folder is None:
        raise ConfigError("--mcap writes next to the CSV: give --out too")
    require_mcap()
    return JointTap()


def _tokens(a: np.ndarray) -> list[str]:
    """A column as JSON tokens: floats at full precision (``repr``, as the CSV), non-finite
    floats ``null`` (JSON has no NaN), booleans ``true``/``false``, strings quoted."""
    a = np.asarray(a)
    kind = a.dtype.kind
    if kind == "f":
        out = list(map(repr, a.tolist()))
        bad = np.flatnonzero(~np.isfinite(a))
        for i in bad.tolist():
            out[i] = "null"
        return out
    if kind == "b":
        return ["true" if v else "false" for v in a.tolist()]
    if kind in "iu":
        return list(map(str, a.tolist()))
    cache: dict[str, str] = {}
    return [cache.get(v) or cache.setdefault(v, json.dumps(v)) for v in map(str, a.tolist())]


def _stamp_tokens(t: np.ndarray) -> tuple[list[int], list[str], list[str]]:
    """log times [ns] and the sec, nsec tokens of each row's ``timestamp``."""
    ns = np.maximum(np.rint(np.asarray(t, dtype=float) * 1e9).astype(np.int64), 0)
    return ns.tolist(), list(map(str, (ns // 1_000_000_000).tolist())), \
        list(map(str, (ns % 1_000_000_000).tolist()))


_STAMP = '{"timestamp":{"sec":%s,"nsec":%s}'


def _joint_template(names: tuple[str, ...], keys: tuple[str, ...]) -> str:
    """``%s`` template of a foxglove.JointStates message: sec, nsec, then per joint the
    ``keys`` values in order."""
    joints = ",".join('{"name":' + json.dumps(n) + "," + ",".join(f'"{k}":%s' for k in keys)
                      + "}" for n in names)
    return _STAMP + ',"joints":[' + joints + "]}"


def _flat_template(keys: tuple[str, ...]) -> str:
    """``%s`` template of a flat flexbiped.* message: sec, nsec, then ``keys``' values."""
    return _STAMP + "".join(f',"{k}":%s' for k in keys) + "}"


def _plain(v: Any) -> Any:
    """JSON-safe: numpy to Python, non-finite floats to None."""
    if isinstance(v, np.ndarray | np.generic):
        v = v.tolist()
    if isinstance(v, float):
        return v if math.isfinite(v) else None
    if isinstance(v, Mapping):
        return {str(k): _plain(x) for k, x in v.items()}
    if isinstance(v, list | tuple):
        return [_plain(x) for x in v]
    return v


def _summary_metadata(summary: Mapping) -> dict[str, str]:
    """MCAP metadata values are strings: strings stay, everything else as JSON."""
    return {str(k): v if isinstance(v, str) else json.dumps(_plain(v))
            for k, v in summary.items()}


def write_run_mcap(path: str | Path, cols: Mapping[str, np.ndarray], summary: Mapping,
                   cfg: Config, tap: JointTap, scenario: str) -> Path:
    """Write the run's MCAP file (module docstring: channels, attachments, metadata).

    Args:
        path: destination (written to ``path.part`` and renamed, as the CSV).
        cols: the run's columns (``run_walk`` / ``run_push``; the CSV's rows).
        summary: the run's JSON summary (→ metadata ``summary``).
        cfg: the run's parameters (→ attachment ``config.toml``, the MJCF from its robot).
        tap: the :class:`JointTap` that observed the run.
        scenario: ``walk`` or ``push`` (metadata ``run``).
    """
    import os

    from mcap.well_known import MessageEncoding, SchemaEncoding
    from mcap.writer import CompressionType, Writer

    from flexbiped.model.biped import build_model
    from flexbiped.params import to_toml

    path = Path(path)
    n = len(cols["t"])
    if len(tap) not in (n, n - 1):
        raise ValueError(f"the tap saw {len(tap)} periods, the log has {n}")
    ns, sec, nsec = _stamp_tokens(cols["t"])
    # rows of the tap (every period; a fall's last one missing if the observer skipped it)
    rows = np.searchsorted(np.asarray(cols["t"]), np.asarray(tap.t) - 1e-9).tolist()

    tmp = path.with_name(path.name + ".part")
    with open(tmp, "wb") as f:
        w = Writer(f, compression=CompressionType.ZSTD)
        w.start(profile="", library=f"flexbiped {__version__}")

        def publish(topic: str, schema: dict[str, Any], template: str, rows: list[int],
                    columns: list[list[str]]) -> None:
            sid = w.register_schema(schema["title"], SchemaEncoding.JSONSchema,
                                    json.dumps(schema).encode())
            cid = w.register_channel(topic, MessageEncoding.JSON, sid)
            st = [sec[i] for i in rows], [nsec[i] for i in rows]
            for i, values in zip(rows, zip(*st, *columns, strict=True), strict=True):
                w.add_message(cid, ns[i], (template % values).encode(), ns[i], sequence=i)

        def joint_tokens(*blocks: np.ndarray) -> list[list[str]]:
            """Per joint, the blocks' columns interleaved: j0 b0, j0 b1, …, j1 b0, …"""
            stacked = np.stack([np.asarray(b, dtype=float).reshape(len(rows), -1)
                                for b in blocks], axis=2).reshape(len(rows), -1)
            return [_tokens(stacked[:, c]) for c in range(stacked.shape[1])]

        m = len(rows)
        act = ACTUATED_JOINTS
        pv = ("position", "velocity")
        publish("/joint_states", JOINT_STATES_SCHEMA, _joint_template(act + FLEX_JOINTS, pv),
                rows, joint_tokens(tap.q, tap.qd) if m else [])
        publish("/sensors/encoders", JOINT_STATES_SCHEMA, _joint_template(act, pv), rows,
                joint_tokens(tap.encoder, tap.velocity) if m else [])
        las = np.asarray(tap.laser, dtype=float).reshape(m, 2)
        lv = np.asarray(tap.laser_valid, dtype=bool).reshape(m, 2)
        publish("/sensors/lasers", _flat_schema(
            "flexbiped.Lasers", "the two laser distance sensors as the controller received "
            "them", LASER_FIELDS, {"valid_left": "boolean", "valid_right": "boolean"}),
            _flat_template(tuple(k for k, _ in LASER_FIELDS)), rows,
            [_tokens(las[:, 0]), _tokens(las[:, 1]), _tokens(lv[:, 0]), _tokens(lv[:, 1])])
        publish("/command", JOINT_STATES_SCHEMA, _joint_template(act, ("effort",)), rows,
                joint_tokens(tap.tau) if m else [])

        # per-row channels straight from the columns
        kinds = {"support": "string", "phase": "string", "laser_valid": "boolean",
                 "beam_hit_other": "boolean"}
        every = list(range(n))
        for topic, title, desc, fields in (
                ("/estimate", "flexbiped.Estimate", "the controller's estimates and "
                 "commands (support-foot frame + origin = world)", ESTIMATE_FIELDS),
                ("/truth", "flexbiped.Truth", "ground truth of the simulated robot",
                 TRUTH_FIELDS),
                ("/contact", "flexbiped.Contact", "bush contact forces and the true COP",
                 CONTACT_FIELDS)):
            present = tuple((nm, d) for nm, d in fields if nm in cols)
            keys = tuple(nm for nm, _ in present)
            publish(topic, _flat_schema(title, desc, present, kinds), _flat_template(keys),
                    every, [_tokens(cols[k]) for k in keys])

        spec, _ = build_model(cfg.robot, cfg.sensors.laser, cfg.belief.z_g, cfg.sim.timestep)
        w.add_attachment(0, 0, "robot.xml", "application/xml", spec.to_xml().encode())
        w.add_attachment(0, 0, "config.toml", "application/toml", to_toml(cfg).encode())
        w.add_metadata("run", {"scenario": scenario,
                               "controller": str(summary.get("controller", "")),
                               "flexbiped": __version__, "periods": str(n),
                               "control_period_s": repr(cfg.sim.control_period)})
        w.add_metadata("summary", _summary_metadata(summary))
        w.finish()
    os.replace(tmp, path)
    return path
