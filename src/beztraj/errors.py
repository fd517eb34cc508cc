"""The one exception type for bad input.

Every public entry point validates its arguments once and raises
:class:`InputError` with a one-line message that names the offending field.
It subclasses :class:`ValueError`, so ``except ValueError`` keeps working; the
command line maps it to exit code 2.
"""

from __future__ import annotations

__all__ = ["InputError"]


class InputError(ValueError):
    """Bad user input: the message is one line and names the field.

    Examples
    --------
    >>> err = InputError("max_velocity: must be > 0, got -1.0 at index 2")
    >>> isinstance(err, ValueError)
    True
    """
