"""Joint names: the defaults ``j1 .. jN`` and the checks every name passes.

Names go into tables, CSV headers, ROS messages and file names, so they must be
non-empty, unique, and free of commas, quotes and control characters (NUL, tab,
newline, ...), which would break those formats or hide a typo.
"""

from __future__ import annotations

import functools
import unicodedata
from collections.abc import Sequence

from beztraj.errors import InputError

__all__ = ["check_joint_names", "default_names"]


@functools.lru_cache(maxsize=64)
def default_names(n: int) -> tuple[str, ...]:
    """``("j1", ..., "jn")``.

    Examples
    --------
    >>> default_names(3)
    ('j1', 'j2', 'j3')
    """
    return tuple(f"j{i + 1}" for i in range(n))


def check_joint_names(joint_names: Sequence[str] | None, n: int) -> tuple[str, ...]:
    r"""Validate ``n`` joint names (``None``: the defaults).

    Raises
    ------
    InputError
        Naming ``joint_names`` or the bad entry.

    Examples
    --------
    >>> check_joint_names(["a", "b\x00"], 2)
    Traceback (most recent call last):
    ...
    beztraj.errors.InputError: joint_names[1]: must not contain control characters
    """
    if joint_names is None:
        return default_names(n)
    if isinstance(joint_names, str) or not isinstance(joint_names, Sequence):
        raise InputError("joint_names: must be a list of strings")
    if len(joint_names) != n:
        raise InputError(f"joint_names: has {len(joint_names)} entries, expected {n}")
    for i, name in enumerate(joint_names):
        if not isinstance(name, str) or not name.strip():
            raise InputError(f"joint_names[{i}]: must be a non-empty string")
        if any(c in name for c in ',"\n\r'):
            raise InputError(f"joint_names[{i}]: must not contain commas, quotes or newlines")
        if any(unicodedata.category(c) == "Cc" for c in name):
            raise InputError(f"joint_names[{i}]: must not contain control characters")
    if len(set(joint_names)) != n:
        raise InputError("joint_names: names must be unique")
    return tuple(joint_names)
