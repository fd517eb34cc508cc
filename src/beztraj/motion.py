"""The interface every multi-joint motion shares: the Bezier trajectory and the baselines.

A motion is rest-to-rest over ``[0, duration]`` seconds and has ``n_dof`` joints.
Subclasses provide :meth:`Motion.at_time` and the certified peaks; sampling on a
controller clock (:meth:`Motion.sample`) is written once, here.
"""

from __future__ import annotations

import abc
import math
from collections.abc import Iterator

import numpy as np
from numpy.typing import ArrayLike

from beztraj._types import FloatArray
from beztraj.errors import InputError

__all__ = [
    "Immutable",
    "MAX_SAMPLES",
    "MAX_SAMPLE_BYTES",
    "Motion",
    "WrappedMotion",
    "check_dt",
    "check_sample_memory",
    "check_times",
    "frozen_array",
    "sample_chunks",
    "sample_count",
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


#: Most samples one clock may have (any motion, any number of joints).
MAX_SAMPLES = 50_000_000
#: Largest in-memory sampled trajectory, bytes (``t`` plus four ``(n, n_dof)``
#: float64 arrays): 1 GiB, so :meth:`Motion.sample` fails as bad input, before
#: allocating, rather than as an internal MemoryError. File exports that stream
#: (:mod:`beztraj.io.export` CSV and JSON) need no such array.
MAX_SAMPLE_BYTES = 1 << 30
#: Values (a time and four per joint) of one piece of :func:`sample_chunks`, so
#: evaluation intermediates and a streaming export's text stay a few MB whatever
#: the motion's length.
CHUNK_VALUES = 1 << 16


def check_dt(dt: object) -> float:
    """Validate a sample period: a finite number > 0, s; returns it as float.

    Examples
    --------
    >>> check_dt(0.001)
    0.001
    """
    if isinstance(dt, bool) or not isinstance(dt, (int, float, np.floating, np.integer)):
        raise InputError(f"dt: must be a number, got {type(dt).__name__}")
    value = float(dt)
    if not math.isfinite(value) or value <= 0.0:
        raise InputError(f"dt: must be a finite number > 0, got {value!r}")
    return value


def sample_count(duration: float, dt: float) -> int:
    """Number of samples :func:`sample_times` gives, computed without allocating.

    Raises
    ------
    InputError
        If ``dt`` is bad or gives more than :data:`MAX_SAMPLES` samples.

    Examples
    --------
    >>> sample_count(1.0, 0.375), sample_count(1.0, 0.25), sample_count(0.0, 0.001)
    (4, 5, 1)
    """
    return _grid_size(duration, check_dt(dt)) + (1 if duration > 0 else 0)


def _grid_size(duration: float, dt: float) -> int:
    """Count of the grid times ``k dt`` before the closing sample (``k = 0, 1, ...``)."""
    if duration <= 0:
        return 1
    ratio = duration / dt  # may be inf for a subnormal dt: compared before int()
    if not ratio * (1.0 + _GRID_RTOL) < MAX_SAMPLES:
        raise InputError(
            f"dt: {dt!r} s gives more than {MAX_SAMPLES:,} samples over {duration:g} s"
        )
    n_full = int(math.floor(ratio * (1.0 + _GRID_RTOL)))
    k = np.arange(max(n_full - 2, 0), n_full + 1, dtype=np.float64)
    # The grid is k * dt for k below the first k whose time reaches the end.
    below = k * dt < duration * (1.0 - _GRID_RTOL)
    return int(k[0]) + int(np.count_nonzero(below)) if below.size else 0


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
        If ``dt`` is not a finite positive number or gives more than
        :data:`MAX_SAMPLES` samples.

    Examples
    --------
    >>> sample_times(1.0, 0.375).tolist()
    [0.0, 0.375, 0.75, 1.0]
    >>> sample_times(1.0, 0.25).tolist()
    [0.0, 0.25, 0.5, 0.75, 1.0]
    >>> sample_times(0.0, 0.001).tolist()
    [0.0]
    """
    return np.concatenate(list(_time_chunks(duration, check_dt(dt), MAX_SAMPLES)))


def _time_chunks(duration: float, dt: float, size: int) -> Iterator[FloatArray]:
    """The times of :func:`sample_times` in consecutive pieces of at most ``size``."""
    n_grid = _grid_size(duration, dt)
    for first in range(0, n_grid, size):
        yield np.arange(first, min(first + size, n_grid), dtype=np.float64) * dt
    if duration > 0:
        yield np.array([float(duration)])


def check_sample_memory(n_samples: int, n_dof: int) -> None:
    """Refuse an in-memory sampling larger than :data:`MAX_SAMPLE_BYTES`, naming ``dt``."""
    size = n_samples * (1 + 4 * n_dof) * 8
    if size > MAX_SAMPLE_BYTES:
        raise InputError(
            f"dt: {n_samples:,} samples of {n_dof} joint(s) need {size / 2**30:.1f} GiB of "
            f"arrays, above the {MAX_SAMPLE_BYTES / 2**30:g} GiB bound; use a larger dt "
            "(or a .csv/.json export, which streams)"
        )


def sample_chunks(
    motion: Motion, dt: float
) -> Iterator[tuple[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray]]:
    """:meth:`Motion.sample` in consecutive pieces, for exports that stream.

    Yields ``(t, q, qd, qdd, qddd)`` for at most ``CHUNK_VALUES / (1 + 4 n_dof)``
    samples at a time; concatenated they equal :meth:`Motion.sample` exactly (every value is
    evaluated at the same time, by the same elementwise kernel).
    """
    dt = check_dt(dt)
    size = max(1, CHUNK_VALUES // (1 + 4 * motion.n_dof))
    for t in _time_chunks(motion.duration, dt, size):
        q, qd, qdd, qddd = motion.evaluate_unchecked(t)
        yield t, q, qd, qdd, qddd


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
    >>> check_times("0.5")
    Traceback (most recent call last):
    ...
    beztraj.errors.InputError: t: must be a number or an array of numbers, got dtype <U3
    """
    if isinstance(t, np.ma.MaskedArray):
        raise InputError("t: masked arrays are not accepted (a masked entry has no value)")
    try:
        raw = np.asarray(t)
    except (TypeError, ValueError):
        raise InputError("t: must be a number or an array of numbers") from None
    if raw.dtype.kind not in "iuf":  # strings, booleans, objects: not times
        raise InputError(f"t: must be a number or an array of numbers, got dtype {raw.dtype}")
    arr = raw.astype(np.float64, copy=False)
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

    def rates_unchecked(self, t: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
        """qd, qdd, qddd at trusted times ``t``: :meth:`evaluate_unchecked` without q.

        For callers that need no positions (peak searches, vibration): a motion may
        skip its position evaluation here (the Bezier motion's correctly rounded
        positions are its costliest part).
        """
        _, qd, qdd, qddd = self.evaluate_unchecked(t)
        return qd, qdd, qddd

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

        Evaluated in pieces (:func:`sample_chunks`), so only the result is held in
        memory; a result above :data:`MAX_SAMPLE_BYTES` is refused before any
        allocation (:class:`~beztraj.errors.InputError` naming ``dt``).

        Returns
        -------
        t : ndarray, shape (n,)
            Times, s; first exactly 0, last exactly ``duration``.
        q, qd, qdd, qddd : ndarray, shape (n, n_dof)
            Position, velocity, acceleration, jerk.
        """
        n_samples = sample_count(self.duration, dt)
        check_sample_memory(n_samples, self.n_dof)
        t = np.empty(n_samples)
        q, qd, qdd, qddd = (np.empty((n_samples, self.n_dof)) for _ in range(4))
        first = 0
        for chunk in sample_chunks(self, dt):
            last = first + chunk[0].shape[0]
            for out, part in zip((t, q, qd, qdd, qddd), chunk, strict=True):
                out[first:last] = part
            first = last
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
