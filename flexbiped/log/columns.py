"""The column dictionary: unit and meaning of every column of every CSV the tools write.

One source of truth: ``reproduce`` writes it as ``columns.md`` beside the logs, and
``tests/test_columns.py`` checks that each column of the push, walk, identify, linear and
pattern CSVs has an entry here. Frames and signs as in DESIGN.md: world x forward, y left, z
up; the support-foot frame has its origin on the floor below the support ankle; positive Δx_g:
the true COG ahead of the encoder COG. Booleans are 1/0; units in brackets (``–``: none).

Sweep CSVs (``sweep.csv``, ``robustness.csv``) hold one row per run: the swept parameters
(unit from the parameter's docstring, as the sweep's axis labels show it), ``controller``,
``fell``, ``error`` and the metrics of the run's JSON summary (unit from the name's suffix:
``_m`` metres, ``_s`` seconds, ``_rad_s`` rad/s, ``_hz`` Hz; see ``sweep.labels``).
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Column:
    """One CSV column: its unit (``"m"``, ``"–"`` …) and what it holds."""

    unit: str
    meaning: str


_LOOP = {  # push and walk logs (sim.recorder), one row per control period
    "t": Column("s", "time since the start of the run (the stance settles first)"),
    "support": Column("–", "support foot, the kinematic root: right or left (DESIGN.md)"),
    "phase": Column("–", "pattern phase: single or double support"),
    "x_cmd": Column("m", "commanded COG x (pattern), world"),
    "y_cmd": Column("m", "commanded COG y (pattern), world"),
    "ax_cmd": Column("m/s²", "x COG acceleration command p̈_g^cmd of eq. (22): the pattern's, "
                             "after the pendulum-inverse feed-forward (x_cmd is its position)"),
    "ax_ref": Column("m/s²", "x COG acceleration p̈_g^ref handed to eq. (18): ax_cmd + the PD "
                             "feedback + the reaction-force term of eq. (22) + the workspace "
                             "observer's estimate"),
    "x_g": Column("m", "COG x from the encoders (rigid model, the paper's p_g), world"),
    "y_g": Column("m", "COG y from the encoders, world"),
    "dx_g_est": Column("m", "Δx_g estimated from the lasers, eq. (4)"),
    "dx_g_true": Column("m", "true COG − x_g in the true support-sole frame (ground truth)"),
    "x_com_true": Column("m", "the simulator's COG x (load side), world"),
    "y_com_true": Column("m", "the simulator's COG y, world"),
    "z_com_true": Column("m", "the simulator's COG height above the floor"),
    "dq_ankle_est": Column("rad", "ankle-spring deflection estimated from the lasers"),
    "flex_true": Column("rad", "true passive angle of the support hinge, forward lean +"),
    "x_cop_true": Column("m", "true centre of pressure x of the bush contact forces; empty "
                              "(NaN) without contact"),
    "y_cop_true": Column("m", "true centre of pressure y; NaN without contact"),
    "cop_margin": Column("m", "signed distance of the true COP to the edge of the support "
                              "polygon (hull of the bush contact points of the feet on the "
                              "floor): + inside, 0 on an edge, − outside; NaN without contact "
                              "(analysis.support_polygon)"),
    "x_zmp_est": Column("m", "ZMP x estimated as the paper does: eq. (30) on the twice-"
                             "differentiated x_g + Δx_g (Sec. V-B)"),
    "y_zmp_est": Column("m", "ZMP y by eq. (30) on the encoder y_g"),
    "pelvis_z": Column("m", "true pelvis height above the floor"),
    "push_force": Column("N", "external force on the pelvis along x"),
    "tau_max": Column("N m", "largest |motor torque| of the 12 joints"),
    "x_swing_cmd": Column("m", "swing-sole x command, world"),
    "z_swing_cmd": Column("m", "swing-sole height command"),
    "x_swing": Column("m", "swing-sole x from the encoders, world"),
    "z_swing": Column("m", "swing-sole height from the encoders"),
    "right_x": Column("m", "true right sole point x (below the hinge), world"),
    "right_y": Column("m", "true right sole point y, world"),
    "right_yaw": Column("rad", "true right sole yaw"),
    "left_x": Column("m", "true left sole point x, world"),
    "left_y": Column("m", "true left sole point y, world"),
    "left_yaw": Column("rad", "true left sole yaw"),
    "right_fz": Column("N", "normal force of the floor on the right bushes"),
    "left_fz": Column("N", "normal force of the floor on the left bushes"),
    "gain_blend": Column("–", "laser trust β in [0, 1] (1: every laser term acts)"),
    "dy_g_comp": Column("m", "lateral tilt compensation added to the y command (beyond the "
                             "paper)"),
    "laser_valid": Column("–", "1 if both laser readings were valid this period"),
    "beam_hit_other": Column("–", "1 if a beam met something other than the floor"),
}

_IDENTIFY = {k: _LOOP[k] for k in ("t", "dx_g_est", "dx_g_true", "x_g", "x_com_true",
                                    "push_force")}

_LINEAR = {  # the Fig. 6 loop (analysis.linear_model), from the ankle axis
    "t": Column("s", "time since the pattern start"),
    "x_cmd": Column("m", "COG command (pattern x)"),
    "x_g": Column("m", "motor-side COG (Fig. 6)"),
    "dx_g": Column("m", "spring deflection x_com − x_g"),
    "x_com": Column("m", "load-side (true) COG"),
    "x_zmp": Column("m", "eq. (30) on x_com"),
    "x_zmp_cmd": Column("m", "eq. (30) on the command"),
}

_PATTERN = {  # pattern.walking_pattern.WalkingPattern.table()
    "t": Column("s", "pattern time (0 at the pattern start)"),
    "x_g": Column("m", "COG command x, world"),
    "y_g": Column("m", "COG command y, world"),
    "z_g": Column("m", "COG command height"),
    "vx_g": Column("m/s", "COG command velocity x"),
    "vy_g": Column("m/s", "COG command velocity y"),
    "ax_g": Column("m/s²", "COG command acceleration x"),
    "ay_g": Column("m/s²", "COG command acceleration y"),
    "x_f": Column("m", "swing (non-root) foot x command; jumps at lift-off"),
    "y_f": Column("m", "swing foot y command"),
    "z_f": Column("m", "swing foot height command"),
    "x_zmp": Column("m", "ZMP x of the pattern, eq. (30)"),
    "y_zmp": Column("m", "ZMP y of the pattern"),
    "x_s": Column("m", "support (root) foot x"),
    "y_s": Column("m", "support foot y"),
    "support": Column("–", "support foot: right or left"),
    "phase": Column("–", "single or double support"),
}

#: The state logs for ``flexbiped replay`` (``log.state_log``): ``t`` and one column per
#: MuJoCo position coordinate, named after its joint; described by the name's pattern.
_STATE = {
    "t": Column("s", "MuJoCo's clock: the time this qpos belongs to (the end of the period)"),
    "<joint>": Column("rad", "angle of a hinge joint (the 12 actuated joints and the two "
                             "passive ankle hinges)"),
    "<joint>_x, _y, _z": Column("m", "position of a free joint (the pelvis), world"),
    "<joint>_qw, _qx, _qy, _qz": Column("–", "orientation quaternion of a free joint"),
}

#: ``{csv kind: {column: Column}}``; a CSV's kind is its file name up to the first ``_`` or
#: ``.`` (``walk_paper.csv`` → ``walk``), or ``state`` for ``*_state.csv``.
COLUMNS: dict[str, dict[str, Column]] = {
    "push": _LOOP, "walk": _LOOP, "identify": _IDENTIFY, "linear": _LINEAR,
    "pattern": _PATTERN, "state": _STATE,
}

TITLES = {
    "push": "push_C.csv and walk_C.csv — push and walk logs (one row per 1 ms control period)",
    "identify": "identify.csv — the Fig. 3 identification run",
    "linear": "linear_C.csv — the Fig. 6 linear loop on the walking command (Fig. 9)",
    "pattern": "pattern.csv — the walking pattern of Fig. 8",
    "state": "push_C_state.csv and walk_C_state.csv — the simulated pose per period, for "
             "flexbiped replay",
}


def kind_of(filename: str) -> str:
    """The CSV kind of a file name: ``"walk_gravity-aware.csv"`` → ``"walk"``."""
    stem = filename.rsplit("/", 1)[-1]
    if stem.endswith("_state.csv"):
        return "state"
    return stem.split(".")[0].split("_")[0]


def describe(filename: str, column: str) -> Column | None:
    """The entry of ``column`` of the CSV ``filename``, or ``None`` if it has none."""
    kind = kind_of(filename)
    if kind == "state" and column != "t":
        return _state_column(column)
    return COLUMNS.get(kind, {}).get(column)


def _state_column(column: str) -> Column | None:
    """A state log's coordinate column by its name's pattern (``log.state_log.qpos_names``)."""
    from flexbiped.model.names import ACTUATED_JOINTS, FLEX_JOINTS

    if column in ACTUATED_JOINTS or column in FLEX_JOINTS:
        return _STATE["<joint>"]
    base, _, part = column.rpartition("_")
    if base and part in ("x", "y", "z"):
        return _STATE["<joint>_x, _y, _z"]
    if base and part in ("qw", "qx", "qy", "qz"):
        return _STATE["<joint>_qw, _qx, _qy, _qz"]
    return None


def markdown() -> str:
    """The dictionary as Markdown (``columns.md``): one table per CSV kind."""
    out = ["# Columns of the CSV logs", "", __doc__.split("\n\n", 1)[1].strip(), ""]
    for kind, title in TITLES.items():
        out += [f"## {title}", "", "| column | unit | meaning |", "|---|---|---|"]
        out += [f"| `{k}` | {c.unit} | {c.meaning} |" for k, c in COLUMNS[kind].items()]
        out.append("")
    return "\n".join(out)
