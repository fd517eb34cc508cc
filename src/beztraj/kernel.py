r"""The compiled kernel's array functions: certified peaks and eq 14's final arithmetic.

Thin typed wrappers over :mod:`beztraj._ckernel` (C99 in ``csrc/``, built at install
by ``setup.py``): they broadcast and lay out the arrays, the C loops do the work.
:func:`duration_from_peaks` is the one implementation of eq 14's final arithmetic
(cube root included) that every runtime path uses, so that a plan equals a batch
plan and scales by powers of two to the bit. The numpy implementation in
:mod:`beztraj.bezier_profile` is the reference the tests compare against.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

try:
    # (Imported by its full name: a compiled module, not a package attribute.)
    import beztraj._ckernel as _ckernel
except ImportError as exc:  # pragma: no cover - only without a build
    raise ImportError(
        "beztraj._ckernel (the compiled kernel) is not built: install beztraj with "
        "`pip install .` or `pip install -e .`, which needs a C compiler (gcc or clang) "
        "and the Python headers"
    ) from exc

__all__ = [
    "DURATION_ROUND_UP",
    "SHAPED_SEARCH_RTOL",
    "cbrt",
    "duration_from_peaks",
    "limit_terms",
    "motion_derivatives",
    "normalized_peaks",
    "shaped_objective",
    "shaped_peaks",
    "shortest_shaped_duration",
    "unit_shaped_peaks",
]

FloatArray = NDArray[np.float64]

#: Durations are rounded up by this factor (about 45 ulp) so that peaks recomputed
#: from them, ``|D| S_r / T**r``, never exceed a limit through rounding alone.
DURATION_ROUND_UP: float = _ckernel.DURATION_ROUND_UP
#: The shaped duration search (:func:`shortest_shaped_duration`) stops when its
#: feasible/infeasible bracket is this tight (relative).
SHAPED_SEARCH_RTOL: float = _ckernel.SHAPED_SEARCH_RTOL


def _flat(x: ArrayLike) -> FloatArray:
    return np.ascontiguousarray(x, dtype=np.float64).reshape(-1)


def normalized_peaks(m_t: ArrayLike, m_p: ArrayLike) -> FloatArray:
    r"""Certified suprema :math:`S_1, S_2, S_3` of :math:`|s'|, |s''|, |s'''|` (eq 14, T = 1).

    The algorithm of :func:`beztraj.bezier_profile.normalized_peaks` (a 32-cell bracketing
    grid on ``[0, 1/2]``, safeguarded Newton on each bracket), compiled.

    Parameters
    ----------
    m_t, m_p : array_like, shape (...)
        Shape parameters (broadcast together), inside their bounds.

    Returns
    -------
    ndarray, shape (3, ...)
        ``S_1, S_2, S_3`` (dimensionless).

    Examples
    --------
    >>> [round(float(x), 6) for x in normalized_peaks(0.0, 0.5)]
    [2.460938, 12.922832, 105.248939]
    """
    m_t, m_p = np.broadcast_arrays(
        np.asarray(m_t, dtype=np.float64), np.asarray(m_p, dtype=np.float64)
    )
    out = np.empty((3, m_t.size))
    _ckernel.normalized_peaks(_flat(m_t), _flat(m_p), out)
    return out.reshape((3,) + m_t.shape)


def motion_derivatives(m_t: ArrayLike, m_p: ArrayLike, t_r: ArrayLike) -> FloatArray:
    """Normalized position, velocity, acceleration and jerk of shapes at times (eq 8-11).

    :func:`beztraj.bezier_profile.shape_derivatives` (the reference) to order 3,
    compiled, and exactly at rest outside ``(0, 1)`` (eq 12): ``s = 0`` and no motion
    for ``t_r <= 0``, ``s = 1`` and no motion for ``t_r >= 1``.

    Parameters
    ----------
    m_t, m_p, t_r : array_like
        Shapes and normalized times, broadcast together to shape (...).

    Returns
    -------
    ndarray, shape (4, ...)
        The position and its first three time derivatives at ``T = 1``.

    Examples
    --------
    >>> motion_derivatives(0.3, 0.5, [0.0, 0.5, 1.0])[0].tolist()
    [0.0, 0.5, 1.0]
    """
    m_t, m_p, t = np.broadcast_arrays(
        np.asarray(m_t, dtype=np.float64),
        np.asarray(m_p, dtype=np.float64),
        np.asarray(t_r, dtype=np.float64),
    )
    out = np.empty((4, t.size))
    _ckernel.motion_derivatives(_flat(m_t), _flat(m_p), _flat(t), out)
    return out.reshape((4,) + t.shape)


def shaped_peaks(
    m_t: float,
    m_p: float,
    duration: float,
    amplitudes: ArrayLike,
    times: ArrayLike,
    stop: float,
    n_samples: int,
) -> FloatArray:
    """Sampled peaks of a shaped unit move (the search objective of :mod:`beztraj.shaping`).

    Parameters
    ----------
    m_t, m_p : float
        Shape.
    duration : float
        Unshaped duration ``T``, s.
    amplitudes, times : array_like, shape (k,)
        The shaper's impulses (dimensionless) and their times, s.
    stop : float
        Last sample time, s (``T`` plus the shaper's delay).
    n_samples : int
        Samples, uniform on ``[0, stop]``.

    Returns
    -------
    ndarray, shape (3,)
        Largest sampled ``|qd|, |qdd|, |qddd|`` of ``sum_i A_i s(u((t - t_i) / T))``
        (1/s, 1/s², 1/s³): a lower bound of the suprema, not certified.

    Examples
    --------
    >>> p = shaped_peaks(0.3, 0.4, 1.0, [1.0], [0.0], 1.0, 2001)
    >>> bool(np.all(p <= normalized_peaks(0.3, 0.4)))
    True
    """
    out = np.empty(3)
    _ckernel.shaped_peaks(
        float(m_t), float(m_p), float(duration), _flat(amplitudes), _flat(times), float(stop),
        int(n_samples), out,
    )  # fmt: skip
    return out


def unit_shaped_peaks(
    m_t: float,
    m_p: float,
    duration: float,
    amplitudes: ArrayLike,
    times: ArrayLike,
    normalized: ArrayLike | None = None,
    refine: bool = True,
) -> FloatArray:
    r"""Peaks of a shaped unit move, per smooth piece (:func:`beztraj.shapers.unit_shaped_peaks`).

    The shaped move :math:`f(t) = \sum_i A_i\, s(u((t - t_i)/T))` is a polynomial
    between the breakpoints :math:`t_i` and :math:`t_i + T`; on each piece a
    bracketing grid of 64 cells per unit of :math:`t/T` (at least 8) and safeguarded
    Newton refinement of every bracketed maximum, compiled
    (:func:`beztraj.shapers.reference_unit_shaped_peaks` is the numpy reference).

    Parameters
    ----------
    m_t, m_p : float
        Shape, inside its bounds.
    duration : float
        Unshaped duration ``T``, s, ``> 0``.
    amplitudes, times : array_like, shape (k,)
        The shaper's impulses (positive, dimensionless) and their times (s,
        increasing from 0); ``1 <= k <= 16``.
    normalized : array_like, shape (3,), optional
        ``S_1, S_2, S_3`` of the shape (:func:`normalized_peaks`), if known.
    refine : bool
        ``True``: certified suprema. ``False``: one Newton step per bracket (a lower
        bound close to them; the duration search's objective).

    Returns
    -------
    ndarray, shape (3,)
        Suprema of ``|qd|, |qdd|, |qddd|`` of the shaped unit move (1/s, 1/s², 1/s³).

    Examples
    --------
    >>> p = unit_shaped_peaks(0.3, 0.4, 1.0, [1.0], [0.0])     # one impulse: no shaping
    >>> bool(np.array_equal(p, normalized_peaks(0.3, 0.4)))
    True
    """
    out = np.empty(3)
    known = np.empty(0) if normalized is None else _flat(normalized)
    _ckernel.unit_shaped_peaks(
        float(m_t), float(m_p), float(duration), _flat(amplitudes), _flat(times), known,
        bool(refine), out,
    )  # fmt: skip
    return out


def shortest_shaped_duration(
    m_t: ArrayLike,
    m_p: ArrayLike,
    distance: ArrayLike,
    limits: ArrayLike,
    amplitudes: ArrayLike,
    times: ArrayLike,
    bracket: tuple[float, float],
    first: float,
    refine: bool = True,
) -> tuple[float, int]:
    """The shortest feasible unshaped duration of shaped joints met in a bracket.

    ``T`` is feasible when the shaped peaks of every joint (:func:`unit_shaped_peaks`
    times ``|D|``) are within its limits. The search (``bz_shortest_shaped`` in C)
    shrinks ``(lo, hi]``: each trial after ``first`` is a secant step on
    ``phi(ln T) = ln max_r ratio_r**(1/r)`` through the last two trials, or with one
    trial the root stretch ``T exp(phi)`` (exact when the shaped peaks scale like the
    unshaped ones, ``T**-r``; velocity-limited shaped moves do not, as the impulses
    spread a longer move less); a trial outside the bracket is replaced by its
    geometric middle, one at a bracket end (``phi = 0``: the binding ratio is 1 to
    rounding) is tried just inside it, and after 20 trials only the middle is
    taken, so the bracket always shrinks.

    Parameters
    ----------
    m_t, m_p, distance : array_like, shape (n,)
        Shapes and displacements (position units; the sign does not matter).
    limits : array_like, shape (3, n)
        Velocity, acceleration, jerk limits, units/s, /s², /s³.
    amplitudes, times : array_like, shape (k,)
        The shaper's impulses and their times, s.
    bracket : (float, float)
        ``(lo, hi)``, s: ``hi`` feasible, ``lo >= 0`` infeasible or not of interest.
    first : float
        The first duration tried, s.
    refine : bool
        Certified peaks (``True``) or the fast lower bound (``False``).

    Returns
    -------
    tuple of (float, int)
        ``hi`` once it is within :data:`SHAPED_SEARCH_RTOL` (``1e-12``, relative)
        of ``lo`` (feasible, and no more than that above an infeasible duration),
        s; and the trials made (<= 100).

    Examples
    --------
    >>> zero = normalized_peaks(0.3, 0.4)                      # one impulse: eq 14
    >>> t, _ = shortest_shaped_duration([0.3], [0.4], [1.0], [[1.0], [1.0], [1.0]],
    ...                                 [1.0], [0.0], (0.0, 10.0), 10.0)
    >>> bool(abs(t - duration_from_peaks(zero, 1.0, 1.0, 1.0, 1.0)) < 1e-11)
    True
    """
    mt, mp, dist = _flat(m_t), _flat(m_p), np.abs(_flat(distance))
    lim = np.ascontiguousarray(np.asarray(limits, dtype=np.float64).reshape(3, -1).T)
    known = np.ascontiguousarray(normalized_peaks(mt, mp).T)
    return _ckernel.shortest_shaped(
        mt, mp, dist, lim, known, _flat(amplitudes), _flat(times), bool(refine),
        float(bracket[0]), float(bracket[1]), float(first),
    )  # fmt: skip


def shaped_objective(
    distance: float,
    limits: ArrayLike,
    amplitudes: ArrayLike,
    times: ArrayLike,
    bounds: tuple[tuple[float, float], tuple[float, float]],
) -> _ckernel.ShapedObjective:
    """The shaped planner's objective for one joint, a callable of a shape ``x`` (2,).

    ``objective(x)`` clips ``x`` to ``bounds`` (``(M_T_BOUNDS, M_P_BOUNDS)``) and
    returns the shortest unshaped duration (s) whose fast shaped peaks
    (:func:`unit_shaped_peaks`, ``refine=False``) fit ``limits`` (3,), searched by
    :func:`shortest_shaped_duration` in ``(0, T_14]`` (``T_14`` the shape's eq-14
    duration) from the smaller of ``T_14`` and the previous call's answer
    (neighbouring shapes have nearly the same one). Its attributes ``calls`` and
    ``trials`` count the calls and the search's trials.

    ``objective.minimize(x0, xatol, fatol, maxiter)`` minimizes it by Nelder-Mead
    from ``x0`` (2,), step for step as ``scipy.optimize.minimize(objective, x0,
    method="Nelder-Mead", options={"xatol": xatol, "fatol": fatol, "maxiter":
    maxiter})`` does (the tests compare the two), in C: it returns the best shape
    ``(m_t, m_p)`` (unclipped), its value (s) and the iterations.

    Examples
    --------
    >>> f = shaped_objective(1.0, [1.0, 1.0, 1.0], [1.0], [0.0], ((0.0, 0.75), (0.0, 1.5)))
    >>> bool(abs(f(np.array([0.3, 0.4]))
    ...          - duration_from_peaks(normalized_peaks(0.3, 0.4), 1.0, 1.0, 1.0, 1.0)) < 1e-11)
    True
    """
    (t_lo, t_hi), (p_lo, p_hi) = bounds
    return _ckernel.ShapedObjective(
        float(distance), _flat(limits), _flat(amplitudes), _flat(times),
        np.array([t_lo, t_hi, p_lo, p_hi], dtype=np.float64),
    )  # fmt: skip


def _broadcast(
    peaks: ArrayLike, *columns: ArrayLike
) -> tuple[FloatArray, list[FloatArray], tuple[int, ...]]:
    """Peaks (3, n) and columns (n,), contiguous, broadcast together; and the shape."""
    s = np.asarray(peaks, dtype=np.float64)
    arrays = np.broadcast_arrays(*(np.asarray(x, dtype=np.float64) for x in columns), s[0])
    shape = arrays[0].shape
    # Each S_r broadcasts against the distances like the limits do.
    lead = (1,) * (len(shape) - (s.ndim - 1))
    s = s.reshape((3,) + lead + s.shape[1:])
    flat_peaks = np.ascontiguousarray(np.broadcast_to(s, (3,) + shape).reshape(3, -1))
    return flat_peaks, [_flat(x) for x in arrays[:-1]], shape


def limit_terms(
    peaks: ArrayLike,
    distance: ArrayLike,
    max_velocity: ArrayLike,
    max_acceleration: ArrayLike,
    max_jerk: ArrayLike,
) -> FloatArray:
    r"""The three terms of eq 14, :math:`(|D| S_1/v, \sqrt{|D| S_2/a}, \sqrt[3]{|D| S_3/j})`.

    Parameters
    ----------
    peaks : array_like, shape (3, ...)
        ``S_1, S_2, S_3`` (dimensionless).
    distance : array_like, shape (...)
        Displacement ``D`` (position units); its sign does not matter.
    max_velocity, max_acceleration, max_jerk : array_like, shape (...)
        Limits, units/s, units/s², units/s³, all ``> 0``.

    Returns
    -------
    ndarray, shape (3, ...)
        Seconds; the largest times :data:`DURATION_ROUND_UP` is
        :func:`duration_from_peaks`, to the bit.

    Examples
    --------
    >>> limit_terms([1.5, 6.0, 48.0], 2.0, 3.0, 12.0, 96.0).tolist()
    [1.0, 1.0, 1.0]
    """
    flat_peaks, (d, v, a, j), shape = _broadcast(
        peaks, distance, max_velocity, max_acceleration, max_jerk
    )
    out = np.empty((3, d.size))
    _ckernel.limit_terms(flat_peaks, d, v, a, j, out)
    return out.reshape((3,) + shape)


def duration_from_peaks(
    peaks: ArrayLike,
    distance: ArrayLike,
    max_velocity: ArrayLike,
    max_acceleration: ArrayLike,
    max_jerk: ArrayLike,
) -> FloatArray:
    r"""Minimal feasible duration of a shape under velocity, acceleration, jerk limits (eq 14).

    .. math::
        T = \max\left(\frac{|D| S_1}{v_{max}},\ \sqrt{\frac{|D| S_2}{a_{max}}},\
        \sqrt[3]{\frac{|D| S_3}{j_{max}}}\right) \cdot (1 + 10^{-14})

    The cube root is the kernel's own (:func:`cbrt`), exact under scaling by powers
    of 8; the compiled solver computes its durations with the same C routine.

    Parameters
    ----------
    peaks : array_like, shape (3, ...)
        ``S_1, S_2, S_3`` from :func:`normalized_peaks`.
    distance : array_like, shape (...)
        Displacement ``D`` (position units); its sign does not matter.
    max_velocity, max_acceleration, max_jerk : array_like, shape (...)
        Limits, units/s, units/s², units/s³, all ``> 0``.

    Returns
    -------
    ndarray, shape (...)
        Duration, s; ``0`` where ``D == 0``. Rounded up by a relative ``1e-14`` so
        that the peaks recomputed from it stay within the limits exactly.

    Examples
    --------
    >>> round(float(duration_from_peaks([1.5, 6.0, 48.0], 2.0, 3.0, 12.0, 96.0)), 12)
    1.0
    """
    flat_peaks, (d, v, a, j), shape = _broadcast(
        peaks, distance, max_velocity, max_acceleration, max_jerk
    )
    out = np.empty(d.size)
    _ckernel.durations(flat_peaks, d, v, a, j, out)
    return out.reshape(shape)


def cbrt(x: ArrayLike) -> FloatArray:
    """The kernel's cube root: faithful, deterministic, exact under scaling by 8.

    Parameters
    ----------
    x : array_like, shape (...)

    Returns
    -------
    ndarray, shape (...)

    Examples
    --------
    >>> cbrt([27.0, -8.0, 0.0]).tolist()
    [3.0, -2.0, 0.0]
    """
    arr = np.asarray(x, dtype=np.float64)
    out = np.empty(arr.size)
    _ckernel.cbrt(_flat(arr), out)
    return out.reshape(arr.shape)
