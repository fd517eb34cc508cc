"""Independent reference implementations used only by the tests.

They share no code with the package: de Casteljau evaluation of the two Bezier
curves, a Chebyshev interpolant of the composed position (exact: u(t) is cubic, as
its fourth difference 0 - 4 m_t + 3 - 4 (1 - m_t) + 1 vanishes, and s has degree
10), the roots of its derivatives from the colleague matrix, and exact rational
arithmetic on the monomial form.
"""

from __future__ import annotations

import numpy as np
from numpy.polynomial import chebyshev as C


def de_casteljau(control, x):
    x = np.asarray(x, dtype=float)
    points = [np.full_like(x, c, dtype=float) for c in control]
    while len(points) > 1:
        points = [(1 - x) * a + x * b for a, b in zip(points[:-1], points[1:], strict=True)]
    return points[0]


def position(m_t, m_p, t_r):
    u = de_casteljau([0.0, m_t, 0.5, 1.0 - m_t, 1.0], t_r)
    return de_casteljau([0, 0, 0, 0, m_p, 0.5, 1 - m_p, 1, 1, 1, 1], u)


def chebyshev_position(m_t, m_p, degree=30):
    """Chebyshev interpolant of s(u(t)) on [0, 1]: exact, as u is cubic and s has degree 10."""
    return C.Chebyshev.interpolate(lambda x: position(m_t, m_p, x), degree, domain=[0.0, 1.0])


def peaks(m_t, m_p):
    """Suprema of |s'|, |s''|, |s'''| on [0, 1] from the roots of the next derivative."""
    cheb = chebyshev_position(m_t, m_p)
    out = []
    for r in (1, 2, 3):
        f = cheb.deriv(r)
        roots = f.deriv().roots()
        roots = roots[np.abs(roots.imag) < 1e-9].real
        candidates = np.concatenate([roots[(roots >= 0.0) & (roots <= 1.0)], [0.0, 1.0]])
        out.append(np.abs(f(candidates)).max())
    return np.array(out)


def dense_peaks(motion, n=200_001):
    """Largest |qd|, |qdd|, |qddd| per joint on a dense grid: a lower bound of the supremum."""
    t = np.linspace(0.0, motion.duration, n)
    _, qd, qdd, qddd = motion.at_time(t)
    return np.abs(qd).max(axis=0), np.abs(qdd).max(axis=0), np.abs(qddd).max(axis=0)


# --- exact rational arithmetic: no rounding at all ---------------------------------
from fractions import Fraction  # noqa: E402
from math import comb  # noqa: E402


def _bezier_monomial(control):
    """Exact monomial coefficients (lowest first) of a Bezier curve with rational points."""
    n = len(control) - 1
    coeffs = [Fraction(0)] * (n + 1)
    for i, p in enumerate(control):
        for k in range(n - i + 1):  # x^i (1-x)^(n-i) = sum_k C(n-i,k) (-1)^k x^(i+k)
            coeffs[i + k] += Fraction(comb(n, i) * comb(n - i, k) * (-1) ** k) * p
    return coeffs


def _mul(a, b):
    out = [Fraction(0)] * (len(a) + len(b) - 1)
    for i, x in enumerate(a):
        for j, y in enumerate(b):
            out[i + j] += x * y
    return out


def exact_position_poly(m_t, m_p):
    """s(u(t)) as exact rational monomial coefficients, for rational m_t, m_p."""
    m_t, m_p, half = Fraction(m_t), Fraction(m_p), Fraction(1, 2)
    u = _bezier_monomial([Fraction(0), m_t, half, 1 - m_t, Fraction(1)])
    s = _bezier_monomial([0, 0, 0, 0, m_p, half, 1 - m_p, 1, 1, 1, 1])
    out = [Fraction(0)]
    for c in reversed(s):  # Horner in polynomials
        out = _mul(out, u)
        out[0] += c
    while len(out) > 1 and out[-1] == 0:
        out.pop()
    return out


def exact_derivative(poly, t, order):
    """Exact value of the order-th derivative at rational t, returned as float."""
    t = Fraction(t)
    total = Fraction(0)
    for k in range(order, len(poly)):
        falling = 1
        for i in range(order):
            falling *= k - i
        total += poly[k] * falling * t ** (k - order)
    return float(total)
