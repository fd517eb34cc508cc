"""A joint's profile that never moves backwards: for position bounds the optimum overshoots.

The ``optimal`` family's optimum under modes or a snap limit need not be monotone; where
it passes a position bound between the rest points, :func:`solve_joint_monotone` gives
the joint the shaped profile of :mod:`beztraj.optimal.vibration` (step 1), certified the
same way (:func:`beztraj.optimal.planner.plan_optimal`'s ``monotone=``).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from beztraj._types import Profile
from beztraj.modes import Mode
from beztraj.optimal.segments import Segments
from beztraj.optimal.shaped import close_cruises, padded_profile

# The joint solver's own steps, shared: its shaped profile, closing and certificate.
from beztraj.optimal.vibration import (
    SOLVE_MARGIN,
    DurationTooShortError,
    JointSolution,
    _certified,
    _closed,
    _shaped_fallback,
)

__all__ = ["solve_joint_monotone"]


def solve_joint_monotone(
    distance: float,
    max_velocity: float,
    max_acceleration: float,
    max_jerk: float,
    max_snap: float | None = None,
    modes: Sequence[Mode] = (),
    duration: float | None = None,
) -> Segments:
    """The joint's shaped profile (step 1): it never moves backwards, so never overshoots.

    For a joint whose optimum leaves its position bounds between the rest points: the
    7-segment profile (the snap cascade under a snap limit) convolved with ZV shapers
    for its modes, a convolution with positive weights of a monotone motion, certified
    as :func:`~beztraj.optimal.vibration.solve_joint` certifies its results. With
    ``duration`` (``DurationTooShortError`` below the own one by more than rounding):
    the shaped profile of that duration when it is certified (a band is re-checked),
    else rest followed by the own one. Parameters as
    :func:`~beztraj.optimal.vibration.solve_joint`; planned against the limits times
    ``1 - SOLVE_MARGIN``; ``ArithmeticError`` when nothing is certified.

    >>> seg = solve_joint_monotone(0.8, 1.24, 6.0, 80.0, modes=[Mode(150.8, 0.03)])
    >>> round(seg.duration, 5), bool(seg.position_extremes()[0] == 0.0)
    (0.94767, True)
    """
    given = (max_velocity, max_acceleration, max_jerk) + (() if max_snap is None else (max_snap,))
    limits = tuple(x * (1.0 - SOLVE_MARGIN) for x in given)
    if distance == 0.0:
        rest = [0.0] if duration is None else [duration]
        return Segments.from_arrays(rest, [0.0], [0.0])
    own = _monotone_certified(_shaped_fallback(distance, limits, modes), distance, given, modes)
    if own is None:
        raise ArithmeticError("solve_joint_monotone: no certified shaped profile")
    if duration is None or duration <= own.duration:
        if duration is not None and duration < own.duration * (1.0 - _DURATION_ULPS):
            raise DurationTooShortError(
                f"duration {duration!r} s is below the shaped profile's {own.duration!r} s"
            )
        return own
    stretched = _shaped_fallback(distance, limits, modes, duration)
    found = _monotone_certified(stretched, distance, given, modes, duration)
    if found is not None:
        return found
    return Segments.from_arrays(*padded_profile((own.h, own.jerk0, own.snap), duration))


#: A duration within this (relative) of the shaped profile's own is the own one.
_DURATION_ULPS = 8.0 * float(np.finfo(np.float64).eps)


def _monotone_certified(
    profile: Profile,
    distance: float,
    given: Sequence[float],
    modes: Sequence[Mode],
    duration: float | None = None,
) -> Segments | None:
    """The shaped profile closed and certified against the given limits, or ``None``."""
    solution = JointSolution(Segments.from_arrays(*close_cruises(*profile)), "shaped")
    seg = _closed(solution, distance).segments
    if not _certified((seg.h, seg.jerk0, seg.snap), distance, given, modes, duration):
        return None
    return seg
