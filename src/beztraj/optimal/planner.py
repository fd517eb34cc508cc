r"""Plan a multi-joint motion of the ``optimal`` family: the dispatch over the joint solvers.

- Without ``max_snap`` and modes every joint is the time-optimal 7-segment profile
  (:mod:`beztraj.optimal.seven_segment`, closed form, vectorized over joints).
- With ``max_snap`` or modes, each joint is solved by
  :func:`beztraj.optimal.vibration.solve_joint` (snap-limited and/or
  vibration-constrained, exact switch times).

Time synchronization (``sync="time"``) re-solves every joint at the common duration
``T = max_k T_k`` (not a time stretch: each joint keeps full jerk where it can).
With modes a joint is feasible at every longer duration: the joint solver falls
back to a shaped profile of that duration, or to rest followed by its own optimum
(the mode is at rest until the joint moves, and ends as the own optimum leaves it),
so the slowest joint's duration is the common one.
``sync="phase"`` moves all joints along one normalized profile ``s(t)``,
``q_k = q_{0,k} + D_k s(t)`` (a straight line in joint space), planned under the
tightest normalized limits ``min_k limit_k / |D_k|`` (and, with modes, under every
mode of a moving joint).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Iterable

import numpy as np
from numpy.typing import ArrayLike

from beztraj._types import FloatArray
from beztraj.errors import InputError
from beztraj.modes import Mode, as_modes
from beztraj.optimal.segments import Segments
from beztraj.optimal.seven_segment import (
    segments_from_timing,
    synchronized_profile,
    time_optimal_timing,
)
from beztraj.optimal.trajectory import OptimalMotion, pad_segments
from beztraj.problem import LIMIT_RANGE, Problem, as_vector

__all__ = ["OPTIMAL_SYNC_MODES", "PROFILES", "check_profile", "joint_modes", "plan_optimal"]


#: Profile families of ``plan(..., profile=...)``: the paper's Bezier (default) and
#: this family.
PROFILES = ("bezier", "optimal")
#: Synchronization modes of this family.
OPTIMAL_SYNC_MODES = ("time", "phase")


def joint_modes(problem: Problem, modes: Iterable[Mode]) -> tuple[tuple[Mode, ...], ...]:
    """The modes that apply to each joint, after checking that every named joint exists.

    Examples
    --------
    >>> from beztraj.problem import make_problem
    >>> p = make_problem([0, 0], [1, 1], [1, 1], [1, 1], [1, 1], joint_names=["x", "y"])
    >>> [len(m) for m in joint_modes(p, [Mode(10.0, joints=("y",)), Mode(20.0)])]
    [1, 2]
    """
    out: list[list[Mode]] = [[] for _ in range(problem.n_dof)]
    names = problem.joint_names
    for i, mode in enumerate(modes):
        if mode.joints is not None:
            for item in mode.joints:
                if isinstance(item, str) and item not in names:
                    raise InputError(f"modes[{i}].joints: {item!r} is not a joint name")
                if not isinstance(item, str) and not 0 <= item < problem.n_dof:
                    raise InputError(
                        f"modes[{i}].joints: index {item} is out of range ({problem.n_dof} joints)"
                    )
            indices = [names.index(x) if isinstance(x, str) else x for x in mode.joints]
            twice = [k for j, k in enumerate(indices) if k in indices[:j]]
            if twice:
                raise InputError(
                    f"modes[{i}].joints: joint {names[twice[0]]!r} is given twice (by index "
                    "and by name)"
                )
        for k in range(problem.n_dof):
            if mode.applies_to(k, names[k]):
                out[k].append(mode)
    return tuple(tuple(m) for m in out)


def check_profile(value: object, field: str = "profile") -> str:
    """Validate a profile family name (one of :data:`PROFILES`).

    Examples
    --------
    >>> check_profile("optimal")
    'optimal'
    >>> check_profile("fast")
    Traceback (most recent call last):
    ...
    beztraj.errors.InputError: profile: must be one of bezier, optimal, got 'fast'
    """
    if not isinstance(value, str) or value not in PROFILES:
        raise InputError(f"{field}: must be one of {', '.join(PROFILES)}, got {value!r}")
    return value


def _check_sync(sync: object) -> str:
    if not isinstance(sync, str) or sync not in OPTIMAL_SYNC_MODES:
        raise InputError(f"sync: must be one of {', '.join(OPTIMAL_SYNC_MODES)}, got {sync!r}")
    return sync


def plan_optimal(
    problem: Problem,
    max_snap: ArrayLike | None = None,
    modes: Iterable[Mode] | Mode | None = (),
    sync: str = "time",
    monotone: frozenset[int] = frozenset(),
) -> OptimalMotion:
    """Plan the time-optimal motion of the ``optimal`` family for a validated problem.

    Parameters
    ----------
    problem : Problem
        Start, goal and v/a/j limits (see :func:`beztraj.problem.make_problem`).
    max_snap : array_like, shape (n_dof,) or scalar, optional
        Snap limit per joint, units/s⁴, ``> 0``: the jerk becomes continuous.
    modes : sequence of Mode, optional
        Vibration modes the motion must leave at rest (each applies to every joint
        unless it names its joints).
    sync : {"time", "phase"}
        Time synchronization (each joint re-solved at the common duration) or phase
        synchronization (one normalized profile for all joints).
    monotone : frozenset of int
        Joints (any, for phase synchronization: the shared path) planned with the
        shaped profile, which never moves backwards
        (:func:`~beztraj.optimal.monotone.solve_joint_monotone`): for joints whose
        optimum overshoots a position bound between the rest points.

    Returns
    -------
    OptimalMotion
        Certified peaks within the limits.

    Raises
    ------
    InputError
        Naming the bad field.

    Examples
    --------
    >>> from beztraj.problem import make_problem
    >>> m = plan_optimal(make_problem([0.0, 0.0], [1.0, 0.2], [1.0, 1.0], [2.0, 2.0], [5.0, 5.0]))
    >>> round(m.duration, 6), m.joint_durations.round(6).tolist()
    (1.9, [1.9, 1.085767])
    """
    sync = _check_sync(sync)
    if max_snap is None and (modes is None or (type(modes) is tuple and not modes)):
        return _plan_seven_segment(problem, sync)
    n = problem.n_dof
    snap = None if max_snap is None else _check_snap(max_snap, n)
    mode_tuple = as_modes(modes)
    per_joint = joint_modes(problem, mode_tuple)
    if snap is None and not mode_tuple:
        return _plan_seven_segment(problem, sync)
    _check_band_widths(problem, mode_tuple)
    if sync == "phase":
        return _plan_solved_phase(problem, snap, per_joint, mode_tuple, bool(monotone))
    return _plan_solved(problem, snap, per_joint, mode_tuple, monotone)


#: Most oscillations of the residual across a band, ``tau omega T / pi`` with ``T``
#: the joint's 7-segment duration (a lower bound of its own): the band solver's
#: certificate and its exchange need samples in proportion (Table 4's +-10 % band: 4.4;
#: 30 take seconds; 90 took minutes and, before a cap on the samples, all memory).
MAX_BAND_OSCILLATIONS = 40.0
#: Relative margin on the shared jerk of a phase-synchronized 7-segment plan:
#: ``D_k * fl(J_k / D_k)`` is within two roundings of ``J_k``.
_PHASE_JERK_MARGIN = 4.0 * float(np.finfo(np.float64).eps)


def _check_snap(max_snap: ArrayLike, n: int) -> FloatArray:
    """The snap limits, one per joint: finite, in the limits' certified range.

    ``inf`` is refused (no snap limit is ``max_snap=None``): the snap-limited profile
    is built from the limit itself.

    Examples
    --------
    >>> _check_snap(5287.0, 2).tolist()
    [5287.0, 5287.0]
    >>> _check_snap([1.0, float("inf")], 2)
    Traceback (most recent call last):
    ...
    beztraj.errors.InputError: max_snap[1]: must be finite, got inf
    """
    per_joint = np.broadcast_to(max_snap, (n,)) if np.ndim(max_snap) == 0 else max_snap
    snap = as_vector("max_snap", per_joint, n)
    lo, hi = LIMIT_RANGE
    bad = np.flatnonzero((snap < lo) | (snap > hi))
    if bad.size:
        k = int(bad[0])
        if snap[k] <= 0.0:
            what = "must be > 0"
        else:
            what = f"must be in [{lo:g}, {hi:g}] (certified numerical range)"
        raise InputError(f"max_snap[{k}]: {what}, got {float(snap[k])!r}")
    return snap


def _check_band_widths(problem: Problem, modes: tuple[Mode, ...]) -> None:
    """Refuse a band the solver cannot certify in reasonable time (one line, the field)."""
    bands = [(i, m) for i, m in enumerate(modes) if not m.is_nominal]
    if not bands:
        return
    durations = _plan_seven_segment(problem, "time").joint_durations
    names = problem.joint_names
    for i, mode in bands:
        for k in range(problem.n_dof):
            if not mode.applies_to(k, names[k]):
                continue
            count = mode.tolerance * mode.natural_frequency * float(durations[k]) / math.pi
            if count > MAX_BAND_OSCILLATIONS:
                raise InputError(
                    f"modes[{i}].tolerance: the band spans {count:.3g} oscillations of the "
                    f"residual over joint {names[k]!r}'s move (at most "
                    f"{MAX_BAND_OSCILLATIONS:g}: tau * omega * T / pi); use a narrower band "
                    "or a nominal mode"
                )


def _plan_seven_segment(problem: Problem, sync: str) -> OptimalMotion:
    """Every joint a 7-segment profile, time- or phase-synchronized (closed form)."""
    dist = np.abs(problem.displacement)
    v, a, j = problem.max_velocity, problem.max_acceleration, problem.max_jerk
    if sync == "time":
        h, jerk0, peaks, own, duration = synchronized_profile(dist, v, a, j)
        return OptimalMotion.from_trusted(problem, h, jerk0, np.zeros_like(h), own, peaks, duration)
    own_timing = time_optimal_timing(dist, v, a, j)
    t_j, t_a, t_c = own_timing[:3]
    own_durations = t_j + t_a + t_j + t_c + t_j + t_a + t_j  # in segment order, as in C
    moving = dist > 0.0
    if not np.any(moving):
        return _seven_segment_motion(problem, own_timing, j, own_durations, sync)
    with np.errstate(divide="ignore"):
        scale = np.where(moving, dist, 1.0)
        limits = [float(np.min(np.where(moving, x / scale, math.inf))) for x in (v, a, j)]
    # Each joint's jerk is its distance times the shared one: rounded, it could exceed
    # the joint's own limit by an ulp (the closed form keeps v and a below theirs).
    limits[2] *= 1.0 - _PHASE_JERK_MARGIN
    path = time_optimal_timing(1.0, *limits)
    phase_timing = tuple(np.where(moving, x, 0.0) for x in (path[0], path[1], path[2])) + (
        dist * path[3],
        dist * path[4],
    )
    return _seven_segment_motion(problem, phase_timing, dist * limits[2], own_durations, sync)


def _seven_segment_motion(
    problem: Problem,
    timing: tuple[FloatArray, ...],
    jerk: FloatArray,
    own_durations: FloatArray,
    sync: str,
) -> OptimalMotion:
    """The phase-synchronized motion of 7-segment timings."""
    t_j, t_a, t_c = timing[0], timing[1], timing[2]
    h, jerk0, snap = segments_from_timing(t_j, t_a, t_c, jerk)
    moving = t_j > 0.0
    # The 7-segment profile's suprema in closed form: cruise velocity, plateau (or
    # pulse-top) acceleration, and the jerk of the pulses.
    peaks = np.stack([timing[3], timing[4], np.where(moving, jerk, 0.0), np.zeros_like(t_j)])
    return OptimalMotion(problem, h, jerk0, snap, own_durations, sync=sync, peaks=peaks)


def _solve(
    distance: float,
    limits: tuple[float, float, float],
    snap: float | None,
    modes: tuple[Mode, ...],
    duration: float | None,
    monotone: bool = False,
) -> Segments:
    # Imported here: the vibration-constrained solver needs scipy's LP, which a
    # 7-segment plan does not.
    from beztraj.optimal.monotone import solve_joint_monotone
    from beztraj.optimal.vibration import solve_joint

    solver = solve_joint_monotone if monotone else solve_joint
    return solver(distance, *limits, max_snap=snap, modes=modes, duration=duration)


def _plan_solved(
    problem: Problem,
    snap: FloatArray | None,
    per_joint: tuple[tuple[Mode, ...], ...],
    modes: tuple[Mode, ...],
    monotone: frozenset[int] = frozenset(),
) -> OptimalMotion:
    """Each joint by the snap/vibration solver, then synchronized by re-solving."""
    dist = np.abs(problem.displacement)
    n = problem.n_dof
    limits = [
        (
            float(problem.max_velocity[k]),
            float(problem.max_acceleration[k]),
            float(problem.max_jerk[k]),
        )
        for k in range(n)
    ]
    joint_snap = [None if snap is None else float(snap[k]) for k in range(n)]
    own: list[Segments | None] = [None] * n
    own_durations = np.zeros(n)
    for k in range(n):
        if dist[k] > 0.0:
            seg = _solve(
                float(dist[k]), limits[k], joint_snap[k], per_joint[k], None, k in monotone
            )
            own[k] = seg
            own_durations[k] = seg.duration
    duration = float(own_durations.max())
    profiles = [
        _synchronized(
            own[k], float(dist[k]), limits[k], joint_snap[k], per_joint[k], duration, k in monotone
        )
        for k in range(n)
    ]
    h, jerk0, snap_rows = pad_segments([(s.h, s.jerk0, s.snap) for s in profiles])
    return OptimalMotion(
        problem,
        h,
        jerk0,
        snap_rows,
        own_durations,
        sync="time",
        max_snap=snap,
        modes=modes,
        duration=duration,
    )


def _plan_solved_phase(
    problem: Problem,
    snap: FloatArray | None,
    per_joint: tuple[tuple[Mode, ...], ...],
    modes: tuple[Mode, ...],
    monotone: bool = False,
) -> OptimalMotion:
    r"""Phase synchronization with a snap limit or modes: one normalized path ``s(t)``.

    Joint ``k`` moves :math:`q_{0,k} + D_k s(t)`, so its velocity ... snap are
    :math:`|D_k|` times the path's, and (the residual being linear in the input) so
    is each mode's residual. The path is solved once under the tightest normalized
    limits ``min_k limit_k / |D_k|`` over the moving joints and under every mode that
    applies to a moving joint, with the band bound ``min_k bound_k / |D_k|`` over
    those joints (:meth:`~beztraj.modes.Mode.residual_bound`; with the default bound,
    which scales with the acceleration limit, it is the normalized path's own
    default).
    """
    dist = np.abs(problem.displacement)
    moving = dist > 0.0
    n = problem.n_dof
    if not np.any(moving):
        zeros = np.zeros((n, 1))
        return OptimalMotion(problem, zeros, zeros, zeros, np.zeros(n), sync="phase")
    scale = dist[moving]
    limits = (
        float(np.min(problem.max_velocity[moving] / scale)),
        float(np.min(problem.max_acceleration[moving] / scale)),
        float(np.min(problem.max_jerk[moving] / scale)),
    )
    path_snap = None if snap is None else float(np.min(snap[moving] / scale))
    path_modes = []
    for mode in modes:
        users = [k for k in np.flatnonzero(moving) if mode in per_joint[k]]
        if users:
            bound = min(
                mode.residual_bound(float(problem.max_acceleration[k])) / dist[k] for k in users
            )
            path_modes.append(dataclasses.replace(mode, max_residual=bound, joints=None))
    path = _solve(1.0, limits, path_snap, tuple(path_modes), None, monotone)
    rows = [
        (path.h, dist[k] * path.jerk0, dist[k] * path.snap) if moving[k] else ([0.0], [0.0], [0.0])
        for k in range(n)
    ]
    h, jerk0, snap_rows = pad_segments(rows)
    # Each joint's own duration under the shared path is the path's (phase sync).
    own = np.where(moving, path.duration, 0.0)
    return OptimalMotion(
        problem, h, jerk0, snap_rows, own, sync="phase", max_snap=snap, modes=modes
    )


def _synchronized(
    own: Segments | None,
    distance: float,
    limits: tuple[float, float, float],
    snap: float | None,
    modes: tuple[Mode, ...],
    duration: float,
    monotone: bool = False,
) -> Segments:
    """Joint's profile lasting ``duration``: its own when it is the slowest."""
    if own is None:
        return Segments.from_arrays(np.zeros(0), np.zeros(0), np.zeros(0))
    if own.duration >= duration:
        return own
    return _solve(distance, limits, snap, modes, duration, monotone)
