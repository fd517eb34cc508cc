"""The one exception type for bad input.

Every public entry point validates its arguments once and raises
:class:`InputError` with a one-line message that names the offending field.
It subclasses :class:`ValueError`, so ``except ValueError`` keeps working; the
command line maps it to exit code 2.
"""

from __future__ import annotations

from collections.abc import Mapping

__all__ = ["InputError", "renamed_field"]


class InputError(ValueError):
    """Bad user input: the message is one line and names the field.

    Examples
    --------
    >>> err = InputError("max_velocity: must be > 0, got -1.0 at index 2")
    >>> isinstance(err, ValueError)
    True
    """


def renamed_field(err: InputError, names: Mapping[str, str]) -> InputError:
    """The error with its field renamed (a Python field to the option that set it).

    The field is the message's text before ``:`` or an index ``[``; one not in
    ``names`` is kept.

    Examples
    --------
    >>> str(renamed_field(InputError("max_snap[0]: must be > 0"), {"max_snap": "--max-snap"}))
    '--max-snap[0]: must be > 0'
    """
    message = str(err)
    field = message.split(":", 1)[0].split("[", 1)[0]
    if field not in names:
        return InputError(message)
    return InputError(names[field] + message[len(field) :])
