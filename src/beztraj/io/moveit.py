"""Read MoveIt's ``joint_limits.yaml``.

The format (``moveit_setup_assistant`` writes it)::

    joint_limits:
      joint1:
        has_velocity_limits: true
        max_velocity: 2.0
        has_acceleration_limits: true
        max_acceleration: 5.0
        has_jerk_limits: false
        max_jerk: 0

As in MoveIt, a limit counts only when its ``has_*_limits`` flag is ``true``; other
keys (position and effort limits, scaling factors) are accepted and ignored. The
file is parsed with PyYAML's ``safe_load`` after a size check.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from beztraj.errors import InputError
from beztraj.io.problem_file import read_text_bounded
from beztraj.problem import as_vector

__all__ = ["LimitsFile", "load_joint_limits", "merge_limits", "parse_joint_limits"]

#: (quantity, flag key, value key) per limit MoveIt can give.
_LIMITS = (
    ("velocity", "has_velocity_limits", "max_velocity"),
    ("acceleration", "has_acceleration_limits", "max_acceleration"),
    ("jerk", "has_jerk_limits", "max_jerk"),
)

_FIELD = "--joint-limits"


@dataclass(frozen=True)
class LimitsFile:
    """Per-joint limits read from a file; ``None`` where the file sets none.

    Attributes
    ----------
    source : str
        Where the limits came from (option and file name), for error messages.
    joint_names : tuple of str
        In file order.
    max_velocity, max_acceleration, max_jerk : dict of str to float
        Limits > 0 by joint name, units/s, units/s², units/s³; joints without the
        limit are absent.
    """

    source: str
    joint_names: tuple[str, ...]
    max_velocity: dict[str, float]
    max_acceleration: dict[str, float]
    max_jerk: dict[str, float]


def _positive(value: Any, where: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise InputError(f"{where}: must be a number, got {type(value).__name__}")
    if not math.isfinite(value) or value <= 0:
        raise InputError(f"{where}: must be a finite number > 0, got {value!r}")
    return float(value)


def parse_joint_limits(text: str, source: str = _FIELD) -> LimitsFile:
    r"""Parse the text of a ``joint_limits.yaml``.

    Raises
    ------
    InputError
        One line naming ``source`` and the key: invalid YAML, no ``joint_limits``
        mapping, a non-boolean flag, a missing or non-positive limit.

    Examples
    --------
    >>> lim = parse_joint_limits(
    ...     "joint_limits:\n  a: {has_velocity_limits: true, max_velocity: 2}\n")
    >>> lim.joint_names, lim.max_velocity, lim.max_jerk
    (('a',), {'a': 2.0}, {})
    """
    from beztraj.io.ros import require_yaml

    yaml = require_yaml(_FIELD)
    try:
        doc = yaml.safe_load(text)
    except yaml.YAMLError as err:
        mark = getattr(err, "problem_mark", None)
        where = f" at line {mark.line + 1}" if mark is not None else ""
        problem = getattr(err, "problem", None) or type(err).__name__
        raise InputError(f"{source}: invalid YAML{where}: {problem}") from None
    except RecursionError:
        raise InputError(f"{source}: nested too deeply") from None
    if not isinstance(doc, dict) or "joint_limits" not in doc:
        raise InputError(f"{source}: no 'joint_limits' mapping at the top level")
    joints = doc["joint_limits"]
    if not isinstance(joints, dict) or not joints:
        raise InputError(f"{source}: joint_limits: must map joint names to their limits")
    names: list[str] = []
    found: dict[str, dict[str, float]] = {q: {} for q, _, _ in _LIMITS}
    for name, entry in joints.items():
        if not isinstance(name, str) or not name.strip():
            raise InputError(f"{source}: joint_limits: joint names must be strings, got {name!r}")
        if not isinstance(entry, dict):
            raise InputError(f"{source}: joint_limits.{name}: must be a mapping of limits")
        names.append(name)
        for quantity, flag, key in _LIMITS:
            where = f"{source}: joint_limits.{name}"
            has = entry.get(flag, False)
            if not isinstance(has, bool):
                raise InputError(f"{where}.{flag}: must be true or false, got {has!r}")
            if has:
                if key not in entry:
                    raise InputError(f"{where}.{key}: missing, but {flag} is true")
                found[quantity][name] = _positive(entry[key], f"{where}.{key}")
    return LimitsFile(
        source,
        tuple(names),
        found["velocity"],
        found["acceleration"],
        found["jerk"],
    )


def load_joint_limits(path: str | Path) -> LimitsFile:
    """Read and parse a MoveIt ``joint_limits.yaml`` (at most 1 MiB)."""
    source = f"{_FIELD} {str(path)!r}"
    return parse_joint_limits(read_text_bounded(path, _FIELD), source)


#: Problem keys the limit files can fill, with the quantity each holds.
_PROBLEM_KEYS = (
    ("max_velocity", "velocity"),
    ("max_acceleration", "acceleration"),
    ("max_jerk", "jerk"),
)


def merge_limits(document: dict[str, Any], files: Sequence[LimitsFile]) -> dict[str, Any]:
    """Fill a parsed problem document's limits and joint names from limit files.

    Parameters
    ----------
    document : dict
        A parsed problem file (see :mod:`beztraj.io.problem_file`); the limit keys
        may be absent.
    files : sequence of LimitsFile
        In precedence order (``--joint-limits`` before ``--urdf``): for each joint
        and limit the first file that sets it wins, then the problem file.

    Returns
    -------
    dict
        A new document for :func:`~beztraj.io.problem_file.problem_from_mapping`.
        The joint names are the problem file's ``joint_names`` when it has them
        (limits are then looked up by name), else the first file's joints in file
        order, which must then be as many as ``start`` has entries.

    Raises
    ------
    InputError
        Naming the file or key: a joint count that does not match ``start``, a
        joint the files do not list, or a limit that no source gives.
    """
    out = dict(document)
    if not files:
        return out
    start = document.get("start")
    n = len(start) if isinstance(start, list) else None
    if "joint_names" in document:
        names = document["joint_names"]
        if not isinstance(names, list) or not all(isinstance(x, str) for x in names):
            raise InputError("joint_names: must be a list of strings")
    else:
        first = files[0]
        names = list(first.joint_names)
        if n is not None and len(names) != n:
            raise InputError(
                f"{first.source}: lists {len(names)} joints but start has {n} entries; "
                "set joint_names in PROBLEM to choose the joints"
            )
        out["joint_names"] = names
    for key, quantity in _PROBLEM_KEYS:
        values: list[float | None] = []
        for name in names:
            found = [f for f in files if name in getattr(f, key)]
            values.append(getattr(found[0], key)[name] if found else None)
        if all(v is not None for v in values):
            out[key] = values
            continue
        missing = names[values.index(None)]
        if key not in document:
            hint = " (URDF has none)" if quantity != "velocity" else ""
            sources = ", ".join(f.source for f in files)
            raise InputError(
                f"{key}: no {quantity} limit for joint {missing!r} in PROBLEM or {sources}"
                f"{hint}; add {key} to PROBLEM or has_{quantity}_limits to joint_limits.yaml"
            )
        given = as_vector(key, document[key], len(names))
        out[key] = [float(g) if v is None else v for v, g in zip(values, given, strict=True)]
    return out
