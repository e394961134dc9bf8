"""Fuzz the CLI's input validation (issue 8): bad input → exit status 2, exactly one line on
stderr naming the offending key/value, no traceback, nothing on stdout, no output files.

The CLI runs in-process (``flexbiped.cli.main`` with stdout/stderr redirected) and every
generated input is invalid by construction, so nothing should get past validation; as a
safety net the simulations (push, walk, identification) are replaced by a function that
raises, so a value that slips through fails the test instead of running for seconds.
A few valid ``--print-config`` cases check the other side: exit 0 and TOML that loads back
to the same Config. Hypothesis: 260 examples in all.
"""

import contextlib
import datetime
import io
import itertools
import math
import tomllib

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from flexbiped.cli import main
from flexbiped.params import Config, load_config, with_overrides

SETTINGS = {"deadline": None, "suppress_health_check": [HealthCheck.too_slow]}


class SimulationStartedError(Exception):
    """Raised by the stand-in simulations: validation let a value through."""


def _refuse(*_a, **_k):
    raise SimulationStartedError("validation let an input through to a simulation")


@pytest.fixture(scope="module", autouse=True)
def no_simulations():
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr("flexbiped.sim.push.run_push", _refuse)
        mp.setattr("flexbiped.sim.walk.run_walk", _refuse)
        mp.setattr("flexbiped.sim.identify.run_identification", _refuse)
        mp.setattr("flexbiped.bench.timing.run_all", _refuse)
        yield


@pytest.fixture(scope="module")
def work(tmp_path_factory):
    return tmp_path_factory.mktemp("fuzz")


_counter = itertools.count()


def run(args):
    """(exit status, stdout, stderr) of ``flexbiped ARGS`` in this process."""
    out, err = io.StringIO(), io.StringIO()
    code = None
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            main(list(args))
        except SystemExit as e:
            code = e.code
    return code, out.getvalue(), err.getvalue()


def assert_refused(args, names, folder=None):
    """Exit 2, one 'flexbiped: error:' line naming one of ``names``, nothing else."""
    code, out, err = run(args)
    assert code == 2, (args, code, out, err)
    assert err.endswith("\n") and err.count("\n") == 1, repr(err)
    line = err.rstrip("\n")
    assert line.startswith("flexbiped: error: "), line
    assert "Traceback" not in err and "Traceback" not in out
    assert out == "", out
    assert any(n in line for n in names), (names, line)
    if folder is not None:
        assert not folder.exists() or not any(folder.iterdir()), list(folder.iterdir())
    return line


# --------------------------------------------------------------------------- CLI options

def _unparsable(kind):
    def ok(s):
        try:
            kind(s)
        except ValueError:
            return True
        return False
    return st.text(max_size=12).filter(ok)


_NONFINITE = st.sampled_from(["nan", "NaN", "inf", "-inf", "Infinity", "-Infinity", "+inf"])
_BIG = 1e12


def _below(x, inclusive=False):
    return st.floats(-_BIG, x, exclude_max=not inclusive).map(repr)


def _above(x, inclusive=False):
    return st.floats(x, _BIG, exclude_min=not inclusive).map(repr)


def _ints_outside(lo, hi):
    return st.one_of(st.integers(-10**9, lo - 1), st.integers(hi + 1, 10**9)).map(str)


#: (command, option, names the message may use, strategy of invalid values)
FLOAT_OPTIONS = [
    ("push", "--push-force", ("--push-force", "push_force"),
     st.one_of(_below(-500.0), _above(500.0))),
    ("push", "--push-duration", ("--push-duration", "push_duration"),
     st.one_of(_below(0.0, inclusive=True), _above(10.0))),
    ("push", "--duration", ("--duration", "duration"),
     st.one_of(_below(0.0, inclusive=True), _above(120.0))),
    ("push", "--laser-noise", ("--laser-noise", "noise"), _below(0.0)),
    ("push", "--laser-dropout", ("--laser-dropout", "dropout"),
     st.one_of(_below(0.0), _above(1.0))),
    ("walk", "--ankle-stiffness-scale", ("--ankle-stiffness-scale", "ankle_stiffness_scale"),
     st.one_of(_below(0.0, inclusive=True), _above(10.0))),
    ("walk", "--laser-dropout", ("--laser-dropout", "dropout"), _above(1.0)),
    ("design", "--mass", ("--mass", "mass"), _below(0.0, inclusive=True)),
    ("design", "--stiffness", ("--stiffness", "stiffness"), _below(0.0, inclusive=True)),
    ("design", "--pendulum-length", ("--pendulum-length", "pendulum_length"),
     _below(0.0, inclusive=True)),
    ("identify", "--mass", ("--mass", "mass"), _below(0.0, inclusive=True)),
]
INT_OPTIONS = [
    ("walk", "--steps", ("--steps", "steps"), _ints_outside(1, 200)),
    ("pattern", "--steps", ("--steps", "steps"), _ints_outside(1, 200)),
    ("push", "--seed", ("--seed", "seed"), st.integers(-10**9, -1).map(str)),
    ("walk", "--seed", ("--seed", "seed"), st.integers(-10**9, -1).map(str)),
]


@st.composite
def bad_option(draw):
    if draw(st.booleans()):
        cmd, opt, names, out_of_range = draw(st.sampled_from(FLOAT_OPTIONS))
        value = draw(st.one_of(out_of_range, _NONFINITE, _unparsable(float)))
    else:
        cmd, opt, names, out_of_range = draw(st.sampled_from(INT_OPTIONS))
        value = draw(st.one_of(out_of_range, _unparsable(int),
                               st.floats(-100, 100).filter(lambda x: x != int(x)).map(repr)))
    return cmd, opt, names, value


@settings(max_examples=90, **SETTINGS)
@given(case=bad_option())
def test_bad_option_values(work, case):
    cmd, opt, names, value = case
    folder = work / f"out{next(_counter)}"
    assert_refused([cmd, f"{opt}={value}", "--out", str(folder)], names, folder)


@settings(max_examples=40, **SETTINGS)
@given(cmd=st.sampled_from(["push", "walk", "linear"]),
       value=st.text(max_size=15).filter(lambda s: s not in ("robust", "paper", "gravity-aware")))
def test_bad_controller(work, cmd, value):
    folder = work / f"out{next(_counter)}"
    line = assert_refused([cmd, f"--controller={value}", "--out", str(folder)],
                          ("--controller",), folder)
    assert repr(value) in line  # the value itself, quoted


@settings(max_examples=15, **SETTINGS)
@given(cmd=st.sampled_from(["push", "walk", "identify", "design", "linear", "pattern"]),
       opt=st.from_regex(r"--[a-z][a-z0-9-]{0,12}", fullmatch=True))
def test_unknown_option(cmd, opt):
    known = {"--controller", "--push-force", "--push-duration", "--duration", "--seed",
             "--laser-noise", "--laser-dropout", "--ankle-stiffness-scale", "--config",
             "--out", "--json", "--print-config", "--steps", "--push-at", "--feedforward",
             "--no-feedforward", "--from-csv", "--column", "--mass", "--stiffness",
             "--damping", "--pendulum-length", "--help"}
    if any(k.startswith(opt) for k in known):  # click completes unique prefixes? be safe
        return
    assert_refused([cmd, opt], (opt,))


# --------------------------------------------------------------------------- TOML configs

_DEFAULTS = Config().model_dump()


def _leaves(d, prefix=()):
    for k, v in d.items():
        if isinstance(v, dict):
            yield from _leaves(v, prefix + (k,))
        else:
            yield prefix + (k,), v


LEAVES = dict(_leaves(_DEFAULTS))
FLOAT_KEYS = sorted(k for k, v in LEAVES.items() if isinstance(v, float))
INT_KEYS = sorted(k for k, v in LEAVES.items() if isinstance(v, int) and not isinstance(v, bool))
MASS_STIFFNESS = sorted(k for k in FLOAT_KEYS if k[-1].endswith("mass") or
                        k[-1].endswith("stiffness"))
SECTIONS = sorted({k[:i] for k in LEAVES for i in range(1, len(k))})
assert len(MASS_STIFFNESS) >= 10 and ("robot", "ankle_stiffness") in MASS_STIFFNESS


def _toml_char(c):
    if c in '"\\':
        return "\\" + c
    if ord(c) < 0x20 or ord(c) == 0x7F:
        return f"\\u{ord(c):04x}"
    return c


def _toml_scalar(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    if isinstance(v, int):
        return str(v)
    if isinstance(v, str):
        return '"' + "".join(_toml_char(c) for c in v) + '"'
    if isinstance(v, datetime.date):
        return v.isoformat()
    if isinstance(v, list):
        return "[" + ", ".join(_toml_scalar(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{" + ", ".join(f"{k} = {_toml_scalar(x)}" for k, x in v.items()) + "}"
    raise TypeError(type(v))


def _toml(entries):
    """TOML text from {(section..., key): value} (written here, not by flexbiped.to_toml)."""
    tables = {}
    for path, v in entries.items():
        tables.setdefault(path[:-1], {})[path[-1]] = v
    lines = []
    for table, kv in tables.items():
        if table:
            lines.append(f"[{'.'.join(table)}]")
        lines += [f"{k} = {_toml_scalar(v)}" for k, v in kv.items()]
        lines.append("")
    return "\n".join(lines)


_BARE_KEY = st.from_regex(r"[A-Za-z_][A-Za-z0-9_-]{0,14}", fullmatch=True)
_NON_NUMERIC_STR = st.text(max_size=10).filter(
    lambda s: not _parses_float(s) and s.strip().lower() not in ("true", "false"))


def _parses_float(s):
    try:
        float(s)
    except ValueError:
        return False
    return True


def _valid_extra(draw):
    """A few valid entries around the bad one (the error must still name the bad one)."""
    keys = draw(st.lists(st.sampled_from(sorted(k for k, v in LEAVES.items() if v is not None)),
                         max_size=3, unique=True))
    return {k: LEAVES[k] for k in keys}


@st.composite
def bad_config(draw):
    """(TOML text, names the message may use)."""
    kind = draw(st.sampled_from(["unknown", "wrong_type", "nonfinite", "nonpositive",
                                 "int_wrong", "impossible"]))
    entries = _valid_extra(draw)
    if kind == "unknown":
        section = draw(st.sampled_from([(), *SECTIONS]))
        key = draw(_BARE_KEY.filter(lambda k: section + (k,) not in LEAVES
                                    and section + (k,) not in SECTIONS))
        path = section + (key,)
        value = draw(st.one_of(st.integers(-5, 5), st.floats(-1, 1), st.text(max_size=5)))
    elif kind == "wrong_type":
        path = draw(st.sampled_from(FLOAT_KEYS))
        value = draw(st.one_of(_NON_NUMERIC_STR, st.lists(st.integers(), min_size=1, max_size=3),
                               st.dates(), st.just({"a": 1})))
    elif kind == "nonfinite":
        path = draw(st.sampled_from(FLOAT_KEYS))
        value = draw(st.sampled_from([math.nan, math.inf, -math.inf]))
    elif kind == "nonpositive":
        path = draw(st.sampled_from(MASS_STIFFNESS))
        value = draw(st.one_of(st.floats(-1e6, 0.0), st.integers(-10**6, 0)))
    elif kind == "int_wrong":
        path = draw(st.sampled_from(INT_KEYS))
        value = draw(st.one_of(st.floats(-100, 100).filter(lambda x: x != int(x)),
                               _NON_NUMERIC_STR, st.lists(st.integers(), min_size=1,
                                                          max_size=2)))
    else:  # physically impossible combinations that each field alone allows
        case = draw(st.sampled_from(["hinge", "heel", "range", "period"]))
        if case == "hinge":
            h = draw(st.floats(0.095, 0.5))
            entries.update({("robot", "hinge_height"): h, ("robot", "ankle_height"): 0.095})
            return _toml(entries), ("hinge_height",)
        if case == "heel":
            entries.update({("robot", "heel_length"): draw(st.floats(0.22, 1.0)),
                            ("robot", "foot_length"): 0.22})
            return _toml(entries), ("heel_length",)
        if case == "range":
            lo = draw(st.floats(0.3, 2.0))
            entries.update({("sensors", "laser", "range_min"): lo,
                            ("sensors", "laser", "range_max"): lo * draw(st.floats(0.1, 1.0))})
            return _toml(entries), ("range_min", "range_max")
        entries.update({("sim", "timestep"): 0.001,
                        ("sim", "control_period"): draw(st.sampled_from([0.0015, 0.0025,
                                                                         0.0005]))})
        return _toml(entries), ("control_period",)
    entries.pop(path, None)
    entries[path] = value
    names = (".".join(path), path[-1]) if kind != "unknown" else (".".join(path),)
    return _toml(entries), names


_CMDS = st.sampled_from(["push", "walk", "identify", "model", "pattern", "design", "linear"])


@settings(max_examples=90, **SETTINGS)
@given(case=bad_config(), cmd=_CMDS)
def test_bad_config_values(work, case, cmd):
    text, names = case
    n = next(_counter)
    path = work / f"c{n}.toml"
    path.write_text(text, encoding="utf-8")
    tomllib.loads(text)  # the TOML itself is well-formed: the values are what is wrong
    folder = work / f"out{n}"
    assert_refused([cmd, "--config", str(path), "--out", str(folder)], names, folder)


def _malformed(s):
    try:
        tomllib.loads(s)
    except tomllib.TOMLDecodeError:
        return True
    return False


@settings(max_examples=25, **SETTINGS)
@given(text=st.one_of(
    st.text(max_size=40),
    st.sampled_from(["[robot", "mass = ", "[a]\nx = 1\n[a]\nx = 2", "x = [1, 2", "= 3",
                     "[belief]\nmass = 30 kg", 'x = "unterminated']),
).filter(_malformed), cmd=_CMDS)
def test_malformed_toml(work, text, cmd):
    n = next(_counter)
    path = work / f"m{n}.toml"
    path.write_text(text, encoding="utf-8")
    folder = work / f"out{n}"
    assert_refused([cmd, "--config", str(path), "--out", str(folder)], (repr(str(path)),),
                   folder)


@settings(max_examples=10, **SETTINGS)
@given(name=st.from_regex(r"[a-z0-9_]{1,12}\.toml", fullmatch=True), cmd=_CMDS)
def test_missing_config_file(work, name, cmd):
    path = work / "does_not_exist" / name
    folder = work / f"out{next(_counter)}"
    assert_refused([cmd, "--config", str(path), "--out", str(folder)], (str(path),), folder)


# --------------------------------------------------------------------------- the valid side

@settings(max_examples=20, **SETTINGS)
@given(force=st.floats(-500, 500), seed=st.integers(0, 2**31), steps=st.integers(1, 200))
def test_print_config_round_trips(work, force, seed, steps):
    code, out, err = run(["push", "--push-force", repr(force), "--seed", str(seed),
                          "--print-config"])
    assert code == 0, err
    data = tomllib.loads(out)
    assert data["push"]["push_force"] == force and data["sim"]["seed"] == seed
    path = work / f"p{next(_counter)}.toml"
    path.write_text(out, encoding="utf-8")
    assert load_config(path) == with_overrides(Config(), {"push_force": force, "seed": seed})
    code, out, err = run(["walk", "--steps", str(steps), "--print-config"])
    assert code == 0, err
    assert tomllib.loads(out)["gait"]["steps"] == steps


# ------------------------------------------------- bugs these tests found (since fixed)

@pytest.mark.parametrize("entry,names", [
    ('[belief]\nmass = "30"\n', ("belief.mass",)),
    ("[gait]\nsteps = true\n", ("gait.steps",)),
    ("[sim]\nseed = false\n", ("sim.seed",)),
])
def test_wrong_type_is_not_coerced(work, entry, names):
    path = work / f"w{next(_counter)}.toml"
    path.write_text(entry, encoding="utf-8")
    assert_refused(["pattern", "--config", str(path)], names)


def test_unknown_key_with_a_newline_is_one_line(work):
    path = work / f"n{next(_counter)}.toml"
    path.write_text('[robot]\n"a\\nb" = 1\n', encoding="utf-8")
    assert_refused(["pattern", "--config", str(path)], ("robot.a",))
