r"""Double-double arithmetic: error-free transformations on floats and arrays of them.

A double-double is an unevaluated sum ``hi + lo`` of two floats, about 106 bits.
The transformations are exact (Knuth's TwoSum, Dekker's product with Veltkamp's
splitting): ``two_sum(a, b) == (s, e)`` with ``s + e == a + b`` exactly and ``s``
the rounded sum. They serve the correctly rounded Bezier positions
(:mod:`beztraj.position`) and the shaped profiles' knot times
(:mod:`beztraj.optimal.shaped`). Each function takes floats or arrays of the same
shape (broadcasting as numpy does) and returns the same kind.
"""

from __future__ import annotations

from typing import TypeVar

from beztraj._types import FloatArray

__all__ = ["dd_add", "dd_mul", "fast_two_sum", "two_prod", "two_sum"]

Real = TypeVar("Real", float, FloatArray)

_SPLIT = 134217729.0  # 2**27 + 1, Dekker's splitter


def two_sum(a: Real, b: Real) -> tuple[Real, Real]:
    """``a + b`` rounded and its exact rounding error (Knuth's TwoSum, any order of size).

    Examples
    --------
    >>> two_sum(1.0, 2.0**-60)
    (1.0, 8.673617379884035e-19)
    """
    s = a + b
    bb = s - a
    return s, (a - (s - bb)) + (b - bb)


def fast_two_sum(a: Real, b: Real) -> tuple[Real, Real]:
    """:func:`two_sum` for ``|a| >= |b|`` (or ``a == 0``): three operations."""
    s = a + b
    return s, b - (s - a)


def _split(a: Real) -> tuple[Real, Real]:
    c = _SPLIT * a
    hi = c - (c - a)
    return hi, a - hi


def two_prod(a: Real, b: Real) -> tuple[Real, Real]:
    """``a * b`` rounded and its exact rounding error (Dekker), barring over/underflow.

    Examples
    --------
    >>> p, e = two_prod(1.0 + 2.0**-30, 1.0 + 2.0**-30)
    >>> e == 2.0**-60
    True
    """
    p = a * b
    ah, al = _split(a)
    bh, bl = _split(b)
    return p, ((ah * bh - p) + ah * bl + al * bh) + al * bl


def dd_add(ah: Real, al: Real, bh: Real, bl: Real) -> tuple[Real, Real]:
    """``(ah + al) + (bh + bl)`` as a normalized double-double (relative error ~2**-106)."""
    s, e = two_sum(ah, bh)
    t, f = two_sum(al, bl)
    s, e = fast_two_sum(s, e + t)
    return fast_two_sum(s, e + f)


def dd_mul(ah: Real, al: Real, bh: Real, bl: Real) -> tuple[Real, Real]:
    """``(ah + al) * (bh + bl)`` as a normalized double-double (relative error ~2**-104)."""
    p, e = two_prod(ah, bh)
    return fast_two_sum(p, e + (ah * bl + al * bh))
