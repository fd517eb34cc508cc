r"""Synchronization of joints: time synchronization (eq 18-20) and phase synchronization.

**Time** (the paper's): all joints start and stop together; the common duration is
the slowest joint's, :math:`T_{sync} = \max_k T_k` (eq 18), and each joint keeps its
own shape, stretched in time by :math:`c_k = T_k / T_{sync} \le 1` (eq 19), which
scales its velocity by :math:`c_k`, acceleration by :math:`c_k^2` and jerk by
:math:`c_k^3` (eq 20).

**Phase** (beyond the paper; Ruckig's name for it): all joints share one shape
:math:`(m_t, m_p)`, so every joint follows the same normalized profile
:math:`s(u(t/T))` and the joint-space path is the straight line from start to goal.
For a shared shape the synchronized duration is
:math:`\max_k \max(c_{1,k} S_1, c_{2,k} S_2^{1/2}, c_{3,k} S_3^{1/3})` with
:math:`c_{1,k} = |D_k|/v_k`, :math:`c_{2,k} = \sqrt{|D_k|/a_k}`,
:math:`c_{3,k} = \sqrt[3]{|D_k|/j_k}`; as the ``S_r`` are shared, this is eq 14 of a
single *virtual joint* with coefficients :math:`\max_k c_{r,k}`
(:func:`phase_limits`). Any shape solver then finds the best shared shape.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike

from beztraj._types import FloatArray
from beztraj.errors import InputError
from beztraj.solvers.solution import ShapeSolution, regimes_from_terms
from beztraj.timing import JointMoves, duration_from_terms, limit_terms, time_scales

__all__ = ["SYNC_MODES", "phase_limits", "share_shape", "time_synchronize"]

#: Synchronization modes accepted by ``plan(..., sync=MODE)``.
SYNC_MODES = ("time", "phase")


def time_synchronize(
    joint_durations: ArrayLike, axis: int = -1
) -> tuple[float | FloatArray, FloatArray]:
    """Common duration and per-joint stretch factors (eq 18, 19).

    Parameters
    ----------
    joint_durations : array_like, shape (..., n, ...)
        Minimal duration of each joint alone, s (0 for a stationary joint); the
        joints along ``axis``, any other axes index problems.
    axis : int
        The joints' axis.

    Returns
    -------
    duration : float or ndarray
        ``max(joint_durations)`` along ``axis``, s: a float for 1-D input,
        otherwise an array of the other axes' shape.
    sync_factors : ndarray, shape of ``joint_durations``
        ``c_k = T_k / T_sync`` in ``[0, 1]``, read-only; 0 for a stationary joint,
        and all 0 when no joint of a problem moves.

    Raises
    ------
    ValueError
        (:class:`~beztraj.errors.InputError`) for a NaN, infinite or negative duration.

    Examples
    --------
    >>> T, c = time_synchronize([1.0, 2.0, 0.0])
    >>> T, c.tolist()
    (2.0, [0.5, 1.0, 0.0])
    >>> T, c = time_synchronize([[1.0, 2.0], [0.0, 0.0]])
    >>> T.tolist(), c.tolist()
    ([2.0, 0.0], [[0.5, 1.0], [0.0, 0.0]])
    """
    durations = np.asarray(joint_durations, dtype=np.float64)
    if durations.ndim != 1:
        return _synchronize_problems(durations, axis)
    # The largest entry is exact either way; for a few durations the float
    # built-ins are the faster. max() and min() of floats may skip a NaN, the sum
    # cannot: it is NaN when an entry is (an inf of either sign fails the range).
    if 0 < durations.size <= 64:
        values = durations.tolist()
        total = sum(values)
        duration, lowest = max(values), min(values)
        finite = total == total and duration < math.inf
    else:
        duration, lowest = float(durations.max()), float(durations.min())
        finite = duration < math.inf  # numpy's max is NaN when an entry is
    if not (finite and lowest >= 0.0):
        raise InputError("joint_durations: must be finite and >= 0")
    factors: FloatArray = durations / duration if duration > 0.0 else np.zeros_like(durations)
    factors.setflags(write=False)
    # A view of read-only data: the trajectory keeps it without a copy.
    return (duration if duration > 0.0 else 0.0), factors[...]


def _synchronize_problems(durations: FloatArray, axis: int) -> tuple[FloatArray, FloatArray]:
    """:func:`time_synchronize` of many problems at once (joints along ``axis``)."""
    if durations.size and not (np.all(np.isfinite(durations)) and durations.min() >= 0.0):
        raise InputError("joint_durations: must be finite and >= 0")
    duration: FloatArray = durations.max(axis=axis)
    common = np.expand_dims(duration, axis)
    with np.errstate(divide="ignore", invalid="ignore"):
        factors: FloatArray = np.where(common > 0.0, durations / common, 0.0)
    factors.setflags(write=False)
    return duration, factors


def phase_limits(limits: JointMoves) -> JointMoves:
    r"""The virtual joint whose eq-14 duration is the phase-synchronized duration.

    For a shared shape with peaks :math:`S_r`, joint ``k`` needs
    :math:`\max_r c_{r,k} S_r^{1/r}`, so all of them together need
    :math:`\max_r (\max_k c_{r,k}) S_r^{1/r}`: one joint with ``|D| = 1`` and limits
    :math:`v = 1/\max_k c_{1,k}`, :math:`a = 1/(\max_k c_{2,k})^2`,
    :math:`j = 1/(\max_k c_{3,k})^3`.

    Parameters
    ----------
    limits : JointMoves
        ``|D|`` and limits of the ``n`` joints, shape (n,); at least one moves.

    Returns
    -------
    JointMoves
        Arrays of shape (1,).

    Examples
    --------
    >>> import numpy as np
    >>> joints = JointMoves(np.array([1.0, 2.0]), np.array([1.0, 1.0]),
    ...                      np.array([4.0, 1.0]), np.array([1.0, 8.0]))
    >>> v = phase_limits(joints)
    >>> [round(float(x[0]), 12) for x in (v.max_velocity, v.max_acceleration, v.max_jerk)]
    [0.5, 0.5, 1.0]
    """
    scales = time_scales(
        limits.distance, limits.max_velocity, limits.max_acceleration, limits.max_jerk
    )
    c1, c2, c3 = scales.max(axis=1)
    one = np.ones(1)
    return JointMoves(one, one / c1, one / c2**2, one / c3**3)


def share_shape(shared: ShapeSolution, limits: JointMoves) -> ShapeSolution:
    """Give every joint the one shape of ``shared`` (phase synchronization).

    Each joint's duration is then its own eq-14 time with that shape; the slowest
    one is the virtual joint's duration.

    Parameters
    ----------
    shared : ShapeSolution
        The solution of the virtual joint (:func:`phase_limits`), shape (1,).
    limits : JointMoves
        The ``n`` joints, shape (n,).

    Returns
    -------
    ShapeSolution
        Arrays of shape (n,) and (3, n).
    """
    n = limits.distance.size
    peaks = np.repeat(shared.normalized_peaks, n, axis=1)
    terms = limit_terms(
        peaks, limits.distance, limits.max_velocity, limits.max_acceleration, limits.max_jerk
    )
    return ShapeSolution(
        m_t=np.full(n, shared.m_t[0]),
        m_p=np.full(n, shared.m_p[0]),
        durations=np.where(limits.distance > 0.0, duration_from_terms(terms), 0.0),
        normalized_peaks=peaks,
        evaluations=shared.evaluations,
        regimes=regimes_from_terms(terms),
        cost_history=shared.cost_history,
        best_path=shared.best_path,
    )
