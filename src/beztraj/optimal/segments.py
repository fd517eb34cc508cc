r"""One joint's rest-to-rest profile as segments of linear jerk: exact states and certified peaks.

The shared representation of the ``optimal`` family. A profile for a
**non-negative** displacement (the move's sign is applied outside) is ``n``
segments; segment ``k`` lasts ``h[k] >= 0`` s and has the jerk

.. math::

    j(\tau) = j_{0,k} + \sigma_k \tau, \qquad \tau \in [0, h_k],

(``jerk0[k]`` and ``snap[k]``): bang-bang jerk when ``snap == 0``, a snap-limited
profile when the jerk is piecewise linear and continuous. The motion starts at
rest at position 0; acceleration, velocity and position follow by exact
polynomial integration (no sampling):

.. math::

    a = a_k + j_{0,k}\tau + \sigma_k\tau^2/2,\quad
    v = v_k + a_k\tau + j_{0,k}\tau^2/2 + \sigma_k\tau^3/6,\quad
    p = p_k + v_k\tau + a_k\tau^2/2 + j_{0,k}\tau^3/6 + \sigma_k\tau^4/24.

The kernels take arrays of shape ``(..., n)`` (any leading batch shape, e.g. one
row per joint; pad shorter profiles with zero-length segments) and return arrays
of the leading shape. Peaks are certified: the supremum over the continuous
motion, taken at the segment ends and at the closed-form roots of each segment's
derivative polynomials (acceleration extrema where the jerk crosses zero, velocity
extrema where the acceleration does, position extrema where the velocity does).
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction

import numpy as np
from numpy.typing import ArrayLike

from beztraj._types import FloatArray
from beztraj.double_double import dd_add, dd_mul, two_prod, two_sum

#: 1/6 and 1/24 as double-doubles (the Taylor coefficients of the knot states).
_SIXTH = (1.0 / 6.0, float(Fraction(1, 6) - Fraction(1.0 / 6.0)))
_TWENTY_FOURTH = (1.0 / 24.0, float(Fraction(1, 24) - Fraction(1.0 / 24.0)))

__all__ = [
    "ProfilePeaks",
    "Segments",
    "certified_peaks",
    "evaluate",
    "float_knot_states",
    "knot_states",
    "knot_times",
    "position_extremes",
]


#: Bisection steps for a velocity root inside a monotone piece of a segment: 64
#: halvings take any bracket in [0, h] down to the spacing of floats.
_ROOT_BISECTIONS = 64


def knot_times(h: ArrayLike) -> FloatArray:
    """Start time of every segment and the end time, s; shape ``(..., n + 1)``.

    Examples
    --------
    >>> knot_times([0.5, 0.0, 0.25]).tolist()
    [0.0, 0.5, 0.5, 0.75]
    """
    lengths = np.asarray(h, dtype=np.float64)
    zero = np.zeros(lengths.shape[:-1] + (1,))
    return np.concatenate([zero, np.cumsum(lengths, axis=-1)], axis=-1)


def _dd_cumsum(high: FloatArray, low: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Running sums of double-doubles along the last axis, each to about 2**-100.

    numpy's ``cumsum`` of the high parts, and each step's exact rounding error by
    TwoSum (with the difference to ``cumsum``'s own partial sum, which is exact by
    Sterbenz's lemma: the result does not rely on ``cumsum`` being sequential),
    summed with the low parts in a second, plain ``cumsum``.
    """
    total = np.cumsum(high, axis=-1)
    before = np.concatenate([np.zeros(total.shape[:-1] + (1,)), total[..., :-1]], axis=-1)
    summed, error = two_sum(before, high)
    return two_sum(total, np.cumsum(error + low + (summed - total), axis=-1))


def _dd_times_h(h: FloatArray, high: FloatArray, low: FloatArray) -> tuple[FloatArray, FloatArray]:
    return dd_mul(h, np.zeros_like(h), high, low)


def _dd_states(
    length: FloatArray, j0: FloatArray, s: FloatArray
) -> tuple[tuple[FloatArray, FloatArray], ...]:
    r"""Knot position, velocity and acceleration in double-double, shape (..., n + 1) each.

    The Taylor steps :math:`a_{k+1} = a_k + h (j + h s / 2)`,
    :math:`v_{k+1} = v_k + h (a_k + h (j / 2 + h s / 6))`,
    :math:`p_{k+1} = p_k + h (v_k + h (a_k / 2 + h (j / 6 + h s / 24)))` in
    double-double, summed by :func:`_dd_cumsum`: the states are the exact ones of the
    float data to about ``2**-100`` of the largest term. Plain float sums are off by
    ``eps`` times the largest partial sum, which matters twice: a cruise far longer
    than the ramps turns the acceleration's rounding (1e-21 through 6e8 s) into a
    position that never closes (1e-4), and a joint stretched by synchronization that
    swings far (velocity 0.057 over a move of 9.5e-6) loses 2e-12 of its distance.
    """
    zero_h = np.zeros_like(length)
    sixth = (np.full_like(length, _SIXTH[0]), np.full_like(length, _SIXTH[1]))
    twenty_fourth = (
        np.full_like(length, _TWENTY_FOURTH[0]),
        np.full_like(length, _TWENTY_FOURTH[1]),
    )
    snap_h = two_prod(s, length)
    # a-step: h (j + (s h) / 2)
    inner = dd_add(j0, zero_h, snap_h[0] / 2.0, snap_h[1] / 2.0)
    a_hi, a_lo = _dd_cumsum(*_dd_times_h(length, *inner))
    pad = np.zeros(length.shape[:-1] + (1,))
    a_hi, a_lo = np.concatenate([pad, a_hi], axis=-1), np.concatenate([pad, a_lo], axis=-1)
    a_k = (a_hi[..., :-1], a_lo[..., :-1])
    # v-step: h (a_k + h (j / 2 + (s h) / 6))
    w = dd_add(j0 / 2.0, zero_h, *dd_mul(*snap_h, *sixth))
    w = dd_add(*a_k, *_dd_times_h(length, *w))
    v_hi, v_lo = _dd_cumsum(*_dd_times_h(length, *w))
    v_hi, v_lo = np.concatenate([pad, v_hi], axis=-1), np.concatenate([pad, v_lo], axis=-1)
    v_k = (v_hi[..., :-1], v_lo[..., :-1])
    # p-step: h (v_k + h (a_k / 2 + h (j / 6 + (s h) / 24)))
    u = dd_add(*dd_mul(j0, zero_h, *sixth), *dd_mul(*snap_h, *twenty_fourth))
    u = dd_add(a_k[0] / 2.0, a_k[1] / 2.0, *_dd_times_h(length, *u))
    u = dd_add(*v_k, *_dd_times_h(length, *u))
    p_hi, p_lo = _dd_cumsum(*_dd_times_h(length, *u))
    p_hi, p_lo = np.concatenate([pad, p_hi], axis=-1), np.concatenate([pad, p_lo], axis=-1)
    return (p_hi, p_lo), (v_hi, v_lo), (a_hi, a_lo)


def float_knot_states(
    h: ArrayLike, jerk0: ArrayLike, snap: ArrayLike
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """:func:`knot_states` summed in plain float arithmetic, about ten times faster.

    Off by ``eps`` times the largest partial sum (see :func:`_dd_states`): for the
    solvers' inner iterations (the switch-time program, the grid profile's linear
    maps), whose results are certified and closed with :func:`knot_states`.
    Shapes as :func:`knot_states`.
    """
    length = np.asarray(h, dtype=np.float64)
    j0 = np.asarray(jerk0, dtype=np.float64)
    s = np.asarray(snap, dtype=np.float64)
    h2 = length * length
    h3 = h2 * length
    zero = np.zeros(length.shape[:-1] + (1,))
    a = np.concatenate([zero, np.cumsum(j0 * length + s * h2 / 2.0, axis=-1)], axis=-1)
    a_k = a[..., :-1]
    dv = a_k * length + j0 * h2 / 2.0 + s * h3 / 6.0
    v = np.concatenate([zero, np.cumsum(dv, axis=-1)], axis=-1)
    v_k = v[..., :-1]
    dp = v_k * length + a_k * h2 / 2.0 + j0 * h3 / 6.0 + s * h2 * h2 / 24.0
    p = np.concatenate([zero, np.cumsum(dp, axis=-1)], axis=-1)
    j = np.concatenate([j0, (j0 + s * length)[..., -1:]], axis=-1)
    return p, v, a, j


def knot_states(
    h: ArrayLike, jerk0: ArrayLike, snap: ArrayLike
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    r"""Exact position, velocity, acceleration and jerk at every knot, from rest at 0.

    The exact states of the float data, each rounded once: the Taylor steps are
    summed in double-double (:func:`_dd_states`), so a long cruise or a joint that
    swings far beyond its distance keeps its end state (plain sums:
    :func:`float_knot_states`).

    Parameters
    ----------
    h, jerk0, snap : array_like, shape (..., n)
        Segment durations (s, ``>= 0``), jerk at each segment's start (units/s³)
        and its constant snap (units/s⁴).

    Returns
    -------
    p, v, a, j : ndarray, shape (..., n + 1)
        State at the knots :func:`knot_times`. ``p``, ``v``, ``a`` are continuous.
        The jerk may jump at a knot: ``j[..., k]`` for ``k < n`` is the jerk at the
        start of segment ``k`` (``jerk0``), ``j[..., n]`` the jerk at the end of the
        last segment.

    Examples
    --------
    A jerk pulse of +1 for 1 s then -1 for 1 s ends at acceleration 0:

    >>> p, v, a, j = knot_states([1.0, 1.0], [1.0, -1.0], [0.0, 0.0])
    >>> a.tolist(), v.tolist(), p.tolist()
    ([0.0, 1.0, 0.0], [0.0, 0.5, 1.0], [0.0, 0.16666666666666666, 1.0])
    """
    length = np.asarray(h, dtype=np.float64)
    j0 = np.asarray(jerk0, dtype=np.float64)
    s = np.asarray(snap, dtype=np.float64)
    (p_hi, p_lo), (v_hi, v_lo), (a_hi, a_lo) = _dd_states(length, j0, s)
    p, v, a = p_hi + p_lo, v_hi + v_lo, a_hi + a_lo
    j = np.concatenate([j0, (j0 + s * length)[..., -1:]], axis=-1)
    return p, v, a, j


def _local_state(
    tau: FloatArray,
    p0: FloatArray,
    v0: FloatArray,
    a0: FloatArray,
    j0: FloatArray,
    s: FloatArray,
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """Position, velocity, acceleration and jerk ``tau`` s into a segment (Horner forms)."""
    jerk = j0 + s * tau
    acc = a0 + tau * (j0 + tau * s / 2.0)
    vel = v0 + tau * (a0 + tau * (j0 / 2.0 + tau * s / 6.0))
    pos = p0 + tau * (v0 + tau * (a0 / 2.0 + tau * (j0 / 6.0 + tau * s / 24.0)))
    return pos, vel, acc, jerk


def evaluate(
    h: ArrayLike,
    jerk0: ArrayLike,
    snap: ArrayLike,
    t: ArrayLike,
    states: tuple[FloatArray, FloatArray, FloatArray] | None = None,
) -> FloatArray:
    """Position, velocity, acceleration, jerk and snap of ONE profile at times ``t``.

    Parameters
    ----------
    h, jerk0, snap : array_like, shape (n,)
        The segments (see the module docstring).
    t : array_like, any shape
        Times, s. Before 0 the motion rests at 0; from the end time on it rests at
        its final position (all derivatives 0).
    states : tuple of ndarray, shape (n + 1,) each, optional
        The knot position, velocity and acceleration (:func:`knot_states`), when the
        caller keeps them; computed otherwise.

    Returns
    -------
    ndarray, shape (5,) + t.shape
        Rows: position, velocity (units/s), acceleration (units/s²), jerk
        (units/s³), snap (units/s⁴). At a knot the right-hand limit is returned.

    Examples
    --------
    >>> out = evaluate([1.0, 1.0], [1.0, -1.0], [0.0, 0.0], [0.5, 1.0, 2.0])
    >>> out[2].tolist(), out[3].tolist()
    ([0.5, 1.0, 0.0], [1.0, -1.0, 0.0])
    """
    length = np.asarray(h, dtype=np.float64)
    j0 = np.asarray(jerk0, dtype=np.float64)
    s = np.asarray(snap, dtype=np.float64)
    times = np.asarray(t, dtype=np.float64)
    knots = knot_times(length)
    p, v, a = knot_states(length, j0, s)[:3] if states is None else states
    end = knots[-1]
    flat = times.ravel()
    out = np.zeros((5, flat.size))
    if length.size == 0 or end <= 0.0:
        return out.reshape((5,) + times.shape)
    i = np.clip(np.searchsorted(knots, flat, side="right") - 1, 0, length.size - 1)
    tau = np.clip(flat - knots[i], 0.0, length[i])
    pos, vel, acc, jerk = _local_state(tau, p[i], v[i], a[i], j0[i], s[i])
    moving = (flat >= 0.0) & (flat < end)
    out[0] = np.where(moving, pos, np.where(flat < 0.0, 0.0, p[-1]))
    out[1] = np.where(moving, vel, 0.0)
    out[2] = np.where(moving, acc, 0.0)
    out[3] = np.where(moving, jerk, 0.0)
    out[4] = np.where(moving, s[i], 0.0)
    # "+ 0.0" turns -0.0 into 0.0.
    return out.reshape((5,) + times.shape) + 0.0


@dataclass(frozen=True)
class ProfilePeaks:
    """Certified suprema over the continuous motion; each array has the batch shape.

    Attributes
    ----------
    velocity, acceleration, jerk, snap : ndarray
        ``sup |v|`` (units/s), ``sup |a|`` (units/s²), ``sup |j|`` (units/s³) and
        ``max |snap|`` over segments of positive length (units/s⁴; the snap between
        jumps of the jerk, which are not counted here).
    """

    velocity: FloatArray
    acceleration: FloatArray
    jerk: FloatArray
    snap: FloatArray


def _quadratic_roots(
    c0: FloatArray, c1: FloatArray, c2: FloatArray
) -> tuple[FloatArray, FloatArray]:
    """Real roots of ``c0 + c1 x + c2 x^2``, stable form; ``nan`` where there is none."""
    with np.errstate(divide="ignore", invalid="ignore"):
        disc = c1 * c1 - 4.0 * c2 * c0
        root_disc = np.sqrt(np.where(disc >= 0.0, disc, np.nan))
        q = -0.5 * (c1 + np.where(c1 >= 0.0, root_disc, -root_disc))
        quad = c2 != 0.0
        first = np.where(quad, q / np.where(quad, c2, 1.0), np.nan)
        second = np.where(q != 0.0, c0 / np.where(q != 0.0, q, 1.0), np.nan)
        linear = np.where(c1 != 0.0, -c0 / np.where(c1 != 0.0, c1, 1.0), np.nan)
    return np.where(quad, first, linear), np.where(quad, second, np.nan)


def _inside(root: FloatArray, length: FloatArray) -> FloatArray:
    """``root`` where it lies strictly inside ``(0, length)``, else 0 (a segment end)."""
    ok = np.isfinite(root) & (root > 0.0) & (root < length)
    return np.where(ok, root, 0.0)


def certified_peaks(h: ArrayLike, jerk0: ArrayLike, snap: ArrayLike) -> ProfilePeaks:
    r"""Certified ``sup |v|, |a|, |j|, |snap|`` over the continuous motion.

    Each segment's candidates are its two ends and the interior roots of the next
    derivative: the jerk's zero :math:`\tau = -j_0/\sigma` for the acceleration, the
    acceleration's (at most two, closed-form quadratic) zeros for the velocity.

    Parameters
    ----------
    h, jerk0, snap : array_like, shape (..., n)
        The segments.

    Returns
    -------
    ProfilePeaks
        Arrays of shape ``(...)``.

    Examples
    --------
    A triangular jerk (snap +-1, jerk continuous) that peaks at 1 at t = 1:

    >>> pk = certified_peaks([1.0, 1.0], [0.0, 1.0], [1.0, -1.0])
    >>> pk.jerk.tolist(), pk.acceleration.tolist(), pk.snap.tolist()
    (1.0, 1.0, 1.0)
    """
    length = np.asarray(h, dtype=np.float64)
    j0 = np.asarray(jerk0, dtype=np.float64)
    s = np.asarray(snap, dtype=np.float64)
    _, v, a, _ = knot_states(length, j0, s)
    a_k, v_k = a[..., :-1], v[..., :-1]
    live = length > 0.0
    j_end = j0 + s * length
    jerk = np.max(np.where(live, np.maximum(np.abs(j0), np.abs(j_end)), 0.0), axis=-1)
    snap_peak = np.max(np.where(live, np.abs(s), 0.0), axis=-1)
    # Acceleration: ends (knots) and the jerk's zero inside a segment.
    with np.errstate(divide="ignore", invalid="ignore"):
        jerk_zero = np.where(s != 0.0, -j0 / np.where(s != 0.0, s, 1.0), np.nan)
    tau_a = _inside(jerk_zero, length)
    a_inner = a_k + tau_a * (j0 + tau_a * s / 2.0)
    acceleration = np.maximum(
        np.max(np.abs(a), axis=-1), np.max(np.where(live, np.abs(a_inner), 0.0), axis=-1)
    )
    # Velocity: knots and the acceleration's zeros inside a segment.
    velocity = np.max(np.abs(v), axis=-1)
    for root in _quadratic_roots(a_k, j0, s / 2.0):
        tau = _inside(root, length)
        v_inner = v_k + tau * (a_k + tau * (j0 / 2.0 + tau * s / 6.0))
        velocity = np.maximum(velocity, np.max(np.where(live, np.abs(v_inner), 0.0), axis=-1))
    return ProfilePeaks(velocity, acceleration, jerk, snap_peak)


def position_extremes(
    h: ArrayLike, jerk0: ArrayLike, snap: ArrayLike
) -> tuple[FloatArray, FloatArray]:
    r"""Certified minimum and maximum position over the continuous motion.

    The candidates are the knots and the velocity's zeros inside a segment. The
    acceleration's zeros cut each segment into at most three pieces on which the
    velocity (a cubic) is monotone; a piece whose end velocities differ in sign
    holds one zero, found by bisection to the spacing of floats. A profile whose
    velocity never changes sign (every time-optimal one) has its extremes at the
    two ends and needs no search.

    Parameters
    ----------
    h, jerk0, snap : array_like, shape (..., n)
        The segments.

    Returns
    -------
    low, high : ndarray, shape (...)
        Position extremes, units (the start is 0).

    Examples
    --------
    An overshoot: the velocity turns negative inside the second segment, at
    :math:`\tau = 1 + \sqrt 2`, where the position peaks at :math:`1 + 2\sqrt 2 / 3`:

    >>> low, high = position_extremes([1.0, 3.0], [1.0, -1.0], [0.0, 0.0])
    >>> float(low), round(float(high), 12), round(1 + 2 * 2**0.5 / 3, 12)
    (0.0, 1.942809041582, 1.942809041582)
    """
    shape_in = np.shape(h)
    n = shape_in[-1] if shape_in else 1
    length = np.asarray(h, dtype=np.float64).reshape(-1, n)
    j0 = np.asarray(jerk0, dtype=np.float64).reshape(-1, n)
    s = np.asarray(snap, dtype=np.float64).reshape(-1, n)
    p, v, a, _ = knot_states(length, j0, s)
    low, high = np.min(p, axis=-1), np.max(p, axis=-1)
    out_shape = shape_in[:-1]
    p_k, v_k, a_k = p[..., :-1], v[..., :-1], a[..., :-1]
    r1, r2 = _quadratic_roots(a_k, j0, s / 2.0)
    cuts = np.sort(np.stack([_inside(r1, length), _inside(r2, length)], axis=-1), axis=-1)
    # Pieces [0, c1], [c1, c2], [c2, h] (a cut at 0 gives an empty piece).
    bounds = np.stack(
        [np.zeros_like(length), cuts[..., 0], np.maximum(cuts[..., 1], cuts[..., 0]), length],
        axis=-1,
    )
    # Where a segment has no interior zero of the acceleration its cut is 0.
    bounds[..., 2] = np.where(cuts[..., 1] > 0.0, bounds[..., 2], bounds[..., 1])
    lo_t, hi_t = bounds[..., :-1], bounds[..., 1:]

    def vel(tau: FloatArray) -> FloatArray:
        return v_k[..., None] + tau * (
            a_k[..., None] + tau * (j0[..., None] / 2.0 + tau * s[..., None] / 6.0)
        )

    v_lo, v_hi = vel(lo_t), vel(hi_t)
    crossing = (hi_t > lo_t) & (np.sign(v_lo) * np.sign(v_hi) < 0.0)
    if not np.any(crossing):
        return low.reshape(out_shape), high.reshape(out_shape)
    lo, hi = lo_t[crossing], hi_t[crossing]
    sign_lo = np.sign(v_lo[crossing])
    row, seg, _ = np.nonzero(crossing)
    pv, vv, av = p_k[row, seg], v_k[row, seg], a_k[row, seg]
    jv, sv = j0[row, seg], s[row, seg]
    for _ in range(_ROOT_BISECTIONS):
        mid = 0.5 * (lo + hi)
        vm = vv + mid * (av + mid * (jv / 2.0 + mid * sv / 6.0))
        left = np.sign(vm) == sign_lo
        lo = np.where(left, mid, lo)
        hi = np.where(left, hi, mid)
    root = 0.5 * (lo + hi)
    pos = pv + root * (vv + root * (av / 2.0 + root * (jv / 6.0 + root * sv / 24.0)))
    np.minimum.at(low, row, pos)
    np.maximum.at(high, row, pos)
    return low.reshape(out_shape), high.reshape(out_shape)


@dataclass(frozen=True)
class Segments:
    """One joint's profile, frozen: segment durations, start jerks and snaps, shape (n,).

    A thin holder over the kernels of this module (see the module docstring).

    Examples
    --------
    >>> seg = Segments.from_arrays([1.0, 1.0], [1.0, -1.0], [0.0, 0.0])
    >>> seg.duration, seg.displacement, seg.peaks().velocity.tolist()
    (2.0, 1.0, 1.0)
    """

    h: FloatArray
    jerk0: FloatArray
    snap: FloatArray

    @classmethod
    def from_arrays(cls, h: ArrayLike, jerk0: ArrayLike, snap: ArrayLike) -> Segments:
        """Copy the three arrays into read-only float64 arrays of one shape (n,)."""
        arrays = [np.array(x, dtype=np.float64, ndmin=1) for x in (h, jerk0, snap)]
        for arr in arrays:
            arr.setflags(write=False)
        return cls(arrays[0], arrays[1], arrays[2])

    @property
    def duration(self) -> float:
        """Total time, s."""
        return float(np.sum(self.h))

    @property
    def displacement(self) -> float:
        """Final position, units (exact integration)."""
        return float(knot_states(self.h, self.jerk0, self.snap)[0][-1])

    def knot_states(self) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
        """See :func:`knot_states`."""
        return knot_states(self.h, self.jerk0, self.snap)

    def evaluate(self, t: ArrayLike) -> FloatArray:
        """See :func:`evaluate`; shape ``(5,) + t.shape``."""
        return evaluate(self.h, self.jerk0, self.snap, t)

    def peaks(self) -> ProfilePeaks:
        """See :func:`certified_peaks`."""
        return certified_peaks(self.h, self.jerk0, self.snap)

    def position_extremes(self) -> tuple[float, float]:
        """See :func:`position_extremes`."""
        low, high = position_extremes(self.h, self.jerk0, self.snap)
        return float(low), float(high)
