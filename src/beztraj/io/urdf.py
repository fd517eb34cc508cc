"""Read joint velocity limits from a URDF file.

URDF's ``<limit velocity="..."/>`` is the only kinematic limit it has: there are
no acceleration or jerk limits, so those must come from the problem file or a
MoveIt ``joint_limits.yaml``. Joints of type ``revolute``, ``prismatic`` and
``continuous`` that do not ``<mimic>`` another are the robot's joints, in file
order; ``fixed``, ``floating`` and ``planar`` joints are skipped.

The file is parsed with the standard library after a size check, and refused if
it declares a DOCTYPE or entities, so entity expansion ("billion laughs") and
external entities cannot happen.
"""

from __future__ import annotations

import math
import re
import xml.etree.ElementTree as ET
from pathlib import Path

from beztraj.errors import InputError
from beztraj.io.moveit import LimitsFile
from beztraj.io.problem_file import read_text_bounded

__all__ = ["load_urdf_limits", "parse_urdf_limits"]

_FIELD = "--urdf"
_MOVING = ("revolute", "prismatic", "continuous")
_KNOWN = _MOVING + ("fixed", "floating", "planar")
#: Declarations that could expand entities or fetch external files.
_DECLARATION = re.compile(r"<!\s*(DOCTYPE|ENTITY)", re.IGNORECASE)


def parse_urdf_limits(text: str, source: str = _FIELD) -> LimitsFile:
    """Parse URDF text; returns the velocity limits of its moving joints.

    Raises
    ------
    InputError
        One line naming ``source``: a DOCTYPE/ENTITY declaration, malformed XML,
        a root other than ``<robot>``, a joint without name or type, a
        non-positive or non-numeric ``velocity``.

    Examples
    --------
    >>> lim = parse_urdf_limits('<robot name="r"><joint name="a" type="revolute">'
    ...     '<limit lower="-1" upper="1" effort="5" velocity="2.5"/></joint></robot>')
    >>> lim.joint_names, lim.max_velocity, lim.max_acceleration
    (('a',), {'a': 2.5}, {})
    """
    if _DECLARATION.search(text):
        raise InputError(f"{source}: DOCTYPE and ENTITY declarations are not allowed")
    try:
        root = ET.fromstring(text)
    except ET.ParseError as err:
        raise InputError(f"{source}: invalid XML: {err}") from None
    if root.tag != "robot":
        raise InputError(f"{source}: root element must be <robot>, got <{root.tag}>")
    names: list[str] = []
    velocity: dict[str, float] = {}
    for joint in root.findall("joint"):
        name = joint.get("name")
        kind = joint.get("type")
        if not name:
            raise InputError(f"{source}: a <joint> has no name")
        if kind not in _KNOWN:
            raise InputError(f"{source}: joint {name!r}: unknown type {kind!r}")
        if kind not in _MOVING or joint.find("mimic") is not None:
            continue
        if name in names:
            raise InputError(f"{source}: joint {name!r} appears twice")
        names.append(name)
        limit = joint.find("limit")
        raw = limit.get("velocity") if limit is not None else None
        if raw is None:
            continue  # continuous joints may have no <limit>
        try:
            value = float(raw)
        except ValueError:
            raise InputError(
                f"{source}: joint {name!r}: <limit velocity> must be a number, got {raw!r}"
            ) from None
        if not math.isfinite(value) or value <= 0.0:
            raise InputError(f"{source}: joint {name!r}: <limit velocity> must be > 0, got {raw!r}")
        velocity[name] = value
    if not names:
        raise InputError(f"{source}: no revolute, prismatic or continuous joints")
    return LimitsFile(source, tuple(names), velocity, {}, {})


def load_urdf_limits(path: str | Path) -> LimitsFile:
    """Read and parse a URDF file (at most 1 MiB)."""
    source = f"{_FIELD} {str(path)!r}"
    return parse_urdf_limits(read_text_bounded(path, _FIELD), source)
