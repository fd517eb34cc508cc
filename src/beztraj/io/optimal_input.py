"""Input of the ``optimal`` family at the edges: problem-file keys and command-line values.

Problem files (TOML or JSON) may set ``profile`` (``"bezier"`` or ``"optimal"``),
``max_snap`` (a number or one per joint) and ``modes``, a list of tables (TOML's
``[[modes]]``) with the keys of :class:`beztraj.modes.Mode`:

.. code-block:: toml

    profile = "optimal"
    max_snap = [5287.0]

    [[modes]]
    natural_frequency = 150.8   # rad/s
    damping_ratio = 0.03
    tolerance = 0.1

On the command line a mode is ``FREQ[:DAMPING[:TOL]]`` (``--mode 150.8:0.03:0.1``).
Every error is one :class:`~beztraj.errors.InputError` line naming the field.
"""

from __future__ import annotations

import math
from typing import Any

from beztraj.errors import InputError
from beztraj.modes import Mode
from beztraj.optimal.planner import PROFILES, check_profile

__all__ = [
    "MODE_KEYS",
    "PROFILES",
    "check_profile",
    "max_snap_from_value",
    "mode_from_options",
    "mode_from_spec",
    "modes_from_tables",
]

#: Keys of one ``[[modes]]`` table.
MODE_KEYS = ("natural_frequency", "damping_ratio", "tolerance", "max_residual", "joints")


def _with_field(field: str, err: InputError) -> InputError:
    """The error of a Mode's own check, its message prefixed by where the mode came from."""
    return InputError(f"{field}.{err}")


def mode_from_spec(text: str, field: str = "--mode") -> Mode:
    """A :class:`Mode` from ``FREQ[:DAMPING[:TOL]]`` (rad/s, ratio, relative band).

    Examples
    --------
    >>> mode_from_spec("150.8:0.03:0.1")
    Mode(natural_frequency=150.8, damping_ratio=0.03, tolerance=0.1, max_residual=None, joints=None)
    >>> mode_from_spec("150.8:x")
    Traceback (most recent call last):
    ...
    beztraj.errors.InputError: --mode: damping 'x' is not a number (FREQ[:DAMPING[:TOL]])
    """
    parts = text.split(":")
    if not 1 <= len(parts) <= 3 or not parts[0]:
        raise InputError(f"{field}: expected FREQ[:DAMPING[:TOL]], got {text!r}")
    values = []
    for name, part in zip(("frequency", "damping", "tolerance"), parts, strict=False):
        try:
            values.append(float(part))
        except ValueError:
            raise InputError(
                f"{field}: {name} {part!r} is not a number (FREQ[:DAMPING[:TOL]])"
            ) from None
    frequency, damping, tolerance = (values + [0.0, 0.0])[:3]
    try:
        return Mode(frequency, damping, tolerance)
    except InputError as err:
        raise InputError(f"{field}: {err}") from None


def mode_from_options(
    natural_frequency: float, damping_ratio: float | None, options: dict[str, str]
) -> Mode:
    """A nominal :class:`Mode` from two command-line numbers; an error names the option.

    ``options`` maps the Mode's field names to the options that set them.

    Examples
    --------
    >>> opts = {"natural_frequency": "--natural-frequency", "damping_ratio": "--damping"}
    >>> mode_from_options(150.8, None, opts).damping_ratio
    0.0
    >>> mode_from_options(150.8, 1.5, opts)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    beztraj.errors.InputError: --damping: must be in [0, 0.99] ...
    """
    try:
        return Mode(natural_frequency, 0.0 if damping_ratio is None else damping_ratio)
    except InputError as err:
        message = str(err)
        name = message.split(":", 1)[0]
        raise InputError(options.get(name, name) + message[len(name) :]) from None


def modes_from_tables(value: Any, field: str = "modes") -> tuple[Mode, ...]:
    """Modes from a problem file's ``modes`` list of tables.

    Examples
    --------
    >>> [m.natural_frequency for m in modes_from_tables([{"natural_frequency": 10}])]
    [10.0]
    >>> modes_from_tables([{"natural_frequency": 10, "damping": 0.1}])
    Traceback (most recent call last):
    ...
    beztraj.errors.InputError: modes[0].damping: unknown key (allowed: natural_frequency, \
damping_ratio, tolerance, max_residual, joints)
    """
    if isinstance(value, dict):
        value = [value]
    if not isinstance(value, list):
        raise InputError(f"{field}: must be a list of tables ([[modes]] in TOML)")
    modes = []
    for i, table in enumerate(value):
        where = f"{field}[{i}]"
        if not isinstance(table, dict):
            raise InputError(f"{where}: must be a table of {', '.join(MODE_KEYS)}")
        unknown = sorted(set(table) - set(MODE_KEYS))
        if unknown:
            raise InputError(f"{where}.{unknown[0]}: unknown key (allowed: {', '.join(MODE_KEYS)})")
        if "natural_frequency" not in table:
            raise InputError(f"{where}.natural_frequency: missing required key")
        args = dict(table)
        if "joints" in args and isinstance(args["joints"], list):
            args["joints"] = tuple(args["joints"])
        try:
            modes.append(Mode(**args))
        except InputError as err:
            raise _with_field(where, err) from None
        except OverflowError:  # a JSON integer beyond the float range
            raise InputError(f"{where}: a number is too large for a float") from None
    return tuple(modes)


def max_snap_from_value(value: Any, field: str = "max_snap") -> float | list[float]:
    """A file's ``max_snap``: one number or a list of numbers (checked by the planner).

    Examples
    --------
    >>> max_snap_from_value([5287, 100.0])
    [5287.0, 100.0]
    """
    items = value if isinstance(value, list) else [value]
    out = []
    for k, item in enumerate(items):
        name = f"{field}[{k}]" if isinstance(value, list) else field
        if isinstance(item, bool) or not isinstance(item, (int, float)):
            raise InputError(f"{name}: must be a number, got {type(item).__name__}")
        try:
            number = float(item)
        except OverflowError:  # a JSON integer beyond the float range
            number = math.inf
        if not math.isfinite(number) or number <= 0.0:
            raise InputError(f"{name}: must be a finite number > 0, got {number!r}")
        out.append(number)
    return out if isinstance(value, list) else out[0]
