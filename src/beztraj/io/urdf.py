"""Read joint velocity and position limits from a URDF file.

URDF's ``<limit lower="..." upper="..." velocity="..."/>`` holds the only
kinematic limits it has: there are no acceleration or jerk limits, so those must
come from the problem file or a MoveIt ``joint_limits.yaml``. Joints of type
``revolute``, ``prismatic`` and ``continuous`` that do not ``<mimic>`` another are
the robot's joints, in file order (the joint order used when the problem gives no
``joint_names``); ``fixed``, ``floating`` and ``planar`` joints are skipped.
Revolute and prismatic joints have position limits ``lower``/``upper`` (URDF's
default for a missing attribute is 0); continuous joints have none.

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


def _attribute(
    limit: ET.Element, key: str, name: str, source: str, default: str | None
) -> float | None:
    """A ``<limit>`` attribute as a finite float (``default`` when it is absent)."""
    raw = limit.get(key, default)
    if raw is None:
        return None
    try:
        value = float(raw)
    except ValueError:
        raise InputError(
            f"{source}: joint {name!r}: <limit {key}> must be a number, got {raw!r}"
        ) from None
    if not math.isfinite(value):
        raise InputError(f"{source}: joint {name!r}: <limit {key}> must be finite, got {raw!r}")
    return value


def parse_urdf_limits(text: str, source: str = _FIELD) -> LimitsFile:
    """Parse URDF text; returns the velocity and position limits of its moving joints.

    Raises
    ------
    InputError
        One line naming ``source``: a DOCTYPE/ENTITY declaration, malformed XML,
        a root other than ``<robot>``, a joint without name or type, a
        non-positive or non-numeric ``velocity``, a non-numeric ``lower`` or
        ``upper``, ``lower > upper``.

    Examples
    --------
    >>> lim = parse_urdf_limits('<robot name="r"><joint name="a" type="revolute">'
    ...     '<limit lower="-1" upper="1" effort="5" velocity="2.5"/></joint></robot>')
    >>> lim.joint_names, lim.max_velocity, lim.max_acceleration, lim.max_position
    (('a',), {'a': 2.5}, {}, {'a': 1.0})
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
    lower: dict[str, float] = {}
    upper: dict[str, float] = {}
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
        if limit is None:
            if kind != "continuous":  # URDF requires <limit> for revolute and prismatic
                raise InputError(f"{source}: joint {name!r}: a {kind} joint needs a <limit>")
            continue  # continuous joints may have no <limit>
        value = _attribute(limit, "velocity", name, source, None)
        if value is not None:
            if value <= 0.0:
                raise InputError(
                    f"{source}: joint {name!r}: <limit velocity> must be > 0, "
                    f"got {limit.get('velocity')!r}"
                )
            velocity[name] = value
        if kind == "continuous":
            continue  # no position limits, whatever lower/upper say
        # URDF's default for a missing lower or upper is 0.
        low = _attribute(limit, "lower", name, source, "0") or 0.0
        high = _attribute(limit, "upper", name, source, "0") or 0.0
        if low > high:
            raise InputError(
                f"{source}: joint {name!r}: <limit lower> {low!r} is above upper {high!r}"
            )
        lower[name], upper[name] = low, high
    if not names:
        raise InputError(f"{source}: no revolute, prismatic or continuous joints")
    return LimitsFile(
        source,
        tuple(names),
        velocity,
        {},
        {},
        ordered=True,
        min_position=lower,
        max_position=upper,
    )


def load_urdf_limits(path: str | Path) -> LimitsFile:
    """Read and parse a URDF file (at most 1 MiB)."""
    source = f"{_FIELD} {str(path)!r}"
    return parse_urdf_limits(read_text_bounded(path, _FIELD), source)
