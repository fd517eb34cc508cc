r"""The paper's two-parameter motion shape, its derivatives and its certified peaks.

For one joint the normalized position is :math:`s(u(t_r))` with :math:`t_r = t/T`:

* the path :math:`s(u)` is the 10th-order Bezier curve with control points
  ``[0, 0, 0, 0, m_p, 0.5, 1 - m_p, 1, 1, 1, 1]`` (Han et al. 2026, eq 6, 12, 13);
* the time law :math:`u(t_r)` is the 4th-order Bezier curve with control points
  ``[0, m_t, 0.5, 1 - m_t, 1]`` (eq 8, 9);
* the time derivatives follow from the chain rule (eq 11), generalized here to any
  order by Faa di Bruno's formula;
* the peaks :math:`S_1, S_2, S_3` of :math:`|s'|, |s''|, |s'''|` at :math:`T = 1` fix
  the minimal duration of a move (eq 14).

The parameter box is ``m_t in [0, 0.75]``, ``m_p in [0, 1.5]``. The paper allows
``0 <= m_t <= 1``, but :math:`u'(1/2) = 1.5 - 2 m_t`, so the time law runs backwards
for ``m_t > 0.75``; the path is monotone for ``m_p in [0, 1.5]`` as the paper says.

Both curves are point-symmetric about their middle, so :math:`s(1 - t) = 1 - s(t)`:
velocity and jerk are even about :math:`t = 1/2`, acceleration is odd, and every
:math:`|s^{(r)}|` takes its supremum on :math:`[0, 1/2]`. The peak search uses this.
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from beztraj import bezier
from beztraj._types import FloatArray

__all__ = [
    "M_T_BOUNDS",
    "M_P_BOUNDS",
    "path_control_points",
    "time_control_points",
    "shape_derivatives",
    "normalized_peaks",
    "peaks_and_maxima",
    "LocalMaxima",
]


#: Bounds of the time-law parameter ``m_t``: ``u(t_r)`` is monotone exactly here.
M_T_BOUNDS: tuple[float, float] = (0.0, 0.75)
#: Bounds of the path parameter ``m_p``: ``s(u)`` is monotone exactly here (eq 13).
M_P_BOUNDS: tuple[float, float] = (0.0, 1.5)

_PATH_DEGREE = 10
_TIME_DEGREE = 4
#: Highest time derivative the kernels produce: jerk (3) plus two more for the
#: Newton refinement of the jerk peak.
_MAX_ORDER = 5
#: Cells of the bracketing grid on ``t_r in [0, 1/2]``. Checked against an
#: independent root-finding oracle over the whole parameter box in the tests.
_GRID_CELLS = 32
#: Safeguarded Newton steps per bracket at most; each bracket stops once its
#: Newton step or its bracket is below ``_STEP_TOL`` (bisection alone gets a cell
#: of width 1/64 there in 24 steps). Typical brackets converge in 2-4 steps.
_MAX_REFINE_STEPS = 40
#: Convergence in t_r: a maximum located to 1e-9 has a value error of order
#: ``|f''| 1e-18``, far below the 1e-12 relative the peaks are certified to.
_STEP_TOL = 1e-9
#: The Newton start stays this fraction of the cell away from its ends.
_START_MARGIN = 0.05


def path_control_points(m_p: ArrayLike) -> FloatArray:
    """Normalized path control points (eq 12, 13).

    Parameters
    ----------
    m_p : array_like, shape (...)
        Path shape parameter, dimensionless.

    Returns
    -------
    ndarray, shape (..., 11)
        ``[0, 0, 0, 0, m_p, 0.5, 1 - m_p, 1, 1, 1, 1]``.

    Examples
    --------
    >>> path_control_points(0.25).tolist()
    [0.0, 0.0, 0.0, 0.0, 0.25, 0.5, 0.75, 1.0, 1.0, 1.0, 1.0]
    """
    m_p = np.asarray(m_p, dtype=np.float64)[..., None]
    return _PATH_BASE + m_p * _PATH_SLOPE


def time_control_points(m_t: ArrayLike) -> FloatArray:
    """Normalized time-law control points ``W`` (eq 9).

    Parameters
    ----------
    m_t : array_like, shape (...)
        Time-law shape parameter, dimensionless.

    Returns
    -------
    ndarray, shape (..., 5)
        ``[0, m_t, 0.5, 1 - m_t, 1]``.

    Examples
    --------
    >>> time_control_points(0.25).tolist()
    [0.0, 0.25, 0.5, 0.75, 1.0]
    """
    m_t = np.asarray(m_t, dtype=np.float64)[..., None]
    return _TIME_BASE + m_t * _TIME_SLOPE


_PATH_BASE = np.array([0, 0, 0, 0, 0, 0.5, 1, 1, 1, 1, 1], dtype=np.float64)
_PATH_SLOPE = np.array([0, 0, 0, 0, 1, 0, -1, 0, 0, 0, 0], dtype=np.float64)
_TIME_BASE = np.array([0, 0, 0.5, 1, 1], dtype=np.float64)
_TIME_SLOPE = np.array([0, 1, 0, -1, 0], dtype=np.float64)


@functools.cache
def _derivative_table(base: tuple[float, ...], slope: tuple[float, ...]) -> FloatArray:
    """Control points of derivatives ``0.._MAX_ORDER`` of the family ``base + m * slope``.

    Every hodograph is degree-elevated back to the curve's degree, so one Bernstein
    basis evaluation and one matrix product give all derivatives at once.

    Returns
    -------
    ndarray, shape (2 * (_MAX_ORDER + 1), n + 1)
        Row ``r`` holds the base's r-th derivative, row ``_MAX_ORDER + 1 + r`` the
        slope's.
    """
    degree = len(base) - 1
    rows = []
    for curve in (base, slope):
        for r in range(_MAX_ORDER + 1):
            if r <= degree:
                rows.append(bezier.elevate(bezier.hodograph(curve, r), degree))
            else:
                rows.append(np.zeros(degree + 1))
    table = np.stack(rows)
    table.setflags(write=False)
    return table


def _time_table() -> FloatArray:
    return _derivative_table(tuple(_TIME_BASE.tolist()), tuple(_TIME_SLOPE.tolist()))


def _path_table() -> FloatArray:
    return _derivative_table(tuple(_PATH_BASE.tolist()), tuple(_PATH_SLOPE.tolist()))


def _family(both: FloatArray, m: FloatArray) -> FloatArray:
    """Split ``[base derivatives; slope derivatives]`` rows and combine with ``m``."""
    r = _MAX_ORDER + 1
    out: FloatArray = both[:r] + m * both[r:]
    return out


def _flat_derivatives(
    m_t: FloatArray, m_p: FloatArray, t_r: FloatArray, max_order: int
) -> FloatArray:
    """:func:`shape_derivatives` on flat arrays of shape (N,); returns (max_order + 1, N)."""
    inner = _family(_time_table() @ bezier.bernstein_rows(_TIME_DEGREE, t_r), m_t)
    return _compose(inner, m_p, max_order)


def _compose(inner: FloatArray, m_p: FloatArray, max_order: int) -> FloatArray:
    """Evaluate the path at ``u = inner[0]`` and chain its derivatives with ``inner``."""
    outer = _family(_path_table() @ bezier.bernstein_rows(_PATH_DEGREE, inner[0]), m_p)
    return _faa_di_bruno(outer, inner, max_order)


def _faa_di_bruno(outer: FloatArray, inner: FloatArray, max_order: int) -> FloatArray:
    r"""Time derivatives of :math:`s(u(t))` from those of ``s`` (in u) and ``u`` (in t).

    Orders 1 to 3 are eq 11 of the paper; orders 4 and 5 continue the same chain
    rule (Faa di Bruno / Bell polynomials).

    Parameters
    ----------
    outer : ndarray, shape (R + 1, ...)
        ``s, s_u, s_uu, ...`` evaluated at ``u(t)``.
    inner : ndarray, shape (R + 1, ...)
        ``u, u_t, u_tt, ...``.
    max_order : int
        Highest order wanted, ``<= 5``.

    Returns
    -------
    ndarray, shape (max_order + 1, ...)
    """
    s0, s1, s2, s3, s4, s5 = outer
    _, u1, u2, u3, u4, u5 = inner
    out = np.empty((max_order + 1,) + s0.shape)
    out[0] = s0
    if max_order >= 1:
        out[1] = s1 * u1
    if max_order >= 2:
        # Powers and products shared by the orders (this kernel runs in every APSO
        # iteration, so each saved array operation counts).
        u1_2 = u1 * u1
        out[2] = s2 * u1_2 + s1 * u2
    if max_order >= 3:
        u1_3 = u1_2 * u1
        u1u2 = u1 * u2
        out[3] = s3 * u1_3 + 3.0 * s2 * u1u2 + s1 * u3
    if max_order >= 4:
        u2_2 = u2 * u2
        out[4] = s4 * (u1_2 * u1_2) + 6.0 * s3 * (u1_2 * u2) + s2 * (4.0 * u1 * u3 + 3.0 * u2_2)
        out[4] += s1 * u4
    if max_order >= 5:
        out[5] = (
            s5 * (u1_3 * u1_2)
            + 10.0 * s4 * (u1_3 * u2)
            + s3 * (10.0 * u1_2 * u3 + 15.0 * u1u2 * u2)
            + s2 * (5.0 * u1 * u4 + 10.0 * u2 * u3)
            + s1 * u5
        )
    return out


def shape_derivatives(
    m_t: ArrayLike, m_p: ArrayLike, t_r: ArrayLike, max_order: int = 3
) -> FloatArray:
    r"""Normalized position and its time derivatives at :math:`T = 1` (eq 8-11).

    Parameters
    ----------
    m_t, m_p : array_like
        Shape parameters, dimensionless; broadcast against ``t_r``.
    t_r : array_like
        Normalized time :math:`t / T` in ``[0, 1]``.
    max_order : int
        Highest derivative, ``0 <= max_order <= 5``.

    Returns
    -------
    ndarray, shape (max_order + 1, ...)
        ``out[0] = s``, ``out[1] = ds/dt_r``, ``out[2] = d^2 s/dt_r^2``, ... For a
        move of displacement ``D`` and duration ``T`` the joint's r-th derivative is
        ``D * out[r] / T**r`` (eq 11).

    Examples
    --------
    >>> d = shape_derivatives(0.3, 0.5, [0.0, 0.5, 1.0])
    >>> d[0].tolist()                  # starts at 0, passes 1/2, ends at 1
    [0.0, 0.5, 1.0]
    >>> bool(abs(d[1:, [0, 2]]).max() == 0.0)   # rest at both ends (eq 12)
    True
    """
    m_t, m_p, t_r = np.broadcast_arrays(
        np.asarray(m_t, dtype=np.float64),
        np.asarray(m_p, dtype=np.float64),
        np.asarray(t_r, dtype=np.float64),
    )
    flat = _flat_derivatives(m_t.ravel(), m_p.ravel(), t_r.ravel(), max_order)
    return flat.reshape((max_order + 1,) + t_r.shape)


@functools.cache
def _grid_time_law() -> tuple[FloatArray, FloatArray]:
    """The bracketing grid on ``[0, 1/2]`` and the time law's derivative rows on it."""
    grid = np.linspace(0.0, 0.5, _GRID_CELLS + 1)
    rows = _time_table() @ bezier.bernstein_rows(_TIME_DEGREE, grid)
    grid.setflags(write=False)
    rows.setflags(write=False)
    return grid, rows


def normalized_peaks(m_t: ArrayLike, m_p: ArrayLike) -> FloatArray:
    r"""Certified suprema :math:`S_1, S_2, S_3` of :math:`|s'|, |s''|, |s'''|` over ``[0, 1]``.

    These are the peaks of eq 14 at :math:`T = 1`. They are found, not sampled: a
    grid of ``_GRID_CELLS`` cells on ``[0, 1/2]`` (enough, by symmetry) brackets
    every local maximum of :math:`|s^{(r)}|` by a sign change of its derivative,
    and each bracket is refined by safeguarded Newton steps on
    :math:`s^{(r+1)} = 0` to machine precision. The supremum is the largest of the
    refined maxima and the grid values.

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
    >>> S = normalized_peaks(0.0, 0.5)
    >>> [round(float(x), 6) for x in S]
    [2.460938, 12.922832, 105.248939]
    """
    m_t, m_p = np.broadcast_arrays(
        np.asarray(m_t, dtype=np.float64), np.asarray(m_p, dtype=np.float64)
    )
    peaks = peaks_and_maxima(m_t.ravel(), m_p.ravel()).peaks
    out: FloatArray = peaks.reshape((3,) + m_t.shape)
    return out


class LocalMaxima(NamedTuple):
    """Output of :func:`peaks_and_maxima`: the peaks and where they are attained.

    Attributes
    ----------
    peaks : ndarray, shape (3, P)
        Certified ``S_1, S_2, S_3`` of each shape, as :func:`normalized_peaks`.
    order : ndarray of int, shape (M,)
        Derivative order ``r`` in ``{1, 2, 3}`` of each local maximum. The first
        ``3 P`` entries are the largest grid value of each order and shape, the
        rest the refined maxima of every bracket.
    shape_index : ndarray of int, shape (M,)
        Which of the P shapes it belongs to.
    t_r : ndarray, shape (M,)
        Normalized time in ``[0, 1/2]`` where ``|s^(r)|`` is largest in its bracket.
    value : ndarray, shape (M,)
        ``|s^(r)(t_r)|`` there (dimensionless, at ``T = 1``).
    """

    peaks: FloatArray
    order: NDArray[np.intp]
    shape_index: NDArray[np.intp]
    t_r: FloatArray
    value: FloatArray


def peaks_and_maxima(m_t: FloatArray, m_p: FloatArray) -> LocalMaxima:
    """Certified peaks of flat shapes, with every refined local maximum behind them.

    The one peak search of this module (see :func:`normalized_peaks`); the exact
    solver uses the local maxima as the smooth pieces of the non-smooth peaks.

    Parameters
    ----------
    m_t, m_p : ndarray, shape (P,)
        Shape parameters, inside their bounds.

    Returns
    -------
    LocalMaxima
        ``peaks`` of shape (3, P) and the refined maxima, shape (M,) each.

    Examples
    --------
    >>> lm = peaks_and_maxima(np.array([0.0]), np.array([0.5]))
    >>> bool(np.all(lm.value <= lm.peaks[lm.order - 1, lm.shape_index]))
    True
    """
    n_shapes = m_t.size
    grid, time_rows = _grid_time_law()
    n_grid = grid.size
    # Time law on the grid for every shape: (R + 1, P * G), shape-major.
    r = _MAX_ORDER + 1
    inner = (time_rows[:r, None, :] + m_t[None, :, None] * time_rows[r:, None, :]).reshape(r, -1)
    d = _compose(inner, np.repeat(m_p, n_grid), max_order=4).reshape(5, n_shapes, n_grid)
    peaks = np.abs(d[1:4]).max(axis=2)  # grid values, (3, P)
    # Brackets of local maxima of |s^(r)|: its slope goes from > 0 to <= 0.
    slope_of_abs = np.where(d[1:4] < 0.0, -d[2:5], d[2:5])
    order, shape_index, cell = np.nonzero(
        (slope_of_abs[..., :-1] > 0.0) & (slope_of_abs[..., 1:] <= 0.0)
    )
    # The grid's own maximum is a piece too: at t = 1/2 the slope vanishes by
    # symmetry, and there no sign change brackets it.
    at = np.abs(d[1:4]).argmax(axis=2)  # (3, P)
    grid_order = np.repeat(np.arange(3), n_shapes)
    grid_shape = np.tile(np.arange(n_shapes), 3)
    grid_t = grid[at.ravel()]
    grid_value = peaks.ravel().copy()
    t_best = np.empty(0)
    refined = np.empty(0)
    if shape_index.size:
        lo, hi = grid[cell], grid[cell + 1]
        slope_lo = slope_of_abs[order, shape_index, cell]
        slope_hi = slope_of_abs[order, shape_index, cell + 1]
        # Secant estimate of the slope's zero: a close start for Newton, kept off
        # the bracket's ends. (At t = 1/2 the slopes of |s^(1)| and |s^(3)| vanish
        # by symmetry, so there the secant lands on the end even when the maximum
        # is inside the cell.)
        secant = slope_lo / (slope_lo - slope_hi)
        start = lo + (hi - lo) * np.clip(secant, _START_MARGIN, 1.0 - _START_MARGIN)
        refined, t_best = _refine_maxima(
            m_t[shape_index], m_p[shape_index], lo, hi, start, order + 1
        )
        np.maximum.at(peaks, (order, shape_index), refined)
    return LocalMaxima(
        peaks,
        np.concatenate([grid_order, order]) + 1,
        np.concatenate([grid_shape, shape_index]),
        np.concatenate([grid_t, t_best]),
        np.concatenate([grid_value, refined]),
    )


def _refine_maxima(
    m_t: FloatArray,
    m_p: FloatArray,
    lo: FloatArray,
    hi: FloatArray,
    start: FloatArray,
    order: NDArray[np.intp],
) -> tuple[FloatArray, FloatArray]:
    """:func:`refine_maxima` of the shapes ``(m_t, m_p)``, all shape (M,)."""

    def evaluate(x: FloatArray, max_order: int) -> FloatArray:
        return _flat_derivatives(m_t, m_p, x, max_order)

    return refine_maxima(evaluate, lo, hi, start, order)


def refine_maxima(
    evaluate: Callable[[FloatArray, int], FloatArray],
    lo: FloatArray,
    hi: FloatArray,
    start: FloatArray,
    order: NDArray[np.intp],
) -> tuple[FloatArray, FloatArray]:
    """Refine local maxima of ``|f^(order)|`` bracketed in ``[lo, hi]``; all shape (M,).

    ``evaluate(x, k)`` returns ``f, f', ..., f^(k)`` at the points ``x`` (shape
    (M,)), shape ``(k + 1, M)``: the normalized shape (:func:`_refine_maxima`) or any
    other smooth function, such as a shaped motion (:mod:`beztraj.shaping`).

    On entry the derivative of ``|f^(order)|`` is ``> 0`` at ``lo`` and ``<= 0`` at
    ``hi``, and ``start`` lies in the bracket. Each step takes a Newton step on
    ``f^(order+1) = 0`` and falls back to bisection when the step leaves the
    bracket, so the bracket always holds a maximum. Returns the largest
    ``|f^(order)|`` met and the time where it was met, both shape (M,): every
    value is attained, so the result never exceeds the true supremum.
    """
    cols = np.arange(order.size)
    best = np.zeros(order.size)
    where = start.copy()
    x = start.copy()
    active = np.ones(order.size, dtype=bool)  # brackets not yet converged
    for _ in range(_MAX_REFINE_STEPS):
        # Every bracket is evaluated at every step, converged or not: the arrays
        # keep one length, so each value's rounding does not depend on which other
        # brackets (or shapes) share the call.
        d = evaluate(x, _MAX_ORDER)
        f = d[order, cols]
        better = np.abs(f) > best
        where = np.where(better, x, where)
        np.maximum(best, np.abs(f), out=best)
        sign = np.where(f < 0.0, -1.0, 1.0)
        g = sign * d[order + 1, cols]
        dg = sign * d[order + 2, cols]
        rising = g > 0.0
        lo = np.where(active & rising, x, lo)
        hi = np.where(active & ~rising, x, hi)
        with np.errstate(divide="ignore", invalid="ignore"):
            newton = g / dg
        step = x - newton
        # Newton is trusted where |s^(order)| is concave; a step past the bracket
        # is clipped to its end (a maximum *at* the end, t = 1/2 for velocity and
        # jerk, then converges quadratically too), and a second push out of the
        # same end falls back to bisection, so the bracket keeps shrinking.
        trusted = (dg < 0.0) & np.isfinite(step)
        clipped = np.clip(step, lo, hi)
        stalled = (clipped == x) & (step != x)
        take = trusted & ~stalled
        x = np.where(active, np.where(take, clipped, 0.5 * (lo + hi)), x)
        # Done when the accepted Newton step is tiny (quadratic convergence: the
        # next error is far smaller still) or the bracket itself is.
        active &= ~((take & (np.abs(newton) <= _STEP_TOL)) | (hi - lo <= _STEP_TOL))
        if not active.any():
            break
    f = np.abs(evaluate(x, 3)[order, cols])
    where = np.where(f > best, x, where)
    np.maximum(best, f, out=best)
    return best, where
