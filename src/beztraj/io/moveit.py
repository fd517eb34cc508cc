"""Read MoveIt's ``joint_limits.yaml`` and merge robot limit files into a problem.

The format (``moveit_setup_assistant`` writes it; UR's official file uses xacro's
``!degrees`` tag)::

    default_velocity_scaling_factor: 0.1
    default_acceleration_scaling_factor: 0.1
    joint_limits:
      joint1:
        has_position_limits: true
        min_position: !degrees -360
        max_position: !degrees 360
        has_velocity_limits: true
        max_velocity: 2.0
        has_acceleration_limits: true
        max_acceleration: 5.0
        has_jerk_limits: false
        max_jerk: 0

As in MoveIt, a limit counts only when its ``has_*_limits`` flag is ``true``;
effort limits and other keys are accepted and ignored. The two scaling factors
must be in ``(0, 1]``; they apply when the command line gives no
``--velocity-scaling`` / ``--acceleration-scaling``.

The file is parsed after a size check by PyYAML's safe loader extended with two
tags and nothing else: ``!degrees X`` reads as ``radians(X)`` and ``!radians X``
as ``X``. An integer too large for a float is reported with its field, not as
an internal error.

A YAML mapping's key order is not a joint order (ros-industrial's files are
alphabetical), so :func:`merge_limits` never takes one from it: the joints are the
problem's ``joint_names`` or, without them, the URDF's.
"""

from __future__ import annotations

import functools
import math
import re
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from beztraj.errors import InputError
from beztraj.io.problem_file import read_text_bounded
from beztraj.limits import LIMIT_FIELDS, check_scaling, tightest

__all__ = [
    "LimitsFile",
    "load_joint_limits",
    "merge_limits",
    "parse_joint_limits",
    "safe_loader",
    "scaling_defaults",
]

#: (quantity, flag key, value key) per limit MoveIt can give.
_LIMITS = (
    ("velocity", "has_velocity_limits", "max_velocity"),
    ("acceleration", "has_acceleration_limits", "max_acceleration"),
    ("jerk", "has_jerk_limits", "max_jerk"),
)
#: The top-level scaling factors MoveIt's ``joint_limits.yaml`` may hold.
_SCALING_KEYS = ("default_velocity_scaling_factor", "default_acceleration_scaling_factor")

_FIELD = "--joint-limits"

#: Longest integer literal (digits) the loader converts: a float holds at most
#: 309 integer digits, so anything longer is an error anyway, and Python refuses
#: to parse more than 4300 digits (``int`` raises ``ValueError``).
_MAX_INT_DIGITS = 400
#: A plain decimal number, the only argument ``!degrees`` and ``!radians`` take.
_NUMBER = re.compile(r"[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?")


@dataclass(frozen=True)
class LimitsFile:
    """Per-joint limits read from a file; absent where the file sets none.

    Attributes
    ----------
    source : str
        Where the limits came from (option and file name), for error messages.
    joint_names : tuple of str
        In file order.
    ordered : bool
        Whether the file order is the robot's joint order (a URDF's is; a YAML
        mapping's key order is not).
    max_velocity, max_acceleration, max_jerk : dict of str to float
        Limits > 0 by joint name, units/s, units/s², units/s³; joints without the
        limit are absent.
    min_position, max_position : dict of str to float
        Position bounds by joint name (rad or m); joints without bounds are absent.
    velocity_scaling, acceleration_scaling : float or None
        MoveIt's ``default_*_scaling_factor``, in ``(0, 1]``, when the file has it.
    """

    source: str
    joint_names: tuple[str, ...]
    max_velocity: dict[str, float]
    max_acceleration: dict[str, float]
    max_jerk: dict[str, float]
    ordered: bool = False
    min_position: dict[str, float] = field(default_factory=dict)
    max_position: dict[str, float] = field(default_factory=dict)
    velocity_scaling: float | None = None
    acceleration_scaling: float | None = None


class _HugeInteger:
    """An integer literal too large for a float, kept so the error can name its field."""

    def __init__(self, digits: int) -> None:
        self.digits = digits


@functools.lru_cache(maxsize=1)
def safe_loader() -> Any:
    """PyYAML's ``SafeLoader`` plus ``!degrees`` and ``!radians``, built on first use.

    Examples
    --------
    >>> import yaml
    >>> yaml.load("[!degrees 180, !radians 1.5]", Loader=safe_loader())
    [3.141592653589793, 1.5]
    """
    from beztraj.io.ros import require_yaml

    yaml = require_yaml(_FIELD)

    class _Loader(yaml.SafeLoader):  # type: ignore[misc, name-defined]
        pass

    def angle(loader: Any, node: Any, to_radians: bool) -> float:
        text = loader.construct_scalar(node)
        if not isinstance(text, str) or not _NUMBER.fullmatch(text.strip()):
            raise yaml.constructor.ConstructorError(
                None, None, f"{node.tag} needs a number, got {text!r}", node.start_mark
            )
        value = float(text)
        return math.radians(value) if to_radians else value

    def integer(loader: Any, node: Any) -> Any:
        text = str(loader.construct_scalar(node)).replace("_", "")
        digits = sum(c.isdigit() for c in text)
        if digits > _MAX_INT_DIGITS:
            return _HugeInteger(digits)
        value = yaml.SafeLoader.construct_yaml_int(loader, node)
        try:
            float(value)
        except OverflowError:
            return _HugeInteger(digits)
        return value

    _Loader.add_constructor("!degrees", lambda ld, nd: angle(ld, nd, True))
    _Loader.add_constructor("!radians", lambda ld, nd: angle(ld, nd, False))
    _Loader.add_constructor("tag:yaml.org,2002:int", integer)
    return _Loader


#: Deepest flow nesting (``[`` and ``{``) a limits file may hold: a joint_limits.yaml
#: needs 2. Deeper text is refused before parsing, because PyYAML's pure-Python
#: parser spends seconds on 50,000 levels before it gives up with a RecursionError.
_MAX_FLOW_DEPTH = 64
#: Quoted scalars and comments, whose brackets do not nest.
_QUOTED_OR_COMMENT = re.compile(r"'(?:[^']|'')*'|\"(?:[^\"\\]|\\.)*\"|#[^\n]*")


def flow_depth(text: str) -> int:
    """Deepest nesting of ``[``/``{`` in ``text``, outside quotes and comments.

    Examples
    --------
    >>> flow_depth("a: {b: [1, 2], c: '[[['}  # [[")
    2
    """
    codes = np.frombuffer(_QUOTED_OR_COMMENT.sub("", text).encode(), dtype=np.uint8)
    if codes.size == 0:
        return 0
    step = np.isin(codes, _OPENERS).astype(np.int64) - np.isin(codes, _CLOSERS)
    return int(max(0, np.cumsum(step).max()))


_OPENERS = np.array([ord("["), ord("{")], dtype=np.uint8)
_CLOSERS = np.array([ord("]"), ord("}")], dtype=np.uint8)


def _number(value: Any, where: str) -> float:
    if isinstance(value, _HugeInteger):
        raise InputError(
            f"{where}: must be a finite number, got an integer of {value.digits} digits"
        )
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise InputError(f"{where}: must be a number, got {type(value).__name__}")
    if not math.isfinite(value):
        raise InputError(f"{where}: must be a finite number, got {value!r}")
    return float(value)


def _positive(value: Any, where: str) -> float:
    number = _number(value, where)
    if number <= 0:
        raise InputError(f"{where}: must be a finite number > 0, got {value!r}")
    return number


def _flag(entry: dict[str, Any], flag: str, where: str) -> bool:
    has = entry.get(flag, False)
    if not isinstance(has, bool):
        raise InputError(f"{where}.{flag}: must be true or false, got {has!r}")
    return has


def parse_joint_limits(text: str, source: str = _FIELD) -> LimitsFile:
    r"""Parse the text of a ``joint_limits.yaml``.

    Raises
    ------
    InputError
        One line naming ``source`` and the key: invalid YAML, no ``joint_limits``
        mapping, a non-boolean flag, a missing or non-positive limit, a scaling
        factor outside ``(0, 1]``, ``min_position > max_position``.

    Examples
    --------
    >>> lim = parse_joint_limits(
    ...     "joint_limits:\n  a: {has_velocity_limits: true, max_velocity: !degrees 180}\n")
    >>> lim.joint_names, lim.max_velocity, lim.max_jerk
    (('a',), {'a': 3.141592653589793}, {})
    """
    from beztraj.io.ros import require_yaml

    yaml = require_yaml(_FIELD)
    if flow_depth(text) > _MAX_FLOW_DEPTH:
        raise InputError(f"{source}: nested too deeply (over {_MAX_FLOW_DEPTH} levels of [ or {{)")
    try:
        doc = yaml.load(text, Loader=safe_loader())  # a SafeLoader subclass
    except yaml.YAMLError as err:
        mark = getattr(err, "problem_mark", None)
        where = f" at line {mark.line + 1}" if mark is not None else ""
        problem = getattr(err, "problem", None) or type(err).__name__
        raise InputError(f"{source}: invalid YAML{where}: {problem}") from None
    except RecursionError:
        raise InputError(f"{source}: nested too deeply") from None
    if not isinstance(doc, dict) or "joint_limits" not in doc:
        raise InputError(f"{source}: no 'joint_limits' mapping at the top level")
    scaling: list[float | None] = []
    for key in _SCALING_KEYS:
        if key in doc:
            value = doc[key]
            if isinstance(value, _HugeInteger):
                value = math.inf
            scaling.append(check_scaling(f"{source}: {key}", value))
        else:
            scaling.append(None)
    joints = doc["joint_limits"]
    if not isinstance(joints, dict) or not joints:
        raise InputError(f"{source}: joint_limits: must map joint names to their limits")
    names: list[str] = []
    found: dict[str, dict[str, float]] = {q: {} for q, _, _ in _LIMITS}
    lower: dict[str, float] = {}
    upper: dict[str, float] = {}
    for name, entry in joints.items():
        if not isinstance(name, str) or not name.strip():
            raise InputError(f"{source}: joint_limits: joint names must be strings, got {name!r}")
        if not isinstance(entry, dict):
            raise InputError(f"{source}: joint_limits.{name}: must be a mapping of limits")
        names.append(name)
        where = f"{source}: joint_limits.{name}"
        for quantity, flag, key in _LIMITS:
            if _flag(entry, flag, where):
                if key not in entry:
                    raise InputError(f"{where}.{key}: missing, but {flag} is true")
                found[quantity][name] = _positive(entry[key], f"{where}.{key}")
        if _flag(entry, "has_position_limits", where):
            for key, out in (("min_position", lower), ("max_position", upper)):
                if key not in entry:
                    raise InputError(f"{where}.{key}: missing, but has_position_limits is true")
                out[name] = _number(entry[key], f"{where}.{key}")
            if lower[name] > upper[name]:
                raise InputError(
                    f"{where}.min_position: {lower[name]!r} is above max_position {upper[name]!r}"
                )
    return LimitsFile(
        source,
        tuple(names),
        found["velocity"],
        found["acceleration"],
        found["jerk"],
        ordered=False,
        min_position=lower,
        max_position=upper,
        velocity_scaling=scaling[0],
        acceleration_scaling=scaling[1],
    )


def load_joint_limits(path: str | Path) -> LimitsFile:
    """Read and parse a MoveIt ``joint_limits.yaml`` (at most 1 MiB)."""
    source = f"{_FIELD} {str(path)!r}"
    return parse_joint_limits(read_text_bounded(path, _FIELD), source)


#: Problem keys the limit files can fill, with the quantity each holds.
_PROBLEM_KEYS = tuple(zip(LIMIT_FIELDS, ("velocity", "acceleration", "jerk"), strict=True))


def _joint_count(document: dict[str, Any]) -> int | None:
    """Entries per position row of a problem document (``start`` or the first waypoint)."""
    rows = document.get("waypoints")
    first = rows[0] if isinstance(rows, list) and rows else document.get("start")
    return len(first) if isinstance(first, list) else None


def _joint_order(document: dict[str, Any], files: Sequence[LimitsFile]) -> list[str]:
    """The joints of the problem: its ``joint_names``, else the URDF's order."""
    n = _joint_count(document)
    if "joint_names" in document:
        names = document["joint_names"]
        if not isinstance(names, list) or not all(isinstance(x, str) for x in names):
            raise InputError("joint_names: must be a list of strings")
        for f in files:
            for i, name in enumerate(names):
                if name not in f.joint_names:
                    raise InputError(
                        f"joint_names[{i}]: {name!r} is not a joint of {f.source} "
                        f"(it has {', '.join(f.joint_names)})"
                    )
        return list(names)
    ordered = [f for f in files if f.ordered]
    if not ordered:
        raise InputError(
            "joint_names: required with --joint-limits alone (a YAML mapping's key order is "
            "not a joint order); set joint_names in PROBLEM or give --urdf"
        )
    first = ordered[0]
    names = list(first.joint_names)
    if n is not None and len(names) != n:
        raise InputError(
            f"{first.source}: lists {len(names)} joints but the positions have {n} entries; "
            "set joint_names in PROBLEM to choose the joints"
        )
    for f in files:
        missing = [name for name in names if name not in f.joint_names]
        if missing:
            raise InputError(
                f"{f.source}: has no joint {missing[0]!r} of {first.source}; "
                "set joint_names in PROBLEM"
            )
    return names


def _problem_values(document: dict[str, Any], key: str, n: int) -> list[float | None]:
    """The problem file's own entries of ``key`` (``None`` for each when absent)."""
    if key not in document:
        return [None] * n
    from beztraj.problem import as_vector  # noqa: PLC0415 - validation only

    # inf: no limit (or bound) from the problem file, the robot files' apply.
    return [float(x) for x in as_vector(key, document[key], n, allow_infinite=True)]


def merge_limits(document: dict[str, Any], files: Sequence[LimitsFile]) -> dict[str, Any]:
    """Fill a parsed problem document's joint names and limits from robot limit files.

    Parameters
    ----------
    document : dict
        A parsed problem file (see :mod:`beztraj.io.problem_file`); the limit keys
        may be absent.
    files : sequence of LimitsFile
        MoveIt ``joint_limits.yaml`` and URDF contents.

    Returns
    -------
    dict
        A new document for :func:`~beztraj.io.problem_file.problem_from_mapping`:

        * ``joint_names``: the problem file's when it has them (every file must
          list each of them), else the URDF's joints in URDF order, which must then
          be as many as the positions have entries. A YAML file's key order is
          never used: without ``joint_names`` and without a URDF, this is an error.
        * ``max_velocity``, ``max_acceleration``, ``max_jerk``: per joint the
          tightest (smallest) value of the problem file and every file.
        * ``min_position``, ``max_position``: per joint the tightest bounds
          (largest lower, smallest upper; ``-inf``/``inf`` where none is given).

    Raises
    ------
    InputError
        Naming the file or key: no joint order, a joint count that does not
        match, a joint a file does not list, a limit that no source gives, bounds
        that exclude each other.

    Examples
    --------
    >>> yaml_file = LimitsFile("--joint-limits", ("b", "a"), {"a": 2.0, "b": 1.0},
    ...                        {"a": 5.0, "b": 5.0}, {})
    >>> doc = merge_limits({"joint_names": ["a", "b"], "start": [0, 0], "goal": [1, 1],
    ...                     "max_velocity": [1.5, 3.0], "max_jerk": [9, 9]}, [yaml_file])
    >>> doc["max_velocity"], doc["max_acceleration"]
    ([1.5, 1.0], [5.0, 5.0])
    """
    out = dict(document)
    if not files:
        return out
    names = _joint_order(document, files)
    out["joint_names"] = names
    n = len(names)
    for key, quantity in _PROBLEM_KEYS:
        own = _problem_values(document, key, n)
        values = [
            tightest([own[k], *(getattr(f, key).get(name) for f in files)])
            for k, name in enumerate(names)
        ]
        if None in values:
            missing = names[values.index(None)]
            hint = " (URDF has none)" if quantity != "velocity" else ""
            sources = ", ".join(f.source for f in files)
            raise InputError(
                f"{key}: no {quantity} limit for joint {missing!r} in PROBLEM or {sources}"
                f"{hint}; add {key} to PROBLEM or has_{quantity}_limits to joint_limits.yaml"
            )
        out[key] = values
    for key, lowest, unbounded in (
        ("min_position", False, -math.inf),
        ("max_position", True, math.inf),
    ):
        own = _problem_values(document, key, n)
        bounds = [
            tightest([own[k], *(getattr(f, key).get(name) for f in files)], lowest=lowest)
            for k, name in enumerate(names)
        ]
        out[key] = [unbounded if b is None else b for b in bounds]
    return out


def scaling_defaults(files: Sequence[LimitsFile]) -> tuple[float | None, float | None]:
    """MoveIt's ``default_velocity/acceleration_scaling_factor`` of the files (tightest)."""
    return (
        tightest([f.velocity_scaling for f in files]),
        tightest([f.acceleration_scaling for f in files]),
    )
