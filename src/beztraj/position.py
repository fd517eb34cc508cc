r"""Correctly rounded positions of the Bezier motion: monotone and in range to the bit.

A joint of the paper's motion is at :math:`q(t) = q_0 + D\, s(u(t / T))` (eq 8-11)
with ``D = goal - start``. In exact arithmetic :math:`q` runs monotonically from
start to goal (``m_t in [0, 0.75]``, ``m_p in [0, 1.5]``). Plain floating-point
evaluation does not: rounding makes samples step back or pass the goal by an ulp.

This module returns, for every float time ``t``, **the float nearest to the exact**
:math:`q(t)` (``t / T``, ``D`` and the shape taken as the exact rationals their
floats are). Rounding to nearest is monotone, and start and goal are floats, so
the result never steps backwards and never leaves ``[min(start, goal),
max(start, goal)]``, for any set of times and any call order: a construction, not
a tolerance.

How: the position is evaluated in double-double arithmetic (about 106 bits) by
Horner's rule on the exact monomial coefficients of the time law (a cubic) and the
path (degree 10), on the half of the move nearer to its end point (by the point
symmetry :math:`s(u(1 - x)) = 1 - s(u(x))`), so small offsets from start or goal
keep their relative accuracy. A rigorous bound on the error (Higham's Horner bound
with a factor 2 to spare) decides whether the double-double value rounds to one
float whatever the error; when it does not (about once in 1e12 evaluations), the
position is computed exactly in rational arithmetic and rounded.
"""

from __future__ import annotations

import functools
from fractions import Fraction
from math import comb

import numpy as np

from beztraj._types import FloatArray
from beztraj.double_double import dd_add, dd_mul, fast_two_sum, two_prod, two_sum

__all__ = ["correctly_rounded_positions", "exact_position"]


#: Relative error of one double-double operation, with room to spare
#: (Joldes, Muller & Popescu 2017 bound the accurate algorithms by 3 * 2**-106).
_EPS = 2.0**-102
#: Factor on the error bound: covers the bound's own float evaluation.
_SAFETY = 2.0


def _monomial(control: list[tuple[Fraction, Fraction]]) -> list[tuple[Fraction, Fraction]]:
    """Monomial coefficients ``(alpha_j, beta_j)`` of a Bezier curve with points ``a + b m``."""
    n = len(control) - 1
    out = [(Fraction(0), Fraction(0)) for _ in range(n + 1)]
    for i, (a, b) in enumerate(control):
        for k in range(n - i + 1):  # x^i (1-x)^(n-i) = sum_k C(n-i,k) (-1)^k x^(i+k)
            c = comb(n, i) * comb(n - i, k) * (-1) ** k
            alpha, beta = out[i + k]
            out[i + k] = (alpha + c * a, beta + c * b)
    return out


@functools.cache
def _coefficients() -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """``alpha, beta`` of the time law (in ``m_t``) and the path (in ``m_p``), lowest first.

    Every coefficient is a small dyadic rational, so the floats are exact.
    """
    z, h, one = Fraction(0), Fraction(1, 2), Fraction(1)
    time = _monomial([(z, z), (z, one), (h, z), (one, -one), (one, z)])
    path = _monomial([(z, z)] * 4 + [(z, one), (h, z), (one, -one)] + [(one, z)] * 4)
    out = []
    for coeffs in (time, path):
        for part in range(2):
            values = [c[part] for c in coeffs]
            arr = np.array([float(v) for v in values])
            if any(Fraction(float(v)) != v for v in values):  # pragma: no cover
                raise RuntimeError("position: a coefficient is not a float")
            out.append(arr)
    return out[0], out[1], out[2], out[3]


def _dd_coefficients(
    alpha: FloatArray, beta: FloatArray, m: FloatArray
) -> list[tuple[FloatArray, FloatArray]]:
    """``alpha_j + beta_j m`` per joint as double-doubles (exact to a few 2**-106)."""
    out = []
    for a, b in zip(alpha, beta, strict=True):
        p, e = two_prod(np.full_like(m, b), m)
        out.append(dd_add(p, e, np.full_like(m, a), np.zeros_like(m)))
    return out


def _horner(
    coeffs: list[tuple[FloatArray, FloatArray]], xh: FloatArray, xl: FloatArray
) -> tuple[FloatArray, FloatArray]:
    rh, rl = coeffs[-1]
    for ch, cl in reversed(coeffs[:-1]):
        rh, rl = dd_mul(rh, rl, xh, xl)
        rh, rl = dd_add(rh, rl, ch, cl)
    return rh, rl


def _abs_sum(coeffs: list[tuple[FloatArray, FloatArray]], x: FloatArray, power: int) -> FloatArray:
    """``sum_j j**power |c_j| x**j`` (``power`` 0 or 1), in float: a sum of positive terms."""
    total = np.zeros_like(x)
    for j in range(len(coeffs) - 1, 0, -1):  # Horner on positive terms; c_0 is 0 here
        total = (total + (j**power) * np.abs(coeffs[j][0])) * x
    return total


def correctly_rounded_positions(
    start: FloatArray,
    goal: FloatArray,
    m_t: FloatArray,
    m_p: FloatArray,
    duration: float,
    t: FloatArray,
) -> FloatArray:
    r"""The float nearest to the exact position :math:`q_0 + D s(u(t/T))` of every joint.

    Parameters
    ----------
    start, goal, m_t, m_p : ndarray, shape (n_dof,)
        Ends and shapes of the joints.
    duration : float
        ``T``, s, ``> 0``.
    t : ndarray, shape (...)
        Times, s; ``t <= 0`` gives start, ``t >= T`` gives goal.

    Returns
    -------
    ndarray, shape ``t.shape + (n_dof,)``
        Correctly rounded positions: monotone in ``t`` and within
        ``[min(start, goal), max(start, goal)]``, to the bit.

    Examples
    --------
    >>> one = np.ones(1)
    >>> q = correctly_rounded_positions(0 * one, one, 0.3 * one, 0.5 * one, 2.0,
    ...                                 np.array([0.0, 1.0, 2.0]))
    >>> q[:, 0].tolist()
    [0.0, 0.5, 1.0]
    """
    t_alpha, t_beta, p_alpha, p_beta = _coefficients()
    shape = t.shape + (start.shape[0],)
    tt = np.broadcast_to(t[..., None], shape).reshape(-1, start.shape[0])
    ones = np.ones_like(tt)
    q0, q1 = start * ones, goal * ones
    # y = t / T on the first half, (T - t) / T on the second (the symmetric end),
    # as a double-double: T - t is exact by two_sum, the quotient's residual by two_prod.
    late = tt > 0.5 * duration
    nh, nl = two_sum(np.where(late, duration, tt), np.where(late, -tt, 0.0))
    yh = nh / duration
    ph, pl = two_prod(yh, np.full_like(yh, duration))
    yl = (((nh - ph) - pl) + nl) / duration
    yh, yl = fast_two_sum(yh, yl)
    inside = (tt > 0.0) & (tt < duration)
    yh = np.where(inside, np.clip(yh, 0.0, 0.5), 0.0)
    yl = np.where(inside, yl, 0.0)
    time_c = _dd_coefficients(t_alpha, t_beta, np.asarray(m_t, dtype=np.float64))
    path_c = _dd_coefficients(p_alpha, p_beta, np.asarray(m_p, dtype=np.float64))
    uh, ul = _horner(time_c, yh, yl)
    sh, sl = _horner(path_c, uh, ul)
    # Error bounds (Higham 2002, eq 5.3, per operation _EPS; x's own error adds a
    # derivative term; coefficients add one _EPS sum each).
    n_t, n_p = len(time_c) - 1, len(path_c) - 1
    err_u = ((2 * n_t + 1) * _abs_sum(time_c, yh, 0) + n_t * _abs_sum(time_c, yh, 1)) * _EPS
    u_up = uh + 2.0 * err_u
    err_s = (2 * n_p + 1) * _abs_sum(path_c, u_up, 0) * _EPS + _abs_sum(
        path_c, u_up, 1
    ) / np.maximum(u_up, np.finfo(float).tiny) * err_u
    # q = start + D s early, goal - D s late, with D = goal - start exact.
    dh, dl = two_sum(q1, -q0)
    sign = np.where(late, -1.0, 1.0)
    mh, ml = dd_mul(dh, dl, sign * sh, sign * sl)
    base = np.where(late, q1, q0)
    qh, ql = dd_add(mh, ml, base, np.zeros_like(base))
    err = _SAFETY * (np.abs(dh) * err_s + 4.0 * _EPS * (np.abs(mh) + np.abs(qh)))
    up = np.nextafter(qh, np.inf) - qh
    down = qh - np.nextafter(qh, -np.inf)
    sure = (ql + err < 0.5 * up) & (ql - err > -0.5 * down)
    out = np.where(inside, qh, np.where(tt <= 0.0, q0, q1))
    out = np.where((q1 == q0) & inside, q0, out)
    for i, k in zip(*np.nonzero(inside & ~sure & (q1 != q0)), strict=True):
        out[i, k] = exact_position(
            float(q0[i, k]),
            float(q1[i, k]),
            float(m_t[k]),
            float(m_p[k]),
            duration,
            float(tt[i, k]),
        )
    result: FloatArray = out.reshape(shape)
    return result


def exact_position(
    start: float, goal: float, m_t: float, m_p: float, duration: float, t: float
) -> float:
    """The exact position in rational arithmetic, rounded to the nearest float.

    Examples
    --------
    >>> exact_position(0.0, 1.0, 0.3, 0.5, 2.0, 1.0)
    0.5
    """
    if t <= 0.0:
        return start
    if t >= duration:
        return goal
    x = Fraction(t) / Fraction(duration)
    t_alpha, t_beta, p_alpha, p_beta = _coefficients()
    ft, fp = Fraction(m_t), Fraction(m_p)
    u = Fraction(0)
    for a, b in zip(reversed(t_alpha.tolist()), reversed(t_beta.tolist()), strict=True):
        u = u * x + Fraction(a) + Fraction(b) * ft
    s = Fraction(0)
    for a, b in zip(reversed(p_alpha.tolist()), reversed(p_beta.tolist()), strict=True):
        s = s * u + Fraction(a) + Fraction(b) * fp
    q = Fraction(start) + (Fraction(goal) - Fraction(start)) * s
    return float(q)
