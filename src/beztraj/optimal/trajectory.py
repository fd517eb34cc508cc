r"""The frozen multi-joint motion of the ``optimal`` family.

Each joint ``k`` follows its own profile of linear-jerk segments (see
:mod:`beztraj.optimal.segments`) for the displacement ``|D_k|``, applied with the
move's sign: :math:`q_k(t) = q_{0,k} + \operatorname{sign}(D_k)\,p_k(t)`. The
segments are exact (switch times, no grid), so the peaks are the certified suprema
of the continuous motion; time synchronization re-solves each joint at the common
duration instead of stretching it.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike

from beztraj._types import FloatArray
from beztraj.motion import Immutable, Motion, frozen_array
from beztraj.optimal import segments as sg

if TYPE_CHECKING:
    from beztraj.modes import Mode
    from beztraj.problem import Problem

__all__ = ["OptimalMotion", "UnboundedSnapError", "pad_segments"]

#: A jump of the jerk at a knot smaller than this fraction of the joint's peak jerk
#: is rounding of the switch times, not an impulse of snap (the solvers meet their
#: equations to 1e-12 relative).
_JERK_JUMP_RTOL = 1e-9
#: A given common duration and the longest joint's segment sum agree to this many ulps.
_SUM_ULPS = 64


class UnboundedSnapError(ArithmeticError):
    """The motion's jerk jumps (bang-bang profile): its snap has no finite peak."""


def pad_segments(
    profiles: Sequence[tuple[ArrayLike, ArrayLike, ArrayLike]],
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Stack per-joint segments into arrays of shape (n_dof, n >= 1), padding with empty segments.

    Examples
    --------
    >>> one, two = ([1.0], [2.0], [0.0]), ([0.5, 0.5], [1.0, -1.0], [0.0, 0.0])
    >>> h, jerk0, snap = pad_segments([one, two])
    >>> h.tolist(), jerk0.tolist()
    ([[1.0, 0.0], [0.5, 0.5]], [[2.0, 0.0], [1.0, -1.0]])
    """
    # At least one (empty) segment, so that a motion whose joints all stay put has
    # segments to evaluate.
    width = max((np.size(p[0]) for p in profiles), default=1) or 1
    out = np.zeros((3, len(profiles), width))
    for k, profile in enumerate(profiles):
        for row, values in enumerate(profile):
            flat = np.asarray(values, dtype=np.float64).ravel()
            out[row, k, : flat.size] = flat
    return out[0], out[1], out[2]


#: An excursion past the start or the goal by at most this fraction of ``|D|`` is
#: rounding, not an overshoot (:meth:`OptimalMotion._profile_range`).
ROUNDING_EXCURSION = 1e-13


def _position(p: ArrayLike, start: ArrayLike, goal: ArrayLike) -> FloatArray:
    """Joint position for the profile's position ``p`` in ``[0, |D|]`` (the sign applied).

    Two branches, so that ``q`` is exactly ``start`` at ``p = 0`` and exactly
    ``goal`` at ``p = |D|``.
    """
    dist = np.asarray(goal, dtype=np.float64) - np.asarray(start, dtype=np.float64)
    sign = np.where(dist < 0.0, -1.0, 1.0)
    magnitude = np.abs(dist)
    p = np.asarray(p, dtype=np.float64)
    near_start = np.asarray(start) + sign * p
    near_goal = np.asarray(goal) - sign * (magnitude - p)
    out: FloatArray = np.where(p <= 0.5 * magnitude, near_start, near_goal)
    return out


class OptimalMotion(Immutable, Motion):
    r"""A rest-to-rest motion of ``n_dof`` joints, each a profile of linear-jerk segments.

    Build it with :func:`beztraj.optimal.plan_optimal` (or ``plan(...,
    profile="optimal")``); all arrays are read-only.

    Parameters
    ----------
    problem : Problem
        The validated input (start, goal, limits, joint names).
    h, jerk0, snap : array_like, shape (n_dof, n)
        Each joint's segments for ``|D_k|`` (see :mod:`beztraj.optimal.segments`).
    joint_durations : array_like, shape (n_dof,)
        Each joint's own minimal duration under its constraints, s (for phase
        synchronization with ``max_snap`` or modes: the shared path's duration).
    sync : str
        ``"time"`` or ``"phase"``.
    max_snap : array_like, shape (n_dof,), optional
        The snap limit the profiles were planned under, units/s⁴.
    modes : tuple of Mode
        The vibration constraints the profiles meet.
    peaks : array_like, shape (4, n_dof), optional
        Certified suprema of ``|v|, |a|, |j|, |snap|`` when the planner knows them
        in closed form (the 7-segment profile); default: from the segments
        (:func:`~beztraj.optimal.segments.certified_peaks`).
    duration : float, optional
        The common duration ``T``, s. Default: the longest joint's segment sum. A
        time-synchronized plan passes its ``max_k T_k`` (each joint re-solved at it),
        as the segment sums of a re-solved joint may differ from it in the last bits;
        they must agree to ``_SUM_ULPS`` ulps. A joint is at its goal, at rest, from
        ``min(its segment sum, T)`` on.

    Attributes
    ----------
    duration : float
        Common duration ``T``, s (the longest joint's segments).
    joint_durations, sync_factors : ndarray, shape (n_dof,)
        ``T_k`` and ``T_k / T``.
    peak_velocity, peak_acceleration, peak_jerk : ndarray, shape (n_dof,)
        Certified suprema of ``|qd|``, ``|qdd|``, ``|qddd|`` per joint.

    Examples
    --------
    >>> from beztraj.optimal import plan_optimal
    >>> from beztraj.problem import make_problem
    >>> m = plan_optimal(make_problem([0.0], [0.8], [1.24], [6.0], [80.0]))
    >>> round(m.duration, 9), m.peak_jerk.tolist(), m.jerk_is_continuous
    (0.926827957, [80.0], False)
    """

    __slots__ = (
        "_duration",
        "_knots",
        "_peaks",
        "_range",
        "h",
        "jerk0",
        "joint_durations",
        "max_snap",
        "modes",
        "problem",
        "snap",
        "sync",
        "sync_factors",
    )

    problem: Problem
    h: FloatArray
    jerk0: FloatArray
    snap: FloatArray
    joint_durations: FloatArray
    sync_factors: FloatArray
    sync: str
    max_snap: FloatArray | None
    modes: tuple[Mode, ...]
    _duration: float
    _peaks: FloatArray
    _range: list[FloatArray]
    _knots: list[tuple[FloatArray, FloatArray, FloatArray]]

    #: Profile family name, as ``plan(..., profile=...)`` and the JSON output spell it.
    name = "optimal"

    def __init__(
        self,
        problem: Problem,
        h: ArrayLike,
        jerk0: ArrayLike,
        snap: ArrayLike,
        joint_durations: ArrayLike,
        *,
        sync: str = "time",
        max_snap: ArrayLike | None = None,
        modes: tuple[Mode, ...] = (),
        peaks: ArrayLike | None = None,
        duration: float | None = None,
    ) -> None:
        set_ = object.__setattr__
        lengths = frozen_array(h)
        set_(self, "problem", problem)
        set_(self, "h", lengths)
        set_(self, "jerk0", frozen_array(jerk0))
        set_(self, "snap", frozen_array(snap))
        durations = frozen_array(joint_durations)
        total = lengths.sum(axis=-1) if lengths.size else np.zeros(problem.n_dof)
        longest = float(total.max()) if total.size else 0.0
        if duration is None:
            duration = longest
        elif abs(longest - duration) > _SUM_ULPS * np.spacing(duration):
            raise ValueError(f"duration {duration!r} s: the segments last {longest!r} s")
        set_(self, "_duration", float(duration))
        set_(self, "joint_durations", durations)
        factors = durations / duration if duration > 0.0 else np.zeros_like(durations)
        set_(self, "sync_factors", frozen_array(factors))
        set_(self, "sync", str(sync))
        set_(self, "max_snap", None if max_snap is None else frozen_array(max_snap))
        set_(self, "modes", tuple(modes))
        if peaks is None:
            pk = sg.certified_peaks(self.h, self.jerk0, self.snap)
            peaks = [pk.velocity, pk.acceleration, pk.jerk, pk.snap]
        set_(self, "_peaks", frozen_array(peaks))
        set_(self, "_range", [])
        set_(self, "_knots", [])

    @classmethod
    def from_trusted(
        cls,
        problem: Problem,
        h: FloatArray,
        jerk0: FloatArray,
        snap: FloatArray,
        joint_durations: FloatArray,
        peaks: FloatArray,
        duration: float,
    ) -> OptimalMotion:
        """A time-synchronized motion from arrays the planner owns (no copies, no checks).

        The arrays, of the shapes of :class:`OptimalMotion`'s parameters, are made
        read-only and kept (views of one block the planner made are fine); ``peaks``
        must be certified and ``duration`` the longest joint's.
        """
        self = cls.__new__(cls)
        set_ = object.__setattr__
        for array in (h, jerk0, snap, joint_durations, peaks):
            array.setflags(write=False)
        factors = joint_durations / duration if duration > 0.0 else np.zeros_like(joint_durations)
        factors.setflags(write=False)
        set_(self, "problem", problem)
        set_(self, "h", h)
        set_(self, "jerk0", jerk0)
        set_(self, "snap", snap)
        set_(self, "joint_durations", joint_durations)
        set_(self, "sync_factors", factors)
        set_(self, "sync", "time")
        set_(self, "max_snap", None)
        set_(self, "modes", ())
        set_(self, "_duration", duration)
        set_(self, "_peaks", peaks)
        set_(self, "_range", [])
        set_(self, "_knots", [])
        return self

    def __repr__(self) -> str:
        return (
            f"OptimalMotion(n_dof={self.n_dof}, duration={self.duration:.6g} s, "
            f"sync={self.sync!r}, modes={len(self.modes)})"
        )

    @property
    def duration(self) -> float:
        """Common duration ``T``, s."""
        return self._duration

    @property
    def n_dof(self) -> int:
        """Number of joints."""
        return int(self.problem.n_dof)

    @property
    def joint_names(self) -> tuple[str, ...]:
        """Joint names, length n_dof."""
        return self.problem.joint_names

    @property
    def start(self) -> FloatArray:
        """Start positions, shape (n_dof,)."""
        return self.problem.start

    @property
    def goal(self) -> FloatArray:
        """Goal positions, shape (n_dof,)."""
        return self.problem.goal

    @property
    def peak_velocity(self) -> FloatArray:
        """Certified peak ``|qd|`` per joint, units/s, shape (n_dof,)."""
        return frozen_array(self._peaks[0])

    @property
    def peak_acceleration(self) -> FloatArray:
        """Certified peak ``|qdd|`` per joint, units/s², shape (n_dof,)."""
        return frozen_array(self._peaks[1])

    @property
    def peak_jerk(self) -> FloatArray:
        """Certified peak ``|qddd|`` per joint, units/s³, shape (n_dof,)."""
        return frozen_array(self._peaks[2])

    @property
    def jerk_is_continuous(self) -> bool:
        """Whether every joint's jerk is continuous (from 0 at the start to 0 at the end)."""
        _, _, _, j_knots = sg.knot_states(self.h, self.jerk0, self.snap)
        ends = self.jerk0 + self.snap * self.h
        # Jerk at each knot from the left (0 before the start) and from the right.
        zero = np.zeros(self.h.shape[:-1] + (1,))
        left = np.concatenate([zero, ends], axis=-1)
        right = np.concatenate([j_knots[..., :-1], zero], axis=-1)
        scale = np.maximum(self._peaks[2], np.finfo(np.float64).tiny)[:, None]
        return bool(np.all(np.abs(left - right) <= _JERK_JUMP_RTOL * scale))

    @property
    def peak_snap(self) -> FloatArray:
        """Certified peak ``|d⁴q/dt⁴|`` per joint, units/s⁴, shape (n_dof,).

        Raises
        ------
        UnboundedSnapError
            If the jerk jumps (a bang-bang profile: plan with ``max_snap``).
        """
        if not self.jerk_is_continuous:
            raise UnboundedSnapError(
                "the jerk of this motion jumps (bang-bang); plan with max_snap for a finite snap"
            )
        return frozen_array(self._peaks[3])

    @property
    def position_range(self) -> FloatArray:
        """Certified lowest and highest position of each joint, shape (2, n_dof).

        Rows: minimum, maximum over the continuous motion (the velocity's zeros
        inside a segment included, see :func:`~beztraj.optimal.segments.position_extremes`).
        A motion that stays between its start and goal has exactly those as its range.
        """
        low, high = self._profile_range()
        ends = np.stack(
            [_position(low, self.start, self.goal), _position(high, self.start, self.goal)]
        )
        # The motion passes through the start and the goal exactly.
        ends = np.concatenate([ends, [self.start, self.goal]])
        return frozen_array([ends.min(axis=0), ends.max(axis=0)])

    def _profile_range(self) -> tuple[FloatArray, FloatArray]:
        """Each joint's position range in profile units (0 at the start, ``|D|`` at the goal).

        The certified extremes, except that an excursion past the start or the goal by
        at most :data:`ROUNDING_EXCURSION` of ``|D|`` is rounding (the end position is
        closed to 1e-14, a knot rounded): the range is then ``[0, |D|]`` on that side,
        and positions are evaluated clipped to it. So a goal on a position bound is
        reached without a rounding step past it; a real overshoot is kept.
        """
        if not self._range:
            low, high = sg.position_extremes(self.h, self.jerk0, self.snap)
            magnitude = np.abs(self.goal - self.start)
            low = np.where(low >= -ROUNDING_EXCURSION * magnitude, 0.0, low)
            high = np.where(high <= magnitude * (1.0 + ROUNDING_EXCURSION), magnitude, high)
            self._range.append(frozen_array([low, high]))
        return self._range[0][0], self._range[0][1]

    @property
    def breakpoints(self) -> FloatArray:
        """Times where some joint's jerk or snap is not smooth (the knots), s; shape (k,)."""
        knots = sg.knot_times(self.h).ravel()
        return frozen_array(np.unique(np.clip(np.append(knots, self.duration), 0.0, self.duration)))

    def evaluate_unchecked(
        self, t: FloatArray
    ) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
        """q, qd, qdd, qddd at trusted times ``t``, each of shape ``t.shape + (n_dof,)``."""
        flat = t.ravel()
        start, goal = self.start, self.goal
        dist = goal - start
        out = np.zeros((4, flat.size, self.n_dof))
        for k in range(self.n_dof):
            if dist[k] == 0.0:
                out[0, :, k] = start[k]
                continue
            sign = 1.0 if dist[k] > 0.0 else -1.0
            if not self._knots:
                # Each joint's knot states once (double-double sums), for every call.
                self._knots.append(sg.knot_states(self.h, self.jerk0, self.snap)[:3])
            p, v, a = self._knots[0]
            state = sg.evaluate(self.h[k], self.jerk0[k], self.snap[k], flat, (p[k], v[k], a[k]))
            ended = flat >= min(float(np.sum(self.h[k])), self.duration)
            along = state[0]
            if np.any(along < 0.0) or np.any(along > abs(dist[k])):
                # Only where a sample passes an end: a rounding excursion is clipped.
                low, high = self._profile_range()
                along = np.clip(along, low[k], high[k])
            # After the joint's own end: the goal itself.
            out[0, :, k] = np.where(ended, goal[k], _position(along, start[k], goal[k]))
            out[1:, :, k] = np.where(ended, 0.0, sign * state[1:4]) + 0.0
        shape = t.shape + (self.n_dof,)
        return (
            out[0].reshape(shape),
            out[1].reshape(shape),
            out[2].reshape(shape),
            out[3].reshape(shape),
        )

    def segments(self, joint: int) -> sg.Segments:
        """Joint ``joint``'s profile for ``|D|`` (the move's sign not applied)."""
        return sg.Segments.from_arrays(self.h[joint], self.jerk0[joint], self.snap[joint])

    def plot(self, path: str | None = None, **kwargs: Any) -> Any:
        """Plot position, velocity, acceleration and jerk with the limits (needs ``plot`` extra).

        Imports matplotlib lazily; see :func:`beztraj.plots.plot_trajectory`.
        """
        import importlib

        # Imported here so that matplotlib stays out of the core.
        plots = importlib.import_module("beztraj.plots")
        return plots.plot_trajectory(self, path=path, **kwargs)
