"""Fuzzing of the problem-file loaders (issue 6, item 4).

TOML and JSON problem files, and MoveIt ``joint_limits.yaml`` and URDF limit files
when those loaders exist. The only outcomes allowed are a valid result or an
:class:`InputError` with a one-line message; hostile inputs (huge files, deep
nesting, billion-laughs entities, YAML alias bombs, NaN/inf literals, wrong types)
must neither hang nor exhaust memory.
"""

from __future__ import annotations

import contextlib
import importlib.util
import json
import resource
import signal
import string
import tempfile
import time
from pathlib import Path

import pytest
from _profiles import profile
from hypothesis import example, given
from hypothesis import strategies as st

from beztraj.errors import InputError
from beztraj.io.problem_file import MAX_FILE_BYTES, load_problem_file

HAS_MOVEIT = importlib.util.find_spec("beztraj.io.moveit") is not None
HAS_URDF = importlib.util.find_spec("beztraj.io.urdf") is not None
HAS_YAML = importlib.util.find_spec("yaml") is not None

#: One loader call on at most 1 MiB must finish well within this (s); the real
#: cost is milliseconds, so hitting it means a hang or a super-linear blow-up.
TIME_LIMIT_S = 10
#: Peak memory growth allowed per hostile input (bytes): a 1 MiB file parsed into
#: Python objects takes a few tens of MiB at most; entity or alias expansion would
#: take gigabytes.
MEMORY_LIMIT = 256 << 20

_DIR = Path(tempfile.mkdtemp(prefix="beztraj-fuzz-"))
VALID = {
    "start": [0.0, 1.0],
    "goal": [1.0, -1.0],
    "max_velocity": [1.0, 2.0],
    "max_acceleration": [3.0, 4.0],
    "max_jerk": [5.0, 6.0],
}
VALID_TOML = (
    "start = [0.0, 1.0]\ngoal = [1.0, -1.0]\nmax_velocity = [1.0, 2.0]\n"
    'max_acceleration = [3.0, 4.0]\nmax_jerk = [5.0, 6.0]\njoint_names = ["a", "b"]\n'
    'solver = "exact"\nseed = 3\n'
)


@contextlib.contextmanager
def bounded():
    """Fail on a hang (SIGALRM) or on memory growth beyond MEMORY_LIMIT."""

    def on_alarm(signum, frame):
        raise TimeoutError(f"loader ran longer than {TIME_LIMIT_S} s")

    before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
    old = signal.signal(signal.SIGALRM, on_alarm)
    signal.alarm(TIME_LIMIT_S)
    try:
        yield
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, old)
    grown = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024 - before
    assert grown < MEMORY_LIMIT, f"peak memory grew by {grown / 2**20:.0f} MiB"


def outcome(load, arg):
    """Run a loader: returns ``"ok"`` or ``"error"``; any other exception propagates."""
    with bounded():
        try:
            load(arg)
        except InputError as err:
            message = str(err)
            assert message and "\n" not in message, repr(message)
            return "error"
    return "ok"


def write(name: str, data: str | bytes) -> Path:
    path = _DIR / name
    if isinstance(data, bytes):
        path.write_bytes(data)
    else:
        path.write_text(data, encoding="utf-8", errors="surrogatepass")
    return path


# --- strategies ---------------------------------------------------------------------
_scalars = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(-(10**400), 10**400),  # beyond float range: must be refused cleanly
    st.floats(allow_nan=True, allow_infinity=True),
    st.text(max_size=20),
)
_json_values = st.recursive(
    _scalars,
    lambda inner: (
        st.lists(inner, max_size=6) | st.dictionaries(st.text(max_size=8), inner, max_size=6)
    ),
    max_leaves=30,
)
_keys = st.sampled_from([*VALID, "joint_names", "solver", "seed", "extra", "Start", ""])


@st.composite
def documents(draw):
    """Mostly-valid problem documents with a few keys broken, dropped or added."""
    doc = dict(VALID)
    for key in draw(st.lists(_keys, max_size=4)):
        action = draw(st.sampled_from(["replace", "drop", "vector"]))
        if action == "drop":
            doc.pop(key, None)
        elif action == "replace":
            doc[key] = draw(_json_values)
        else:
            doc[key] = draw(st.lists(_scalars, min_size=0, max_size=4))
    return doc


def _toml_value(value):
    """A TOML literal for simple values, or None when TOML cannot express it."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        return {"nan": "nan", "inf": "inf", "-inf": "-inf"}.get(repr(value), repr(value))
    if isinstance(value, str):
        return json.dumps(value)  # a JSON string is a valid TOML basic string
    if isinstance(value, list):
        items = [_toml_value(v) for v in value]
        return None if None in items else "[" + ", ".join(items) + "]"
    return None


def mutate(text: str, data) -> str:
    """Random character-level edits of a valid file."""
    chars = list(text)
    for _ in range(data.draw(st.integers(1, 6))):
        pos = data.draw(st.integers(0, len(chars)))
        op = data.draw(st.sampled_from(["insert", "delete", "replace"]))
        ch = data.draw(st.sampled_from(list(string.printable) + ["\x00", "é", "\ufeff", "[", "{"]))
        if op == "insert":
            chars.insert(pos, ch)
        elif chars and pos < len(chars):
            if op == "delete":
                del chars[pos]
            else:
                chars[pos] = ch
    return "".join(chars)


# --- TOML and JSON problem files -----------------------------------------------------
@profile(max_examples=60)
@given(doc=documents())
@example(doc={**VALID, "start": [float("nan"), 0.0]})
@example(doc={**VALID, "max_jerk": [float("inf"), 1.0]})
@example(doc={**VALID, "seed": 2**70})
@example(doc={**VALID, "goal": [10**400, 0]})
def test_json_documents(doc):
    text = json.dumps(doc, allow_nan=True)  # writes NaN / Infinity literals
    assert outcome(load_problem_file, write("doc.json", text)) in ("ok", "error")
    toml_lines = [(k, _toml_value(v)) for k, v in doc.items()]
    if all(v is not None for _, v in toml_lines) and all(k.isidentifier() for k, _ in toml_lines):
        text = "".join(f"{k} = {v}\n" for k, v in toml_lines)
        assert outcome(load_problem_file, write("doc.toml", text)) in ("ok", "error")


@profile(max_examples=80)
@given(data=st.data(), kind=st.sampled_from(["json", "toml"]))
def test_mutated_files(data, kind):
    base = json.dumps(VALID) if kind == "json" else VALID_TOML
    text = mutate(base, data)
    assert outcome(load_problem_file, write(f"m.{kind}", text)) in ("ok", "error")


@profile(max_examples=40)
@given(raw=st.binary(max_size=300), suffix=st.sampled_from([".json", ".toml", ".yaml", ""]))
def test_arbitrary_bytes(raw, suffix):
    assert outcome(load_problem_file, write("raw" + suffix, raw)) == "error" or suffix in (
        ".json",
        ".toml",
    )


def test_valid_files_load():
    assert outcome(load_problem_file, write("ok.json", json.dumps(VALID))) == "ok"
    loaded = load_problem_file(write("ok.toml", VALID_TOML))
    assert loaded.problem.joint_names == ("a", "b") and loaded.seed == 3


HOSTILE = {
    "huge.json": "[" + "0," * (MAX_FILE_BYTES // 2 + 10) + "0]",
    "huge.toml": "start = [" + "0," * (MAX_FILE_BYTES // 2 + 10) + "0]\n",
    "deep.json": "[" * 500_000 + "]" * 500_000,
    "deep_obj.json": '{"a":' * 150_000 + "1" + "}" * 150_000,
    "deep.toml": "start = " + "[" * 400_000 + "]" * 400_000 + "\n",
    "deep_inline.toml": "start = " + "{a = " * 100_000 + "1" + "}" * 100_000 + "\n",
    "nan.json": '{"start": [NaN], "goal": [1], "max_velocity": [1], '
    '"max_acceleration": [1], "max_jerk": [1]}',
    "inf.json": '{"start": [0], "goal": [Infinity], "max_velocity": [1], '
    '"max_acceleration": [1], "max_jerk": [1]}',
    "big_float.json": '{"start": [0], "goal": [1e999], "max_velocity": [1], '
    '"max_acceleration": [1], "max_jerk": [1]}',
    "nan.toml": "start = [nan]\ngoal = [1.0]\nmax_velocity = [1]\n"
    "max_acceleration = [1]\nmax_jerk = [1]\n",
    # inf is "no limit" (issue 10), but a joint needs one finite limit:
    "inf.toml": "start = [0]\ngoal = [1]\nmax_velocity = [inf]\n"
    "max_acceleration = [inf]\nmax_jerk = [inf]\n",
    "minus_inf.toml": "start = [0]\ngoal = [1]\nmax_velocity = [-inf]\n"
    "max_acceleration = [1]\nmax_jerk = [1]\n",
    "many_joints.json": json.dumps({k: [1.0] * 20_000 for k in VALID}),
    "long_string.toml": 'solver = "' + "x" * (MAX_FILE_BYTES - 20) + '"\n',
    "wrong_top.json": "[1, 2, 3]",
    "bom.json": "\ufeff" + json.dumps(VALID),
    "null_bytes.toml": "start = [0]\x00\n",
}


@pytest.mark.parametrize("name", sorted(HOSTILE))
def test_hostile_problem_files(name):
    start = time.perf_counter()
    assert outcome(load_problem_file, write(name, HOSTILE[name])) == "error"
    assert time.perf_counter() - start < TIME_LIMIT_S


def test_file_larger_than_bound_is_not_read_whole():
    path = _DIR / "sparse.json"
    with path.open("wb") as fh:  # 4 GiB sparse file: reading it whole would blow memory
        fh.truncate(4 << 30)
    with pytest.raises(InputError, match="larger than"):
        with bounded():
            load_problem_file(path)
    path.unlink()


@pytest.mark.parametrize("suffix", [".json", ".toml"])
def test_integer_over_4300_digits(suffix):
    digits = "1" + "0" * 5000
    text = (
        '{"start": [' + digits + '], "goal": [1], "max_velocity": [1], '
        '"max_acceleration": [1], "max_jerk": [1]}'
        if suffix == ".json"
        else f"start = [{digits}]\ngoal = [1]\nmax_velocity = [1]\n"
        "max_acceleration = [1]\nmax_jerk = [1]\n"
    )
    assert outcome(load_problem_file, write("bigint" + suffix, text)) == "error"


# --- MoveIt joint_limits.yaml ---------------------------------------------------------
needs_moveit = pytest.mark.skipif(
    not (HAS_MOVEIT and HAS_YAML), reason="beztraj.io.moveit or PyYAML not available"
)
VALID_YAML = (
    "joint_limits:\n"
    "  a:\n    has_velocity_limits: true\n    max_velocity: 2.0\n"
    "    has_acceleration_limits: true\n    max_acceleration: 5\n"
    "    has_jerk_limits: false\n    max_jerk: 0\n"
    "  b: {has_velocity_limits: true, max_velocity: 1.5}\n"
)


def _moveit():
    from beztraj.io import moveit

    return moveit


@needs_moveit
def test_valid_yaml_loads():
    assert outcome(_moveit().parse_joint_limits, VALID_YAML) == "ok"
    assert outcome(_moveit().load_joint_limits, write("ok.yaml", VALID_YAML)) == "ok"


@needs_moveit
@profile(max_examples=100)
@given(data=st.data())
def test_mutated_yaml(data):
    assert outcome(_moveit().parse_joint_limits, mutate(VALID_YAML, data)) in ("ok", "error")


@needs_moveit
@profile(max_examples=60)
@given(value=_json_values, flag=st.one_of(st.booleans(), _scalars))
def test_yaml_wrong_types(value, flag):
    import yaml

    doc = {"joint_limits": {"a": {"has_velocity_limits": flag, "max_velocity": value}}}
    text = yaml.safe_dump(doc)
    assert outcome(_moveit().parse_joint_limits, text) in ("ok", "error")
    assert outcome(_moveit().parse_joint_limits, yaml.safe_dump(value)) == "error"


_ALIAS_BOMB = "a: &a [x, x, x, x, x, x, x, x, x, x]\n" + "".join(
    f"{chr(98 + i)}: &{chr(98 + i)} [" + ", ".join([f"*{chr(97 + i)}"] * 10) + "]\n"
    for i in range(9)
)
HOSTILE_YAML = {
    "alias_bomb": _ALIAS_BOMB
    + "joint_limits: {j: {has_velocity_limits: true, max_velocity: *j}}\n",
    "alias_bomb_values": _ALIAS_BOMB.replace("\n", "\n", 1)
    + "joint_limits: {j: {has_velocity_limits: true, max_velocity: *i}}\n",
    "deep": "joint_limits: " + "[" * 50_000 + "]" * 50_000 + "\n",
    "python_object": "joint_limits: !!python/object/apply:os.system ['echo pwned']\n",
    "python_name": "joint_limits: !!python/name:os.system\n",
    "nan": "joint_limits: {j: {has_velocity_limits: true, max_velocity: .nan}}\n",
    "inf": "joint_limits: {j: {has_velocity_limits: true, max_velocity: .inf}}\n",
    "big": "joint_limits: {j: {has_velocity_limits: true, max_velocity: 1e999}}\n",
    "flag_string": "joint_limits: {j: {has_velocity_limits: 'yes', max_velocity: 1}}\n",
    "list_key": "joint_limits: {? [a, b] : {has_velocity_limits: true}}\n",
    "empty": "",
    "tabs": "joint_limits:\n\tj: 1\n",
}


@needs_moveit
@pytest.mark.parametrize("name", sorted(HOSTILE_YAML))
def test_hostile_yaml(name):
    assert outcome(_moveit().parse_joint_limits, HOSTILE_YAML[name]) == "error"


@needs_moveit
def test_huge_yaml_file_refused():
    text = VALID_YAML + "# " + "x" * MAX_FILE_BYTES + "\n"
    assert outcome(_moveit().load_joint_limits, write("huge.yaml", text)) == "error"


# --- URDF -------------------------------------------------------------------------------
needs_urdf = pytest.mark.skipif(not HAS_URDF, reason="beztraj.io.urdf not available")
VALID_URDF = (
    '<?xml version="1.0"?>\n<robot name="r">\n'
    '  <joint name="a" type="revolute"><limit lower="-1" upper="1" effort="5" velocity="2.5"/>'
    "</joint>\n"
    '  <joint name="b" type="continuous"/>\n'
    '  <joint name="c" type="fixed"/>\n</robot>\n'
)


def _urdf():
    from beztraj.io import urdf

    return urdf


@needs_urdf
def test_valid_urdf_loads():
    assert outcome(_urdf().parse_urdf_limits, VALID_URDF) == "ok"
    assert outcome(_urdf().load_urdf_limits, write("ok.urdf", VALID_URDF)) == "ok"


@needs_urdf
@profile(max_examples=100)
@given(data=st.data())
def test_mutated_urdf(data):
    assert outcome(_urdf().parse_urdf_limits, mutate(VALID_URDF, data)) in ("ok", "error")


@needs_urdf
@profile(max_examples=60)
@given(
    velocity=st.one_of(st.text(max_size=12), st.floats().map(repr), st.integers().map(str)),
    kind=st.one_of(st.sampled_from(["revolute", "prismatic", "continuous", "fixed"]), st.text()),
    name=st.text(max_size=8),
)
def test_urdf_attribute_values(velocity, kind, name):
    from xml.sax.saxutils import quoteattr

    text = (
        f"<robot name='r'><joint name={quoteattr(name)} type={quoteattr(kind)}>"
        f"<limit velocity={quoteattr(velocity)}/></joint></robot>"
    )
    assert outcome(_urdf().parse_urdf_limits, text) in ("ok", "error")


_LAUGHS = (
    '<?xml version="1.0"?>\n<!DOCTYPE lolz [\n <!ENTITY lol "lol">\n'
    + "".join(
        f' <!ENTITY lol{i} "' + f"&lol{i - 1 if i > 1 else ''};" * 10 + '">\n' for i in range(1, 10)
    )
    + ']>\n<robot name="&lol9;"><joint name="a" type="revolute"/></robot>\n'
)


def _one_joint(velocity):
    return f"<robot><joint name='a' type='revolute'><limit velocity='{velocity}'/></joint></robot>"


HOSTILE_URDF = {
    "billion_laughs": _LAUGHS,
    "billion_laughs_spaced": _LAUGHS.replace("<!DOCTYPE", "<!DOCTYPE  "),
    "external_entity": '<?xml version="1.0"?><!DOCTYPE r [<!ENTITY x SYSTEM "file:///etc/passwd">]>'
    '<robot name="&x;"><joint name="a" type="revolute"/></robot>',
    "parameter_entity": '<!DOCTYPE r [<!ENTITY % p SYSTEM "http://127.0.0.1:9/x">%p;]><robot/>',
    "deep": "<robot>" + "<a>" * 100_000 + "</a>" * 100_000 + "</robot>",
    "not_xml": "{robot}",
    "wrong_root": "<robt><joint name='a' type='revolute'/></robt>",
    "nan_velocity": _one_joint("nan"),
    "inf_velocity": _one_joint("inf"),
    "negative": _one_joint("-1"),
    "huge_velocity": _one_joint("1e999"),
    "no_joints": "<robot name='r'/>",
    "twice": "<robot><joint name='a' type='revolute'/><joint name='a' type='revolute'/></robot>",
    "encoding_decl": '<?xml version="1.0" encoding="UTF-16"?><robot/>',
    "empty": "",
}


@needs_urdf
@pytest.mark.parametrize("name", sorted(HOSTILE_URDF))
def test_hostile_urdf(name):
    assert outcome(_urdf().parse_urdf_limits, HOSTILE_URDF[name]) == "error"


@needs_urdf
def test_huge_urdf_file_refused():
    text = VALID_URDF + "<!-- " + "x" * MAX_FILE_BYTES + " -->\n"
    assert outcome(_urdf().load_urdf_limits, write("huge.urdf", text)) == "error"
