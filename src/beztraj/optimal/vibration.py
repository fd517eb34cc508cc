r"""One joint's time-optimal rest-to-rest profile under a snap limit and vibration modes.

:func:`solve_joint` is the joint solver of the ``optimal`` family when ``max_snap`` or
modes are given (the plain 7-segment case is closed form,
:mod:`beztraj.optimal.seven_segment`). The method (issue 12, GUIDE section 6):

1. **Bounds.** The 7-segment duration is a lower bound. A shaped profile is a
   feasible upper bound, always: the 7-segment profile (for a snap limit, the snap
   cascade :func:`~beztraj.optimal.shaped.snap_cascade`: a 7-segment at the jerk
   that makes it shortest, followed by a moving average of length ``g/S`` or
   ``2g/S``) convolved with a ZV shaper per nominal mode (exact zero residual, damped
   or not) and with ZV shapers repeated until each band's residual bound holds
   (:mod:`beztraj.optimal.shaped`). Convolutions never raise a peak.
2. **Structure.** The fine-grid LP (:mod:`beztraj.optimal.lp`) bisected on the
   duration, then solved just above its minimal duration with the least total
   control (which removes the grid's chattering), guesses the switching structure.
3. **Exact switch times** (:mod:`beztraj.optimal.recovery`): a small nonlinear
   program on the segment durations with the exact end state, modal end states and
   limits, then Newton polishing to ``1e-12``.
4. **Certification.** Peaks by :func:`~beztraj.optimal.segments.certified_peaks`;
   end state and nominal residual to ``1e-12`` relative; a band's residual at
   every frequency of the band, not only at samples
   (:func:`~beztraj.optimal.band.band_certificate`: samples plus a bound on the
   residual's curvature in the frequency between them); when it fails, the worst
   frequencies of a set about 130 times denser than the program's are added and
   the program repeated (the exchange). If anything fails, or
   the result is not faster, the shaped profile of step 1 is returned: "infeasible"
   never happens.

A band's residual bound is :meth:`beztraj.modes.Mode.residual_bound` (scale-aware,
relative to the static deflection ``a_max / omega^2`` unless given).
"""

from __future__ import annotations

import functools
import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from beztraj._types import FloatArray, Profile
from beztraj.modes import Mode
from beztraj.optimal.exchange import BAND_POINTS, add_worst, band_excess, mode_rows
from beztraj.optimal.grid_profile import exact_grid_profile
from beztraj.optimal.grid_search import grid_feasible, minimal_grid_duration
from beztraj.optimal.highs import WarmStart
from beztraj.optimal.lp import GridProfile, ModeRows, grid_lp
from beztraj.optimal.recovery import (
    EQUALITY_RTOL,
    Structure,
    levels_from_grid,
    solve_switch_times,
)
from beztraj.optimal.residual import residual_amplitude
from beztraj.optimal.segments import Segments, certified_peaks, knot_states
from beztraj.optimal.shaped import (
    base_profile,
    close_cruises,
    close_profile,
    convolve_impulses,
    padded_profile,
    zv_impulses,
)

__all__ = ["DurationTooShortError", "JointSolution", "solve_joint", "solve_joint_detailed"]


#: Grid intervals of the structure LP. 200 resolves the Table 4 structure (the
#: recovered switch times do not depend on it; only the guess does).
LP_INTERVALS = 200
#: Relative width at which the duration bisection of the LP stops (the grid's own
#: error is larger; the switch-time program removes both).
_BISECTION_RTOL = 2e-5
#: The structure LP is solved this far (relative) above the bisected duration.
_STRUCTURE_SLACK = 1e-5
#: A band's duration search starts this many half periods of its slowest mode above
#: the 7-segment's time, or above the snap cascade's under a snap limit.
_BAND_START = 0.55
#: Rounds of adding the worst band frequencies when the dense check fails, and
#: frequencies added per band and round.
_EXCHANGE_ROUNDS = 4
#: After an exchange the bisection first tries these steps (relative) above the last
#: duration, which a small residual excess needs, before the shaped upper bound.
_EXCHANGE_STEPS = (1e-4, 1e-3)
#: The switch-time program is skipped for structures with more segments (a snap
#: grid far from bang-bang): the grid profile is kept.
_MAX_STRUCTURE_SEGMENTS = 80
#: Own minimal-time solutions kept for the re-solve at a common duration.
_OWN_CACHE_SIZE = 64
#: Whether step 3 (exact switch times from the LP's structure) runs after the grid
#: profile; its result replaces the grid profile when it is certified and faster. Not
#: for bands: there the LP's structure is far from feasible once made bang-bang (the
#: bound is 1e-4 of the static deflection) and the sequential LP stalls; the exact
#: optimum would be about 0.09 % shorter on Table 4 (docs/vibration.md).
RECOVER_SWITCH_TIMES = True
#: Certified peaks may exceed a limit *of the solver* by this relative amount
#: (rounding only: the recovery aims active limits at ``1 - 1e-12`` of the limit).
PEAK_RTOL = 1e-12
#: The solver plans against the given limits times ``1 - SOLVE_MARGIN``, so that its
#: rounding (``PEAK_RTOL``; a moving average's knot states, a few ulps of the jerk)
#: never carries a certified peak above a *given* limit: the result's certified peaks
#: are checked against the given limits with no slack (:func:`solve_joint_detailed`).
#: It lengthens a motion by about ``SOLVE_MARGIN`` relative (0.1 ns of Table 4).
SOLVE_MARGIN = 1e-10
#: The margins tried in turn: a solution whose certified peaks still exceed a given
#: limit (the snap-limited fallback and recovery were seen 1e-9 to 1.3e-8 over on
#: moves whose limits differ by 1e5) is solved again with a wider one.
_MARGINS = (SOLVE_MARGIN, 1e-8, 1e-6, 1e-4)
#: A certified profile ends at rest to this fraction of its own peaks too (rounding of
#: the limits is far below it unless a limit is out of reach by a factor of 1e3 or more).
_OWN_REST_RTOL = 1e-9
#: A solution whose end position is off by more than this (relative) is scaled to it.
_CLOSE_RTOL = 1e-14
#: Most ZV shapers a band fallback stacks; each divides the band-edge residual by
#: at least ``1 / cos(pi (1 - tau) / 2) > 1.4`` for ``tau < 0.5``.
_MAX_ZV_STACK = 80


class DurationTooShortError(ArithmeticError):
    """A duration below the joint's own minimal duration was asked for (a caller's bug)."""


@dataclass(frozen=True)
class JointSolution:
    """A joint's profile and how it was obtained.

    Attributes
    ----------
    segments : Segments
        The profile (non-negative displacement).
    method : str
        ``"exact"`` (LP structure, exact switch times), ``"shaped"`` (the fallback of
        step 1), ``"padded"`` (a given duration reached by resting before the own
        optimum) or ``"seven-segment"`` (no snap limit, no modes).
    """

    segments: Segments
    method: str


def _certified(
    profile: Profile,
    distance: float,
    limits: Sequence[float],
    modes: Sequence[Mode],
    duration: float | None,
) -> bool:
    """Whether the profile meets the end state, the limits and the modes (step 4)."""
    h, j0, s = profile
    if h.size == 0 or not all(np.all(np.isfinite(x)) for x in profile) or np.any(h < 0.0):
        return False
    p, v, a, j = knot_states(h, j0, s)
    v_max, a_max, j_max = limits[:3]
    if abs(p[-1] - distance) > EQUALITY_RTOL * distance * 4.0:
        return False
    # At rest to EQUALITY_RTOL of the limits (the position is closed later, _closed): a
    # recovery whose floats cannot resolve it (a snap ramp's ulp against a plateau 5e5
    # times longer: 1.5e-12) is not certified; the cascade, which closes, is kept.
    if abs(v[-1]) > EQUALITY_RTOL * v_max or abs(a[-1]) > EQUALITY_RTOL * a_max:
        return False
    if duration is not None and abs(float(np.sum(h)) - duration) > EQUALITY_RTOL * duration * 4.0:
        return False
    pk = certified_peaks(h, j0, s)
    peaks = [pk.velocity, pk.acceleration, pk.jerk] + ([pk.snap] if len(limits) == 4 else [])
    if len(limits) == 4 and abs(j[-1]) > EQUALITY_RTOL * j_max:
        return False
    # At rest on the motion's own scale too: under a snap limit 1e84 times below the
    # jerk limit's reach, a program whose rows all sit below rounding of the limits
    # returned one ramp of snap (its end velocity its own peak) as "at rest".
    own_ends = [(v[-1], pk.velocity), (a[-1], pk.acceleration)]
    own_ends += [(j[-1], pk.jerk)] if len(limits) == 4 else []
    if any(abs(end) > _OWN_REST_RTOL * peak for end, peak in own_ends):
        return False
    if any(float(pv) > lim * (1.0 + PEAK_RTOL) for pv, lim in zip(peaks, limits, strict=True)):
        return False
    for m in modes:
        if m.is_nominal:
            amp = float(residual_amplitude(h, j0, s, [m.natural_frequency], m.damping_ratio)[0])
            if amp > 4.0 * EQUALITY_RTOL * a_max / m.natural_frequency**2:
                return False
    return not any(x.size for x in band_excess(profile, modes, a_max))


def _shaped_fallback(
    distance: float,
    limits: Sequence[float],
    modes: Sequence[Mode],
    duration: float | None = None,
) -> Profile:
    """Step 1's feasible profile: the base convolved with ZV shapers (see the module docstring).

    With ``duration``, the base is the profile of the remaining duration (the shapers'
    delays subtracted), so the result lasts exactly ``duration``.
    """
    a_max = limits[1]
    shapers: list[tuple[FloatArray, FloatArray]] = []
    for m in modes:
        if m.is_nominal:
            shapers.append(zv_impulses(m.natural_frequency, m.damping_ratio))
    base = base_profile(distance, limits, None)
    profile = _apply(base, shapers)
    for m in modes:
        if m.is_nominal:
            continue
        zv = zv_impulses(m.natural_frequency, m.damping_ratio)
        for _ in range(_MAX_ZV_STACK):
            if not band_excess(profile, [m], a_max)[0].size:
                break
            shapers.append(zv)
            profile = convolve_impulses(*profile, *zv)
    if duration is None:
        return profile
    delay = float(sum(times[-1] for _, times in shapers))
    base = base_profile(distance, limits, duration - delay)
    return _apply(base, shapers)


def _apply(profile: Profile, shapers: Sequence[tuple[FloatArray, FloatArray]]) -> Profile:
    for amplitudes, times in shapers:
        profile = convolve_impulses(*profile, amplitudes, times)
    return profile


def _grid_solution(
    distance: float,
    limits: Sequence[float],
    modes: Sequence[Mode],
    lower: float,
    upper: float,
    duration: float | None,
) -> tuple[Profile | None, GridProfile, list[ModeRows], WarmStart] | None:
    """Step 2: the LP (bisected unless ``duration``), its grid profile made exact, its basis.

    A band is certified over the whole band; when that fails, the worst frequencies
    of the dense set join the LP and the bisection resumes above the last
    infeasible duration (the exchange). Without a band the grid profile is left to
    the caller (``None``): it is only needed when the exact switch times fail.
    """
    a_max = limits[1]
    rows = mode_rows(modes, a_max, BAND_POINTS)
    # With a snap limit the search starts at the cascade's time (the 7-segment and a
    # moving average): the 7-segment's own time is far below what a snap
    # limit allows, where the grid LP is infeasible and tells the search nothing.
    start = float(np.sum(base_profile(distance, limits, None)[0])) if len(limits) == 4 else None
    band_modes = [m for m in modes if not m.is_nominal]
    if band_modes and duration is None:
        # A band costs about 0.6-1.6 half periods of its slowest mode over the
        # 7-segment (40 random stages; over the cascade with a snap limit): the
        # search starts just below that.
        half = max(m.damped_period for m in band_modes) / 2.0
        start = (lower if start is None else start) + _BAND_START * half
    warm = WarmStart()  # every LP of the search and the exchange starts from the last
    for _ in range(_EXCHANGE_ROUNDS + 1):
        if duration is None:
            grid = minimal_grid_duration(
                distance, limits, rows, lower, upper, LP_INTERVALS, _BISECTION_RTOL, start, warm
            )
        else:
            found = grid_lp(distance, limits, rows, duration, LP_INTERVALS, "velocity")
            if found is None:
                return None
            grid = found
        if all(m.is_nominal for m in modes):
            return None, grid, rows, warm
        profile = exact_grid_profile(grid, distance, limits, rows, a_max)
        excess = band_excess(profile, modes, a_max)
        if not any(x.size for x in excess):
            return profile, grid, rows, warm
        rows = add_worst(rows, profile, modes, excess, a_max)
        lower = max(lower, grid.duration * (1.0 - 2.0 * _BISECTION_RTOL))
        for step in _EXCHANGE_STEPS:
            step_up = grid.duration * (1.0 + step)
            if step_up < upper and grid_feasible(
                distance, limits, rows, step_up, LP_INTERVALS, warm
            ):
                upper = step_up
                break
    return None


def _switch_time_solution(
    distance: float,
    limits: Sequence[float],
    modes: Sequence[Mode],
    grid: GridProfile,
    rows: list[ModeRows],
    duration: float | None,
    warm: WarmStart | None = None,
) -> Profile | None:
    """Step 3: the LP's structure near its optimum (from ``warm``), exact switch times."""
    a_max = limits[1]
    control_limit = limits[-1]
    if duration is None:
        near = grid_lp(
            distance,
            limits,
            rows,
            grid.duration * (1.0 + _STRUCTURE_SLACK),
            LP_INTERVALS,
            "effort",
            warm,
        )
        grid = near if near is not None else grid
    structure = levels_from_grid(grid, control_limit)
    if structure.levels.size > _MAX_STRUCTURE_SEGMENTS:
        return None
    for _ in range(_EXCHANGE_ROUNDS + 1):
        profile = solve_switch_times(structure, distance, limits, rows, a_max, duration)
        excess = band_excess(profile, modes, a_max)
        if not any(x.size for x in excess):
            return profile
        rows = add_worst(rows, profile, modes, excess, a_max)
        h, j0, s = profile
        levels = (s if len(limits) == 4 else j0) / control_limit
        structure = Structure(np.round(levels), h, len(limits))
    return None


@functools.lru_cache(maxsize=_OWN_CACHE_SIZE)
def _own_solution(
    distance: float,
    max_velocity: float,
    max_acceleration: float,
    max_jerk: float,
    max_snap: float | None,
    modes: tuple[Mode, ...],
) -> JointSolution:
    """The joint's own minimal-time solution, cached (the result is frozen).

    Every minimal-time request goes through it: a synchronized plan (and
    ``beztraj vibration``'s common-duration rows) asks for it again when it re-solves
    the joint at the common duration.
    """
    return _solve(distance, max_velocity, max_acceleration, max_jerk, max_snap, modes, None)


def solve_joint_detailed(
    distance: float,
    max_velocity: float,
    max_acceleration: float,
    max_jerk: float,
    max_snap: float | None = None,
    modes: Sequence[Mode] = (),
    duration: float | None = None,
) -> JointSolution:
    """:func:`solve_joint` with the method that produced the profile.

    Parameters and returns as :func:`solve_joint`, the profile wrapped in a
    :class:`JointSolution`. A minimal-time solution under a snap limit or modes
    (``duration`` None) is cached; the closed-form 7-segment case is not.

    Under a snap limit or modes the joint is solved against its limits times
    ``1 - SOLVE_MARGIN`` and the result's certified peaks are checked against the
    given limits with no slack; where they exceed one, it is solved again with the
    next, wider margin of ``_MARGINS``.

    Raises
    ------
    ArithmeticError
        If a certified peak exceeds a given limit (a bug: never seen).
    """
    if max_snap is None and not modes:
        return _solve(distance, max_velocity, max_acceleration, max_jerk, None, (), duration)
    given = (max_velocity, max_acceleration, max_jerk) + (() if max_snap is None else (max_snap,))
    names = ("velocity", "acceleration", "jerk", "snap")[: len(given)]
    excess = ""
    for margin in _MARGINS:
        v, a, j, *s = (x * (1.0 - margin) for x in given)
        snap = s[0] if s else None
        if duration is None:
            solution = _own_solution(distance, v, a, j, snap, tuple(modes))
        else:
            try:
                solution = _solve(distance, v, a, j, snap, modes, duration)
            except DurationTooShortError:  # this margin's own optimum is longer
                continue
        solution = _closed(solution, distance)
        seg = solution.segments
        pk = certified_peaks(seg.h, seg.jerk0, seg.snap)
        peaks = (pk.velocity, pk.acceleration, pk.jerk, pk.snap)[: len(given)]
        over = [
            f"{name} {float(peak)!r} above its limit {limit!r}"
            for name, peak, limit in zip(names, peaks, given, strict=True)
            if float(peak) > limit
        ]
        if not over:
            return solution
        excess = over[0]
    if duration is not None:
        # No margin re-solved it at ``duration`` (seen once): rest, then its own optimum.
        own = solve_joint(distance, max_velocity, max_acceleration, max_jerk, max_snap, modes)
        profile = padded_profile((own.h, own.jerk0, own.snap), duration)
        return JointSolution(Segments.from_arrays(*profile), "padded")
    raise ArithmeticError(f"solve_joint: certified peak {excess}")


def _closed(solution: JointSolution, distance: float) -> JointSolution:
    """The solution ending at ``distance`` to rounding (:func:`close_profile`)."""
    seg = solution.segments
    profile = close_profile(seg.h, seg.jerk0, seg.snap, distance, _CLOSE_RTOL)
    if profile is None:
        return solution
    return JointSolution(Segments.from_arrays(*profile), solution.method)


def _solve(
    distance: float,
    max_velocity: float,
    max_acceleration: float,
    max_jerk: float,
    max_snap: float | None = None,
    modes: Sequence[Mode] = (),
    duration: float | None = None,
) -> JointSolution:
    """The solver behind :func:`solve_joint_detailed` (uncached)."""
    limits: tuple[float, ...] = (max_velocity, max_acceleration, max_jerk)
    if max_snap is not None:
        limits += (max_snap,)
    if distance == 0.0:
        rest = [0.0] if duration is None else [duration]
        seg = Segments.from_arrays(rest, [0.0], [0.0])
        return JointSolution(seg, "seven-segment")
    if max_snap is None and not modes:
        return JointSolution(
            Segments.from_arrays(*base_profile(distance, limits, duration)), "seven-segment"
        )
    fallback = _shaped_fallback(distance, limits, modes)
    fallback_time = float(np.sum(fallback[0]))
    lower = float(np.sum(base_profile(distance, limits[:3], None)[0]))
    if duration is not None:
        own = _own_solution(
            distance, max_velocity, max_acceleration, max_jerk, max_snap, tuple(modes)
        )
        if duration < own.segments.duration:
            raise DurationTooShortError(
                f"duration {duration!r} s is below the joint's minimal {own.segments.duration!r} s"
            )
        if duration == own.segments.duration:
            return own
    best: Profile = fallback
    method = "shaped"
    best_time = fallback_time
    has_band = any(not m.is_nominal for m in modes)
    # A band at a given duration skips the LP: the shaped profile of that duration when
    # it is long enough, else rest followed by the own optimum (exact and certified);
    # the LP at a fixed duration with the band's exchange costs seconds, gains no time.
    run_lp = not (has_band and duration is not None)
    if not modes and duration is None:
        # Snap limit only: the cascade is bang-bang in the snap; its switch times are
        # the start of the exact program (a local optimum no slower than the cascade).
        h, j0, s = fallback
        # A moving average's segments at half the limit start full levels (rounded half
        # away from zero: to even, the exact halves the cascade gives became 0, a
        # structure the program cannot solve, and the slower cascade was kept).
        ratio = s / limits[3]
        levels = np.sign(ratio) * np.floor(np.abs(ratio) + 0.5)
        # A run of one level (a closed cruise's pulse) is one segment of the program.
        first = np.flatnonzero(np.r_[True, levels[1:] != levels[:-1]])
        structure = Structure(levels[first], np.add.reduceat(h, first), 4)
        try:
            exact = solve_switch_times(structure, distance, limits, [], limits[1], None)
        except (ArithmeticError, np.linalg.LinAlgError, ValueError):
            exact = None
        if exact is not None and _certified(exact, distance, limits, modes, None):
            if float(np.sum(exact[0])) < fallback_time:
                return JointSolution(Segments.from_arrays(*exact), "exact")
        return JointSolution(Segments.from_arrays(*close_cruises(*fallback)), "shaped")
    found = None
    if run_lp:
        try:
            found = _grid_solution(distance, limits, modes, lower, fallback_time, duration)
        except (ArithmeticError, np.linalg.LinAlgError, ValueError):
            found = None
    if found is not None:
        grid_profile, grid, rows, warm = found
        exact = None
        if RECOVER_SWITCH_TIMES and not has_band:
            try:
                exact = _switch_time_solution(distance, limits, modes, grid, rows, duration, warm)
            except (ArithmeticError, np.linalg.LinAlgError, ValueError):
                exact = None
            if exact is not None and not _certified(exact, distance, limits, modes, duration):
                exact = None
        # The grid profile (its durations sum to grid_time) only when it may win.
        grid_time = float(np.sum(np.full(grid.control.size, grid.duration / grid.control.size)))
        exact_time = math.inf if exact is None else float(np.sum(exact[0]))
        if grid_profile is None and (duration is None or exact is None):
            if exact is None or exact_time >= min(grid_time, best_time):
                try:
                    grid_profile = exact_grid_profile(grid, distance, limits, rows, limits[1])
                except (ArithmeticError, np.linalg.LinAlgError, ValueError):
                    grid_profile = None
        if grid_profile is not None and _certified(grid_profile, distance, limits, modes, duration):
            if duration is not None or grid_time <= best_time:
                best, method, best_time = grid_profile, "grid", grid_time
        if exact is not None and (duration is not None or exact_time < best_time):
            best, method = exact, "exact"
    if method != "shaped":
        return JointSolution(Segments.from_arrays(*best), method)
    if duration is None:
        return JointSolution(Segments.from_arrays(*close_cruises(*fallback)), "shaped")
    if duration >= fallback_time:
        shaped = close_cruises(*_shaped_fallback(distance, limits, modes, duration))
        if _certified(shaped, distance, limits, modes, duration):
            return JointSolution(Segments.from_arrays(*shaped), "shaped")
    padded = padded_profile((own.segments.h, own.segments.jerk0, own.segments.snap), duration)
    return JointSolution(Segments.from_arrays(*padded), "padded")


def solve_joint(
    distance: float,
    max_velocity: float,
    max_acceleration: float,
    max_jerk: float,
    max_snap: float | None = None,
    modes: Sequence[Mode] = (),
    duration: float | None = None,
) -> Segments:
    """One joint's time-optimal profile under v/a/j (and snap) limits and vibration modes.

    Parameters
    ----------
    distance : float
        ``|D| >= 0``, position units (the sign is applied by the caller).
    max_velocity, max_acceleration, max_jerk : float
        Limits ``> 0``, units/s, units/s², units/s³.
    max_snap : float, optional
        Snap limit, units/s⁴: the jerk is then continuous.
    modes : sequence of Mode
        The modes that apply to this joint.
    duration : float, optional
        ``None``: the minimal time. Else the profile of this duration (time
        synchronization): re-solved at it when the LP finds one, else the shaped
        profile of that duration, else rest followed by the own optimum. A duration
        below the own minimal time returns the own optimum.

    Returns
    -------
    Segments
        The profile; certified (see the module docstring), never infeasible.

    Examples
    --------
    >>> from beztraj.modes import Mode
    >>> seg = solve_joint(0.8, 1.24, 6.0, 80.0, modes=[Mode(150.8, 0.03)])
    >>> bool(0.92683 < seg.duration < 0.9275)
    True
    """
    return solve_joint_detailed(
        distance, max_velocity, max_acceleration, max_jerk, max_snap, modes, duration
    ).segments
