"""The pieces of eq 14: each term at one local maximum in time, to second order in the shape.

The duration of a shape is the largest of a few smooth pieces (a term of eq 14
evaluated at one local maximum of :math:`|s^{(r)}|`); the search linearizes them
and takes Newton steps on them. Their values, gradients (envelope theorem) and
Hessians (a six-point stencil, the moving maximum included) are computed here.
"""

from __future__ import annotations

import numpy as np

from beztraj import bezier_profile
from beztraj._types import FloatArray, IntArray

__all__ = [
    "LOWER",
    "UPPER",
    "EXPONENTS",
    "shape_costs",
    "evaluate_pieces",
    "piece_hessians",
    "pad_pieces",
]

LOWER = np.array([bezier_profile.M_T_BOUNDS[0], bezier_profile.M_P_BOUNDS[0]])

UPPER = np.array([bezier_profile.M_T_BOUNDS[1], bezier_profile.M_P_BOUNDS[1]])

EXPONENTS = np.array([1.0, 0.5, 1.0 / 3.0])

#: Step of the central difference of a piece in the shape parameters; the
#: gradient error is ~ h^2 * (third derivative) + eps / h ~ 1e-10 relative.
FD_STEP = 1e-6

#: Steps of the second-order stencil of a piece (:func:`piece_hessians`): ``m_t``
#: by a central second difference (error ~ a^2 f^(4) / 12 + eps |f| / a^2 ~ 1e-8
#: relative); at a fixed time every piece is linear in ``m_p`` (the path's control
#: points are, eq 13), so its ``m_p`` differences are exact for any step.
HESS_STEP_T = 1e-4

HESS_STEP_P = 1e-2

#: Highest derivative order that is a piece (jerk); its stencil needs two more.
MAX_PIECE_ORDER = 3


def shape_costs(peaks: FloatArray, coeffs: FloatArray) -> FloatArray:
    r"""The three terms of eq 14, :math:`(c_1 S_1, c_2 S_2^{1/2}, c_3 S_3^{1/3})`.

    Parameters
    ----------
    peaks : ndarray, shape (3, ...)
        ``S_1, S_2, S_3`` (dimensionless).
    coeffs : ndarray, shape (3, ...)
        ``c_1, c_2, c_3 >= 0`` (s, when they are :math:`|D|/v`,
        :math:`\sqrt{|D|/a}`, :math:`\sqrt[3]{|D|/j}`).

    Returns
    -------
    ndarray, shape (3, ...)
        The terms, in the unit of ``coeffs``; their maximum is the duration.

    Examples
    --------
    >>> shape_costs(np.array([2.0, 9.0, 27.0]), np.array([1.0, 1.0, 1.0])).tolist()
    [2.0, 3.0, 3.0]
    """
    out: FloatArray = np.stack(
        [coeffs[0] * peaks[0], coeffs[1] * np.sqrt(peaks[1]), coeffs[2] * np.cbrt(peaks[2])]
    )
    return out


def evaluate_pieces(
    x: FloatArray, coeffs: FloatArray
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray]:
    """Certified cost and its smooth pieces, to second order, at shapes ``x`` (K, 2).

    Returns
    -------
    cost : ndarray, shape (K,)
        Certified duration (max of the three terms).
    peaks : ndarray, shape (3, K)
        Certified ``S_1, S_2, S_3``.
    value : ndarray, shape (K, P)
        Value of each piece (a term evaluated at one local maximum), ``-inf``
        padding.
    grad : ndarray, shape (K, P, 2)
        Its gradient in ``(m_t, m_p)``.
    hess : ndarray, shape (K, P, 2, 2)
        Its Hessian (:func:`piece_hessians`, through the term's power).
    """
    k = x.shape[0]
    lm = bezier_profile.peaks_and_maxima(x[:, 0], x[:, 1])
    cost = shape_costs(lm.peaks, coeffs).max(axis=0)
    s, o, t = lm.shape_index, lm.order, lm.t_r
    # Envelope theorem: d|s^(r)(t*)|/dx = sign * ds^(r)/dx at the fixed t*.
    h = FD_STEP
    mt = np.concatenate([x[s, 0] + h, x[s, 0] - h, x[s, 0], x[s, 0]])
    mp = np.concatenate([x[s, 1], x[s, 1], x[s, 1] + h, x[s, 1] - h])
    d = bezier_profile.shape_derivatives(mt, mp, np.tile(t, 4), max_order=3)
    at = d[np.tile(o, 4), np.arange(mt.size)].reshape(4, -1)
    sign = np.sign(at[0] + at[1])
    dval = np.stack([at[0] - at[1], at[2] - at[3]], axis=-1) * (sign / (2.0 * h))[:, None]
    hval = piece_hessians(x[s, 0], x[s, 1], t, o, sign)
    # Through the term's power: d(c S^e) = c e S^(e - 1) dS, and
    # d2(c S^e) = c e S^(e - 1) d2S + c e (e - 1) S^(e - 2) dS dS^T.
    e = EXPONENTS[o - 1]
    c = coeffs[o - 1, s]
    val = c * lm.value**e
    positive = lm.value > 0.0
    with np.errstate(divide="ignore", invalid="ignore"):
        scale = np.where(positive, c * e * lm.value ** (e - 1.0), 0.0)
        scale2 = np.where(positive, c * e * (e - 1.0) * lm.value ** (e - 2.0), 0.0)
    outer = dval[:, :, None] * dval[:, None, :]
    hval = hval * scale[:, None, None] + outer * scale2[:, None, None]
    # Pad into (K, P): stable sort by shape keeps each shape's pieces together.
    order = np.argsort(s, kind="stable")
    counts = np.bincount(s, minlength=k)
    p = max(int(counts.max()) if counts.size else 0, 1)
    slot = np.arange(s.size) - np.repeat(np.cumsum(counts) - counts, counts)
    value = np.full((k, p), -np.inf)
    grad = np.zeros((k, p, 2))
    hess = np.zeros((k, p, 2, 2))
    value[s[order], slot] = val[order]
    grad[s[order], slot] = dval[order] * scale[order, None]
    hess[s[order], slot] = hval[order]
    return cost, lm.peaks, value, grad, hess


def piece_hessians(
    m_t: FloatArray, m_p: FloatArray, t: FloatArray, order: IntArray, sign: FloatArray
) -> FloatArray:
    r"""Hessians in ``(m_t, m_p)`` of pieces :math:`\phi(x) = \max_t \sigma s^{(r)}(t; x)`.

    The pieces are the local maxima behind the peaks :math:`S_r` of eq 14. With
    :math:`f = \sigma s^{(r)}` (eq 11) at its local maximum :math:`t^*(x)` in time,
    :math:`\nabla^2 \phi = f_{xx} - f_{xt} f_{tx} / f_{tt}`: the maximum moves with
    the shape (implicit differentiation of :math:`f_t(t^*(x), x) = 0`). All of it is
    read from one kernel call on a six-point stencil around each piece.

    Parameters
    ----------
    m_t, m_p, t, sign : ndarray, shape (M,)
        Shape, time of the local maximum and sign of :math:`s^{(r)}` there.
    order : ndarray of int, shape (M,)
        ``r`` in ``{1, 2, 3}``.

    Returns
    -------
    ndarray, shape (M, 2, 2)
        Dimensionless, like the peaks.
    """
    a, b = HESS_STEP_T, HESS_STEP_P
    m = order.size
    mt = np.concatenate([m_t, m_t + a, m_t - a, m_t, m_t + a, m_t - a])
    mp = np.concatenate([m_p, m_p, m_p, m_p + b, m_p + b, m_p + b])
    d = bezier_profile.shape_derivatives(mt, mp, np.tile(t, 6), max_order=MAX_PIECE_ORDER + 2)
    cols = np.arange(6 * m)
    sign6 = np.tile(sign, 6)
    f = (sign6 * d[np.tile(order, 6), cols]).reshape(6, m)
    g = (sign6 * d[np.tile(order + 1, 6), cols]).reshape(6, m)  # f_t on the stencil
    f_tt = sign * d[order + 2, np.arange(m)]
    hess = np.zeros((m, 2, 2))
    hess[:, 0, 0] = (f[1] - 2.0 * f[0] + f[2]) / a**2
    hess[:, 0, 1] = hess[:, 1, 0] = ((f[4] - f[1]) - (f[5] - f[2])) / (2.0 * a * b)
    f_tx = np.stack([(g[1] - g[2]) / (2.0 * a), (g[3] - g[0]) / b], axis=-1)
    with np.errstate(divide="ignore"):
        inverse = np.where(f_tt < 0.0, 1.0 / f_tt, 0.0)  # 0: not a strict maximum in t
    out: FloatArray = hess - f_tx[:, :, None] * f_tx[:, None, :] * inverse[:, None, None]
    return out


def pad_pieces(
    value: FloatArray, grad: FloatArray, hess: FloatArray, width: int
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Pad pieces to ``width`` columns (``-inf`` values, zero derivatives)."""
    extra = width - value.shape[1]
    if extra == 0:
        return value, grad, hess
    k = value.shape[0]
    return (
        np.concatenate([value, np.full((k, extra), -np.inf)], axis=1),
        np.concatenate([grad, np.zeros((k, extra, 2))], axis=1),
        np.concatenate([hess, np.zeros((k, extra, 2, 2))], axis=1),
    )
