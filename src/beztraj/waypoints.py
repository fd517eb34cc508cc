"""Waypoint sequences: one motion through several rest points.

:func:`plan_waypoints` plans each leg between consecutive waypoints with
:func:`beztraj.plan` (the chosen solver, synchronization, shaping, scaling and
position bounds), and :class:`WaypointMotion` joins the legs in time: the motion
stops at every waypoint (position exactly the waypoint, velocity, acceleration and
jerk zero), so it is continuous in all four across the joins. Each leg is monotone
in each joint between its rest points (see :mod:`beztraj.limits`), so waypoints
inside the position bounds keep the whole sequence inside them.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from beztraj._types import FloatArray
from beztraj.api import DEFAULT_SOLVER, plan
from beztraj.errors import InputError
from beztraj.limits import check_positions, position_bounds
from beztraj.modes import Mode
from beztraj.motion import Immutable, Motion, frozen_array
from beztraj.problem import as_vector
from beztraj.solvers import APSOSettings

__all__ = ["MAX_WAYPOINTS", "WaypointMotion", "as_waypoints", "plan_waypoints"]


#: Most waypoints one sequence may hold: far above any hand-written sequence, and
#: a bound on the work a hostile problem file can ask for.
MAX_WAYPOINTS = 10_000


def as_waypoints(value: Any) -> FloatArray:
    """Validate waypoint rows: two or more equal-length lists of finite positions.

    Parameters
    ----------
    value : array_like, shape (k, n_dof)
        ``k >= 2`` rows; the first is the start, the last the goal.

    Returns
    -------
    ndarray, shape (k, n_dof)
        Read-only float64.

    Raises
    ------
    InputError
        Naming ``waypoints`` or the bad row, e.g. ``waypoints[2][0]``.

    Examples
    --------
    >>> as_waypoints([[0, 0], [1, 2], [0.5, 0]]).shape
    (3, 2)
    >>> as_waypoints([[0, 0]])
    Traceback (most recent call last):
    ...
    beztraj.errors.InputError: waypoints: needs at least two rows (start and goal), got 1
    """
    if isinstance(value, np.ndarray) and value.ndim == 2:
        value = list(value)
    if isinstance(value, (str, bytes)) or not isinstance(value, Sequence):
        raise InputError(f"waypoints: must be a list of position rows, got {type(value).__name__}")
    if len(value) < 2:
        raise InputError(f"waypoints: needs at least two rows (start and goal), got {len(value)}")
    if len(value) > MAX_WAYPOINTS:
        raise InputError(f"waypoints: has {len(value)} rows, more than the {MAX_WAYPOINTS} allowed")
    first = as_vector("waypoints[0]", value[0])
    rows = [first] + [
        as_vector(f"waypoints[{i}]", row, first.size) for i, row in enumerate(value[1:], start=1)
    ]
    out = np.array(rows, dtype=np.float64)
    out.setflags(write=False)
    return out


class WaypointMotion(Immutable, Motion):
    """Legs of rest-to-rest motions played one after the other.

    Parameters
    ----------
    segments : sequence of Motion
        Consecutive legs: each starts where the previous one ends, at rest.
    joint_names : sequence of str
        One per joint.

    Attributes
    ----------
    segments : tuple of Motion
        The legs (:class:`~beztraj.trajectory.Trajectory` or shaped ones).
    start_times : ndarray, shape (k,)
        When each leg starts, s; leg ``i`` runs over
        ``[start_times[i], start_times[i] + segments[i].duration]``.
    joint_names : tuple of str

    Examples
    --------
    >>> m = plan_waypoints([[0.0], [1.0], [0.0]], 1.0, 2.0, 5.0)
    >>> len(m.segments), bool(m.duration == sum(s.duration for s in m.segments))
    (2, True)
    >>> q, qd, _, _ = m.at_time(m.start_times[1])
    >>> q.tolist(), qd.tolist()
    ([1.0], [0.0])
    """

    __slots__ = ("_duration", "joint_names", "segments", "start_times")

    segments: tuple[Motion, ...]
    start_times: FloatArray
    joint_names: tuple[str, ...]
    _duration: float

    def __init__(self, segments: Sequence[Motion], joint_names: Sequence[str]) -> None:
        legs = tuple(segments)
        if not legs or not all(isinstance(s, Motion) for s in legs):
            raise InputError("segments: must be a non-empty sequence of beztraj motions")
        if len({s.n_dof for s in legs}) != 1 or len(joint_names) != legs[0].n_dof:
            raise InputError("segments: every leg must have the same joints as joint_names")
        ends = np.cumsum([s.duration for s in legs])
        setattr_ = object.__setattr__
        setattr_(self, "segments", legs)
        setattr_(self, "start_times", frozen_array(np.concatenate([[0.0], ends[:-1]])))
        setattr_(self, "joint_names", tuple(joint_names))
        setattr_(self, "_duration", float(ends[-1]))

    def __repr__(self) -> str:
        return (
            f"WaypointMotion(segments={len(self.segments)}, n_dof={self.n_dof}, "
            f"duration={self.duration:.6g} s)"
        )

    @property
    def duration(self) -> float:
        """Total duration, the sum of the legs' durations, s."""
        return self._duration

    @property
    def n_dof(self) -> int:
        """Number of joints."""
        return self.segments[0].n_dof

    @property
    def waypoints(self) -> FloatArray:
        """The rest points, shape (k + 1, n_dof): each leg's start, then the goal."""
        rows = [s.evaluate_unchecked(np.zeros(1))[0][0] for s in self.segments]
        last = self.segments[-1]
        rows.append(last.evaluate_unchecked(np.full(1, last.duration))[0][0])
        return frozen_array(rows)

    def _peak(self, name: str) -> FloatArray:
        return frozen_array(np.max([getattr(s, name) for s in self.segments], axis=0))

    @property
    def peak_velocity(self) -> FloatArray:
        """Certified peak ``|qd|`` per joint over all legs, units/s, shape (n_dof,)."""
        return self._peak("peak_velocity")

    @property
    def peak_acceleration(self) -> FloatArray:
        """Certified peak ``|qdd|`` per joint over all legs, units/s², shape (n_dof,)."""
        return self._peak("peak_acceleration")

    @property
    def peak_jerk(self) -> FloatArray:
        """Certified peak ``|qddd|`` per joint over all legs, units/s³, shape (n_dof,)."""
        return self._peak("peak_jerk")

    @property
    def limits(self) -> FloatArray | None:
        """Velocity, acceleration and jerk limits per joint, shape (3, n_dof), if known."""
        first = getattr(self.segments[0], "limits", None)
        return None if first is None else frozen_array(first)

    @property
    def breakpoints(self) -> FloatArray:
        """Every leg's breakpoints at its place in time (the rest points included), s."""
        cuts = [s.breakpoints + t0 for s, t0 in zip(self.segments, self.start_times, strict=True)]
        return frozen_array(np.unique(np.concatenate([*cuts, [0.0, self.duration]])))

    @property
    def jerk_is_bounded(self) -> bool:
        """Whether every leg's jerk is bounded."""
        return all(s.jerk_is_bounded for s in self.segments)

    def evaluate_unchecked(
        self, t: FloatArray
    ) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
        """q, qd, qdd, qddd at trusted times ``t`` (:meth:`Motion.evaluate_unchecked`)."""
        flat = np.ravel(t)
        leg = np.clip(np.searchsorted(self.start_times, flat, side="right") - 1, 0, None)
        out = [np.empty((flat.size, self.n_dof)) for _ in range(4)]
        for i, segment in enumerate(self.segments):
            mask = leg == i
            if mask.any():
                parts = segment.evaluate_unchecked(flat[mask] - self.start_times[i])
                for whole, part in zip(out, parts, strict=True):
                    whole[mask] = part
        shape = np.shape(t) + (self.n_dof,)
        q, qd, qdd, qddd = (x.reshape(shape) for x in out)
        return q, qd, qdd, qddd

    def plot(self, path: str | None = None, **kwargs: Any) -> Any:
        """Plot the whole sequence (needs the ``plot`` extra).

        See :func:`beztraj.plots.plot_trajectory`.
        """
        import importlib

        # Imported here so that matplotlib stays out of the core.
        plots = importlib.import_module("beztraj.plots")
        return plots.plot_trajectory(self, path=path, **kwargs)


def plan_waypoints(
    waypoints: ArrayLike,
    max_velocity: ArrayLike,
    max_acceleration: ArrayLike,
    max_jerk: ArrayLike,
    *,
    solver: str = DEFAULT_SOLVER,
    seed: int | None = 0,
    rng: np.random.Generator | None = None,
    joint_names: Sequence[str] | None = None,
    apso: APSOSettings | None = None,
    sync: str = "time",
    shaper: str | None = None,
    natural_frequency: float | None = None,
    damping_ratio: float | None = None,
    min_position: ArrayLike | None = None,
    max_position: ArrayLike | None = None,
    velocity_scaling: float = 1.0,
    acceleration_scaling: float = 1.0,
    profile: str = "bezier",
    max_snap: ArrayLike | None = None,
    modes: Iterable[Mode] | Mode | None = (),
) -> WaypointMotion:
    """Plan a motion that stops at every waypoint; each leg is one :func:`beztraj.plan`.

    Parameters
    ----------
    waypoints : array_like, shape (k, n_dof)
        ``k >= 2`` positions; the first is the start, the last the goal.
    max_velocity, max_acceleration, max_jerk : array_like, shape (n_dof,), or float
        Limits, as for :func:`beztraj.plan`.
    solver, seed, rng, joint_names, apso, sync, shaper, natural_frequency, damping_ratio
        As for :func:`beztraj.plan`, applied to every leg (a generator ``rng`` is
        drawn from leg after leg).
    min_position, max_position : array_like, shape (n_dof,), or float, optional
        Position bounds; every waypoint must be inside them.
    velocity_scaling, acceleration_scaling : float
        Factors in ``(0, 1]``, as for :func:`beztraj.plan`.
    profile, max_snap, modes
        The profile family and its options, as for :func:`beztraj.plan`.

    Returns
    -------
    WaypointMotion
        ``segments`` (``k - 1`` legs), ``duration`` (their sum), ``at_time``,
        ``sample``, ``plot``; certified peaks over the whole sequence.

    Raises
    ------
    InputError
        One line naming the field, e.g. ``waypoints[2][0]: joint 'j1' at 4.0 is
        above its max_position 2.9671``.

    Examples
    --------
    >>> m = plan_waypoints([[0.0, 0.0], [1.0, 0.5], [0.0, 0.5]], [1.0, 1.0], 2.0, 5.0)
    >>> [round(s.duration, 4) for s in m.segments], m.joint_names
    ([2.0695, 2.0695], ('j1', 'j2'))
    """
    rows = as_waypoints(waypoints)
    n = rows.shape[1]
    if min_position is not None or max_position is not None:
        lower, upper = position_bounds(min_position, max_position, n)
        names = _names(joint_names, n)
        for i, row in enumerate(rows):
            check_positions(f"waypoints[{i}]", row, lower, upper, names)
    segments = [
        plan(
            rows[i],
            rows[i + 1],
            max_velocity,
            max_acceleration,
            max_jerk,
            solver=solver,
            seed=seed,
            rng=rng,
            joint_names=joint_names,
            apso=apso,
            sync=sync,
            shaper=shaper,
            natural_frequency=natural_frequency,
            damping_ratio=damping_ratio,
            min_position=min_position,
            max_position=max_position,
            velocity_scaling=velocity_scaling,
            acceleration_scaling=acceleration_scaling,
            profile=profile,
            max_snap=max_snap,
            modes=modes,
        )
        for i in range(rows.shape[0] - 1)
    ]
    names = getattr(segments[0], "joint_names", None) or _names(joint_names, n)
    return WaypointMotion(segments, names)


def _names(joint_names: Sequence[str] | None, n: int) -> tuple[str, ...]:
    """The given names (validated by the first leg) or ``j1 .. jN``, for messages."""
    if joint_names is not None and not isinstance(joint_names, str) and len(joint_names) == n:
        return tuple(str(x) for x in joint_names)
    return tuple(f"j{k + 1}" for k in range(n))
