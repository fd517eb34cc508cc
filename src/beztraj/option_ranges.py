"""Documented numerical ranges of the options beyond the problem (docs/numerical_range.md).

The problem's own range (positions, limits, time scales) is in :mod:`beztraj.problem`;
these bound the vibration mode of shaping and of the flexible-base model.
"""

from __future__ import annotations

from beztraj.errors import InputError

__all__ = ["DAMPING_RATIO_MAX", "MASS_RATIO_RANGE", "NATURAL_FREQUENCY_RANGE", "check_in_range"]

#: Accepted natural frequencies, rad/s, inclusive (docs/numerical_range.md): a
#: shaper's delay ``pi / omega_d`` is then in ``[3e-31, 2.3e31]`` s, within the range
#: of motion durations, so a shaped duration is a finite normal float.
NATURAL_FREQUENCY_RANGE: tuple[float, float] = (1e-30, 1e30)
#: Largest accepted damping ratio: ``sqrt(1 - xi**2) >= 0.14`` (the damped period is
#: at most 7.1 undamped ones) and a ZVD shaper's smallest impulse
#: ``K**2 = exp(-2 pi xi / sqrt(1 - xi**2)) >= 7e-20`` stays a normal float (it
#: underflows to 0 above xi = 0.99996).
DAMPING_RATIO_MAX = 0.99
#: Accepted mass ratios m2/m1, inclusive: the range of the limits of a problem,
#: so a residual (mass ratio times a displacement) is a normal float.
MASS_RATIO_RANGE: tuple[float, float] = (1e-100, 1e100)


def check_in_range(name: str, value: float, lo: float, hi: float) -> float:
    """Return ``value`` if ``lo <= value <= hi``, else raise naming ``name``.

    Examples
    --------
    >>> check_in_range("x", 2.0, 0.0, 1.0)
    Traceback (most recent call last):
    ...
    beztraj.errors.InputError: x: must be in [0, 1] (certified numerical range), got 2.0
    """
    if not lo <= value <= hi:
        raise InputError(
            f"{name}: must be in [{lo:g}, {hi:g}] (certified numerical range), got {value!r}"
        )
    return value
