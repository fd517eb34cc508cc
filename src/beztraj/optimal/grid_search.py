r"""The duration search over the fine-grid LP: the smallest duration the grid can meet.

:func:`minimal_grid_duration` searches the duration with the phase-1 value of
:func:`beztraj.optimal.lp.grid_lp` (objective ``"excess"``), each solve warm-started
from the previous one's basis (:mod:`beztraj.optimal.highs`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from beztraj.optimal.highs import WarmStart
from beztraj.optimal.lp import (
    EXCESS_FLOOR,
    NOMINAL_EXCESS_TOL,
    GridProfile,
    ModeRows,
    grid_lp,
)

__all__ = ["grid_feasible", "minimal_grid_duration"]

#: Relative steps above the lower bound where the duration search starts (most
#: vibration constraints cost well under a percent): two phase-1 values for the first
#: secant step.
PROBE_FACTORS = (3e-4, 3e-3)
#: The secant step aims this fraction of the requested relative width past its
#: estimate of the root, to land on the side that closes the bracket.
_AIM = 0.4
#: Most LP solves of one duration search (a bisection of the bracket needs about 15).
_SEARCH_SOLVES = 60
#: Debugging aid: a list to collect ``(trial, rho, lo, hi)`` of each search step.
_TRACE: list[tuple[float, float, float, float]] | None = None


def _secant_root(points: list[tuple[float, float]], nominal_only: bool) -> float | None:
    """The root of the line through the two phase-1 points nearest to it (or ``None``).

    ``points`` are ``(T, g)``: without a band ``g = rho - threshold``, where ``rho``
    falls about linearly to zero and stays zero past the root (a kink), so only the
    infeasible points (``g > 0``) are used; with a band ``g = log(rho)``, about
    linear in ``T`` across the root (``rho`` falls by a factor of about 10 per 0.5 %
    of duration on the Table 4 stage).
    """
    usable = [p for p in points if p[1] > 0.0] if nominal_only else points
    if len(usable) < 2:
        return None
    (t0, g0), (t1, g1) = sorted(usable, key=lambda p: abs(p[1]))[:2]
    if g0 == g1 or t0 == t1:
        return None
    return t1 - g1 * (t1 - t0) / (g1 - g0)


def _phase1(
    distance: float,
    limits: Sequence[float],
    constraints: Sequence[ModeRows],
    duration: float,
    intervals: int,
    warm: WarmStart | None,
) -> tuple[GridProfile | None, bool]:
    """The phase-1 LP at ``duration`` and whether its value was measured.

    Where phase 1 fails (infeasible limits or a solver error), the plain feasibility
    LP decides: its solution with ``excess`` 0, or ``None`` (not measured either way).
    """
    found = grid_lp(distance, limits, constraints, duration, intervals, "excess", warm)
    if found is not None:
        return found, True
    found = grid_lp(distance, limits, constraints, duration, intervals, "none")
    if found is None:
        return None, False
    return GridProfile(found.duration, found.control, found.order, 0.0), False


def grid_feasible(
    distance: float,
    limits: Sequence[float],
    constraints: Sequence[ModeRows],
    duration: float,
    intervals: int,
    warm: WarmStart | None = None,
) -> bool:
    """Whether the grid LP is feasible at ``duration`` (its phase-1 value at threshold).

    Parameters as :func:`grid_lp`; the decision of :func:`minimal_grid_duration`'s
    steps, so that a check and the search share one basis (``warm``).
    """
    found, _ = _phase1(distance, limits, constraints, duration, intervals, warm)
    threshold = NOMINAL_EXCESS_TOL if all(c.bound is None for c in constraints) else 1.0
    return found is not None and found.excess <= threshold


def minimal_grid_duration(
    distance: float,
    limits: Sequence[float],
    constraints: Sequence[ModeRows],
    lower: float,
    upper: float,
    intervals: int,
    rtol: float,
    start: float | None = None,
    warm: WarmStart | None = None,
) -> GridProfile:
    """The smallest feasible grid duration between an infeasible ``lower`` and ``upper``.

    A safeguarded secant search on the phase-1 value (objective ``"excess"`` of
    :func:`grid_lp`, a function of the duration that meets its threshold at the
    answer): each step aims just past the secant's root, on the side that closes the
    bracket, and bisects when the step would leave the bracket or the bracket did
    not halve. It stops, like a bisection, when the bracket is ``rtol`` (relative)
    wide, and returns the LP's solution at its feasible end. ``upper`` must be
    feasible in continuous time (as the shaped profile that gives it is) and is
    stretched a little if the grid misses it. The first two trials are
    :data:`PROBE_FACTORS` above ``start`` (default ``lower``): a duration near which
    the answer is expected, which need not be a bound. Each solve starts from the
    basis of the previous one (``warm``, default a new :class:`WarmStart`).
    """
    nominal_only = all(c.bound is None for c in constraints)
    threshold = NOMINAL_EXCESS_TOL if nominal_only else 1.0
    lo, hi = lower, upper
    best: GridProfile | None = None
    points: list[tuple[float, float]] = []
    base = lower if start is None else max(lower, start)
    probes = [base * (1.0 + f) for f in PROBE_FACTORS]
    widths = [math.inf, math.inf]  # the bracket's width before the last two steps
    last_feasible = False
    warm = WarmStart() if warm is None else warm
    for _ in range(_SEARCH_SOLVES):
        if best is not None and hi - lo <= rtol * hi:
            return best
        if probes:
            trial = probes.pop(0)
        elif best is None and len(points) == 1 and lo > base:
            # One phase-1 value, all below the root: step up from ``start`` three
            # times as far for the secant's second point (a bisection towards a far
            # ``upper`` lands where ``rho`` sits at its floor and tells nothing).
            trial = min(base + 3.0 * (lo - base), 0.5 * (lo + hi))
        elif best is None and hi - lo <= rtol * hi:
            # The bracket closed below ``upper`` without a feasible grid: stretch it.
            trial = hi
        else:
            root = _secant_root(points, nominal_only)
            trial = 0.5 * (lo + hi)
            # Without a band the secant runs on the infeasible side only (``rho`` has
            # a kink at the root), where it approaches the root monotonically: it
            # always aims just past it, so one feasible step can close the bracket.
            if root is not None and (nominal_only or hi - lo <= 0.5 * widths[-2]):
                past = 1.0 + _AIM * rtol if nominal_only or not last_feasible else 1.0 - _AIM * rtol
                aim = root * past
                if lo < aim < hi:
                    trial = aim
                elif nominal_only and lo < root and aim >= hi:
                    # The root is just below the feasible end: probe just below it,
                    # which closes the bracket when infeasible.
                    trial = max(hi * (1.0 - 0.9 * rtol), trial)
            widths = [widths[-1], hi - lo]
        if not lo < trial <= hi:
            trial = 0.5 * (lo + hi)
        found, measured = _phase1(distance, limits, constraints, trial, intervals, warm)
        if _TRACE is not None:
            _TRACE.append((trial, found.excess if measured and found else math.nan, lo, hi))
        if (
            found is not None
            and measured
            and (nominal_only or found.excess > EXCESS_FLOOR * (1.0 + 1e-9))
        ):
            g = found.excess - threshold if nominal_only else math.log(found.excess)
            points.append((trial, g))
        if found is not None and found.excess <= threshold:
            hi, best, last_feasible = trial, found, True
        else:
            lo, last_feasible = trial, False
            if best is None and trial >= hi:
                if hi >= 1.5 * upper:
                    break
                hi = hi * (1.0 + 10.0 * rtol)
    if best is None:
        raise ArithmeticError("the grid LP found no feasible duration")
    return best
