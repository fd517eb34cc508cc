"""Independent reference implementations used only by the tests.

They share no code with the package: de Casteljau evaluation of the two Bezier
curves, a Chebyshev interpolant of the composed position (exact: u(t) is cubic, as
its fourth difference 0 - 4 m_t + 3 - 4 (1 - m_t) + 1 vanishes, and s has degree
10), the roots of its derivatives from the colleague matrix, exact rational
arithmetic on the monomial form, and a vectorized peak oracle (de Casteljau on
hodographs, dense samples, every large local maximum refined by golden section;
about 1e-14 relative) for the random harness and the long property run.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.polynomial import chebyshev as C

_PHI = (5.0**0.5 - 1.0) / 2.0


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


# --- vectorized oracle: de Casteljau on hodographs, samples and golden section -------
def _de_casteljau(control: list[Any], x: np.ndarray) -> np.ndarray:
    pts = list(control)
    while len(pts) > 1:
        pts = [a + x * (b - a) for a, b in zip(pts[:-1], pts[1:], strict=True)]
    return np.asarray(pts[0] + 0.0 * x)


def _hodograph(control: list[Any]) -> list[Any]:
    n = len(control) - 1
    return [n * (b - a) for a, b in zip(control[:-1], control[1:], strict=True)]


def shape_rates(m_t: np.ndarray, m_p: np.ndarray, t_r: np.ndarray) -> np.ndarray:
    """``s', s'', s'''`` at ``T = 1`` (eq 8-11), shape ``(3,) + broadcast shape``."""
    w0 = [0.0 * m_t, m_t, 0.5 + 0.0 * m_t, 1.0 - m_t, 1.0 + 0.0 * m_t]
    z, o = 0.0 * m_p, 1.0 + 0.0 * m_p
    p0 = [z, z, z, z, m_p, 0.5 + z, o - m_p, o, o, o, o]
    w1 = _hodograph(w0)
    w2 = _hodograph(w1)
    w3 = _hodograph(w2)
    p1 = _hodograph(p0)
    p2 = _hodograph(p1)
    p3 = _hodograph(p2)
    u = _de_casteljau(w0, t_r)
    du, ddu, dddu = (_de_casteljau(w, t_r) for w in (w1, w2, w3))
    s1, s2, s3 = (_de_casteljau(p, u) for p in (p1, p2, p3))
    return np.stack([s1 * du, s2 * du**2 + s1 * ddu, s3 * du**3 + 3.0 * s2 * du * ddu + s1 * dddu])


def _golden_max(value: Any, a: np.ndarray, b: np.ndarray, iterations: int) -> np.ndarray:
    """Golden-section search for the maximum of ``value`` on each bracket ``[a, b]``
    (elementwise); returns the largest value met."""
    c, d = b - _PHI * (b - a), a + _PHI * (b - a)
    fc, fd = value(c), value(d)
    top = np.maximum(fc, fd)
    for _ in range(iterations):
        left = fc > fd
        a, b = np.where(left, a, c), np.where(left, d, b)
        new = np.where(left, b - _PHI * (b - a), a + _PHI * (b - a))
        fnew = value(new)
        c, d = np.where(left, new, d), np.where(left, c, new)
        fc, fd = np.where(left, fnew, fd), np.where(left, fc, fnew)
        top = np.maximum(top, fnew)
    out: np.ndarray = top
    return out


def oracle_peaks(
    m_t: np.ndarray, m_p: np.ndarray, cells: int = 512, keep: int = 6, iterations: int = 44
) -> np.ndarray:
    """Suprema of ``|s'|, |s''|, |s'''|`` per shape, shape (3, M): samples + golden section."""
    m_t = np.asarray(m_t, dtype=float)[:, None]
    m_p = np.asarray(m_p, dtype=float)[:, None]
    grid = np.linspace(0.0, 1.0, cells + 1)
    f = np.abs(shape_rates(m_t, m_p, grid[None, :]))
    best = f.max(axis=2)
    inner = f[..., 1:-1]
    score = np.where((inner >= f[..., :-2]) & (inner >= f[..., 2:]), inner, -1.0)
    top = np.argpartition(-score, keep - 1, axis=2)[..., :keep] + 1
    valid = np.take_along_axis(score, top - 1, axis=2) >= 0.0
    order = np.broadcast_to(np.arange(3)[:, None, None], top.shape)
    idx = np.broadcast_to(np.arange(m_t.shape[0])[None, :, None], top.shape)
    mt, mp = m_t[idx, 0], m_p[idx, 0]

    def value(x: np.ndarray) -> np.ndarray:
        return np.abs(np.take_along_axis(shape_rates(mt, mp, x), order[None], axis=0)[0])

    found = _golden_max(value, grid[top - 1], grid[top + 1], iterations)
    refined = np.where(valid, found, 0.0).max(axis=2)
    out: np.ndarray = np.maximum(best, refined)
    return out


def shaped_oracle_peaks(
    m_t: float,
    m_p: float,
    duration: float,
    amplitudes: Any,
    times: Any,
    cells: int = 4096,
    keep: int = 16,
    iterations: int = 80,
) -> np.ndarray:
    """Suprema of ``|f'|, |f''|, |f'''|`` of a shaped unit move, shape (3,).

    ``f(t) = sum_i A_i s(u((t - t_i) / T))``, each copy at rest outside its support.
    Dense samples on every copy's support ``[t_i, t_i + T]`` (the maxima lie there),
    every large sampled local maximum refined by golden section; every value is
    attained, so the result is a lower bound of each supremum, equal to it to about
    1e-14 once the samples separate the maxima. Shares no code with the package.
    """
    amps = np.asarray(amplitudes, dtype=float)
    delays = np.asarray(times, dtype=float) / duration
    mt, mp = np.array([m_t]), np.array([m_p])

    def rates(x: np.ndarray) -> np.ndarray:
        """Shaped ``f', f'', f'''`` at normalized times x (any shape), ``T = 1``."""
        total = np.zeros((3,) + x.shape)
        for a, d in zip(amps, delays, strict=True):
            arg = x - d
            inside = (arg > 0.0) & (arg < 1.0)
            r = shape_rates(mt[0], mp[0], np.clip(arg, 0.0, 1.0))
            total += a * np.where(inside, r, 0.0)
        return total

    grids = [np.linspace(d, d + 1.0, cells + 1) for d in delays]
    best = np.zeros(3)
    starts: list[tuple[int, float, float]] = []
    for x in grids:
        f = np.abs(rates(x))
        best = np.maximum(best, f.max(axis=1))
        inner = f[:, 1:-1]
        is_max = (inner >= f[:, :-2]) & (inner >= f[:, 2:])
        for r in range(3):
            idx = np.flatnonzero(is_max[r]) + 1
            idx = idx[np.argsort(-f[r, idx])][:keep]
            starts += [(r, x[i - 1], x[i + 1]) for i in idx]
    if starts:
        order = np.array([s[0] for s in starts])
        a = np.array([s[1] for s in starts])
        b = np.array([s[2] for s in starts])
        cols = np.arange(order.size)

        def value(x: np.ndarray) -> np.ndarray:
            return np.abs(rates(x)[order, cols])

        np.maximum.at(best, order, _golden_max(value, a, b, iterations))
    out: np.ndarray = best * float(duration) ** -np.arange(1.0, 4.0)
    return out


# --- modal residual by quadrature: y'' + 2 xi w y' + w^2 y = a(t) ----------------------
_GL_NODES, _GL_WEIGHTS = np.polynomial.legendre.leggauss(16)


def modal_residual(motion: Any, joint: int, omega: float, damping: float) -> tuple[float, float]:
    """Free-ringing amplitude after ``motion`` of one mode driven by a joint's acceleration.

    For ``y'' + 2 xi w y' + w^2 y = a(t)`` from rest, the state after the move (the
    joint is at rest from ``T`` on) rings freely with amplitude
    ``sqrt(y^2 + ((y' + xi w y) / w_d)^2) = |z| / w_d``,
    ``z = int_0^T a(tau) exp((-xi w + i w_d)(T - tau)) dtau`` (Duhamel's integral).
    ``z`` is computed by 16-point Gauss-Legendre quadrature on panels between the
    motion's breakpoints, each at most an eighth of the damped period, with ``a``
    from ``motion.at_time`` (no closed form of the package is used). Returns the
    amplitude and a bound on its rounding error (64 eps times the sum of the
    absolute terms, over ``w_d``).
    """
    w_d = omega * math.sqrt(1.0 - damping**2)
    pole = complex(-damping * omega, w_d)
    T = float(motion.duration)
    cuts = np.unique(np.clip(np.asarray(motion.breakpoints, dtype=float), 0.0, T))
    cuts = np.unique(np.concatenate([[0.0, T], cuts]))
    longest = 2.0 * math.pi / w_d / 8.0
    pieces = [
        np.linspace(a, b, max(1, math.ceil((b - a) / longest)) + 1)
        for a, b in zip(cuts[:-1], cuts[1:], strict=True)
        if b > a
    ]
    if not pieces:
        return 0.0, 0.0
    edges = np.unique(np.concatenate(pieces))
    lo, hi = edges[:-1], edges[1:]
    half = 0.5 * (hi - lo)
    t = (0.5 * (lo + hi))[:, None] + half[:, None] * _GL_NODES[None, :]
    acc = motion.at_time(t.ravel())[2][:, joint].reshape(t.shape)
    terms = (half[:, None] * _GL_WEIGHTS[None, :]) * acc * np.exp(pole * (T - t))
    z = complex(math.fsum(terms.real.ravel()), math.fsum(terms.imag.ravel()))
    error = 64.0 * np.finfo(float).eps * float(np.abs(terms).sum())
    return abs(z) / w_d, error / w_d


def exact_end_state(h: Any, jerk0: Any, snap: Any) -> tuple[float, float, float, float]:
    """Position, velocity, acceleration and jerk at the end of ONE segment profile, exactly.

    The profile's floats are taken as exact rationals and the Taylor steps of each
    segment (constant snap) summed in :class:`fractions.Fraction`: no rounding but
    the final conversion. A profile whose float data do not close (a rest-to-rest
    motion whose acceleration is ``1e-21`` off zero through a cruise of ``6e8`` s
    drifts by ``1e-4`` in position) shows it here, whatever the package's own
    integration says.
    """
    pos = vel = acc = Fraction(0)
    jerk = Fraction(0)
    for length, j0, s in zip(
        np.asarray(h, dtype=float).tolist(),
        np.asarray(jerk0, dtype=float).tolist(),
        np.asarray(snap, dtype=float).tolist(),
        strict=True,
    ):
        if length == 0.0:
            continue
        t, j, sn = Fraction(length), Fraction(j0), Fraction(s)
        pos += t * (vel + t * (acc / 2 + t * (j / 6 + t * sn / 24)))
        vel += t * (acc + t * (j / 2 + t * sn / 6))
        acc += t * (j + t * sn / 2)
        jerk = j + sn * t
    return float(pos), float(vel), float(acc), float(jerk)
