"""The interface every multi-joint motion shares: the Bezier trajectory and the baselines.

A motion is rest-to-rest over ``[0, duration]`` seconds and has ``n_dof`` joints.
Subclasses provide :meth:`Motion.at_time` and the certified peaks; sampling on a
controller clock (:meth:`Motion.sample`) is written once, here.
"""

from __future__ import annotations

import abc
import math

import numpy as np
from numpy.typing import ArrayLike

from beztraj._types import FloatArray
from beztraj.errors import InputError

__all__ = [
    "Immutable",
    "Motion",
    "WrappedMotion",
    "check_times",
    "frozen_array",
    "sample_times",
]


#: Relative tolerance under which ``duration`` counts as a multiple of ``dt``
#: (so no near-duplicate last row is appended by :func:`sample_times`).
_GRID_RTOL = 1e-9
_FLOAT64 = np.dtype(np.float64)


def frozen_array(array: ArrayLike) -> FloatArray:
    """A read-only float64 array: how motions keep and hand out arrays.

    A read-only native float64 view of read-only data is returned as it is: the
    planner's own results are such views, so they pass from solver to trajectory
    without copies. Anything else is copied, also a read-only array that owns
    its data (its holder can make it writable again) and a read-only view of
    writable data. numpy's flag guards against accidents, not intent: whoever
    holds the owner of shared data (``.base``) can make it writable again, so a
    caller who means to reuse such an owner passes a copy.

    Examples
    --------
    >>> a = frozen_array([1, 2])
    >>> a.flags.writeable, frozen_array(a) is a, frozen_array(a[:]).base is a
    (False, False, True)
    """
    if type(array) is np.ndarray and array.dtype is _FLOAT64 and not array.flags.writeable:
        # Shared: a read-only view of read-only data (see the docstring for who can
        # still write to it). Copied: an owner (its holder can make it writable).
        base = array.base
        if type(base) is np.ndarray and not base.flags.writeable:
            return array
    out = np.array(array, dtype=np.float64)
    out.setflags(write=False)
    return out


def sample_times(duration: float, dt: float) -> FloatArray:
    """Return the controller clock ``0, dt, 2 dt, ...`` closed by exactly ``duration``.

    Parameters
    ----------
    duration : float
        Motion duration, s, ``>= 0``.
    dt : float
        Sample period, s, ``> 0`` and finite.

    Returns
    -------
    t : ndarray, shape (n,)
        Times in s. ``t[0] == 0`` and ``t[-1] == duration`` exactly; a last sample
        is appended when ``duration`` is not a multiple of ``dt``.

    Raises
    ------
    InputError
        If ``dt`` is not a finite positive number.

    Examples
    --------
    >>> sample_times(1.0, 0.375).tolist()
    [0.0, 0.375, 0.75, 1.0]
    >>> sample_times(1.0, 0.25).tolist()
    [0.0, 0.25, 0.5, 0.75, 1.0]
    >>> sample_times(0.0, 0.001).tolist()
    [0.0]
    """
    if isinstance(dt, bool) or not isinstance(dt, (int, float, np.floating, np.integer)):
        raise InputError(f"dt: must be a number, got {type(dt).__name__}")
    dt = float(dt)
    if not math.isfinite(dt) or dt <= 0.0:
        raise InputError(f"dt: must be a finite number > 0, got {dt!r}")
    n_full = int(math.floor(duration / dt * (1.0 + _GRID_RTOL)))
    if n_full > 50_000_000:
        raise InputError(f"dt: {dt!r} s gives more than 50,000,000 samples over {duration} s")
    t = np.arange(n_full + 1, dtype=np.float64) * dt
    t = t[t < duration * (1.0 - _GRID_RTOL)] if duration > 0 else t[:1]
    return np.append(t, duration) if duration > 0 else t


def check_times(t: ArrayLike) -> FloatArray:
    """Validate query times: finite numbers, any shape; returns a float array.

    Raises
    ------
    InputError
        If ``t`` holds non-numbers or non-finite values.

    Examples
    --------
    >>> check_times([0.0, 0.5]).tolist()
    [0.0, 0.5]
    """
    try:
        arr = np.asarray(t, dtype=np.float64)
    except (TypeError, ValueError):
        raise InputError("t: must be a number or an array of numbers") from None
    if not np.all(np.isfinite(arr)):
        raise InputError("t: must be finite")
    return arr


class Immutable:
    """Mixin: instances refuse attribute assignment once built.

    A class sets its attributes in ``__init__`` with ``object.__setattr__``; any
    later assignment raises :class:`AttributeError`.
    """

    __slots__ = ()

    def __setattr__(self, name: str, value: object) -> None:
        raise AttributeError(f"{type(self).__name__} is immutable; cannot set {name!r}")


class Motion(abc.ABC):
    """A rest-to-rest motion of ``n_dof`` joints over ``[0, duration]``.

    Before ``t = 0`` the motion rests at its start, after ``duration`` at its goal.
    Subclasses provide the abstract members; :attr:`breakpoints` and
    :attr:`jerk_is_bounded` have defaults for a motion smooth on ``(0, duration)``.
    """

    __slots__ = ()

    @property
    @abc.abstractmethod
    def duration(self) -> float:
        """Total motion time, s."""

    @property
    @abc.abstractmethod
    def n_dof(self) -> int:
        """Number of joints."""

    @property
    @abc.abstractmethod
    def peak_velocity(self) -> FloatArray:
        """Certified supremum of ``|qd|`` per joint over the whole motion, shape (n_dof,)."""

    @property
    @abc.abstractmethod
    def peak_acceleration(self) -> FloatArray:
        """Certified supremum of ``|qdd|`` per joint, shape (n_dof,)."""

    @property
    @abc.abstractmethod
    def peak_jerk(self) -> FloatArray:
        """Certified supremum of ``|qddd|`` per joint, shape (n_dof,)."""

    @property
    def breakpoints(self) -> FloatArray:
        """Sorted times in ``[0, duration]``, s, where a derivative may jump; shape (k,).

        The default is the two ends: the motion is smooth in between.
        """
        return np.array([0.0, self.duration])

    @property
    def jerk_is_bounded(self) -> bool:
        """Whether the jerk has a finite supremum (``False`` for an acceleration jump)."""
        return True

    @abc.abstractmethod
    def evaluate_unchecked(
        self, t: FloatArray
    ) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
        """:meth:`at_time` without validating ``t`` (for callers that built ``t`` themselves).

        Parameters
        ----------
        t : ndarray of float64
            Finite times, s, any shape.

        Returns
        -------
        q, qd, qdd, qddd : ndarray
            Each of shape ``t.shape + (n_dof,)``.
        """

    def at_time(self, t: ArrayLike) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
        """Position, velocity, acceleration and jerk at time ``t``.

        Parameters
        ----------
        t : float or array_like, shape (n,)
            Times, s. Values outside ``[0, duration]`` give the resting end state.

        Returns
        -------
        q, qd, qdd, qddd : ndarray
            Shape ``(n_dof,)`` for scalar ``t``, ``(n, n_dof)`` for an array; units of
            position, per s, per s², per s³.
        """
        return self.evaluate_unchecked(check_times(t))

    def sample(
        self, dt: float
    ) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray]:
        """Sample on a controller clock of period ``dt`` s (see :func:`sample_times`).

        Returns
        -------
        t : ndarray, shape (n,)
            Times, s; first exactly 0, last exactly ``duration``.
        q, qd, qdd, qddd : ndarray, shape (n, n_dof)
            Position, velocity, acceleration, jerk.
        """
        t = sample_times(self.duration, dt)
        q, qd, qdd, qddd = self.evaluate_unchecked(t)
        return t, q, qd, qdd, qddd


class WrappedMotion(Immutable, Motion):
    """A motion derived from another one, ``inner`` (time-scaled, input-shaped, ...).

    Immutable; it has the inner motion's joints and jerk kind. Subclasses set
    ``inner`` with ``object.__setattr__`` and provide the rest of :class:`Motion`.
    """

    __slots__ = ("inner",)

    inner: Motion

    @property
    def n_dof(self) -> int:
        """Number of joints."""
        return self.inner.n_dof

    @property
    def jerk_is_bounded(self) -> bool:
        """Whether the inner motion's jerk is bounded (``False`` for impulsive jerk)."""
        return self.inner.jerk_is_bounded
