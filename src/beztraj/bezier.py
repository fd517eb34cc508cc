r"""Bernstein-basis kernels: basis, hodographs, evaluation of curves and their derivatives.

Pure, vectorized array-in/array-out functions (Han et al. 2026, eq 1-5). Everything
stays in the Bernstein basis: the paper's monomial matrix (eq 7) is never used (it
also has a sign error in its ``u^6`` row, see the README's errata).

A Bezier curve of degree ``n`` with control points ``P_0..P_n`` is

.. math:: \theta(u) = \sum_{i=0}^{n} \binom{n}{i} u^i (1-u)^{n-i} P_i,\quad u\in[0,1].

Its ``r``-th derivative is a Bezier curve of degree ``n - r`` whose control points
are the ``r``-th forward differences scaled by ``n!/(n-r)!`` (the hodograph).
"""

from __future__ import annotations

import functools
import math

import numpy as np
from numpy.typing import ArrayLike

from beztraj._types import FloatArray

__all__ = ["bernstein_basis", "bernstein_rows", "hodograph", "elevate", "evaluate", "derivatives"]


def bernstein_basis(degree: int, x: ArrayLike) -> FloatArray:
    r"""Bernstein basis polynomials :math:`b_{i,n}(x)` (eq 4) at ``x``.

    Parameters
    ----------
    degree : int
        Polynomial degree ``n >= 0``.
    x : array_like, shape (...)
        Parameter values, normally in ``[0, 1]``.

    Returns
    -------
    ndarray, shape (..., degree + 1)
        ``out[..., i] = C(n, i) x^i (1 - x)^(n - i)``.

    Examples
    --------
    >>> bernstein_basis(2, 0.5).tolist()
    [0.25, 0.5, 0.25]
    >>> round(float(bernstein_basis(10, 0.3).sum()), 12)  # partition of unity
    1.0
    """
    x = np.asarray(x, dtype=np.float64)
    out: FloatArray = np.moveaxis(bernstein_rows(degree, x.ravel()), 0, -1).reshape(
        x.shape + (degree + 1,)
    )
    return out


def bernstein_rows(degree: int, x: FloatArray) -> FloatArray:
    """Bernstein basis with the basis index first: the fast layout for many points.

    Parameters
    ----------
    degree : int
        Polynomial degree ``n``.
    x : ndarray, shape (N,)
        Parameter values.

    Returns
    -------
    ndarray, shape (degree + 1, N)
        ``out[i] = C(n, i) x^i (1 - x)^(n - i)``; each row is contiguous, and the
        powers come from running products rather than ``x ** i``.

    Examples
    --------
    >>> bernstein_rows(2, np.array([0.5])).tolist()
    [[0.25], [0.5], [0.25]]
    """
    rising = np.empty((degree + 1, x.size))
    falling = np.empty((degree + 1, x.size))
    rising[0] = 1.0
    falling[0] = 1.0
    y = 1.0 - x
    for i in range(degree):
        np.multiply(rising[i], x, out=rising[i + 1])
        np.multiply(falling[i], y, out=falling[i + 1])
    rising *= falling[::-1]
    rising *= _binomials(degree)[:, None]
    return rising


@functools.cache
def _binomials(degree: int) -> FloatArray:
    """Row ``degree`` of Pascal's triangle, exact in float64 for the degrees used here."""
    row: FloatArray = np.array([math.comb(degree, i) for i in range(degree + 1)], dtype=np.float64)
    row.setflags(write=False)
    return row


def hodograph(control: ArrayLike, order: int = 1) -> FloatArray:
    r"""Control points of the ``order``-th derivative curve.

    Parameters
    ----------
    control : array_like, shape (..., n + 1)
        Control points of a degree-``n`` curve (last axis).
    order : int
        Derivative order ``0 <= r <= n``.

    Returns
    -------
    ndarray, shape (..., n + 1 - order)
        :math:`\frac{n!}{(n-r)!}\,\Delta^r P_i`.

    Examples
    --------
    >>> hodograph([0.0, 0.0, 1.0], 1).tolist()
    [0.0, 2.0]
    """
    control = np.asarray(control, dtype=np.float64)
    n = control.shape[-1] - 1
    scale = float(np.prod(np.arange(n - order + 1, n + 1, dtype=np.float64)))
    return scale * np.diff(control, n=order, axis=-1)


def elevate(control: ArrayLike, degree: int) -> FloatArray:
    r"""Degree-elevate Bezier control points (the curve is unchanged).

    One step from degree ``m`` to ``m + 1`` is
    :math:`Q_i = \frac{i}{m+1} P_{i-1} + \left(1 - \frac{i}{m+1}\right) P_i`.

    Parameters
    ----------
    control : array_like, shape (..., m + 1)
        Control points of a degree-``m`` curve.
    degree : int
        Target degree, ``>= m``.

    Returns
    -------
    ndarray, shape (..., degree + 1)

    Examples
    --------
    >>> elevate([0.0, 1.0], 2).tolist()     # the line u as a quadratic
    [0.0, 0.5, 1.0]
    """
    out = np.asarray(control, dtype=np.float64)
    for m in range(out.shape[-1] - 1, degree):
        i = np.arange(1, m + 1) / (m + 1)
        inner = i * out[..., :-1] + (1.0 - i) * out[..., 1:]
        out = np.concatenate([out[..., :1], inner, out[..., -1:]], axis=-1)
    return out


def evaluate(control: ArrayLike, x: ArrayLike, order: int = 0) -> FloatArray:
    """Evaluate the ``order``-th derivative of Bezier curves.

    Parameters
    ----------
    control : array_like, shape (..., n + 1)
        Control points; leading axes index independent curves.
    x : array_like, shape (..., k)
        Parameters; leading axes broadcast against ``control``'s.
    order : int
        Derivative order (0 is the curve itself).

    Returns
    -------
    ndarray, shape (..., k)
        ``d^order theta / du^order`` at ``x``.

    Examples
    --------
    >>> evaluate([0.0, 0.5, 1.0], [0.0, 0.5, 1.0]).tolist()   # the identity curve
    [0.0, 0.5, 1.0]
    >>> evaluate([0.0, 0.0, 1.0], [0.25], order=1).tolist()    # d(u^2)/du
    [0.5]
    """
    h = hodograph(control, order)
    basis = bernstein_basis(h.shape[-1] - 1, x)
    out: FloatArray = np.einsum("...kj,...j->...k", basis, h)
    return out


def derivatives(control: ArrayLike, x: ArrayLike, max_order: int) -> FloatArray:
    """Evaluate a curve and its derivatives ``0..max_order`` at once.

    Parameters
    ----------
    control : array_like, shape (..., n + 1)
        Control points.
    x : array_like, shape (..., k)
        Parameters.
    max_order : int
        Highest derivative order; orders above ``n`` are identically zero.

    Returns
    -------
    ndarray, shape (max_order + 1, ..., k)
        ``out[r]`` is the ``r``-th derivative.

    Examples
    --------
    >>> derivatives([0.0, 0.0, 1.0], [0.5], 3)[:, 0].tolist()   # u^2 at u = 1/2
    [0.25, 1.0, 2.0, 0.0]
    """
    control = np.asarray(control, dtype=np.float64)
    n = control.shape[-1] - 1
    x = np.asarray(x, dtype=np.float64)
    rows = [
        evaluate(control, x, r)
        if r <= n
        else np.zeros(np.broadcast_shapes(control.shape[:-1] + (1,), x.shape))
        for r in range(max_order + 1)
    ]
    return np.stack(np.broadcast_arrays(*rows))
